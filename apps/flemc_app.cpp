#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli.hpp"
#include "commands.hpp"

namespace flemc::cli {

std::unique_ptr<CLI::App> makeFlemcApp() {
  auto app = std::make_unique<CLI::App>(
      "flemc: feedback-linearized quadrotor planning, EMC tuning and identification");
  app->set_version_flag("--version", std::string("flemc ") + FLEMC_VERSION);
  app->require_subcommand(1);
  registerPlanCommand(*app);
  registerSimulateCommand(*app);
  registerAnalyzeCommand(*app);
  registerCampaignCommand(*app);
  registerTuneCommand(*app);
  registerIdentifyCommand(*app);
  registerDemoCommand(*app);
  registerConfigCommand(*app);
  registerLogCommand(*app);
  return app;
}

int runFlemc(const std::vector<std::string>& args) {
  std::vector<std::string> storage{"flemc"};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : storage) argv.push_back(s.data());
  const std::unique_ptr<CLI::App> app = makeFlemcApp();
  return run(*app, static_cast<int>(argv.size()), argv.data());
}

std::string defaultDemoConfigFile() {
  const std::filesystem::path in_source = std::filesystem::path(FLEMC_SOURCE_DIR) / kDemoConfig;
  if (std::filesystem::exists(in_source)) return in_source.string();
  return (std::filesystem::path(FLEMC_INSTALLED_SHARE_DIR) / kDemoConfig).string();
}

}  // namespace flemc::cli
