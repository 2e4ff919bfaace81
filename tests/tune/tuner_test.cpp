#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "flemc/tune/history.hpp"
#include "flemc/tune/thread_pool.hpp"
#include "flemc/tune/tuner.hpp"
#include "tune/test_functions.hpp"

namespace flemc {
namespace {

using test::AnalyticEvaluator;
using test::TestFunction;

// The local stage stops on an xtol of 1e-7 in unit coordinates (the log10 range is 4 decades),
// but along Rosenbrock's flat valley a cost gap of 1e-8 still allows ~2e-4 in log10 units.
constexpr double kLog10Tol = 1e-3;
// Cost above the known minimum after a converged run (quadratic growth from 1e-4).
constexpr double kCostTol = 1e-6;

ParameterValues startPoint(std::size_t n) { return ParameterValues(n, 5.0); }

TunerOptions baseOptions() {
  TunerOptions o;
  o.max_evaluations = 120;
  o.local_xtol = 1e-7;
  o.seed = 42;
  return o;
}

void expectSameHistory(const TuneSummary& a, const TuneSummary& b) {
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    ASSERT_EQ(a.history[i].parameters, b.history[i].parameters) << "evaluation " << i;
    ASSERT_EQ(a.history[i].cost.scenario_costs, b.history[i].cost.scenario_costs) << i;
    ASSERT_EQ(a.history[i].cost.cost, b.history[i].cost.cost) << i;
    ASSERT_EQ(a.history[i].best_cost, b.history[i].best_cost) << i;
    ASSERT_EQ(a.history[i].stage, b.history[i].stage) << i;
  }
  EXPECT_EQ(a.best_parameters, b.best_parameters);
  EXPECT_EQ(a.best_cost.cost, b.best_cost.cost);
  EXPECT_EQ(a.global.nlopt_result, b.global.nlopt_result);
  EXPECT_EQ(a.local.nlopt_result, b.local.nlopt_result);
}

TEST(TuneTuner, ConvergesOnShiftedRosenbrockInLogSpace) {
  const AnalyticEvaluator evaluator(TestFunction::kRosenbrock, {0.6, -0.4}, 4);
  const auto space = test::logSpace(2);
  auto options = baseOptions();
  options.max_evaluations = 800;
  ThreadPool pool(2);
  const auto s = runTuner(evaluator, space, startPoint(2), options, &pool);
  EXPECT_LT(s.best_cost.cost - evaluator.minimumMeanCost(), kCostTol);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(std::log10(s.best_parameters[i]), evaluator.optimum()[i], kLog10Tol) << i;
  }
  EXPECT_TRUE(s.global.ran);
  EXPECT_TRUE(s.local.ran);
  EXPECT_EQ(s.evaluations, s.history.size());
  EXPECT_LT(s.best_cost.cost, 0.01 * s.initial_cost.cost);
  EXPECT_EQ(s.history.front().stage, TuneStage::kInitial);
  EXPECT_EQ(s.initial_parameters, startPoint(2));
}

/// Two scenarios that disagree: a heavy one wants log10 p = 1, a light one 0. From
/// log10 p = -0.1 the mean's optimum (0.91) makes the light scenario 42x worse than the start.
class ConflictingScenarios : public CostEvaluator {
 public:
  static constexpr double kStartLog10 = -0.1;
  std::size_t scenarioCount() const override { return 2; }
  std::string scenarioName(std::size_t s) const override { return s == 0 ? "heavy" : "light"; }
  double scenarioCost(const ParameterValues& p, std::size_t s) const override {
    const double z = std::log10(p[0]);
    constexpr double kFloor = 0.01;  // keeps every cost positive
    return s == 0 ? 10.0 * (z - 1.0) * (z - 1.0) + kFloor : z * z + kFloor;
  }
};

TEST(TuneTuner, RelativeMaxAggregateIsWorseThanTheInitialDesignOnNoScenario) {
  const ConflictingScenarios evaluator;
  const auto space = test::logSpace(1);
  const ParameterValues start{std::pow(10.0, ConflictingScenarios::kStartLog10)};
  auto options = baseOptions();
  options.aggregate = {CostAggregate::kMax, 0.2, 0.9, true};
  const auto relative = runTuner(evaluator, space, start, options, nullptr);
  EXPECT_EQ(relative.initial_cost.cost, 1.0);  // the initial design against itself
  EXPECT_LT(relative.best_cost.cost, 0.8);     // both scenarios improve together (minimax 0.72)
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_LT(relative.best_cost.scenario_costs[s], relative.initial_cost.scenario_costs[s]) << s;
  }
  // The same run on absolute costs trades the light scenario for the heavy one: what the
  // relative aggregate is there to prevent (and what makes this test able to fail).
  options.aggregate = {CostAggregate::kMean};
  const auto absolute = runTuner(evaluator, space, start, options, nullptr);
  EXPECT_GT(absolute.best_cost.scenario_costs[1], 10.0 * absolute.initial_cost.scenario_costs[1]);
}

/// Many scenarios that agree but one: every "easy" scenario wants log10 p = 1, the "stubborn" one
/// is best at the start (log10 p = 0) and only slowly worse away from it. A strict max of ratios
/// keeps the start (the stubborn scenario can only get worse); with 5 % allowed the tuner moves
/// as far as the stubborn scenario allows and the mean ratio falls.
class OneStubbornScenario : public CostEvaluator {
 public:
  static constexpr std::size_t kEasy = 9;
  std::size_t scenarioCount() const override { return kEasy + 1; }
  std::string scenarioName(std::size_t s) const override {
    return s == kEasy ? "stubborn" : "easy_" + std::to_string(s);
  }
  double scenarioCost(const ParameterValues& p, std::size_t s) const override {
    const double z = std::log10(p[0]);
    constexpr double kFloor = 0.01;  // keeps every cost positive
    return s == kEasy ? 1.0 + 0.1 * z * z : (z - 1.0) * (z - 1.0) + kFloor;
  }
};

TEST(TuneTuner, AnAllowedRegressionTradesALittleOfTheWorstForTheMean) {
  const OneStubbornScenario evaluator;
  const auto space = test::logSpace(1);
  const ParameterValues start{1.0};
  auto options = baseOptions();
  options.aggregate = {CostAggregate::kMax, 0.2, 0.9, true};
  const auto strict = runTuner(evaluator, space, start, options, nullptr);
  EXPECT_EQ(strict.best_cost.cost, 1.0);  // nothing is better on every scenario
  constexpr double kAllowed = 0.05;
  options.aggregate.allowed_regression = kAllowed;
  const auto bounded = runTuner(evaluator, space, start, options, nullptr);
  const std::vector<double>& initial = bounded.initial_cost.scenario_costs;
  const std::vector<double>& best = bounded.best_cost.scenario_costs;
  double largest = 0.0, mean = 0.0;
  for (std::size_t s = 0; s < best.size(); ++s) {
    largest = std::max(largest, best[s] / initial[s]);
    mean += best[s] / initial[s] / static_cast<double>(best.size());
  }
  // The stubborn scenario ends at its bound (z = 0.707 gives 1.05), the easy ones far better.
  constexpr double kOptimiserTolerance = 1e-3;
  EXPECT_LE(largest, 1.0 + kAllowed + kOptimiserTolerance);
  EXPECT_GT(largest, 1.0 + kAllowed - 0.01);
  EXPECT_LT(mean, 0.3);
  EXPECT_DOUBLE_EQ(bounded.best_cost.cost, mean + kRegressionPenaltyPerUnit *
                                                      std::max(0.0, largest - 1.0 - kAllowed));
}

/// The score of an allowed regression, computed here from the ratios (not by the aggregate; the
/// sums run in another order, so they agree to kSumRoundOff).
constexpr double kSumRoundOff = 1e-12;
double boundedMeanScore(const std::vector<double>& costs, const std::vector<double>& initial,
                        double allowed) {
  double largest = 0.0, mean = 0.0;
  for (std::size_t s = 0; s < costs.size(); ++s) {
    largest = std::max(largest, costs[s] / initial[s]);
    mean += costs[s] / initial[s] / static_cast<double>(costs.size());
  }
  return mean + kRegressionPenaltyPerUnit * std::max(0.0, largest - 1.0 - allowed);
}

double largestRatio(const std::vector<double>& costs, const std::vector<double>& initial) {
  double largest = 0.0;
  for (std::size_t s = 0; s < costs.size(); ++s) largest = std::max(largest, costs[s] / initial[s]);
  return largest;
}

TEST(TuneTuner, AStrictPhaseScoresByTheLargestRatioThenTheRestSearchFromTheBestOfAll) {
  const OneStubbornScenario evaluator;
  const auto space = test::logSpace(1);
  auto options = baseOptions();
  constexpr double kAllowed = 0.05;
  options.aggregate = {CostAggregate::kMax, 0.2, 0.9, true, kAllowed};
  options.strict_share = 0.5;
  const auto s = runTuner(evaluator, space, ParameterValues{1.0}, options, nullptr);
  const std::vector<double>& initial = s.history.front().cost.scenario_costs;
  ASSERT_TRUE(s.strict_global.ran);
  ASSERT_TRUE(s.global.ran);
  // The stages in order: initial, the strict phase (within its share), then the rest.
  const std::size_t strict_budget = std::llround(0.5 * (options.max_evaluations - 1));
  std::size_t strict_evaluations = 0;
  double best_score = std::numeric_limits<double>::infinity();
  std::size_t best_evaluation = 0;
  bool after_strict = false;
  for (const EvaluationRecord& r : s.history) {
    const double score = boundedMeanScore(r.cost.scenario_costs, initial, kAllowed);
    const bool strict = r.stage == TuneStage::kStrictGlobal || r.stage == TuneStage::kStrictLocal;
    if (strict) {
      ASSERT_FALSE(after_strict) << "a strict evaluation after the strict phase: " << r.evaluation;
      ++strict_evaluations;
      EXPECT_DOUBLE_EQ(r.cost.cost, largestRatio(r.cost.scenario_costs, initial)) << r.evaluation;
    } else if (r.stage != TuneStage::kInitial) {
      if (!after_strict) {
        // The phase after it starts from the best of every earlier evaluation by its score.
        EXPECT_NEAR(r.best_cost, std::min(best_score, score), kSumRoundOff) << r.evaluation;
      }
      after_strict = true;
      EXPECT_NEAR(r.cost.cost, score, kSumRoundOff) << r.evaluation;
    }
    if (score < best_score) {
      best_score = score;
      best_evaluation = r.evaluation;
    }
  }
  EXPECT_GT(strict_evaluations, 0U);
  EXPECT_LE(strict_evaluations, strict_budget);
  EXPECT_LE(s.evaluations, options.max_evaluations);
  EXPECT_NEAR(s.best_cost.cost, best_score, kSumRoundOff);
  EXPECT_NEAR(boundedMeanScore(s.history[s.best_evaluation].cost.scenario_costs, initial, kAllowed),
              boundedMeanScore(s.history[best_evaluation].cost.scenario_costs, initial, kAllowed),
              kSumRoundOff);
  // The strict phase keeps the start (the stubborn scenario can only get worse); the rest moves
  // to the stubborn scenario's bound, as a run without the strict phase does.
  constexpr double kOptimiserTolerance = 1e-3;
  const double largest = largestRatio(s.best_cost.scenario_costs, initial);
  EXPECT_LE(largest, 1.0 + kAllowed + kOptimiserTolerance);
  EXPECT_GT(largest, 1.0 + kAllowed - 0.01);
  EXPECT_LT(s.best_cost.cost, 0.3);
}

TEST(TuneTuner, EveryGlobalAlgorithmWithEitherPolishFindsTheQuadraticMinimum) {
  const AnalyticEvaluator evaluator(TestFunction::kQuadratic, {0.5, -1.0, 1.2}, 3);
  const auto space = test::logSpace(3);
  for (const auto global : {GlobalAlgorithm::kCrs2Lm, GlobalAlgorithm::kIsres,
                            GlobalAlgorithm::kDirectL, GlobalAlgorithm::kEsch}) {
    for (const auto local : {LocalAlgorithm::kBobyqa, LocalAlgorithm::kSbplx}) {
      auto options = baseOptions();
      options.global_algorithm = global;
      options.local_algorithm = local;
      options.max_evaluations = 500;
      const auto s = runTuner(evaluator, space, startPoint(3), options, nullptr);
      const std::string what = std::string(toString(global)) + "+" + std::string(toString(local));
      EXPECT_LT(s.best_cost.cost - evaluator.minimumMeanCost(), kCostTol) << what;
      EXPECT_LE(s.evaluations, options.max_evaluations) << what;
    }
  }
}

TEST(TuneTuner, LocalOnlyConvergesAndSaysSo) {
  const AnalyticEvaluator evaluator(TestFunction::kQuadratic, {0.5, -1.0}, 2);
  auto options = baseOptions();
  options.global_algorithm = GlobalAlgorithm::kNone;
  options.max_evaluations = 1000;
  const auto s = runTuner(evaluator, test::logSpace(2), startPoint(2), options, nullptr);
  EXPECT_FALSE(s.global.ran);
  EXPECT_TRUE(s.local.ran);
  EXPECT_EQ(s.stop_reason, TuneStopReason::kConverged);
  EXPECT_LT(s.evaluations, options.max_evaluations);
  EXPECT_EQ(s.local.nlopt_result_name, "XTOL_REACHED");
  EXPECT_LT(s.best_cost.cost - evaluator.minimumMeanCost(), kCostTol);
}

TEST(TuneTuner, TwoRunsOfOneConfigGiveTheSameGains) {
  const AnalyticEvaluator evaluator(TestFunction::kRosenbrock, {0.6, -0.4, 0.2}, 3);
  const auto space = test::logSpace(3);
  for (const auto global :
       {GlobalAlgorithm::kCrs2Lm, GlobalAlgorithm::kIsres, GlobalAlgorithm::kEsch}) {
    auto options = baseOptions();
    options.global_algorithm = global;
    const auto a = runTuner(evaluator, space, startPoint(3), options, nullptr);
    const auto b = runTuner(evaluator, space, startPoint(3), options, nullptr);
    expectSameHistory(a, b);
    // The seed matters for a stochastic algorithm (otherwise the test above proves nothing).
    options.seed = 43;
    const auto c = runTuner(evaluator, space, startPoint(3), options, nullptr);
    EXPECT_NE(a.history[5].parameters, c.history[5].parameters) << toString(global);
  }
}

TEST(TuneTuner, SerialAndParallelRunsAreBitIdentical) {
  const AnalyticEvaluator evaluator(TestFunction::kRosenbrock, {0.6, -0.4, 0.2}, 7);
  const auto space = test::logSpace(3);
  ThreadPool serial(1);
  ThreadPool parallel(3);
  const auto a = runTuner(evaluator, space, startPoint(3), baseOptions(), &serial);
  const auto b = runTuner(evaluator, space, startPoint(3), baseOptions(), &parallel);
  expectSameHistory(a, b);
}

TEST(TuneTuner, EvaluationBudgetIsSplitAndHonoured) {
  const AnalyticEvaluator evaluator(TestFunction::kRosenbrock, {0.6, -0.4, 0.2}, 2);
  auto options = baseOptions();
  options.max_evaluations = 37;
  const auto s = runTuner(evaluator, test::logSpace(3), startPoint(3), options, nullptr);
  EXPECT_EQ(s.evaluations, 37u);
  EXPECT_EQ(s.stop_reason, TuneStopReason::kEvaluationBudget);
  EXPECT_EQ(s.global.evaluations, 25u);  // round(0.7 * 36)
  EXPECT_EQ(s.global.nlopt_result_name, "MAXEVAL_REACHED");
  EXPECT_EQ(s.local.evaluations, 11u);
  EXPECT_EQ(evaluator.calls(), 37u * 2u);  // every evaluation ran both scenarios once
  // best_cost in the history is the running minimum.
  double best = s.history.front().cost.cost;
  for (const auto& r : s.history) {
    best = std::min(best, r.cost.cost);
    ASSERT_EQ(r.best_cost, best);
  }
  EXPECT_EQ(s.best_cost.cost, best);
  EXPECT_EQ(s.history[s.best_evaluation].cost.cost, best);
}

TEST(TuneTuner, WallClockBudgetStopsAfterTheInitialDesign) {
  const AnalyticEvaluator evaluator(TestFunction::kQuadratic, {0.0, 0.0}, 2);
  auto options = baseOptions();
  options.max_wall_time_s = 1e-12;  // already spent once the initial design is evaluated
  const auto s = runTuner(evaluator, test::logSpace(2), startPoint(2), options, nullptr);
  EXPECT_EQ(s.evaluations, 1u);
  EXPECT_EQ(s.stop_reason, TuneStopReason::kWallTimeBudget);
  EXPECT_EQ(s.best_parameters, startPoint(2));
}

TEST(TuneTuner, StopFlagInterruptsAndKeepsTheBestSoFar) {
  const AnalyticEvaluator evaluator(TestFunction::kRosenbrock, {0.6, -0.4}, 2);
  std::atomic<bool> stop{false};
  TuneHooks hooks;
  hooks.stop_requested = &stop;
  hooks.on_evaluation = [&](const EvaluationRecord& r, const TuneProgress& p) {
    EXPECT_EQ(p.evaluations, r.evaluation + 1);
    if (p.evaluations == 10) stop = true;
  };
  const auto s =
      runTuner(evaluator, test::logSpace(2), startPoint(2), baseOptions(), nullptr, hooks);
  EXPECT_EQ(s.stop_reason, TuneStopReason::kInterrupted);
  EXPECT_EQ(s.evaluations, 10u);
  EXPECT_EQ(s.global.nlopt_result_name, "FORCED_STOP");
  EXPECT_FALSE(s.local.ran);
  EXPECT_EQ(s.best_cost.cost, s.history.back().best_cost);
}

/// Interrupts a run after `stop_after` evaluations, then resumes it from its records (through
/// the CSV text, as `--resume` does) and checks it ends exactly like an uninterrupted run.
void expectResumeEquivalence(const TunerOptions& options, std::size_t stop_after) {
  const AnalyticEvaluator evaluator(TestFunction::kRosenbrock, {0.6, -0.4, 0.2}, 3);
  const auto space = test::logSpace(3);
  const auto full = runTuner(evaluator, space, startPoint(3), options, nullptr);
  ASSERT_GT(full.evaluations, stop_after);

  std::atomic<bool> stop{false};
  TuneHooks hooks;
  hooks.stop_requested = &stop;
  hooks.on_evaluation = [&](const EvaluationRecord&, const TuneProgress& p) {
    if (p.evaluations == stop_after) stop = true;
  };
  const auto part = runTuner(evaluator, space, startPoint(3), options, nullptr, hooks);
  ASSERT_EQ(part.evaluations, stop_after);
  ASSERT_EQ(part.stop_reason, TuneStopReason::kInterrupted);

  const std::vector<std::string> names{"s0", "s1", "s2"};
  TuneResume resume;
  resume.records = parseHistoryCsv(formatHistoryCsv(space, names, part.history), space, names, "h");
  resume.previous_wall_time_s = part.wall_time_s;
  const std::size_t calls_before = evaluator.calls();
  const auto resumed = runTuner(evaluator, space, startPoint(3), options, nullptr, {}, resume);
  expectSameHistory(full, resumed);
  EXPECT_EQ(resumed.replayed_evaluations, stop_after);
  // Replayed evaluations were not simulated again.
  EXPECT_EQ(evaluator.calls() - calls_before, 3 * (full.evaluations - stop_after));
}

TEST(TuneTuner, ResumeAfterInterruptRetracesTheSameRun) {
  for (const auto global : {GlobalAlgorithm::kCrs2Lm, GlobalAlgorithm::kIsres,
                            GlobalAlgorithm::kDirectL, GlobalAlgorithm::kEsch}) {
    for (const auto local : {LocalAlgorithm::kBobyqa, LocalAlgorithm::kSbplx}) {
      SCOPED_TRACE(std::string(toString(global)) + "+" + std::string(toString(local)));
      auto options = baseOptions();
      options.global_algorithm = global;
      options.local_algorithm = local;
      expectResumeEquivalence(options, 1);    // right after the initial design
      expectResumeEquivalence(options, 40);   // in the global stage
      expectResumeEquivalence(options, 100);  // in the local stage
    }
  }
}

TEST(TuneTuner, ResumeRetracesARunWithAStrictPhase) {
  auto options = baseOptions();
  options.aggregate = {CostAggregate::kMax, 0.2, 0.9, true, 0.05};
  options.strict_share = 0.5;
  expectResumeEquivalence(options, 30);  // in the strict phase
  expectResumeEquivalence(options, 90);  // in the phase after it
}

TEST(TuneTuner, ResumeWithAChangedConfigIsRefused) {
  const AnalyticEvaluator evaluator(TestFunction::kRosenbrock, {0.6, -0.4}, 2);
  const auto space = test::logSpace(2);
  auto options = baseOptions();
  options.max_evaluations = 30;
  TuneResume resume;
  resume.records = runTuner(evaluator, space, startPoint(2), options, nullptr).history;
  options.seed = 7;
  options.max_evaluations = 60;
  try {
    runTuner(evaluator, space, startPoint(2), options, nullptr, {}, resume);
    FAIL() << "a history from another seed was replayed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resume"), std::string::npos) << e.what();
  }
  // A different initial design is caught at evaluation 0.
  EXPECT_THROW(runTuner(evaluator, space, ParameterValues{4.0, 5.0}, options, nullptr, {}, resume),
               std::invalid_argument);
}

TEST(TuneTuner, HookExceptionsPropagateAfterAStop) {
  const AnalyticEvaluator evaluator(TestFunction::kQuadratic, {0.0, 0.0}, 2);
  TuneHooks hooks;
  hooks.on_evaluation = [](const EvaluationRecord& r, const TuneProgress&) {
    if (r.evaluation == 5) throw std::runtime_error("disk full");
  };
  EXPECT_THROW(runTuner(evaluator, test::logSpace(2), startPoint(2), baseOptions(), nullptr, hooks),
               std::runtime_error);
}

TEST(TuneTuner, BadInputIsRefusedWithAClearMessage) {
  const AnalyticEvaluator evaluator(TestFunction::kQuadratic, {0.0, 0.0}, 2);
  const auto space = test::logSpace(2);
  const auto expectRule = [&](TunerOptions o, const std::string& words) {
    try {
      o.validate();
      FAIL() << "accepted: " << words;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  auto o = baseOptions();
  o.max_evaluations = 0;
  expectRule(o, "max_evaluations");
  o = baseOptions();
  o.max_wall_time_s = 0.0;
  expectRule(o, "max_wall_time_s");
  o = baseOptions();
  o.global_algorithm = GlobalAlgorithm::kNone;
  o.local_algorithm = LocalAlgorithm::kNone;
  expectRule(o, "both 'none'");
  o = baseOptions();
  o.global_fraction = 0.0;
  expectRule(o, "global_fraction");
  o = baseOptions();
  o.local_initial_step = 0.9;
  expectRule(o, "local_initial_step");
  o = baseOptions();
  o.aggregate = {CostAggregate::kMax, 0.2, 0.9, true, 0.05};
  o.strict_share = 1.0;
  expectRule(o, "strict_share must be in [0, 1)");
  o.strict_share = -0.1;
  expectRule(o, "strict_share must be in [0, 1)");
  o.strict_share = 0.5;
  o.aggregate.allowed_regression = 0.0;
  expectRule(o, "strict_share needs an allowed_regression");

  EXPECT_THROW(runTuner(evaluator, space, {500.0, 1.0}, baseOptions(), nullptr),
               std::invalid_argument);
  EXPECT_THROW(runTuner(evaluator, ParameterSpace{}, {}, baseOptions(), nullptr),
               std::invalid_argument);
  const AnalyticEvaluator no_scenarios(TestFunction::kQuadratic, {0.0, 0.0}, 0);
  EXPECT_THROW(runTuner(no_scenarios, space, startPoint(2), baseOptions(), nullptr),
               std::invalid_argument);

  EXPECT_EQ(parseGlobalAlgorithm("GN_DIRECT_L"), GlobalAlgorithm::kDirectL);
  EXPECT_EQ(parseLocalAlgorithm("LN_SBPLX"), LocalAlgorithm::kSbplx);
  try {
    parseGlobalAlgorithm("GN_MLSL");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("GN_CRS2_LM | GN_ISRES | GN_DIRECT_L | GN_ESCH | none"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parseLocalAlgorithm("LN_COBYLA"), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
