#include "flemc/tune/history.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "flemc/logs/atomic_file.hpp"
#include "flemc/schema/rules.hpp"
#include "flemc/tune/text_io.hpp"
#include "tune/test_functions.hpp"

namespace flemc {
namespace {

namespace fs = std::filesystem;

TEST(TuneTextIo, ExactFormatRoundTripsEveryDouble) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    ASSERT_EQ(parseExact(formatConfigNumber(v), "v"), v) << formatConfigNumber(v);
  }
  EXPECT_EQ(formatConfigNumber(0.1), "0.1");
  EXPECT_THROW(parseExact("1.5x", "field"), std::invalid_argument);
  EXPECT_THROW(parseExact("", "field"), std::invalid_argument);
}

TEST(TuneTextIo, AtomicWriteReplacesAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "flemc_tune_atomic_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeFileAtomically(dir / "a.txt", "first");
  writeFileAtomically(dir / "a.txt", "second");
  EXPECT_EQ(readWholeFile(dir / "a.txt"), "second");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
  EXPECT_THROW(readWholeFile(dir / "nope.txt"), std::runtime_error);
  fs::remove_all(dir);
}

std::vector<EvaluationRecord> sampleRecords() {
  std::vector<EvaluationRecord> records(3);
  for (std::size_t i = 0; i < records.size(); ++i) {
    auto& r = records[i];
    r.evaluation = i;
    r.stage = i == 0 ? TuneStage::kInitial : (i == 1 ? TuneStage::kGlobal : TuneStage::kLocal);
    r.parameters = {1.0 / 3.0 + static_cast<double>(i), 2e-7};
    r.cost.scenario_costs = {std::sqrt(2.0) * static_cast<double>(i + 1), 1e300};
    r.cost.cost = 0.1 * static_cast<double>(i);
    r.cost.rejected = i == 1;
    r.best_cost = 0.1 / 7.0;
  }
  return records;
}

TEST(TuneHistory, CsvRoundTripIsExact) {
  const auto space = test::logSpace(2);
  const std::vector<std::string> scenarios{"hover", "gust"};
  const auto records = sampleRecords();
  const std::string text = formatHistoryCsv(space, scenarios, records);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "evaluation,stage,p0,p1,cost_hover,cost_gust,cost,rejected,best_cost");
  const auto back = parseHistoryCsv(text, space, scenarios, "history.csv");
  ASSERT_EQ(back.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(back[i].evaluation, records[i].evaluation);
    EXPECT_EQ(back[i].stage, records[i].stage);
    EXPECT_EQ(back[i].parameters, records[i].parameters);
    EXPECT_EQ(back[i].cost.scenario_costs, records[i].cost.scenario_costs);
    EXPECT_EQ(back[i].cost.cost, records[i].cost.cost);
    EXPECT_EQ(back[i].cost.rejected, records[i].cost.rejected);
    EXPECT_EQ(back[i].best_cost, records[i].best_cost);
  }
}

TEST(TuneHistory, RejectsAHistoryOfAnotherConfig) {
  const auto space = test::logSpace(2);
  const std::string text = formatHistoryCsv(space, {"hover", "gust"}, sampleRecords());
  try {
    parseHistoryCsv(text, space, {"hover"}, "out/history.csv");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("out/history.csv:1"), std::string::npos) << m;
    EXPECT_NE(m.find("do not match"), std::string::npos) << m;
  }
  EXPECT_THROW(parseHistoryCsv(text, test::logSpace(3), {"hover", "gust"}, "h"),
               std::invalid_argument);
}

TEST(TuneHistory, NamesTheBrokenLine) {
  const auto space = test::logSpace(2);
  std::string text = formatHistoryCsv(space, {"a"}, {});
  text += "0,initial,1,2,3,4,0,4\n";
  text += "1,global,1,zz,3,4,0,4\n";
  try {
    parseHistoryCsv(text, space, {"a"}, "h.csv");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("h.csv:3 p1"), std::string::npos) << e.what();
  }
  std::string skipped = formatHistoryCsv(space, {"a"}, {}) + "1,initial,1,2,3,4,0,4\n";
  EXPECT_THROW(parseHistoryCsv(skipped, space, {"a"}, "h"), std::invalid_argument);
  EXPECT_THROW(parseHistoryCsv("", space, {"a"}, "h"), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
