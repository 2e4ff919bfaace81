#include "flemc/planners/time_allocation.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "flemc/planners/yaw.hpp"
#include "support/random_walk.hpp"

namespace flemc {
namespace {

// Margins are relative: the check allows kFeasibilityRelTol; an active limit of an optimal
// allocation sits within this of its bound (sampling of the constraint set is 16 per segment, the
// check 160: the peak between constraint points is a few 1e-3 lower at most).
constexpr double kActiveMargin = 1e-2;

Vehicle hummingbird() {
  Vehicle v;
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  return v;
}

PlanProblem figure(YawMode mode) {
  PlanProblem p;
  p.waypoints_W.resize(3, 8);
  p.waypoints_W << 0.0, 2.0, 4.0, 4.0, 2.0, 0.0, -1.0, 0.0,
                   0.0, 1.0, 0.0, 3.0, 2.0, 3.0, 1.5, 0.0,
                   1.0, 1.5, 1.2, 2.0, 1.0, 1.5, 1.2, 1.0;
  p.yaw_mode = mode;
  p.yaw_waypoints_rad = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5};
  return p;
}

using testing::randomWalk;

constexpr YawMode kEveryYawMode[] = {YawMode::kConstant, YawMode::kWaypoints, YawMode::kFollowVelocity};

#if defined(__SANITIZE_ADDRESS__)
// Under the sanitizers the banded ipopt code runs on a 60-segment walk; 150 takes minutes there.
constexpr int kLongestSanitizedIpoptWalk = 60;
#else
constexpr int kLongestSanitizedIpoptWalk = std::numeric_limits<int>::max();
#endif

DynamicLimits limits() {
  DynamicLimits l = DynamicLimits::forVehicle(hummingbird(), 3.0, 5.0, 0.5, 4.0, 1.5);
  l.validate();
  return l;
}

AllocationSummary run(AllocationMethod method, YawMode yaw = YawMode::kWaypoints,
                      AllocationObjective objective = AllocationObjective::kTime) {
  TrajectoryBuilder builder(figure(yaw));
  AllocationOptions o;
  o.method = method;
  o.objective = objective;
  return allocateTimes(builder, hummingbird(), limits(), o);
}

TEST(TimeAllocation, HeuristicMeetsVelocityAndAccelerationAndTouchesOne) {
  const AllocationSummary s = run(AllocationMethod::kHeuristic);
  const LimitCheck& v = s.feasibility.checks[0];
  const LimitCheck& a = s.feasibility.checks[1];
  EXPECT_GE(v.margin, -1e-3);
  EXPECT_GE(a.margin, -1e-3);
  EXPECT_LT(std::min(v.margin, a.margin), kActiveMargin);
}

TEST(TimeAllocation, HeuristicIsFeasibleOnTheDenseCheckForEveryYawMode) {
  // The velocity/acceleration scaling alone left tilt, yaw-rate and between-sample overshoots of
  // up to 0.1 % (e.g. 3.0016 > 3 m/s on a four-waypoint path); the final stretch removes them.
  for (YawMode yaw : {YawMode::kWaypoints, YawMode::kFollowVelocity, YawMode::kConstant}) {
    const AllocationSummary s = run(AllocationMethod::kHeuristic, yaw);
    EXPECT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
    EXPECT_EQ(s.status, AllocationStatus::kSuccess) << s.message;
  }
  PlanProblem square;
  square.waypoints_W.resize(3, 4);
  square.waypoints_W << 0.0, 3.0, 3.0, 0.0, 0.0, 0.0, 2.0, 2.0, 1.0, 1.5, 1.0, 1.0;
  TrajectoryBuilder builder(square);
  AllocationOptions o;
  o.method = AllocationMethod::kHeuristic;
  const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o);
  EXPECT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
  // Feasible, not slow: the stretch keeps one limit active.
  double closest = 1.0;
  for (const LimitCheck& c : s.feasibility.checks) closest = std::min(closest, c.margin);
  EXPECT_LT(closest, kActiveMargin);
}

TEST(TimeAllocation, IpoptMeetsEveryLimitOnTheDenseGridAndBeatsTheHeuristic) {
  for (YawMode yaw : {YawMode::kConstant, YawMode::kWaypoints, YawMode::kFollowVelocity}) {
    const AllocationSummary s = run(AllocationMethod::kIpopt, yaw);
    EXPECT_EQ(s.status, AllocationStatus::kSuccess) << s.message;
    EXPECT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
    double min_margin = 1.0;
    for (const LimitCheck& c : s.feasibility.checks) min_margin = std::min(min_margin, c.margin);
    EXPECT_LT(min_margin, kActiveMargin) << "an optimal allocation has an active limit";
    const AllocationSummary h = run(AllocationMethod::kHeuristic, yaw);
    if (h.feasibility.feasible) {
      EXPECT_LE(s.total_time_s, h.total_time_s * (1 + 1e-6));
    }
  }
}

TEST(TimeAllocation, IpoptsDenseAndLimitedMemoryHessiansReachTheSameOptimum) {
  // The dense quasi-Newton Hessian (the default) only changes the path, not the problem: both
  // reach the same minimum time to the solver's tolerance (kIpoptTol = 1e-6 on the optimality
  // error of an objective of ~10 s).
  constexpr double kSameOptimumRelTol = 1e-6;
  for (YawMode yaw : {YawMode::kConstant, YawMode::kWaypoints, YawMode::kFollowVelocity}) {
    TrajectoryBuilder builder(figure(yaw));
    AllocationOptions o;
    const std::vector<double> start = heuristicEstimate(builder, limits());
    o.method = AllocationMethod::kIpopt;
    double total[2] = {0.0, 0.0};
    for (IpoptHessian h : {IpoptHessian::kDense, IpoptHessian::kLimitedMemory}) {
      const AllocationSummary s = allocateIpopt(builder, hummingbird(), limits(), o, start, h);
      EXPECT_EQ(s.status, AllocationStatus::kSuccess) << s.message;
      for (double t : s.durations_s) total[static_cast<int>(h)] += t;
    }
    EXPECT_NEAR(total[0], total[1], kSameOptimumRelTol * total[1]) << "yaw " << static_cast<int>(yaw);
  }
}

TEST(TimeAllocation, IpoptFallsBackToItsOwnHessianWhenTheDenseOneFails) {
  // Two iterations cannot solve the problem: the dense attempt fails, the retry with ipopt's own
  // Hessian runs (and stops the same way), and the summary says so. The retry evaluated points
  // that meet every limit (its start does), so its answer is the fastest of them: feasible, not
  // converged.
  TrajectoryBuilder builder(figure(YawMode::kWaypoints));
  AllocationOptions o;
  o.method = AllocationMethod::kIpopt;
  o.max_iterations = 2;
  const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o);
  EXPECT_NE(s.message.find("retried with ipopt's limited-memory Hessian"), std::string::npos) << s.message;
  EXPECT_EQ(s.iterations, 2 * o.max_iterations);
  EXPECT_EQ(s.status, AllocationStatus::kSuccess) << s.message;
  EXPECT_FALSE(s.converged);
  EXPECT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
  EXPECT_NE(s.message.find("not a proven optimum"), std::string::npos) << s.message;
}

TEST(TimeAllocation, IpoptStoppedEarlyOnALongPlanReturnsItsFastestFeasiblePoint) {
  // Three iterations on a 70-segment walk (banded form) do not converge. The answer is the
  // point of least total time among those ipopt evaluated that meet every peak row: it meets
  // every limit on the dense check and is no slower than the start, which ipopt evaluates first.
  // The start is the heuristic's feasible plan slowed by kSlowStart, inside every limit by a
  // margin that no sampling detail can close (the heuristic's own plan touches a limit).
  constexpr double kSlowStart = 1.5;
  TrajectoryBuilder builder(randomWalk(70, 1u, YawMode::kConstant));
  AllocationOptions o;
  o.method = AllocationMethod::kHeuristic;
  std::vector<double> start = allocateTimes(builder, hummingbird(), limits(), o).durations_s;
  double start_total_s = 0.0;
  for (double& t : start) start_total_s += (t *= kSlowStart);
  o.method = AllocationMethod::kIpopt;
  o.max_iterations = 3;
  const AllocationSummary s = allocateIpopt(builder, hummingbird(), limits(), o, start);
  EXPECT_EQ(s.status, AllocationStatus::kSuccess) << s.message;
  EXPECT_FALSE(s.converged);
  EXPECT_NE(s.message.find("not a proven optimum"), std::string::npos) << s.message;
  double total = 0.0;
  for (double t : s.durations_s) total += t;
  EXPECT_LE(total, start_total_s);
  builder.solve(s.durations_s);
  const FeasibilityReport dense = checkFeasibility(builder.trajectory(), hummingbird(), limits(),
                                                   o.samples_per_segment * o.check_factor);
  EXPECT_TRUE(dense.feasible) << dense.violations();
}

TEST(TimeAllocation, IpoptsBandedJacobianReachesTheSameOptimumAsTheWholeOne) {
  // A 60-segment walk solved both ways: a banded Jacobian (band 20 on each side, narrower than the
  // default to keep the whole-Jacobian solve short; with ipopt's limited-memory Hessian) and the
  // whole Jacobian (band >= N, flemc's dense BFGS). Different
  // paths to the same problem's optimum: equal total times to a few times ipopt's tolerance
  // (kIpoptTol = 1e-6 on an optimality error of an objective of ~80 s, and the dropped Jacobian
  // entries below kJacobianBandTolerance).
  constexpr double kSameOptimumRelTol = 1e-5;
  constexpr int kSegments = 60, kBand = 20;
  ASSERT_GT(kSegments, 2 * kBand + 1);
  double total[2] = {0.0, 0.0};
  for (int whole = 0; whole < 2; ++whole) {
    TrajectoryBuilder builder(randomWalk(kSegments, 1u, YawMode::kConstant));
    AllocationOptions o;
    o.method = AllocationMethod::kIpopt;
    o.jacobian_band_segments = whole == 1 ? kSegments : kBand;
    const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o);
    EXPECT_EQ(s.status, AllocationStatus::kSuccess) << s.message;
    EXPECT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
    total[whole] = s.total_time_s;
  }
  EXPECT_NEAR(total[0], total[1], kSameOptimumRelTol * total[1]);
}

TEST(TimeAllocation, IpoptEndsFeasibleOnA100SegmentWalkWithConstantAndWaypointYaw) {
  // The banded form (100 > 2 * 32 + 1) on a walk it was not tuned on. follow_velocity walks of
  // this length seldom converge (docs/benchmarks.md): not asserted here.
  if (kLongestSanitizedIpoptWalk < 100) GTEST_SKIP() << "sanitizer build: the 60-segment banded walk covers this code";
  for (YawMode yaw : {YawMode::kConstant, YawMode::kWaypoints}) {
    TrajectoryBuilder builder(randomWalk(100, 2u, yaw));
    AllocationOptions o;
    o.method = AllocationMethod::kIpopt;
    const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o);
    EXPECT_EQ(s.status, AllocationStatus::kSuccess) << "yaw " << static_cast<int>(yaw) << ": " << s.message;
    EXPECT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
  }
}

TEST(TimeAllocation, IpoptFailingOnALongPlanPointsToNlopt) {
  // Two iterations cannot solve a 70-segment walk (banded form): the failure says what to try.
  TrajectoryBuilder builder(randomWalk(70, 1u, YawMode::kFollowVelocity));
  AllocationOptions o;
  o.method = AllocationMethod::kIpopt;
  o.max_iterations = 2;
  const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o);
  EXPECT_EQ(s.status, AllocationStatus::kSolverFailure);
  EXPECT_NE(s.message.find("time_allocation.method: nlopt"), std::string::npos) << s.message;
  EXPECT_EQ(s.message.find("retried"), std::string::npos) << s.message;  // no dense retry there
}

TEST(TimeAllocation, NloptLowersCostPlusTime) {
  TrajectoryBuilder builder(figure(YawMode::kWaypoints));
  AllocationOptions o;
  o.method = AllocationMethod::kHeuristic;
  const AllocationSummary h = allocateTimes(builder, hummingbird(), limits(), o);
  o.method = AllocationMethod::kNlopt;
  const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o);
  EXPECT_NE(s.status, AllocationStatus::kSolverFailure) << s.message;
  EXPECT_LT(s.cost + o.rho * s.total_time_s, h.cost + o.rho * h.total_time_s);
}

TEST(TimeAllocation, FixedKeepsTheDurations) {
  TrajectoryBuilder builder(figure(YawMode::kConstant));
  AllocationOptions o;
  o.method = AllocationMethod::kFixed;
  const std::vector<double> T(7, 2.0);
  const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o, T);
  EXPECT_EQ(s.durations_s, T);
  EXPECT_DOUBLE_EQ(s.total_time_s, 14.0);
}

TEST(TimeAllocation, BoundaryConditionsBeyondTheLimitsAreRejected) {
  PlanProblem p = figure(YawMode::kConstant);
  p.start_derivatives_W = Eigen::Matrix3Xd::Zero(3, 1);
  p.start_derivatives_W(0, 0) = 4.0;  // faster than max_velocity = 3
  TrajectoryBuilder builder(p);
  AllocationOptions o;
  try {
    allocateTimes(builder, hummingbird(), limits(), o);
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_velocity"), std::string::npos) << e.what();
  }
}

AllocationSummary allocateOnWalk(AllocationMethod method, unsigned seed, YawMode yaw) {
  TrajectoryBuilder builder(randomWalk(10, seed, yaw));
  AllocationOptions o;
  o.method = method;
  return allocateTimes(builder, hummingbird(), limits(), o);
}

TEST(TimeAllocation, NloptEndsFeasibleOnRandomWalksForEveryYawMode) {
  // Its penalties left limits broken by up to 1e-4 relative (yaw waypoints: 1.50013 > 1.5 rad/s);
  // a plain follow_velocity estimate far from feasible made it step out of the FL domain and stop.
  for (YawMode yaw : kEveryYawMode) {
    for (unsigned seed : {1u, 2u, 3u}) {
      const AllocationSummary s = allocateOnWalk(AllocationMethod::kNlopt, seed, yaw);
      EXPECT_EQ(s.status, AllocationStatus::kSuccess) << "seed " << seed << ": " << s.message;
      EXPECT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
    }
  }
}

TEST(TimeAllocation, NloptEndsFeasibleOnA200SegmentFollowVelocityWalk) {
  // Where nlopt once stepped out of the FL domain ("|phi| >= pi/2 ... no feed-forward exists
  // there") and failed; O(N) per evaluation now, about a second here.
  TrajectoryBuilder builder(randomWalk(200, 1u, YawMode::kFollowVelocity));
  AllocationOptions o;
  o.method = AllocationMethod::kNlopt;
  const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o);
  EXPECT_EQ(s.status, AllocationStatus::kSuccess) << s.message;
  EXPECT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
}

/// A random walk's size and yaw mode.
struct WalkCase {
  int segments;
  YawMode yaw;
};

std::string walkCaseName(const ::testing::TestParamInfo<WalkCase>& info) {
  static constexpr const char* kYawNames[] = {"constant", "waypoints", "follow_velocity"};
  // A stream, not operator+: GCC 12's false -Wrestrict positive at -O2.
  std::ostringstream name;
  name << "N" << info.param.segments << "_" << kYawNames[static_cast<int>(info.param.yaw)];
  return name.str();
}

class NloptOnLongWalks : public ::testing::TestWithParam<WalkCase> {};

#if defined(__SANITIZE_ADDRESS__)
// Under the sanitizers the same code runs at 100 segments; 1000 takes minutes there.
constexpr int kLongestSanitizedWalk = 100;
#else
constexpr int kLongestSanitizedWalk = std::numeric_limits<int>::max();
#endif

TEST_P(NloptOnLongWalks, EndsFeasibleWithTheAutomaticBudget) {
  if (GetParam().segments > kLongestSanitizedWalk) {
    GTEST_SKIP() << "sanitizer build: the 100-segment walks cover this code";
  }
  // The automatic budget: L-BFGS runs until its progress stalls (a fixed 200 evaluations left
  // 100-segment walks 2-50 % above their optimum), then the dense-check repair.
  TrajectoryBuilder builder(randomWalk(GetParam().segments, 1u, GetParam().yaw));
  AllocationOptions o;
  o.method = AllocationMethod::kNlopt;
  const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o);
  EXPECT_EQ(s.status, AllocationStatus::kSuccess) << s.message;
  EXPECT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
  EXPECT_EQ(s.message.find("evaluation limit"), std::string::npos) << s.message;
}

INSTANTIATE_TEST_SUITE_P(TimeAllocation, NloptOnLongWalks,
                         ::testing::Values(WalkCase{100, YawMode::kConstant},
                                           WalkCase{100, YawMode::kWaypoints},
                                           WalkCase{100, YawMode::kFollowVelocity},
                                           WalkCase{1000, YawMode::kConstant},
                                           WalkCase{1000, YawMode::kWaypoints},
                                           WalkCase{1000, YawMode::kFollowVelocity}),
                         walkCaseName);

TEST(TimeAllocation, NloptSaysWhenItsEvaluationLimitEndedIt) {
  TrajectoryBuilder builder(randomWalk(100, 1u, YawMode::kWaypoints));
  AllocationOptions o;
  o.method = AllocationMethod::kNlopt;
  o.max_iterations = 20;  // the user's count: no stopping rule
  const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o);
  EXPECT_NE(s.message.find("evaluation limit (20) reached before it converged"), std::string::npos)
      << s.message;
  EXPECT_LT(s.iterations, 2 * o.max_iterations);
}

TEST(TimeAllocation, IpoptSuccessMeansTheDenseCheckHolds) {
  for (YawMode yaw : kEveryYawMode) {
    for (unsigned seed : {1u, 2u, 3u}) {
      const AllocationSummary s = allocateOnWalk(AllocationMethod::kIpopt, seed, yaw);
      if (s.status == AllocationStatus::kSuccess) {
        EXPECT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
      }
    }
  }
}

TEST(TimeAllocation, IpoptThroughYawWaypointsAcrossPlusMinusPiEndsFeasible) {
  // Yaw waypoints on both sides of +-pi: the plan unwraps them the short way, so the nose turns
  // by 0.2-0.4 rad at each waypoint, not by ~2 pi. ipopt once reported success here and then
  // failed the 10x denser check (yaw rate over its limit); success must mean the check holds,
  // in each method that optimises.
  PlanProblem p = figure(YawMode::kWaypoints);
  p.yaw_waypoints_rad = {3.0, -3.0, 3.1, -3.1, 2.9, -2.95, 3.05, -3.0};
  for (AllocationMethod method : {AllocationMethod::kIpopt, AllocationMethod::kNlopt}) {
    TrajectoryBuilder builder(p);
    AllocationOptions o;
    o.method = method;
    const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o);
    EXPECT_EQ(s.status, AllocationStatus::kSuccess) << s.message;
    EXPECT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
    // The planned yaw turns the short way between waypoints: each turn is the wrapped difference
    // of the given headings (0.08-0.43 rad here), to round-off.
    constexpr double kTurnTolRad = 1e-9;
    ASSERT_TRUE(builder.yawIsSolved());
    for (int i = 0; i + 1 < static_cast<int>(p.yaw_waypoints_rad.size()); ++i) {
      const double turn = builder.yawSolution().derivative(i + 1, 0)[0] - builder.yawSolution().derivative(i, 0)[0];
      const double short_way = wrapAngle(p.yaw_waypoints_rad[i + 1] - p.yaw_waypoints_rad[i]);
      EXPECT_NEAR(turn, short_way, kTurnTolRad) << "waypoint " << i;
    }
  }
}

TEST(TimeAllocation, IpoptFromASlowStartReachesTheSameOptimum) {
  // Started far inside every limit, few rows are near their bound; a segment with no row had no
  // lower bound and ipopt shrank it to its minimum. Every segment now keeps its closest row.
  constexpr double kSlowdown = 4.0;
  constexpr double kSameOptimumRelTol = 1e-5;  // two ipopt solves to kIpoptTol = 1e-6
  TrajectoryBuilder builder(figure(YawMode::kConstant));
  AllocationOptions o;
  o.method = AllocationMethod::kIpopt;
  std::vector<double> start = heuristicEstimate(builder, limits());
  const AllocationSummary usual = allocateIpopt(builder, hummingbird(), limits(), o, start);
  for (double& t : start) t *= kSlowdown;
  const AllocationSummary slow = allocateIpopt(builder, hummingbird(), limits(), o, start);
  ASSERT_EQ(slow.status, AllocationStatus::kSuccess) << slow.message;
  double usual_total = 0.0, slow_total = 0.0;
  for (double t : usual.durations_s) usual_total += t;
  for (double t : slow.durations_s) slow_total += t;
  EXPECT_NEAR(slow_total, usual_total, kSameOptimumRelTol * usual_total);
}

TEST(TimeAllocation, IpoptsOptimumDoesNotDependOnRoundOff) {
  // The follow_velocity time-optimal case once took 92 or 200 iterations depending on round-off
  // in the start: the path may change, the optimum must not beyond the solver's tolerance.
  constexpr double kRoundOffPerturbation = 1e-12;  // relative, on every starting duration
  constexpr double kSameOptimumRelTol = 1e-5;      // two ipopt solves to kIpoptTol = 1e-6
  std::vector<PlanProblem> problems;
  for (YawMode yaw : kEveryYawMode) problems.push_back(figure(yaw));
  problems.push_back(randomWalk(10, 3u, YawMode::kFollowVelocity));
  for (const PlanProblem& problem : problems) {
    const int yaw = static_cast<int>(problem.yaw_mode);
    TrajectoryBuilder builder(problem);
    AllocationOptions o;
    o.method = AllocationMethod::kIpopt;
    std::vector<double> start = heuristicEstimate(builder, limits());
    double totals[2] = {0.0, 0.0};
    for (int pass = 0; pass < 2; ++pass) {
      const AllocationSummary s = allocateIpopt(builder, hummingbird(), limits(), o, start);
      ASSERT_EQ(s.status, AllocationStatus::kSuccess) << s.message;
      for (double t : s.durations_s) totals[pass] += t;
      for (std::size_t i = 0; i < start.size(); ++i) {
        start[i] *= 1.0 + (i % 2 == 0 ? 1.0 : -1.0) * kRoundOffPerturbation;
      }
    }
    EXPECT_NEAR(totals[1], totals[0], kSameOptimumRelTol * totals[0]) << "yaw " << yaw;
  }
}

TEST(TimeAllocation, HeuristicStretchesOnlyTheSegmentsThatBreakALimit) {
  // Two straight legs and a turn: after the speed/acceleration scaling a few segments overshoot
  // a limit between samples; the repair stretches those, and most keep the estimate's durations
  // (the uniform stretch changed all of them).
  PlanProblem p;
  p.waypoints_W.resize(3, 13);
  p.waypoints_W << 0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 12.0, 12.0, 12.0, 12.0, 12.0, 12.0,
                   0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0,
                   1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0;
  p.yaw_mode = YawMode::kConstant;
  TrajectoryBuilder builder(p);
  AllocationOptions o;
  o.method = AllocationMethod::kHeuristic;
  const std::vector<double> estimate = heuristicEstimate(builder, limits());
  const AllocationSummary s = allocateTimes(builder, hummingbird(), limits(), o);
  ASSERT_TRUE(s.feasibility.feasible) << s.feasibility.violations();
  ASSERT_NE(s.durations_s, estimate) << "the case must need a stretch to test it";
  std::size_t kept = 0;
  for (std::size_t i = 0; i < estimate.size(); ++i) kept += s.durations_s[i] == estimate[i] ? 1 : 0;
  EXPECT_GE(2 * kept, estimate.size()) << s.message;
}

}  // namespace
}  // namespace flemc
