// Sub-commands listed in `flemc --help` before they exist. To implement one, write
// apps/<name>_command.cpp defining its register function and delete its line here.
#include "cli.hpp"
#include "commands.hpp"

namespace flemc::cli {

void registerPlanCommand(CLI::App& app) {
  registerPendingCommand(app, "plan", "Plan a snap-continuous trajectory through waypoints",
                         "issue 3");
}
void registerSimulateCommand(CLI::App& app) {
  registerPendingCommand(app, "simulate", "Simulate FL-EMC and SE(3) in closed loop", "issue 4");
}
void registerTuneCommand(CLI::App& app) {
  registerPendingCommand(app, "tune", "Auto-tune controller gains against simulated scenarios",
                         "issue 5");
}
void registerDemoCommand(CLI::App& app) {
  registerPendingCommand(app, "demo",
                         "Run the whole pipeline on a config (default data/configs/demo.yaml)",
                         "issue 7");
}
void registerLogCommand(CLI::App& app) {
  registerPendingCommand(app, "log", "Show what a flight log holds (signals, rates, gaps)",
                         "issue 6");
}

}  // namespace flemc::cli
