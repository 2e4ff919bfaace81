// metrics.yaml, metrics.csv and the side-by-side table.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <sstream>
#include <string>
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

/// Splits one CSV line holding no quoted fields.
std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

TEST(SimReport, MetricsCsvHoldsTheYamlValuesOneRowPerRun) {
  const auto records = sampleRecords();
  const YAML::Node yaml = YAML::Load(simulationMetricsYaml(records))["scenarios"];
  std::stringstream csv(simulationMetricsCsv(records));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> header = splitCsvLine(line);
  ASSERT_GE(header.size(), 3u);
  EXPECT_EQ(header[0], "scenario");
  EXPECT_EQ(header[1], "controller");
  int rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> row = splitCsvLine(line);
    ASSERT_EQ(row.size(), header.size()) << line;
    const YAML::Node run = yaml[row[0]][row[1]];
    ASSERT_TRUE(run) << line;
    // Every YAML key is a column, in the same order, with the same text (null -> empty).
    ASSERT_EQ(run.size() + 2, header.size());
    std::size_t k = 2;
    for (const auto& entry : run) {
      EXPECT_EQ(entry.first.as<std::string>(), header[k]);
      EXPECT_EQ(entry.second.IsNull() ? std::string() : entry.second.as<std::string>(), row[k])
          << header[k];
      ++k;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 3);
}

TEST(SimReport, MetricsCsvQuotesNamesThatNeedIt) {
  SimulationRecord r{"wind, gusty \"b\"", "fl_emc", {}};
  const std::string csv = simulationMetricsCsv(std::vector<SimulationRecord>{r});
  EXPECT_NE(csv.find("\n\"wind, gusty \"\"b\"\"\",fl_emc,"), std::string::npos) << csv;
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
