#include "cli.hpp"

#include <exception>
#include <iostream>

#include "flemc/logs/input_file.hpp"
#include "flemc/schema/error.hpp"
#include "flemc/tune/process_group.hpp"

namespace flemc::cli {

CLI::Option* addGainsOption(CLI::App& command, std::string& gains_file) {
  return command
      .add_option("--gains", gains_file,
                  "Controller gains: a gains.yaml from `flemc tune` (replaces the config's "
                  "controller: section)")
      ->check(CLI::ExistingFile)
      ->type_name("FILE");
}

int run(CLI::App& app, int argc, char** argv, std::string* error) {
  const auto fail = [&](int code, const std::string& message) {
    if (error != nullptr) *error = message;
    // Under MPI the ranks usually fail alike (the same config): rank 0 speaks for them.
    if (ProcessGroup::world().isRoot()) std::cerr << "flemc: " << message << "\n";
    return code;
  };
  try {
    app.parse(argc, argv);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive here too, with exit code 0.
    return app.exit(e) == 0 ? kExitOk : kExitUsageError;
  } catch (const ConfigError& e) {
    return fail(kExitUsageError, std::string("config error: ") + e.what());
  } catch (const InputError& e) {  // a bad log or input file is the user's input, like a config
    return fail(kExitUsageError, std::string("input error: ") + e.what());
  } catch (const CommandError& e) {
    return fail(e.code(), e.what());
  } catch (const std::exception& e) {
    return fail(kExitRuntimeFailure, std::string("error: ") + e.what());
  }
}

}  // namespace flemc::cli
