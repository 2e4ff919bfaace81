// controller.fl_emc.disturbance_model.file: the disturbance section of an identification.yaml
// read into the options, relative to the file that names it; bad files name file, line, field
// and the key that named them.
#include "flemc/config/disturbance_model.hpp"

#include <gtest/gtest.h>

#include <string>

#include "flemc/config/config.hpp"
#include "flemc/control/fl_emc_design.hpp"
#include "support/config_test_util.hpp"

namespace flemc {
namespace {

ConfigLoadOptions sourceTreeOptions() {
  ConfigLoadOptions options;
  options.data_dirs = {std::filesystem::path(FLEMC_SOURCE_DIR) / "data"};
  return options;
}

std::string channelLine(const std::string& name, const std::string& body) {
  return "  " + name + ": {" + body + "}\n";
}

/// The shape `flemc identify` writes (other sections are ignored).
std::string identification(const std::string& z_body =
                               "model: white, unit: \"m/s^2\", sigma: 0.0, correlation_time_s: "
                               "0.0, intensity: 0.0, white_noise_sigma: 0.05, "
                               "emc_disturbance_order: 1") {
  const std::string white =
      "model: white, sigma: 0.0, correlation_time_s: 0.0, intensity: 0.0, white_noise_sigma: "
      "1.8, emc_disturbance_order: 1";
  return "log: {rows_in: 10}\n"
         "result: {accepted: true}\n"
         "disturbance:\n" +
         channelLine("specific_force_x",
                     "model: gauss_markov, unit: \"m/s^2\", sigma: 0.034, correlation_time_s: "
                     "0.0156, intensity: 0.1499, white_noise_sigma: 0.0488, step_s: 0.002, "
                     "discrete_pole: 0.88, discrete_noise_variance: 0.000265, "
                     "increment_correlation: -0.475, emc_disturbance_order: 1") +
         channelLine("specific_force_y",
                     "model: random_walk, sigma: 0.04, correlation_time_s: 0.0, intensity: "
                     "0.0548, white_noise_sigma: 0.0505, emc_disturbance_order: 2") +
         channelLine("specific_force_z", z_body) + channelLine("angular_acceleration_x", white) +
         channelLine("angular_acceleration_y", white) +
         channelLine("angular_acceleration_z", white);
}

TEST(DisturbanceModelFile, ReadsEveryChannel) {
  testing::TempFolder folder;
  const auto file = folder.write("identification.yaml", identification());
  const IdentifiedDisturbance m = loadIdentifiedDisturbance(file, "key");
  EXPECT_EQ(m.source, file.string());
  EXPECT_EQ(m.channels[0].kind, IdentifiedDisturbanceKind::kGaussMarkov);
  EXPECT_DOUBLE_EQ(m.channels[0].intensity, 0.1499);
  EXPECT_DOUBLE_EQ(m.channels[0].correlation_time_s, 0.0156);
  EXPECT_EQ(m.channels[1].kind, IdentifiedDisturbanceKind::kRandomWalk);
  EXPECT_EQ(m.channels[1].emc_disturbance_order, 2);
  EXPECT_TRUE(m.channels[2].white());
  EXPECT_DOUBLE_EQ(m.channels[5].white_noise_sigma, 1.8);
}

TEST(DisturbanceModelFile, AConfigNamesItRelativeToItself) {
  testing::TempFolder folder;
  folder.write("out/identify/identification.yaml", identification());
  const auto config =
      folder.write("flight.yaml",
                   "vehicle: hummingbird\n"
                   "controller:\n"
                   "  fl_emc:\n"
                   "    disturbance_model: {file: out/identify/identification.yaml}\n");
  const Config c = loadConfigFile(config, sourceTreeOptions());
  const IdentifiedDisturbance& m = c.controller.fl_emc.disturbance_model.identified;
  ASSERT_TRUE(m.loaded());
  EXPECT_DOUBLE_EQ(m.channels[1].intensity, 0.0548);
  // A design takes it: the horizontal group gets a Kalman block.
  const FlEmcDesign design(c.controller.fl_emc, 200.0, 0.019);
  EXPECT_TRUE(design.group(ChannelGroup::kHorizontal).kalmanBlock().used);
  EXPECT_FALSE(design.group(ChannelGroup::kVertical).kalmanBlock().used);
  // Without the key nothing is read.
  const auto plain = folder.write("plain.yaml", "vehicle: hummingbird\n");
  EXPECT_FALSE(loadConfigFile(plain, sourceTreeOptions())
                   .controller.fl_emc.disturbance_model.identified.loaded());
}

TEST(DisturbanceModelFile, ProblemsNameTheFileTheFieldAndTheKey) {
  testing::TempFolder folder;
  const auto config = [&](const std::string& model_file) {
    return folder.write("c.yaml",
                        "vehicle: hummingbird\n"
                        "controller:\n"
                        "  fl_emc:\n"
                        "    disturbance_model:\n"
                        "      file: " +
                            model_file + "\n");
  };
  const std::string key = "controller.fl_emc.disturbance_model.file";
  // A missing file: at the key, line 5 of the config.
  const auto missing = config("nowhere.yaml");
  testing::expectConfigError([&] { loadConfigFile(missing, sourceTreeOptions()); }, key, 5,
                             "c.yaml", "nowhere.yaml");
  // A missing channel: at the section in the identification file (a block mapping is marked at
  // its first key, line 4).
  std::string no_yaw = identification();
  no_yaw = no_yaw.substr(0, no_yaw.find("  angular_acceleration_z"));
  folder.write("no_yaw.yaml", no_yaw);
  const auto c1 = config("no_yaw.yaml");
  testing::expectConfigError([&] { loadConfigFile(c1, sourceTreeOptions()); },
                             "disturbance.angular_acceleration_z", 4, "no_yaw.yaml", key);
  // A bad field value: its line.
  folder.write("bad_model.yaml", identification("model: pink, intensity: 0.0, "
                                                "correlation_time_s: 0.0, white_noise_sigma: "
                                                "0.0, emc_disturbance_order: 1"));
  const auto c2 = config("bad_model.yaml");
  testing::expectConfigError([&] { loadConfigFile(c2, sourceTreeOptions()); },
                             "disturbance.specific_force_z.model", 6, "bad_model.yaml",
                             "gauss_markov");
  folder.write("bad_order.yaml", identification("model: white, intensity: 0.0, "
                                                "correlation_time_s: 0.0, white_noise_sigma: "
                                                "0.0, emc_disturbance_order: 3"));
  const auto c3 = config("bad_order.yaml");
  testing::expectConfigError([&] { loadConfigFile(c3, sourceTreeOptions()); },
                             "disturbance.specific_force_z.emc_disturbance_order", 6,
                             "bad_order.yaml", "random drift");
  folder.write("no_intensity.yaml", identification("model: random_walk, intensity: 0.0, "
                                                   "correlation_time_s: 0.0, "
                                                   "white_noise_sigma: 0.0, "
                                                   "emc_disturbance_order: 1"));
  const auto c4 = config("no_intensity.yaml");
  testing::expectConfigError([&] { loadConfigFile(c4, sourceTreeOptions()); },
                             "disturbance.specific_force_z.intensity", 6, "no_intensity.yaml",
                             "positive");
  // No disturbance section at all.
  folder.write("none.yaml", "log: {rows_in: 10}\n");
  const auto c5 = config("none.yaml");
  testing::expectConfigError([&] { loadConfigFile(c5, sourceTreeOptions()); }, "disturbance", 1,
                             "none.yaml", "disturbance");
}

TEST(DisturbanceModelFile, ExplicitPredictorEigenvaluesConflictWithIt) {
  testing::TempFolder folder;
  folder.write("identification.yaml", identification());
  const auto config =
      folder.write("c.yaml",
                   "vehicle: hummingbird\n"
                   "controller:\n"
                   "  fl_emc:\n"
                   "    disturbance_model: {file: identification.yaml}\n"
                   "    yaw:\n"
                   "      predictor: {complementary_eigenvalues: [0.1, 0.1, 0.1]}\n");
  testing::expectConfigError([&] { loadConfigFile(config, sourceTreeOptions()); },
                             "controller.fl_emc.yaw.predictor.complementary_eigenvalues", 6,
                             "c.yaml", "disturbance_model.file");
}

}  // namespace
}  // namespace flemc
