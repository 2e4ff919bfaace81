#include "flemc/planners/allocation_constraints.hpp"

#include <cmath>
#include <random>
#include <iomanip>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "flemc/planners/feasibility.hpp"
#include "flemc/planners/time_allocation.hpp"
#include "support/random_walk.hpp"

namespace flemc {
namespace {

// Richardson central differences (h, h/2) in the durations: O(h^4) truncation with h = 1e-3 s and
// O(eps/h) rounding on O(1) scaled constraints; 1e-6 relative to the Jacobian's scale is far
// below any wrong term (a missing chain-rule factor is O(1)).
constexpr double kFdStepS = 1e-3;
constexpr double kFdRelTol = 1e-6;

Vehicle hummingbird() {
  Vehicle v;
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  return v;
}

/// Limits tight enough that many rows of problem() are above the refinement closeness.
DynamicLimits tightLimits(const Vehicle& v) {
  return DynamicLimits::forVehicle(v, 1.5, 2.0, 0.2, 1.0, 0.5);
}

/// Durations of problem()'s four segments.
const std::vector<double> kDurationsS{1.6, 1.2, 1.8, 1.4};

PlanProblem problem(YawMode mode) {
  PlanProblem p;
  p.waypoints_W.resize(3, 5);
  p.waypoints_W << 0.0, 2.0, 2.5, 0.5, -1.0,
                   0.0, 0.5, 2.5, 3.0, 1.0,
                   1.0, 1.5, 1.2, 1.0, 1.4;
  p.yaw_mode = mode;
  p.yaw_rad = 0.3;
  p.yaw_waypoints_rad = {0.0, 1.0, 2.0, -2.5, 0.5};
  p.start_derivatives_W = Eigen::Matrix3Xd::Zero(3, 1);
  p.start_derivatives_W.col(0) << 0.2, 0.1, 0.0;  // leave hover: follow_velocity starts blended
  return p;
}

/// problem(mode) solved at kDurationsS, with its constraints under tightLimits (16 grid samples
/// per segment): the set-up of the peak tests. Built in place (the constraints keep references).
struct SolvedTightPlan {
  explicit SolvedTightPlan(YawMode mode)
      : builder(problem(mode)),
        constraints(vehicle, limits, builder.problem(), 16),
        solved(builder.solve(kDurationsS) == MinDerivativeStatus::kSuccess) {}
  SolvedTightPlan(const SolvedTightPlan&) = delete;
  SolvedTightPlan& operator=(const SolvedTightPlan&) = delete;

  const Vehicle vehicle = hummingbird();
  const DynamicLimits limits = tightLimits(vehicle);
  TrajectoryBuilder builder;
  AllocationConstraints constraints;
  bool solved;
};

TEST(AllocationConstraints, LimitFunctionGradientMatchesDifferences) {
  const Vehicle v = hummingbird();
  const DynamicLimits limits = DynamicLimits::forVehicle(v, 3.0, 6.0, 0.6, 5.0, 2.0);
  for (YawMode mode : {YawMode::kWaypoints, YawMode::kFollowVelocity}) {
    const LimitFunctions f(v, limits, mode, FollowVelocityOptions{});
    LimitInputs x;
    x << 0.7, -0.4, 0.1, 1.2, 0.5, -0.8, 2.0, -1.0, 0.3, 5.0, 3.0, -2.0, 0.4, 0.3, -0.2;
    std::array<double, kNumLimits> g;
    Eigen::Matrix<double, kNumLimits, kLimitInputs> J;
    ASSERT_EQ(f.evaluate(x, g, &J), DomainStatus::kInside);
    for (int i = 0; i < kLimitInputs; ++i) {
      const auto at = [&](double h) {
        LimitInputs y = x;
        y[i] += h;
        std::array<double, kNumLimits> gy;
        EXPECT_EQ(f.evaluate(y, gy, nullptr), DomainStatus::kInside);
        return Eigen::Map<const Eigen::Matrix<double, kNumLimits, 1>>(gy.data()).eval();
      };
      const auto central = [&](double h) { return ((at(h) - at(-h)) / (2 * h)).eval(); };
      const Eigen::Matrix<double, kNumLimits, 1> fd = (4 * central(kFdStepS / 2) - central(kFdStepS)) / 3;
      EXPECT_LT((J.col(i) - fd).norm(), kFdRelTol * (1.0 + fd.norm())) << "input " << i;
    }
  }
}

TEST(AllocationConstraints, PointJacobianMatchesDifferencesInEveryYawMode) {
  const Vehicle v = hummingbird();
  const DynamicLimits limits = DynamicLimits::forVehicle(v, 3.0, 6.0, 0.6, 5.0, 2.0);
  const std::vector<double>& T = kDurationsS;
  for (YawMode mode : {YawMode::kConstant, YawMode::kWaypoints, YawMode::kFollowVelocity}) {
    TrajectoryBuilder builder(problem(mode));
    AllocationConstraints c(v, limits, builder.problem(), 8);
    ASSERT_EQ(builder.solve(T), MinDerivativeStatus::kSuccess);
    c.prepare(builder);
    for (const SamplePoint& p : uniformSamplePoints(4, 5)) {
      std::array<double, kNumLimits> g;
      Eigen::MatrixXd J;
      ASSERT_TRUE(c.evaluatePoint(builder, p, g, &J));
      for (int l = 0; l < 4; ++l) {
        const auto at = [&](double h) {
          std::vector<double> Th = kDurationsS;
          Th[l] += h;
          builder.solve(Th);
          std::array<double, kNumLimits> gh;
          EXPECT_TRUE(c.evaluatePoint(builder, p, gh, nullptr));
          return Eigen::Map<const Eigen::Matrix<double, kNumLimits, 1>>(gh.data()).eval();
        };
        const auto central = [&](double h) { return ((at(h) - at(-h)) / (2 * h)).eval(); };
        const Eigen::Matrix<double, kNumLimits, 1> fd = (4 * central(kFdStepS / 2) - central(kFdStepS)) / 3;
        EXPECT_LT((J.col(l) - fd).norm(), kFdRelTol * (1.0 + fd.norm()))
            << "mode " << static_cast<int>(mode) << " segment " << p.segment << " fraction " << p.fraction
            << " T" << l;
      }
      builder.solve(T);
    }
  }
}

TEST(AllocationConstraints, PeaksAreTheSegmentExtremesAndTheirGradientIsDanskins) {
  for (YawMode mode : {YawMode::kWaypoints, YawMode::kFollowVelocity}) {
    SolvedTightPlan plan(mode);
    ASSERT_TRUE(plan.solved);
    TrajectoryBuilder& builder = plan.builder;
    AllocationConstraints& c = plan.constraints;
    Eigen::VectorXd g;
    Eigen::MatrixXd J;
    ASSERT_TRUE(c.evaluate(builder, g, &J));
    // Independent extreme: brute force on 2000 points per window.
    constexpr int kBrute = 2000;
    for (int r = 0; r < c.numConstraints(); ++r) {
      const PeakRow& row = c.row(r);
      const int lim = static_cast<int>(row.limit);
      if (c.rowCloseness(r, g[r]) < 0.5) continue;  // unrefined rows: grid peaks only
      double brute = row.is_max ? -1e300 : 1e300;
      for (int i = 0; i <= kBrute; ++i) {
        std::array<double, kNumLimits> gp;
        const double sigma = (row.window + static_cast<double>(i) / kBrute) / kPeakWindows;
        ASSERT_TRUE(c.evaluatePoint(builder, {row.segment, sigma}, gp, nullptr));
        brute = row.is_max ? std::max(brute, gp[lim]) : std::min(brute, gp[lim]);
      }
      // The refined peak is at least the brute-force extreme, and above it by no more than the
      // brute-force grid can miss (second order in its spacing).
      const double beyond = row.is_max ? g[r] - brute : brute - g[r];
      EXPECT_GE(beyond, -1e-12 * (1 + std::abs(brute))) << "row " << r;
      EXPECT_LE(beyond, 1e-5 * (1 + std::abs(brute))) << "row " << r;
    }
    for (int l = 0; l < 4; ++l) {
      const auto at = [&](double h) {
        std::vector<double> Th = kDurationsS;
        Th[l] += h;
        builder.solve(Th);
        Eigen::VectorXd gh;
        EXPECT_TRUE(c.evaluate(builder, gh, nullptr));
        return gh;
      };
      const auto central = [&](double h) { return ((at(h) - at(-h)) / (2 * h)).eval(); };
      const Eigen::VectorXd fd = (4 * central(kFdStepS / 2) - central(kFdStepS)) / 3;
      for (int r = 0; r < c.numConstraints(); ++r) {
        if (c.rowCloseness(r, g[r]) < 0.5) continue;
        EXPECT_NEAR(J(r, l), fd[r], 1e-5 * (1.0 + std::abs(fd[r])))
            << "mode " << static_cast<int>(mode) << " row " << r << " T" << l;
      }
    }
  }
}

TEST(AllocationConstraints, ThePeakRefinementClosenessSelectsTheRowsRefined) {
  // Refining every row (closeness 0) against refining from kThreshold: rows whose grid peak is
  // at least that close keep the same exact value bit for bit; the others keep their grid peak,
  // which is never beyond the exact one. Both kinds occur on this plan (checked), so neither
  // half of the test is empty.
  constexpr double kThreshold = 0.9;
  for (YawMode mode : {YawMode::kWaypoints, YawMode::kFollowVelocity}) {
    SolvedTightPlan plan(mode);
    ASSERT_TRUE(plan.solved);
    AllocationConstraints& c = plan.constraints;
    Eigen::VectorXd exact, partial;
    c.setPeakRefineCloseness(0.0);
    ASSERT_TRUE(c.peakValues(plan.builder, exact));
    c.setPeakRefineCloseness(kThreshold);
    ASSERT_TRUE(c.peakValues(plan.builder, partial));
    int same = 0, grid_only = 0;
    for (int r = 0; r < c.numConstraints(); ++r) {
      if (c.rowCloseness(r, partial[r]) >= kThreshold) {
        EXPECT_EQ(partial[r], exact[r]) << "row " << r;
        ++same;
      } else {
        const double beyond = c.row(r).is_max ? partial[r] - exact[r] : exact[r] - partial[r];
        EXPECT_LE(beyond, 0.0) << "row " << r;
        grid_only += partial[r] != exact[r] ? 1 : 0;
      }
    }
    EXPECT_GT(same, 0) << "mode " << static_cast<int>(mode);
    EXPECT_GT(grid_only, 0) << "mode " << static_cast<int>(mode);
  }
  SolvedTightPlan plan(YawMode::kConstant);
  for (double bad : {-0.1, 1.1, std::nan("")}) {
    EXPECT_THROW(plan.constraints.setPeakRefineCloseness(bad), std::invalid_argument) << bad;
  }
}

TEST(AllocationConstraints, AViolatedRowIsOneBeyondItsBound) {
  // Every row exactly at its bound breaks nothing; one row moved past it, max rows up and min
  // rows down, is reported; the tight plan itself breaks some row (checked row by row).
  SolvedTightPlan plan(YawMode::kWaypoints);
  ASSERT_TRUE(plan.solved);
  AllocationConstraints& c = plan.constraints;
  Eigen::VectorXd g;
  ASSERT_TRUE(c.peakValues(plan.builder, g));
  bool any = false;
  for (int r = 0; r < c.numConstraints(); ++r) any = any || c.rowViolation(r, g[r]) > 0.0;
  EXPECT_TRUE(any);
  EXPECT_EQ(c.violatesARow(g), any);
  Eigen::VectorXd at_bound(c.numConstraints());
  for (int r = 0; r < c.numConstraints(); ++r) at_bound[r] = c.rowBound(r);
  EXPECT_FALSE(c.violatesARow(at_bound));
  for (int r : {0, c.numConstraints() - 1}) {
    Eigen::VectorXd beyond = at_bound;
    beyond[r] += c.row(r).is_max ? 1e-9 : -1e-9;
    EXPECT_TRUE(c.violatesARow(beyond)) << "row " << r;
  }
}

TEST(AllocationConstraints, OneLimitAloneIsTheSameValueAsAllLimits) {
  for (YawMode mode : {YawMode::kConstant, YawMode::kWaypoints, YawMode::kFollowVelocity}) {
    SolvedTightPlan plan(mode);
    ASSERT_TRUE(plan.solved);
    TrajectoryBuilder& builder = plan.builder;
    AllocationConstraints& c = plan.constraints;
    for (int j = 0; j < 4; ++j) {
      for (double sigma : {0.0, 0.13, 0.5, 0.77, 1.0}) {
        std::array<double, kNumLimits> all;
        ASSERT_TRUE(c.evaluatePoint(builder, {j, sigma}, all, nullptr));
        for (int lim = 0; lim < kNumLimits; ++lim) {
          double one = 0.0;
          ASSERT_TRUE(c.evaluatePointLimit(builder, {j, sigma}, static_cast<LimitId>(lim), one));
          // The same operations on the same inputs: bit for bit.
          EXPECT_EQ(one, all[lim]) << "mode " << static_cast<int>(mode) << " segment " << j
                                   << " sigma " << sigma << " limit " << lim;
        }
      }
    }
  }
}

TEST(AllocationConstraints, PeakJacobianRowsAreTheWholeMapsAtThePeaks) {
  // peakJacobian evaluates the dual flat map only as far as each peak's rows need; every row must
  // still be the whole map's gradient row there.
  for (YawMode mode : {YawMode::kWaypoints, YawMode::kFollowVelocity}) {
    SolvedTightPlan plan(mode);
    ASSERT_TRUE(plan.solved);
    TrajectoryBuilder& builder = plan.builder;
    AllocationConstraints& c = plan.constraints;
    Eigen::VectorXd g;
    Eigen::MatrixXd J, point_jac;
    ASSERT_TRUE(c.evaluate(builder, g, &J));
    std::array<double, kNumLimits> gp;
    for (int r = 0; r < c.numConstraints(); ++r) {
      const PeakRow& row = c.row(r);
      ASSERT_TRUE(c.evaluatePoint(builder, {row.segment, c.peakFractions()[r]}, gp, &point_jac));
      EXPECT_TRUE(J.row(r) == point_jac.row(static_cast<int>(row.limit)))
          << "mode " << static_cast<int>(mode) << " row " << r;
    }
  }
}

TEST(AllocationConstraints, WeightedJacobianIsTheJacobiansTransposeTimesTheWeights) {
  // Reverse mode (one adjoint solve) against the forward Jacobian (every dc/dT), itself checked
  // against differences above: the same derivatives summed in another order, so round-off only
  // (1e-11 relative: a few hundred terms of O(1) scaled rows; a wrong term is O(1)).
  constexpr double kReverseModeRelTol = 1e-11;
  for (YawMode mode : {YawMode::kConstant, YawMode::kWaypoints, YawMode::kFollowVelocity}) {
    SolvedTightPlan plan(mode);
    ASSERT_TRUE(plan.solved);
    TrajectoryBuilder& builder = plan.builder;
    AllocationConstraints& c = plan.constraints;
    Eigen::VectorXd g, wJ;
    Eigen::MatrixXd J;
    ASSERT_TRUE(c.evaluate(builder, g, &J));
    Eigen::VectorXd w = Eigen::VectorXd::Zero(c.numConstraints());
    ASSERT_TRUE(c.peakJacobianTransposeTimes(builder, w, wJ));
    EXPECT_EQ(wJ, Eigen::VectorXd::Zero(4));
    // Weights on a few rows, two of them sharing a segment (possibly a peak location), then on
    // every row.
    for (int r : {0, 1, 7, c.numConstraints() / 2, c.numConstraints() - 1}) w[r] = 0.5 + r;
    for (int pass = 0; pass < 2; ++pass) {
      ASSERT_TRUE(c.peakJacobianTransposeTimes(builder, w, wJ));
      const Eigen::VectorXd expected = J.transpose() * w;
      EXPECT_LE((wJ - expected).norm(), kReverseModeRelTol * (1.0 + expected.norm()))
          << "mode " << static_cast<int>(mode) << " pass " << pass << "\n"
          << wJ.transpose() << "\n" << expected.transpose();
      for (int r = 0; r < c.numConstraints(); ++r) w[r] = std::sin(1.0 + r);
    }
  }
}

TEST(AllocationConstraints, BandedJacobianIsTheWholeOneWhereItIsAboveTheBandTolerance) {
  // A 120-segment walk (band 24 << 120) at trapezoidal durations scaled three ways (as they come,
  // spread 0.3-3x at random, and all equal): each row's banded entries against the whole
  // Jacobian's (band >= N, every duration's full sensitivity solve), relative to the row's
  // largest entry. The band's windowed solve drops only what is below kJacobianBandTolerance;
  // a row whose whole Jacobian is larger outside its band fails here.
  constexpr int kSegments = 120;
  const Vehicle v = hummingbird();
  const DynamicLimits l = DynamicLimits::forVehicle(v, 3.0, 5.0, 0.5, 4.0, 1.5);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> spread(0.3, 3.0);
  for (YawMode mode : {YawMode::kWaypoints, YawMode::kFollowVelocity}) {
    for (int scaling = 0; scaling < 3; ++scaling) {
      TrajectoryBuilder builder(testing::randomWalk(kSegments, 4u, mode));
      std::vector<double> T = trapezoidalDurations(builder.problem().waypoints_W, l);
      for (double& t : T) t = scaling == 0 ? 1.5 * t : scaling == 1 ? 1.5 * t * spread(rng) : 2.0;
      ASSERT_EQ(builder.solve(T), MinDerivativeStatus::kSuccess);
      AllocationConstraints banded(v, l, builder.problem(), 16), whole(v, l, builder.problem(), 16);
      whole.setJacobianBand(kSegments);
      Eigen::VectorXd g, g_whole;
      Eigen::MatrixXd J;
      ASSERT_TRUE(whole.evaluate(builder, g_whole, &J));
      ASSERT_TRUE(banded.peakValues(builder, g));
      EXPECT_EQ(g, g_whole);  // the values do not depend on the band
      std::vector<double> values;
      ASSERT_TRUE(banded.peakJacobianBand(builder, values));
      ASSERT_EQ(static_cast<int>(values.size()), banded.jacobianNonZeros());
      std::size_t k = 0;
      double worst = 0.0;
      for (int r = 0; r < banded.numConstraints(); ++r) {
        const auto [first, count] = banded.jacobianColumns(banded.row(r).segment);
        ASSERT_LE(count, 2 * kJacobianBandSegments + 1);
        const double scale = J.row(r).cwiseAbs().maxCoeff();
        Eigen::RowVectorXd difference = J.row(r);
        for (int c = 0; c < count; ++c) difference[first + c] -= values[k++];
        worst = std::max(worst, difference.cwiseAbs().maxCoeff() / scale);
      }
      EXPECT_LE(worst, kJacobianBandTolerance) << "mode " << static_cast<int>(mode) << " scaling " << scaling;
      EXPECT_GT(worst, 0.0);  // the band does drop something: the test sees the truncation
      // The figure docs cite (--gtest_output=json shows it per case).
      std::ostringstream worst_text;
      worst_text << std::scientific << std::setprecision(2) << worst;
      RecordProperty("worst_relative_outside_band_mode" + std::to_string(static_cast<int>(mode)) + "_scaling" +
                         std::to_string(scaling),
                     worst_text.str());
    }
  }
}

TEST(AllocationConstraints, PlansUpToTwiceTheBandPlusOneKeepEveryColumn) {
  // 50 segments: more than the band (32) away from some segments, but not longer than
  // 2 * 32 + 1, so the whole Jacobian is kept (and ipopt gets the dense form).
  const Vehicle v = hummingbird();
  const DynamicLimits l = DynamicLimits::forVehicle(v, 3.0, 5.0, 0.5, 4.0, 1.5);
  for (int segments : {50, 2 * kJacobianBandSegments + 1, 2 * kJacobianBandSegments + 2}) {
    const PlanProblem p = testing::randomWalk(segments, 4u, YawMode::kWaypoints);
    const AllocationConstraints c(v, l, p, 16);
    const bool banded = segments > 2 * kJacobianBandSegments + 1;
    EXPECT_EQ(c.jacobianIsBanded(), banded) << segments;
    EXPECT_EQ(c.jacobianColumns(0), std::make_pair(0, banded ? kJacobianBandSegments + 1 : segments)) << segments;
  }
}

TEST(Feasibility, TableNamesTheViolatedLimit) {
  const Vehicle v = hummingbird();
  TrajectoryBuilder builder(problem(YawMode::kWaypoints));
  builder.solve(std::vector<double>{1.6, 1.2, 1.8, 1.4});
  const PlannedTrajectory traj = builder.trajectory();
  // Measure the speed independently on a fine grid.
  double max_speed = 0.0;
  for (double t = 0.0; t <= traj.duration_s(); t += 1e-3) max_speed = std::max(max_speed, traj.sample(t).v_W.norm());
  DynamicLimits generous = DynamicLimits::forVehicle(v, 10.0, 30.0, 1.4, 50.0, 50.0);
  generous.validate();
  const FeasibilityReport ok = checkFeasibility(traj, v, generous, 200);
  EXPECT_TRUE(ok.feasible) << ok.violations();
  EXPECT_NEAR(ok.checks[0].value, max_speed, 1e-4 * max_speed);
  DynamicLimits tight = generous;
  tight.max_velocity_m_s = 0.9 * max_speed;
  const FeasibilityReport bad = checkFeasibility(traj, v, tight, 200);
  EXPECT_FALSE(bad.feasible);
  EXPECT_NE(bad.violations().find("max_speed"), std::string::npos) << bad.violations();
  EXPECT_NEAR(bad.checks[0].margin, 1.0 - 1.0 / 0.9, 1e-3);
  EXPECT_EQ(bad.violations().find("max_zeta"), std::string::npos);
}

TEST(Feasibility, LimitsNoTrajectoryCanMeetAreRejected) {
  Vehicle weak = hummingbird();
  weak.rotor_speed_max_rad_s = 300.0;  // 4 k_f w^2 / m < g: cannot hover
  DynamicLimits l = DynamicLimits::forVehicle(weak, 3.0, 6.0, 0.6, 5.0, 2.0);
  EXPECT_THROW(l.validate(), std::invalid_argument);
  l = DynamicLimits::forVehicle(hummingbird(), 3.0, 6.0, 1.6, 5.0, 2.0);
  EXPECT_THROW(l.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
