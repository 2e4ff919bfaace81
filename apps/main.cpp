// flemc command-line entry point: one sub-command per file in apps/.
#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"flemc: feedback-linearized quadrotor planning, EMC tuning and identification"};
  app.set_version_flag("--version", std::string("flemc ") + FLEMC_VERSION);
  app.require_subcommand(1);
  app.add_subcommand("demo", "Run the whole pipeline on a config (default data/configs/demo.yaml)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return 0;
}
