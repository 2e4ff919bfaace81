#pragma once
// One registration function per sub-command, each defined in its own apps/<name>_command.cpp,
// and the program assembled from them (flemc_app.cpp).

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

namespace flemc::cli {

void registerPlanCommand(CLI::App& app);
void registerSimulateCommand(CLI::App& app);
void registerTuneCommand(CLI::App& app);
void registerIdentifyCommand(CLI::App& app);
void registerDemoCommand(CLI::App& app);
void registerConfigCommand(CLI::App& app);
void registerLogCommand(CLI::App& app);
void registerAnalyzeCommand(CLI::App& app);
void registerCampaignCommand(CLI::App& app);

/// The flemc program: every sub-command registered.
std::unique_ptr<CLI::App> makeFlemcApp();
/// `flemc <args>` in this process (what `flemc demo` runs its stages with); the exit code.
int runFlemc(const std::vector<std::string>& args);

/// The demo config, relative to the source tree or to the installed data folder.
inline constexpr const char* kDemoConfig = "data/configs/demo.yaml";
/// <source>/data/configs/demo.yaml when it exists, else the installed copy.
std::string defaultDemoConfigFile();

}  // namespace flemc::cli
