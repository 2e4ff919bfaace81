// Sub-commands listed in `flemc --help` before they exist. To implement one, write
// apps/<name>_command.cpp defining its register function and delete its line here.
#include "cli.hpp"
#include "commands.hpp"

namespace flemc::cli {

void registerIdentifyCommand(CLI::App& app) {
  registerPendingCommand(app, "identify", "Identify vehicle parameters from flight logs",
                         "issue 6");
}

}  // namespace flemc::cli
