// Defaults and resolved configs survive YAML and back unchanged; the demo config loads.
#include <gtest/gtest.h>

#include <string>

#include "support/config_test_util.hpp"
#include "flemc/config/config.hpp"

namespace flemc {
namespace {

ConfigLoadOptions sourceTreeOptions() {
  ConfigLoadOptions options;
  options.data_dirs = {std::filesystem::path(FLEMC_SOURCE_DIR) / "data"};
  return options;
}

TEST(ConfigRoundTrip, DefaultsLoadBackToTheDefaultStructs) {
  const std::string yaml = defaultConfigYaml();
  SCOPED_TRACE(yaml);
  const Config loaded = loadConfigString(yaml, "<defaults>", sourceTreeOptions());
  EXPECT_EQ(loaded.vehicle, Config{}.vehicle);
  // Writing the loaded config again gives the same text: nothing is lost or reformatted.
  EXPECT_EQ(configToYaml(loaded, "flemc configuration: every key with its default value.\n"
                                 "SI units (m, s, rad, kg, N); angles in radians. Unknown keys "
                                 "are errors.\nA key marked 'required' must be given when its "
                                 "section is written out."),
            yaml);
}

TEST(ConfigRoundTrip, DefaultsAreValid) { EXPECT_NO_THROW(validateConfig(Config{})); }

TEST(ConfigRoundTrip, ResolvedPresetsLoadBackUnchanged) {
  for (const std::string name : {"crazyflie", "hummingbird", "iris"}) {
    const Config config = loadConfigString("vehicle: " + name + "\n", "<" + name + ">",
                                           sourceTreeOptions());
    const std::string yaml = configToYaml(config);
    EXPECT_EQ(loadConfigString(yaml, "<resolved>", sourceTreeOptions()).vehicle, config.vehicle)
        << yaml;
  }
}

TEST(ConfigRoundTrip, DemoConfigLoads) {
  const Config demo = loadConfigFile(std::filesystem::path(FLEMC_SOURCE_DIR) / "data" / "configs" /
                                         "demo.yaml",
                                     sourceTreeOptions());
  EXPECT_EQ(demo.vehicle.name, "hummingbird");
  EXPECT_NO_THROW(validateConfig(demo));
}

TEST(ConfigRoundTrip, DefaultDataDirsFindThePresets) {
  // Without options the compiled-in data folder (or FLEMC_DATA_DIR) must hold the presets.
  EXPECT_EQ(loadConfigString("vehicle: iris\n", "<text>").vehicle.name, "iris");
}

}  // namespace
}  // namespace flemc
