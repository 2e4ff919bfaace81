#include "flemc/tune/report.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "flemc/tune/recorder.hpp"
#include "flemc/tune/text_io.hpp"
#include "tune/test_functions.hpp"

namespace flemc {
namespace {

namespace fs = std::filesystem;

TEST(TuneRecorder, FlushesAParseableHistoryWhileRunning) {
  const fs::path dir = fs::temp_directory_path() / "flemc_tune_recorder_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const test::AnalyticEvaluator evaluator(test::TestFunction::kRosenbrock, {0.6, -0.4}, 2);
  const auto space = test::logSpace(2);
  const std::vector<std::string> names{"s0", "s1"};
  RecorderOptions options;
  options.flush_every_evaluations = 7;
  options.flush_period_s = 1e9;  // count-driven only in this test
  std::vector<std::size_t> flushed_sizes;
  TuneRecorder recorder(
      dir / "history.csv", space, names, options, [&](const std::vector<EvaluationRecord>& r) {
        flushed_sizes.push_back(r.size());
        // What is on disk at each flush is complete and parseable.
        const auto back =
            parseHistoryCsv(readWholeFile(dir / "history.csv"), space, names, "history.csv");
        EXPECT_EQ(back.size(), r.size());
      });
  TuneHooks hooks;
  hooks.on_evaluation = [&](const EvaluationRecord& r, const TuneProgress& p) {
    recorder.record(r, p);
  };
  TunerOptions tuner;
  tuner.max_evaluations = 30;
  const auto s = runTuner(evaluator, space, {5.0, 5.0}, tuner, nullptr, hooks);
  recorder.flush();
  EXPECT_EQ(flushed_sizes, (std::vector<std::size_t>{7, 14, 21, 28, 30}));
  const auto back = parseHistoryCsv(readWholeFile(dir / "history.csv"), space, names, "h");
  ASSERT_EQ(back.size(), s.history.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].parameters, s.history[i].parameters);
    EXPECT_EQ(back[i].cost.cost, s.history[i].cost.cost);
  }
  fs::remove_all(dir);
  EXPECT_THROW(RecorderOptions({0, 1.0}).validate(), std::invalid_argument);
}

TEST(TuneReport, SummaryYamlHoldsCostsCodesAndWallTime) {
  const test::AnalyticEvaluator evaluator(test::TestFunction::kQuadratic, {0.6, -0.4}, 2);
  ControllerTuneReport report;
  report.controller = "fl_emc";
  report.space = test::logSpace(2);
  TunerOptions tuner;
  tuner.max_evaluations = 40;
  report.summary = runTuner(evaluator, report.space, {5.0, 5.0}, tuner, nullptr);
  report.training_scenarios = {"s0", "s1"};
  report.validation_scenarios = {"v0"};
  report.validation_initial = CandidateCost{{4.0}, 4.0, false};
  report.validation_tuned = CandidateCost{{1.0}, 1.0, false};
  const std::string text = formatTuneSummaryYaml({report}, TuneRunStatus::kFinished);
  const auto root = YAML::Load(text);
  EXPECT_EQ(root["status"].as<std::string>(), "finished");
  const auto c = root["controllers"]["fl_emc"];
  EXPECT_EQ(c["evaluations"].as<std::size_t>(), 40u);
  EXPECT_EQ(c["global"]["algorithm"].as<std::string>(), "GN_CRS2_LM");
  EXPECT_EQ(c["global"]["nlopt_result"].as<int>(), 5);
  EXPECT_EQ(c["tuned"]["training_cost"].as<double>(), report.summary.best_cost.cost);
  EXPECT_EQ(c["initial"]["training_cost"].as<double>(), report.summary.initial_cost.cost);
  EXPECT_EQ(c["tuned"]["parameters"]["p1"].as<double>(), report.summary.best_parameters[1]);
  EXPECT_DOUBLE_EQ(c["tuned"]["validation_ratio"].as<double>(), 0.25);
  EXPECT_EQ(c["validation"]["v0"]["initial"].as<double>(), 4.0);
  EXPECT_EQ(previousTuneWallTime(text, "fl_emc"), report.summary.wall_time_s);
  EXPECT_EQ(previousTuneWallTime(text, "se3"), 0.0);
  EXPECT_THROW(previousTuneWallTime("a: [", "fl_emc"), std::invalid_argument);
}

}  // namespace
}  // namespace flemc

namespace flemc {
namespace {

TEST(TuneReport, SummaryOfRecordsMatchesTheTuner) {
  const test::AnalyticEvaluator evaluator(test::TestFunction::kRosenbrock, {0.6, -0.4}, 2);
  TunerOptions tuner;
  tuner.max_evaluations = 50;
  const auto s = runTuner(evaluator, test::logSpace(2), {5.0, 5.0}, tuner, nullptr);
  const auto r = summarizeRecords(s.history, 3.5);
  EXPECT_EQ(r.best_parameters, s.best_parameters);
  EXPECT_EQ(r.best_cost.cost, s.best_cost.cost);
  EXPECT_EQ(r.best_evaluation, s.best_evaluation);
  EXPECT_EQ(r.initial_cost.cost, s.initial_cost.cost);
  EXPECT_EQ(r.evaluations, 50u);
  EXPECT_EQ(r.wall_time_s, 3.5);
  EXPECT_THROW(summarizeRecords({}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
