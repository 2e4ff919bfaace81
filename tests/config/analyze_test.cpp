// The `analyze:` section: defaults, and errors that name the key, the file and the line
// (reversed bounds, non-positive scales, negative latency, equal map axes), plus the FL-EMC
// option the design needs (a negative rotor lag).
#include "flemc/config/analyze.hpp"

#include <gtest/gtest.h>

#include <string>

#include "flemc/config/config.hpp"
#include "support/config_test_util.hpp"

namespace flemc {
namespace {

ConfigLoadOptions sourceTreeOptions() {
  ConfigLoadOptions options;
  options.data_dirs = {std::filesystem::path(FLEMC_SOURCE_DIR) / "data"};
  return options;
}

TEST(AnalyzeConfig, DefaultsAreTheDocumentedSet) {
  const AnalyzeConfig a;
  EXPECT_EQ(a.uncertainty.mass_scale, (UncertainRange{0.7, 1.3}));
  EXPECT_EQ(a.uncertainty.rotor_lag_scale, (UncertainRange{0.5, 2.0}));
  EXPECT_EQ(a.uncertainty.unstated_latency_s, (UncertainRange{0.0, 0.02}));
  EXPECT_EQ(a.uncertainty.thrust_coefficient_scale, (UncertainRange{0.85, 1.15}));
  EXPECT_DOUBLE_EQ(a.uncertainty.mass_scale.at(0, 5), 0.7);
  EXPECT_DOUBLE_EQ(a.uncertainty.mass_scale.at(4, 5), 1.3);
  EXPECT_DOUBLE_EQ(a.uncertainty.mass_scale.at(2, 5), 1.0);
}

TEST(AnalyzeConfig, ErrorsNameKeyFileAndLine) {
  testing::TempFolder folder;
  const auto reversed = folder.write("reversed.yaml",
                                     "vehicle: hummingbird\n"
                                     "analyze:\n"
                                     "  uncertainty:\n"
                                     "    rotor_lag_scale: {lower: 2.0, upper: 0.5}\n");
  testing::expectConfigError([&] { loadConfigFile(reversed, sourceTreeOptions()); },
                             "analyze.uncertainty.rotor_lag_scale.lower", 4, "reversed.yaml",
                             "must not exceed upper");
  const auto negative_latency = folder.write("latency.yaml",
                                             "vehicle: hummingbird\n"
                                             "analyze:\n"
                                             "  uncertainty:\n"
                                             "    unstated_latency: {lower: -0.01, upper: 0.02}\n");
  testing::expectConfigError([&] { loadConfigFile(negative_latency, sourceTreeOptions()); },
                             "analyze.uncertainty.unstated_latency", 4, "latency.yaml",
                             "non-negative");
  const auto zero_scale = folder.write("scale.yaml",
                                       "vehicle: hummingbird\n"
                                       "analyze:\n"
                                       "  uncertainty:\n"
                                       "    mass_scale: {lower: 0, upper: 1.3}\n");
  testing::expectConfigError([&] { loadConfigFile(zero_scale, sourceTreeOptions()); },
                             "analyze.uncertainty.mass_scale", 4, "scale.yaml", "positive");
  const auto same_axes = folder.write("axes.yaml",
                                      "vehicle: hummingbird\n"
                                      "analyze:\n"
                                      "  map: {x: mass_scale, y: mass_scale}\n");
  testing::expectConfigError([&] { loadConfigFile(same_axes, sourceTreeOptions()); },
                             "analyze.map.y", 3, "axes.yaml", "must differ");
  const auto bad_axis = folder.write("bad_axis.yaml",
                                     "vehicle: hummingbird\n"
                                     "analyze:\n"
                                     "  map: {x: wind}\n");
  testing::expectConfigError([&] { loadConfigFile(bad_axis, sourceTreeOptions()); },
                             "analyze.map.x", 3, "bad_axis.yaml", "mass_scale");
  const auto negative_lag = folder.write("lag.yaml",
                                         "vehicle: hummingbird\n"
                                         "controller: {fl_emc: {rotor_time_constant: -0.01}}\n");
  testing::expectConfigError([&] { loadConfigFile(negative_lag, sourceTreeOptions()); },
                             "controller.fl_emc.rotor_time_constant", 2, "lag.yaml", ">= 0");
}

}  // namespace
}  // namespace flemc
