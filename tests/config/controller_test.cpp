// The `controller:` section and gains files: defaults round-trip, partial sections, a gains file
// named from a config, and errors that name key, file and line.
#include "flemc/config/controller.hpp"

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

/// A controller config with every kind of field away from its default.
ControllerConfig tuned() {
  ControllerConfig c;
  c.fl_emc.horizontal.control.bandwidth_hz = 1.7;
  c.fl_emc.horizontal.predictor.spread = 1.3;
  c.fl_emc.vertical.control.complementary_eigenvalues = {0.01, 0.015, 0.02, 0.025};
  c.fl_emc.yaw.predictor.bandwidth_hz = 7.25;
  c.fl_emc.disturbance_order = 2;
  c.fl_emc.cancel_known_terms = false;
  c.fl_emc.position_measurements = PositionMeasurementSet::kPositionAccelerationJerk;
  c.fl_emc.yaw_measurements = YawMeasurementSet::kAngle;
  c.se3.kx_per_s2 = 30.5;
  c.se3.ki_per_s3 = 0.0;
  c.se3.estimator_input = AccelerationSource::kCommanded;
  c.se3.heading = Se3Heading::kProjectedBodyX;
  c.indi.filter_cutoff_hz = 17.5;
  c.indi.torque_increment = false;
  c.indi.rotor_model = RotorLagModel::kAsymmetric;
  return c;
}

TEST(ControllerConfig, DefaultsAndTunedValuesRoundTrip) {
  const Config defaults = loadConfigString(defaultConfigYaml(), "<defaults>", sourceTreeOptions());
  EXPECT_EQ(defaults.controller, ControllerConfig{});
  const ControllerConfig t = tuned();
  EXPECT_NO_THROW(validateControllerConfig(t));
  testing::TempFolder folder;
  const auto file = folder.write("gains.yaml", controllerToYaml(t, "tuned gains"));
  EXPECT_EQ(loadControllerFile(file, sourceTreeOptions()), t);
}

TEST(ControllerConfig, PartialSectionKeepsTheOtherDefaults) {
  const Config c = loadConfigString(
      "vehicle: hummingbird\n"
      "controller:\n"
      "  fl_emc:\n"
      "    horizontal: {control: {bandwidth: 2.5}}\n"
      "    position_measurements: position\n"
      "  se3: {kx: 30}\n",
      "<text>", sourceTreeOptions());
  ControllerConfig expected;
  expected.fl_emc.horizontal.control.bandwidth_hz = 2.5;
  expected.fl_emc.position_measurements = PositionMeasurementSet::kPosition;
  expected.se3.kx_per_s2 = 30.0;
  EXPECT_EQ(c.controller, expected);
}

TEST(ControllerConfig, AConfigNamesAGainsFileWithOverrides) {
  testing::TempFolder folder;
  folder.write("out/gains.yaml", controllerToYaml(tuned()));
  const auto plain =
      folder.write("plain.yaml", "vehicle: hummingbird\ncontroller: out/gains.yaml\n");
  EXPECT_EQ(loadConfigFile(plain, sourceTreeOptions()).controller, tuned());
  const auto overridden =
      folder.write("overridden.yaml",
                   "vehicle: hummingbird\n"
                   "controller: {preset: out/gains.yaml, fl_emc: {cancel_known_terms: true}}\n");
  ControllerConfig expected = tuned();
  expected.fl_emc.cancel_known_terms = true;
  EXPECT_EQ(loadConfigFile(overridden, sourceTreeOptions()).controller, expected);
}

TEST(ControllerConfig, ErrorsNameKeyFileAndLine) {
  testing::TempFolder folder;
  const auto misspelt = folder.write("misspelt.yaml",
                                     "vehicle: hummingbird\n"
                                     "controller:\n"
                                     "  fl_emc:\n"
                                     "    horizontal:\n"
                                     "      control: {bandwith: 2.0}\n");
  testing::expectConfigError([&] { loadConfigFile(misspelt, sourceTreeOptions()); },
                             "controller.fl_emc.horizontal.control.bandwith", 5, "misspelt.yaml",
                             "bandwidth");
  const auto short_list = folder.write("short.yaml",
                                       "vehicle: hummingbird\n"
                                       "controller:\n"
                                       "  fl_emc:\n"
                                       "    yaw:\n"
                                       "      predictor:\n"
                                       "        complementary_eigenvalues: [0.1, 0.2]\n");
  testing::expectConfigError([&] { loadConfigFile(short_list, sourceTreeOptions()); },
                             "controller.fl_emc.yaw.predictor.complementary_eigenvalues", 6,
                             "short.yaml", "must have 3 entries");
  const auto bad_enum = folder.write("enum.yaml",
                                     "vehicle: hummingbird\n"
                                     "controller: {se3: {estimator_input: gps}}\n");
  testing::expectConfigError([&] { loadConfigFile(bad_enum, sourceTreeOptions()); },
                             "controller.se3.estimator_input", 2, "enum.yaml", "commanded");
  const auto gains = folder.write("bad_gains.yaml", "se3: {kv: -1}\n");
  testing::expectConfigError([&] { loadControllerFile(gains, sourceTreeOptions()); }, "se3.kv", 1,
                             "bad_gains.yaml", "> 0");
  const auto bad_indi = folder.write("indi.yaml",
                                     "vehicle: hummingbird\n"
                                     "controller:\n"
                                     "  indi: {kR: 400, filter_cutoff: 0}\n");
  testing::expectConfigError([&] { loadConfigFile(bad_indi, sourceTreeOptions()); },
                             "controller.indi.filter_cutoff", 3, "indi.yaml", "> 0");
  const auto bad_lag = folder.write("lag.yaml",
                                    "vehicle: hummingbird\n"
                                    "controller: {indi: {rotor_model: exact}}\n");
  testing::expectConfigError([&] { loadConfigFile(bad_lag, sourceTreeOptions()); },
                             "controller.indi.rotor_model", 2, "lag.yaml", "asymmetric");
}

}  // namespace
}  // namespace flemc
