#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "flemc/tune/cost_evaluator.hpp"
#include "flemc/tune/thread_pool.hpp"
#include "tune/test_functions.hpp"

namespace flemc {
namespace {

TEST(TuneThreadPool, RunsEveryIndexExactlyOnce) {
  for (const std::size_t threads : {1u, 2u, 3u, 5u}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.threadCount(), threads);
    for (int round = 0; round < 20; ++round) {
      const std::size_t n = 1 + static_cast<std::size_t>(round) * 3;
      std::vector<std::atomic<int>> hits(n);
      pool.parallelFor(n, [&](std::size_t i) { hits[i].fetch_add(1); });
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << i;
    }
  }
}

TEST(TuneThreadPool, WithoutAPoolEveryIndexRunsInOrderOnTheCaller) {
  std::vector<std::size_t> order;
  parallelForOrSerial(nullptr, 7, [&](std::size_t i) { order.push_back(i); });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6}));
  ThreadPool pool(3);
  std::vector<std::atomic<int>> hits(11);
  parallelForOrSerial(&pool, hits.size(), [&](std::size_t i) { hits[i].fetch_add(1); });
  for (std::size_t i = 0; i < hits.size(); ++i) EXPECT_EQ(hits[i].load(), 1) << i;
}

TEST(TuneThreadPool, RethrowsTheLowestIndexExceptionAfterAllRan) {
  for (const std::size_t threads : {1u, 3u}) {
    ThreadPool pool(threads);
    std::atomic<int> ran{0};
    try {
      pool.parallelFor(10, [&](std::size_t i) {
        ran.fetch_add(1);
        if (i == 7 || i == 3) throw std::runtime_error(test::numbered("job ", i));
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "job 3");
    }
    EXPECT_EQ(ran.load(), 10);
    // The pool is still usable afterwards.
    std::atomic<int> again{0};
    pool.parallelFor(4, [&](std::size_t) { again.fetch_add(1); });
    EXPECT_EQ(again.load(), 4);
  }
}

TEST(TuneThreadPool, ParallelCandidateCostIsBitIdenticalToSerial) {
  const test::AnalyticEvaluator evaluator(test::TestFunction::kRosenbrock, {0.3, -0.7, 0.1}, 13);
  ThreadPool serial(1);
  ThreadPool parallel(4);
  for (int k = 0; k < 50; ++k) {
    const double t = 0.013 * k;
    const ParameterValues p{std::exp(t), std::exp(-t) * 0.7, 1.0 + t};
    for (const auto kind : {CostAggregate::kMean, CostAggregate::kMax, CostAggregate::kCvar,
                            CostAggregate::kQuantile}) {
      const CostAggregation aggregate{kind};
      const auto a = evaluateCandidate(evaluator, p, aggregate, &serial);
      const auto b = evaluateCandidate(evaluator, p, aggregate, &parallel);
      const auto c = evaluateCandidate(evaluator, p, aggregate, nullptr);
      ASSERT_EQ(a.scenario_costs, b.scenario_costs);
      ASSERT_EQ(a.scenario_costs, c.scenario_costs);
      // Exact equality on purpose: the reduction order is fixed.
      ASSERT_EQ(a.cost, b.cost);
      ASSERT_EQ(a.cost, c.cost);
    }
  }
}

TEST(TuneCostEvaluator, AggregatesAndRejects) {
  EXPECT_DOUBLE_EQ(aggregateCosts({1.0, 2.0, 6.0}, {CostAggregate::kMean}), 3.0);
  EXPECT_DOUBLE_EQ(aggregateCosts({1.0, 7.0, 6.0}, {CostAggregate::kMax}), 7.0);
  // CVaR of 10 costs 1..10 at share 0.2: the mean of the worst two, 9.5; at 0.25: ceil(2.5) = 3
  // worst, 9; at 1: the mean. The 0.9 quantile of 1..10 (numpy): 9.1.
  const std::vector<double> ten{3.0, 1.0, 4.0, 10.0, 5.0, 9.0, 2.0, 6.0, 8.0, 7.0};
  EXPECT_DOUBLE_EQ(aggregateCosts(ten, {CostAggregate::kCvar, 0.2}), 9.5);
  EXPECT_DOUBLE_EQ(aggregateCosts(ten, {CostAggregate::kCvar, 0.25}), 9.0);
  EXPECT_DOUBLE_EQ(aggregateCosts(ten, {CostAggregate::kCvar, 1.0}), 5.5);
  EXPECT_DOUBLE_EQ(aggregateCosts(ten, {CostAggregate::kQuantile, 0.2, 0.9}), 9.1);
  EXPECT_THROW(aggregateCosts({}, {CostAggregate::kMean}), std::invalid_argument);
  // Relative to the initial design: ratios 2 and 2.5 before the aggregate; the initial design's
  // own costs (no reference given) are all ratio 1.
  const CostAggregation relative_max{CostAggregate::kMax, 0.2, 0.9, true};
  const std::vector<double> initial{1.0, 4.0};
  EXPECT_DOUBLE_EQ(aggregateCosts({2.0, 10.0}, relative_max, initial), 2.5);
  EXPECT_DOUBLE_EQ(aggregateCosts({2.0, 10.0}, {CostAggregate::kMean, 0.2, 0.9, true}, initial),
                   2.25);
  EXPECT_EQ(aggregateCosts({3.0, 7.0}, relative_max), 1.0);
  EXPECT_DOUBLE_EQ(aggregateCosts({2.0, 10.0}, {CostAggregate::kMax}, initial), 10.0);
  EXPECT_THROW(aggregateCosts({2.0}, relative_max, initial), std::invalid_argument);
  const std::vector<double> zero_initial{1.0, 0.0};
  EXPECT_THROW(aggregateCosts({2.0, 1.0}, relative_max, zero_initial), std::invalid_argument);
  // Max with an allowed regression: the mean ratio while the largest is within 1 + 0.1, plus
  // kRegressionPenaltyPerUnit per unit beyond it. Ratios 0.5 and 1.05: within, mean 0.775.
  // Ratios 0.5 and 1.3: 0.9 + 10 x 0.2. The initial design still scores exactly 1.
  const CostAggregation bounded{CostAggregate::kMax, 0.2, 0.9, true, 0.1};
  EXPECT_DOUBLE_EQ(aggregateCosts({0.5, 4.2}, bounded, initial), 0.775);
  EXPECT_DOUBLE_EQ(aggregateCosts({0.5, 5.2}, bounded, initial),
                   0.9 + kRegressionPenaltyPerUnit * 0.2);
  EXPECT_EQ(aggregateCosts({3.0, 7.0}, bounded), 1.0);
  // Continuous at the bound: just inside and just outside differ by the mean's change only.
  const double inside = aggregateCosts({0.5, 4.4 - 1e-9}, bounded, initial);
  const double outside = aggregateCosts({0.5, 4.4 + 1e-9}, bounded, initial);
  constexpr double kNoJump = 1e-8;  // 11 x the 2.5e-10 change of the ratio: no step at the bound
  EXPECT_NEAR(outside, inside, kNoJump);
  // Without relative costs the bound means nothing: the plain max.
  EXPECT_DOUBLE_EQ(aggregateCosts({2.0, 10.0}, {CostAggregate::kMax, 0.2, 0.9, false, 0.1}, initial),
                   10.0);
  EXPECT_EQ(parseCostAggregate("max"), CostAggregate::kMax);
  EXPECT_THROW(parseCostAggregate("median"), std::invalid_argument);

  struct Rejecting : test::AnalyticEvaluator {
    using AnalyticEvaluator::AnalyticEvaluator;
    std::optional<double> rejectionCost(const ParameterValues& p) const override {
      if (p[0] > 10.0) return 1e3;
      return std::nullopt;
    }
  };
  const Rejecting evaluator(test::TestFunction::kQuadratic, {0.0}, 3);
  const auto rejected = evaluateCandidate(evaluator, {20.0}, CostAggregation{}, nullptr);
  EXPECT_TRUE(rejected.rejected);
  EXPECT_EQ(rejected.scenario_costs, (std::vector<double>{1e3, 1e3, 1e3}));
  EXPECT_EQ(evaluator.calls(), 0u);  // nothing simulated
  const auto kept = evaluateCandidate(evaluator, {2.0}, CostAggregation{}, nullptr);
  EXPECT_FALSE(kept.rejected);
  EXPECT_EQ(evaluator.calls(), 3u);
}

TEST(TuneCostEvaluator, NonFiniteScenarioCostIsAContractViolation) {
  struct Broken : test::AnalyticEvaluator {
    using AnalyticEvaluator::AnalyticEvaluator;
    double scenarioCost(const ParameterValues&, std::size_t s) const override {
      return s == 1 ? NAN : 1.0;
    }
  };
  const Broken evaluator(test::TestFunction::kQuadratic, {0.0}, 3);
  try {
    evaluateCandidate(evaluator, {1.0}, CostAggregation{}, nullptr);
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'s1'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flemc
