// metrics.yaml and the side-by-side table.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <vector>

#include "flemc/sim/simulation_report.hpp"

namespace flemc {
namespace {

std::vector<SimulationRecord> sampleRecords() {
  SimulationRecord a{"hover", "fl_emc", {}};
  a.result.metrics.rms_position_error_m = 0.0012;
  a.result.metrics.max_position_error_m = 0.004;
  a.result.metrics.wall_time_s = 0.003;
  a.result.simulated_s = 10.0;
  SimulationRecord b{"hover", "se3", {}};
  b.result.metrics.rms_position_error_m = 0.0048;
  SimulationRecord c{"gusty", "fl_emc", {}};
  c.result.metrics.diverged = true;
  c.result.metrics.diverged_at_s = 2.5;
  c.result.cause = DivergenceCause::kLeftDomain;
  return {a, b, c};
}

TEST(SimReport, MetricsYamlHoldsEveryRunAndParses) {
  const auto records = sampleRecords();
  const YAML::Node root = YAML::Load(simulationMetricsYaml(records));
  const YAML::Node hover = root["scenarios"]["hover"];
  ASSERT_TRUE(hover);
  EXPECT_EQ(hover["fl_emc"]["rms_position_error_m"].as<double>(), 0.0012);
  EXPECT_EQ(hover["fl_emc"]["max_position_error_m"].as<double>(), 0.004);
  EXPECT_FALSE(hover["fl_emc"]["diverged"].as<bool>());
  EXPECT_TRUE(hover["fl_emc"]["diverged_at_s"].IsNull());
  EXPECT_EQ(hover["se3"]["rms_position_error_m"].as<double>(), 0.0048);
  const YAML::Node gusty = root["scenarios"]["gusty"]["fl_emc"];
  EXPECT_TRUE(gusty["diverged"].as<bool>());
  EXPECT_EQ(gusty["diverged_at_s"].as<double>(), 2.5);
  EXPECT_EQ(gusty["divergence_cause"].as<std::string>(), describe(DivergenceCause::kLeftDomain));
  for (const char* key : {"rms_yaw_error_rad", "max_tilt_rad", "saturation_fraction",
                          "rms_torque_Nm", "wall_time_s"})
    EXPECT_TRUE(gusty[key].IsScalar()) << key;
}

TEST(SimReport, TableShowsSideBySideRowsAndRatio) {
  const auto records = sampleRecords();
  const std::string table = simulationMetricsTable(records);
  EXPECT_NE(table.find("rms pos [mm]"), std::string::npos);
  EXPECT_NE(table.find("1.2"), std::string::npos);    // 0.0012 m in mm
  EXPECT_NE(table.find("4.8"), std::string::npos);
  EXPECT_NE(table.find("se3 4"), std::string::npos);  // ratio 0.0048 / 0.0012
  EXPECT_NE(table.find("2.500 s"), std::string::npos);
  // One line per run, plus the header and one ratio line for the two-controller scenario.
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 5);
}

}  // namespace
}  // namespace flemc
