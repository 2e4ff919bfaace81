#include "flemc/logs/log_summary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "flemc/logs/csv_table.hpp"

namespace flemc {
namespace {

const std::string kSampleLog = std::string(FLEMC_SOURCE_DIR) + "/data/logs/cubeorange-mc-hop.ulg";

// What `flemc log data/logs/cubeorange-mc-hop.ulg` prints comes from these two functions.
TEST(LogSummary, ULogTopicsRatesAirborneAndDropouts) {
  const LogSummary s = summarizeLog(kSampleLog);
  EXPECT_EQ(s.kind, LogKind::kULog);
  EXPECT_EQ(s.bytes_parsed, s.bytes);
  auto topic = [&](const std::string& name, int instance) -> const TopicSummary& {
    auto it = std::find_if(s.topics.begin(), s.topics.end(), [&](const TopicSummary& t) {
      return t.name == name && t.multi_id == instance;
    });
    EXPECT_NE(it, s.topics.end()) << name;
    return *it;
  };
  EXPECT_EQ(topic("vehicle_attitude", 0).messages, 1298u);
  EXPECT_EQ(topic("actuator_outputs", 1).messages, 65u);
  // 200 Hz nominal; 1298 messages over 6.5 s with one 0.16 s gap.
  EXPECT_NEAR(topic("vehicle_attitude", 0).gaps.nominalRateHz(), 204.6, 1.0);
  EXPECT_NEAR(topic("vehicle_attitude", 0).mean_rate_hz, 1297 / 6.496, 0.5);
  EXPECT_EQ(topic("vehicle_attitude", 0).gaps.gaps.size(), 1u);
  EXPECT_NEAR(s.duration_s, 6.5, 0.05);
  EXPECT_TRUE(s.airborne_known);
  EXPECT_NEAR(s.airborne_s, 1.15, 0.02);
  EXPECT_EQ(s.airborne_source, "vehicle_land_detected");
  EXPECT_EQ(s.dropouts, 1u);
  EXPECT_FALSE(s.flight_signals.empty());

  const std::string text = formatLogSummary(s);
  EXPECT_NE(text.find("PX4 ULog"), std::string::npos);
  EXPECT_NE(text.find("vehicle_attitude[0]"), std::string::npos);
  EXPECT_NE(text.find("1298"), std::string::npos);
  EXPECT_NE(text.find("airborne: 1.1"), std::string::npos);
  EXPECT_NE(text.find("dropouts: 1"), std::string::npos);
}

TEST(LogSummary, CsvColumnsRowsRateAndGaps) {
  const auto dir = std::filesystem::temp_directory_path() / "flemc_log_summary_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "foreign.csv";
  std::vector<double> t, x;
  for (int i = 0; i < 200; ++i) {
    t.push_back(1e6 + 5000.0 * i + (i >= 100 ? 100000.0 : 0.0));  // us, 200 Hz, one 0.1 s gap
    x.push_back(i % 2 ? std::nan("") : 0.5 * i);                   // every other value missing
  }
  writeCsvTable(path, {"timestamp", "x"}, {t, x});
  const LogSummary s = summarizeLog(path.string());
  EXPECT_EQ(s.kind, LogKind::kCsv);
  EXPECT_EQ(s.rows, 100u);
  EXPECT_EQ(s.dropped_nan_rows, 100u);
  EXPECT_EQ(s.time_column, "timestamp");
  EXPECT_DOUBLE_EQ(s.time_scale_s, 1e-6);
  EXPECT_NEAR(s.rate_hz, 100.0, 1e-9);  // every other row kept: 10 ms spacing
  ASSERT_EQ(s.row_gaps.gaps.size(), 1u);
  EXPECT_NEAR(s.row_gaps.gaps[0].duration_s, 0.11, 1e-9);
  EXPECT_NEAR(s.duration_s, 0.99 + 0.1, 1e-9);
  EXPECT_FALSE(s.canonical);
  ASSERT_EQ(s.columns.size(), 2u);
  EXPECT_EQ(s.columns[1].max, 99.0);
  const std::string text = formatLogSummary(s);
  EXPECT_NE(text.find("rows: 100 (100 NaN rows dropped)"), std::string::npos) << text;
  std::filesystem::remove_all(dir);
}

TEST(LogSummary, UnreadableFilesThrowNamingThem) {
  EXPECT_THROW(summarizeLog("/nonexistent/log.ulg"), std::exception);
  LogSummaryOptions o;
  o.gap_factor = 0.5;
  EXPECT_THROW(summarizeLog(kSampleLog, o), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
