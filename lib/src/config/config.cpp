#include "flemc/config/config.hpp"

#include <string>

#include "flemc/config/disturbance_model.hpp"
#include "flemc/schema/validator.hpp"
#include "flemc/schema/writer.hpp"

namespace flemc {

Config loadConfigFile(const std::filesystem::path& file, const ConfigLoadOptions& options) {
  Config config;
  ConfigReader reader(options);
  reader.readFile(file, config);
  loadControllerDisturbanceModel(config.controller, reader.locations(), "controller",
                                 file.parent_path());
  return config;
}

Config loadConfigString(std::string_view text, const std::string& name,
                        const ConfigLoadOptions& options) {
  Config config;
  ConfigReader reader(options);
  reader.readString(text, name, config);
  loadControllerDisturbanceModel(
      config.controller, reader.locations(), "controller",
      options.base_dir.empty() ? std::filesystem::path(name).parent_path() : options.base_dir);
  return config;
}

std::string configToYaml(const Config& config, std::string_view header) {
  return toConfigYaml(config, header);
}

std::string defaultConfigYaml() {
  return configToYaml(Config{},
                      "flemc configuration: every key with its default value.\n"
                      "SI units (m, s, rad, kg, N); angles in radians. Unknown keys are errors.\n"
                      "A key marked 'required' must be given when its section is written out.");
}

void validateConfig(const Config& config) { validateConfigStruct(config); }

void Config::check(const CheckContext& c) const {
  if (campaign.scenario.empty()) return;
  bool found = false;
  for (const Scenario& s : simulation.scenarios) found = found || s.name == campaign.scenario;
  c.require(found, "campaign.scenario",
            "names no scenario of simulation.scenarios (\"" + campaign.scenario + "\")");
}

}  // namespace flemc
