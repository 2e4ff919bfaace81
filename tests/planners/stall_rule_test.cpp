#include "flemc/planners/stall_rule.hpp"

#include <gtest/gtest.h>

namespace flemc {
namespace {

TEST(StallRule, StopsOnlyAfterAWholeWindowWithoutEnoughProgress) {
  StallRule rule(3, 1e-2);
  // The first window only sets the reference (the best value after 3 evaluations: 100).
  EXPECT_FALSE(rule.stalled(120.0));
  EXPECT_FALSE(rule.stalled(110.0));
  EXPECT_FALSE(rule.stalled(100.0));
  // 100 -> 95: 5 % in the second window, more than 1 %: go on.
  EXPECT_FALSE(rule.stalled(99.0));
  EXPECT_FALSE(rule.stalled(97.0));
  EXPECT_FALSE(rule.stalled(95.0));
  // 95 -> 94.5: 0.53 %: stop at the window's end, not before.
  EXPECT_FALSE(rule.stalled(94.8));
  EXPECT_FALSE(rule.stalled(94.6));
  EXPECT_TRUE(rule.stalled(94.5));
}

TEST(StallRule, DoesNotStopBeforeAFiniteBestExists) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  StallRule rule(2, 1e-2);
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(rule.stalled(kInf));
  EXPECT_FALSE(rule.stalled(10.0));
  EXPECT_FALSE(rule.stalled(10.0));  // the first finite window sets the reference
  EXPECT_FALSE(rule.stalled(10.0));
  EXPECT_TRUE(rule.stalled(10.0));
}

}  // namespace
}  // namespace flemc
