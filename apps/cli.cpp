#include "cli.hpp"

#include <exception>
#include <iostream>

#include "flemc/logs/input_file.hpp"
#include "flemc/schema/error.hpp"

namespace flemc::cli {

CLI::Option* addGainsOption(CLI::App& command, std::string& gains_file) {
  return command
      .add_option("--gains", gains_file,
                  "Controller gains: a gains.yaml from `flemc tune` (replaces the config's "
                  "controller: section)")
      ->check(CLI::ExistingFile)
      ->type_name("FILE");
}

int run(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive here too, with exit code 0.
    return app.exit(e) == 0 ? kExitOk : kExitUsageError;
  } catch (const ConfigError& e) {
    std::cerr << "flemc: config error: " << e.what() << "\n";
    return kExitUsageError;
  } catch (const InputError& e) {  // a bad log or input file is the user's input, like a config
    std::cerr << "flemc: input error: " << e.what() << "\n";
    return kExitUsageError;
  } catch (const CommandError& e) {
    std::cerr << "flemc: " << e.what() << "\n";
    return e.code();
  } catch (const std::exception& e) {
    std::cerr << "flemc: error: " << e.what() << "\n";
    return kExitRuntimeFailure;
  }
}

}  // namespace flemc::cli
