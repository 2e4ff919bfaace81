#include "flemc/planners/trajectory.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "flemc/model/extended_model.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/planners/trajectory_builder.hpp"

namespace flemc {
namespace {

// RK4 at 1 ms on a 6 s snap-continuous flight: local error O(dt^5 r^(5)) with r^(5) = O(10),
// a global error well below 1e-7; 1e-6 m / 1e-6 rad (the foundation issue's bar) catches any
// inconsistency between the flat map's command and the sampled flat outputs.
constexpr double kRk4StepS = 1e-3;
constexpr double kReplayTolM = 1e-6;
constexpr double kReplayTolRad = 1e-6;

PlanProblem demoProblem(YawMode mode) {
  PlanProblem p;
  p.waypoints_W.resize(3, 4);
  p.waypoints_W << 0.0, 2.0, 2.5, 0.5,
                   0.0, 0.5, 2.5, 3.0,
                   1.0, 1.5, 1.2, 1.0;
  p.yaw_mode = mode;
  p.yaw_rad = 0.4;
  p.yaw_waypoints_rad = {0.0, 3.0, -3.0, 1.0};
  return p;
}

PlannedTrajectory build(YawMode mode) {
  TrajectoryBuilder b(demoProblem(mode));
  const std::vector<double> T{2.0, 1.5, 2.5};
  EXPECT_EQ(b.solve(T), MinDerivativeStatus::kSuccess);
  return b.trajectory();
}

TEST(Trajectory, SampleIsThePolynomialAndClampsOutside) {
  const PlannedTrajectory traj = build(YawMode::kWaypoints);
  EXPECT_DOUBLE_EQ(traj.duration_s(), 6.0);
  for (double t : {0.0, 0.7, 2.0, 3.3, 6.0}) {
    const FlatOutputs y = traj.sample(t);
    EXPECT_EQ(y.r_W, traj.position().evaluate(t, 0));
    EXPECT_EQ(y.snap_W, traj.position().evaluate(t, 4));
    EXPECT_EQ(y.psi, traj.yawPolynomial().evaluate(t, 0)[0]);
    EXPECT_EQ(y.psi_acc, traj.yawPolynomial().evaluate(t, 2)[0]);
  }
  EXPECT_EQ(traj.sample(-1.0).r_W, traj.sample(0.0).r_W);
  EXPECT_EQ(traj.sample(99.0).r_W, traj.sample(6.0).r_W);
  // Waypoint yaw turns the short way: 3.0 -> -3.0 is +0.28 rad, not -6 rad.
  EXPECT_NEAR(traj.sample(3.5).psi, 3.0 + (2 * std::numbers::pi - 6.0), 1e-9);
}

TEST(Trajectory, SampleTimesIncludeBothEnds) {
  const std::vector<double> t = sampleTimes(1.005, 100.0);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 1.005);
  EXPECT_EQ(t.size(), 102u);
  EXPECT_EQ(sampleTimes(1.0, 100.0).size(), 101u);
}

/// Integrates the extended model with the flat map's command and compares with the plan.
void expectReplayReproducesPlan(const PlannedTrajectory& traj) {
  Vehicle vehicle;
  vehicle.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  const FlatMap flat_map(vehicle.mass_kg, vehicle.inertia_kgm2);
  const ExtendedModel model(vehicle.inertia_kgm2);
  const auto command = [&](double t) {
    const FlatMapResult r = flat_map.evaluate(traj.sample(t));
    EXPECT_EQ(r.status, DomainStatus::kInside);
    return r;
  };
  Vec14 x = command(0.0).x.pack();
  const auto f = [&](const Vec14& s, double t) {
    return model.derivative(ExtendedState::unpack(s), command(t).u_bar);
  };
  const int steps = static_cast<int>(std::round(traj.duration_s() / kRk4StepS));
  double worst_m = 0.0, worst_rad = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double t = i * kRk4StepS, h = kRk4StepS;
    const Vec14 k1 = f(x, t), k2 = f(x + h / 2 * k1, t + h / 2), k3 = f(x + h / 2 * k2, t + h / 2),
                k4 = f(x + h * k3, t + h);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const ExtendedState s = ExtendedState::unpack(x);
    const FlatOutputs ref = traj.sample(t + h);
    worst_m = std::max(worst_m, (s.r_W - ref.r_W).norm());
    worst_rad = std::max(worst_rad, std::abs(s.euler_xyz[2] - ref.psi));
  }
  EXPECT_LT(worst_m, kReplayTolM);
  EXPECT_LT(worst_rad, kReplayTolRad);
}

TEST(Trajectory, ExtendedModelDrivenByTheFeedForwardFliesThePlan) {
  expectReplayReproducesPlan(build(YawMode::kConstant));
  expectReplayReproducesPlan(build(YawMode::kWaypoints));
  expectReplayReproducesPlan(build(YawMode::kFollowVelocity));
}

TEST(Trajectory, FeedForwardSamplesCarryTheFlatMap) {
  Vehicle vehicle;
  const FlatMap flat_map(vehicle.mass_kg, vehicle.inertia_kgm2);
  const PlannedTrajectory traj = build(YawMode::kConstant);
  const std::vector<TrajectorySample> s = sampleWithFeedForward(traj, flat_map, 50.0);
  ASSERT_EQ(s.size(), 301u);
  EXPECT_EQ(s.back().t_s, 6.0);
  for (const TrajectorySample& sample : s) {
    EXPECT_EQ(sample.state.status, DomainStatus::kInside);
    EXPECT_DOUBLE_EQ(sample.flat.psi, 0.4);
    EXPECT_NEAR(sample.state.thrust_N, vehicle.mass_kg * sample.state.x.zeta, 1e-12);
  }
  // At rest at both ends: hover thrust.
  EXPECT_NEAR(s.front().state.x.zeta, kGravity, 1e-9);
  EXPECT_NEAR(s.back().state.x.zeta, kGravity, 1e-9);
}

TEST(TrajectoryBuilder, RejectsBadPlans) {
  const auto expectError = [](PlanProblem p, const std::string& fragment) {
    try {
      TrajectoryBuilder b(std::move(p));
      ADD_FAILURE() << "expected an error containing '" << fragment << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  PlanProblem p = demoProblem(YawMode::kWaypoints);
  p.waypoints_W.conservativeResize(3, 1);
  expectError(p, "at least two waypoints");
  p = demoProblem(YawMode::kConstant);
  p.waypoints_W.col(2) = p.waypoints_W.col(1);
  expectError(p, "repeat");
  p = demoProblem(YawMode::kConstant);
  p.waypoints_W(1, 3) = std::nan("");
  expectError(p, "waypoint 3 is not finite");
  p = demoProblem(YawMode::kWaypoints);
  p.yaw_waypoints_rad.pop_back();
  expectError(p, "one value per waypoint");
  TrajectoryBuilder b(demoProblem(YawMode::kConstant));
  EXPECT_THROW(b.solve(std::vector<double>{1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(b.solve(std::vector<double>{1.0, -1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(b.solve(std::vector<double>{1.0, INFINITY, 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
