// Campaign statistics against hand computations: numpy's default quantiles, Wilson intervals
// worked by hand from the formula, Spearman's correlation on small cases.
#include "flemc/sim/run_statistics.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace flemc {
namespace {

constexpr double kTolerance = 1e-12;

TEST(RunStatistics, QuantilesInterpolateLikeNumpy) {
  // numpy.quantile([1, 2, 3, 4], q): 0 -> 1, 0.5 -> 2.5, 0.9 -> 3.7, 1 -> 4.
  const std::vector<double> v{1.0, 2.0, 3.0, 4.0};
  EXPECT_NEAR(sortedQuantile(v, 0.0), 1.0, kTolerance);
  EXPECT_NEAR(sortedQuantile(v, 0.5), 2.5, kTolerance);
  EXPECT_NEAR(sortedQuantile(v, 0.9), 3.7, kTolerance);
  EXPECT_NEAR(sortedQuantile(v, 1.0), 4.0, kTolerance);
  EXPECT_NEAR(sortedQuantile(std::vector<double>{5.0}, 0.99), 5.0, kTolerance);
}

TEST(RunStatistics, WilsonIntervalMatchesItsFormula) {
  // 0 of 100 at z = 1.96: [0, z^2 / (n + z^2)] = [0, 0.03701]; 10 of 100: centre 0.114800,
  // half-width 0.059570 (worked by hand from Wilson's formula): [0.05523, 0.17437].
  const ShareInterval none = wilsonInterval(0, 100);
  EXPECT_EQ(none.share, 0.0);
  EXPECT_NEAR(none.lower, 0.0, kTolerance);
  EXPECT_NEAR(none.upper, 1.96 * 1.96 / (100.0 + 1.96 * 1.96), kTolerance);
  const ShareInterval some = wilsonInterval(10, 100);
  EXPECT_NEAR(some.lower, 0.05523, 5e-5);
  EXPECT_NEAR(some.upper, 0.17437, 5e-5);
  const ShareInterval empty = wilsonInterval(0, 0);
  EXPECT_EQ(empty.lower, 0.0);
  EXPECT_EQ(empty.upper, 1.0);
}

TEST(RunStatistics, SpearmanRanksMonotoneTiedAndConstantData) {
  const std::vector<double> x{1.0, 2.0, 3.0, 4.0, 5.0};
  EXPECT_NEAR(spearmanCorrelation(x, std::vector<double>{1.0, 4.0, 9.0, 16.0, 100.0}), 1.0,
              kTolerance);
  EXPECT_NEAR(spearmanCorrelation(x, std::vector<double>{5.0, 3.0, 2.0, 1.0, 0.0}), -1.0,
              kTolerance);
  EXPECT_EQ(spearmanCorrelation(x, std::vector<double>(5, 2.0)), 0.0);
  // Ties share their mean rank: ranks of {1, 2, 2, 3} are {1, 2.5, 2.5, 4}.
  const std::vector<double> r = ranks(std::vector<double>{1.0, 2.0, 2.0, 3.0});
  EXPECT_EQ(r, (std::vector<double>{1.0, 2.5, 2.5, 4.0}));
  // A hand-computed case: x ranks 1..5, y ranks {2, 1, 4, 3, 5}: rho = 1 - 6 * 4 / (5 * 24) = 0.8.
  EXPECT_NEAR(spearmanCorrelation(x, std::vector<double>{20.0, 10.0, 40.0, 30.0, 50.0}), 0.8,
              kTolerance);
}

}  // namespace
}  // namespace flemc
