// flemc campaign end to end: the files it writes, a run reproduced alone from its index, and
// bad input refused with exit 2 naming the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "flemc/logs/csv_table.hpp"
#include "support/command_test_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using flemc::test::RunResult;
using flemc::test::slurp;

class Campaign : public flemc::test::CommandTest {};

// Short hovers keep the test fast; the statistics are checked in tests/campaign.
const std::string kConfig = R"(vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3]
  hover: {position: [0, 0, 1], duration: 2}
  scenarios:
    - name: calm
    - name: noisy
      sensors: {position: {noise: 0.002}}
campaign:
  runs: 6
  scenario: noisy
  uncertainty:
    mass_scale: {distribution: uniform, lower: 0.8, upper: 1.2}
    wind_speed: {distribution: normal, mean: 3, sigma: 1, lower: 0, upper: 6}
)";

flemc::CsvTable readCsv(const fs::path& file) {
  flemc::CsvReadOptions options;
  options.min_rows = 1;  // --run writes one row
  return flemc::readCsvTable(file, options);
}

TEST_F(Campaign, WritesRunsSummaryAndConfigAndReproducesARun) {
  const fs::path config = write("c.yaml", kConfig);
  const fs::path out = dir_ / "out";
  const RunResult r = run("campaign '" + config.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("fl_emc"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("campaign: 6/6 runs"), std::string::npos) << r.err;
  const flemc::CsvTable runs = readCsv(out / "runs.csv");
  ASSERT_EQ(runs.column("run").size(), 6u);
  const std::string summary = slurp(out / "summary.yaml");
  EXPECT_NE(summary.find("failure_share_95: ["), std::string::npos) << summary;
  EXPECT_NE(summary.find("worst_runs:"), std::string::npos);
  EXPECT_EQ(summary.find("nan"), std::string::npos);
  // The resolved config flies the same campaign again.
  const fs::path again = dir_ / "again";
  ASSERT_EQ(run("campaign '" + (out / "config.yaml").string() + "' -o '" + again.string() + "'")
                .exit_code,
            0);
  EXPECT_EQ(slurp(again / "runs.csv"), slurp(out / "runs.csv"));

  // Run 4 alone: the same draw and the same errors as its row, with its flight logs in the
  // layout of flemc simulate (and its figures).
  const fs::path one = dir_ / "one";
  const RunResult alone =
      run("campaign '" + config.string() + "' --run 4 -o '" + one.string() + "' --plot");
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  const flemc::CsvTable row = readCsv(one / "runs.csv");
  for (const char* column : {"mass_scale", "wind_speed_m_s", "fl_emc_rms_position_m",
                             "se3_rms_position_m"}) {
    ASSERT_EQ(row.column(column).size(), 1u);
    EXPECT_EQ(row.column(column)[0], runs.column(column)[4]) << column;
  }
  EXPECT_TRUE(fs::exists(one / "run_4" / "fl_emc" / "log.csv"));
  EXPECT_TRUE(fs::exists(one / "run_4" / "se3" / "log.csv"));
  EXPECT_NE(slurp(one / "metrics.yaml").find("run_4"), std::string::npos);
  EXPECT_TRUE(fs::exists(one / "position_error.png"));
}

TEST_F(Campaign, ResumeExtendsToTheSameRunsAsOneFlight) {
  // Run K depends only on (seed, K): 6 runs resumed to 10 equal 10 runs flown at once.
  const fs::path six = write("six.yaml", kConfig);
  std::string ten_text = kConfig;
  ten_text.replace(ten_text.find("runs: 6"), 7, "runs: 10");
  const fs::path ten = write("ten.yaml", ten_text);
  const fs::path resumed = dir_ / "resumed", whole = dir_ / "whole";
  ASSERT_EQ(run("campaign '" + six.string() + "' -o '" + resumed.string() + "'").exit_code, 0);
  EXPECT_NE(slurp(resumed / "summary.yaml").find("status: finished"), std::string::npos);
  const RunResult r = run("campaign '" + ten.string() + "' --resume '" + resumed.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(run("campaign '" + ten.string() + "' -o '" + whole.string() + "'").exit_code, 0);
  EXPECT_EQ(slurp(resumed / "runs.csv"), slurp(whole / "runs.csv"));
  EXPECT_EQ(slurp(resumed / "summary.yaml"), slurp(whole / "summary.yaml"));

  // Anything else changed is refused, naming the key.
  std::string other = ten_text;
  other.replace(other.find("lower: 0.8, upper: 1.2"), 22, "lower: 0.7, upper: 1.2");
  const fs::path changed = write("changed.yaml", other);
  const RunResult refused =
      run("campaign '" + changed.string() + "' --resume '" + resumed.string() + "'");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("campaign.uncertainty.mass_scale.lower"), std::string::npos)
      << refused.err;
}

TEST_F(Campaign, BadInputExitsWithTwoNamingTheKey) {
  const auto expectRefused = [&](const std::string& text, const std::string& args,
                                 const std::string& fragment) {
    const fs::path config = write("bad.yaml", text);
    const RunResult r =
        run("campaign '" + config.string() + "' -o '" + (dir_ / "bad").string() + "'" + args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad"));
  };
  std::string unknown = kConfig;
  unknown.replace(unknown.find("scenario: noisy"), 15, "scenario: windy");
  expectRefused(unknown, "", "campaign.scenario");
  std::string none = kConfig;
  none.replace(none.find("runs: 6"), 7, "runs: 0");
  expectRefused(none, "", "campaign.runs");
  std::string huge = kConfig;
  huge.replace(huge.find("runs: 6"), 7, "runs: 2000000");
  expectRefused(huge, "", "campaign.runs");
  std::string inverted = kConfig;
  inverted.replace(inverted.find("lower: 0.8, upper: 1.2"), 22, "lower: 1.2, upper: 0.8");
  expectRefused(inverted, "", "campaign.uncertainty.mass_scale.lower");
  expectRefused(kConfig, " --run 6", "--run 6");
}

}  // namespace
