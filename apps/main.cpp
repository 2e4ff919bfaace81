// flemc command-line entry point: one sub-command per file in apps/.
#include <CLI/CLI.hpp>

#include <string>

#include "cli.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"flemc: feedback-linearized quadrotor planning, EMC tuning and identification"};
  app.set_version_flag("--version", std::string("flemc ") + FLEMC_VERSION);
  app.require_subcommand(1);
  flemc::cli::registerPlanCommand(app);
  flemc::cli::registerSimulateCommand(app);
  flemc::cli::registerTuneCommand(app);
  flemc::cli::registerIdentifyCommand(app);
  flemc::cli::registerDemoCommand(app);
  flemc::cli::registerConfigCommand(app);
  flemc::cli::registerLogCommand(app);
  return flemc::cli::run(app, argc, argv);
}
