#pragma once
// One registration function per sub-command, each defined in its own apps/<name>_command.cpp
// (or, until it exists, as a one-line placeholder in apps/pending_commands.cpp).

#include <CLI/CLI.hpp>

namespace flemc::cli {

void registerPlanCommand(CLI::App& app);
void registerSimulateCommand(CLI::App& app);
void registerTuneCommand(CLI::App& app);
void registerIdentifyCommand(CLI::App& app);
void registerDemoCommand(CLI::App& app);
void registerConfigCommand(CLI::App& app);
void registerLogCommand(CLI::App& app);

}  // namespace flemc::cli
