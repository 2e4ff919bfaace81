// The closed-loop runner: convergence with a simple controller, metrics, the log, seeding,
// divergence detection, mismatch and scenario validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "flemc/model/rotations.hpp"
#include "flemc/schema/error.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "sim/test_controller.hpp"

namespace flemc {
namespace {

using testing::ConstantController;
using testing::TestController;

Vehicle testVehicle() {
  Vehicle v;
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  return v;
}

Scenario hoverScenario(double duration_s) {
  Scenario s;
  s.name = "hover";
  s.duration_s = duration_s;
  s.initial_error.position_W_m = Vec3(0.2, -0.1, 0.15);
  return s;
}

bool allFinite(const SimulationLog& log) {
  for (const SimulationLogRow& row : log.rows)
    for (double value : row)
      if (!std::isfinite(value)) return false;
  return true;
}

TEST(SimClosedLoop, TestControllerConvergesToHoverAndTheLogRecordsIt) {
  const Vehicle v = testVehicle();
  Scenario scenario = hoverScenario(6.0);
  scenario.metrics_start_s = 4.0;
  ClosedLoopSimulator sim(v, scenario);
  const HoverReference reference(Vec3(1.0, 2.0, 3.0), 0.0, 6.0);
  TestController controller(v);
  SimulationLog log;
  const SimulationResult result = sim.run(controller, reference, &log);
  ASSERT_FALSE(result.metrics.diverged) << describe(result.cause);
  EXPECT_EQ(result.control_steps, 3000);
  EXPECT_NEAR(result.simulated_s, 6.0, 1e-12);
  // Second-order position loop at 4 rad/s: after 4 s the 0.27 m error has decayed by
  // e^-16 * (1 + 16) ~ 2e-6 relative; 0.1 mm allows the velocity filter's lag.
  EXPECT_LT(result.metrics.max_position_error_m, 1e-4);
  EXPECT_LT(result.metrics.max_tilt_rad, 1e-3);
  EXPECT_EQ(result.metrics.saturation_fraction, 0.0);
  EXPECT_GT(result.metrics.wall_time_s, 0.0);

  ASSERT_EQ(log.rows.size(), 3000u);
  EXPECT_TRUE(allFinite(log));
  const SimulationLogRow& first = log.rows.front();
  EXPECT_EQ(first[kLogT], 0.0);
  EXPECT_NEAR(first[kLogPx], 1.2, 1e-12);  // reference + initial error
  EXPECT_NEAR(first[kLogPzRef], 3.0, 1e-15);
  EXPECT_NEAR(log.rows[1][kLogT], 1.0 / 500.0, 1e-15);
  const SimulationLogRow& last = log.rows.back();
  EXPECT_NEAR(last[kLogPx], 1.0, 1e-4);
  // Hovering: the accelerometer reads +g along z_B, the rotors near the hover speed.
  EXPECT_NEAR(last[kLogAz], kGravity, 1e-3);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(last[kLogRpm1 + i], v.hoverRotorSpeed(), 1.0);
  EXPECT_NEAR(last[kLogQw], 1.0, 1e-6);
}

TEST(SimClosedLoop, MetricsStartExcludesTheTransient) {
  const Vehicle v = testVehicle();
  const HoverReference reference(Vec3::Zero(), 0.0, 3.0);
  TestController controller(v);
  Scenario all = hoverScenario(3.0);
  Scenario late = all;
  late.metrics_start_s = 2.5;
  ClosedLoopSimulator sim_all(v, all), sim_late(v, late);
  const SimulationResult r_all = sim_all.run(controller, reference);
  const SimulationResult r_late = sim_late.run(controller, reference);
  // From t = 0 the max is at least the initial error; from 2.5 s only the tail of the decay.
  EXPECT_GE(r_all.metrics.max_position_error_m, Vec3(0.2, -0.1, 0.15).norm());
  EXPECT_LT(r_late.metrics.max_position_error_m, 0.05 * r_all.metrics.max_position_error_m);
  EXPECT_GT(r_all.metrics.rms_position_error_m, r_late.metrics.rms_position_error_m);
}

TEST(SimClosedLoop, SameSeedGivesBitIdenticalLogs) {
  const Vehicle v = testVehicle();
  Scenario scenario = hoverScenario(2.0);
  scenario.seed = 31;
  scenario.sensors.position.noise_sigma_m = 0.002;
  scenario.sensors.gyro.noise_sigma_rad_s = 0.005;
  scenario.sensors.accelerometer.noise_sigma_m_s2 = 0.05;
  scenario.sensors.attitude.noise_sigma_rad = 0.002;
  scenario.wind.mean_W_m_s = Vec3(2.0, 0.0, 0.0);
  scenario.wind.turbulence.intensity_m_s = Vec3::Constant(0.5);
  scenario.mismatch.rotor_drag_scale = 1.0;
  Vehicle dragging = v;
  dragging.rotor_drag_per_s = Vec3(0.3, 0.3, 0.1).asDiagonal();
  const HoverReference reference(Vec3::Zero(), 0.0, 2.0);
  const auto runLog = [&](std::uint64_t seed) {
    Scenario s = scenario;
    s.seed = seed;
    ClosedLoopSimulator sim(dragging, s);
    TestController controller(dragging);
    SimulationLog log;
    sim.run(controller, reference, &log);
    return log;
  };
  const SimulationLog a = runLog(31), b = runLog(31), c = runLog(32);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_TRUE(a.rows == b.rows);
  EXPECT_FALSE(a.rows == c.rows);
  // Re-running the same simulator object restarts every stream.
  ClosedLoopSimulator sim(dragging, scenario);
  TestController controller(dragging);
  SimulationLog first, second;
  sim.run(controller, reference, &first);
  sim.run(controller, reference, &second);
  EXPECT_TRUE(first.rows == second.rows);
  EXPECT_TRUE(first.rows == a.rows);
}

TEST(SimClosedLoop, FreeFallStopsAtThePositionBound) {
  const Vehicle v = testVehicle();
  Scenario scenario;
  scenario.duration_s = 5.0;
  scenario.divergence_position_error_m = 2.0;
  ClosedLoopSimulator sim(v, scenario);
  const HoverReference reference(Vec3::Zero(), 0.0, 5.0);
  ConstantController off(Vec4::Zero());
  SimulationLog log;
  const SimulationResult r = sim.run(off, reference, &log);
  ASSERT_TRUE(r.metrics.diverged);
  EXPECT_EQ(r.cause, DivergenceCause::kPositionErrorBound);
  // The rotors spin down from hover with their lag, so the fall starts a little late: the
  // bound is crossed after sqrt(2 d / g) = 0.64 s plus at most the ~0.1 s spin-down.
  const double free_fall_s = std::sqrt(2.0 * 2.0 / kGravity);
  EXPECT_GT(r.metrics.diverged_at_s, free_fall_s);
  EXPECT_LT(r.metrics.diverged_at_s, free_fall_s + 0.1);
  EXPECT_EQ(log.rows.size(), static_cast<std::size_t>(r.control_steps));
  EXPECT_TRUE(allFinite(log));
  EXPECT_LE(r.metrics.max_position_error_m, 2.0);
}

TEST(SimClosedLoop, FlippingOverLeavesTheDomain) {
  const Vehicle v = testVehicle();
  Scenario scenario;
  scenario.duration_s = 5.0;
  scenario.divergence_position_error_m = 100.0;
  ClosedLoopSimulator sim(v, scenario);
  const HoverReference reference(Vec3::Zero(), 0.0, 5.0);
  // X layout: rotors 1 (front-right) and 4 (rear-right) at full speed, 2 and 3 off: a roll
  // torque that flips the vehicle within a fraction of a second. Commanded beyond the limit, so
  // every step also counts as saturated.
  const double beyond_max = 1.5 * v.rotor_speed_max_rad_s;
  ConstantController flip(Vec4(beyond_max, 0.0, 0.0, beyond_max));
  const SimulationResult r = sim.run(flip, reference);
  ASSERT_TRUE(r.metrics.diverged);
  EXPECT_EQ(r.cause, DivergenceCause::kLeftDomain);
  EXPECT_EQ(r.domain_status, DomainStatus::kRollSingular);
  EXPECT_LT(r.metrics.diverged_at_s, 1.0);
  EXPECT_LT(r.metrics.max_tilt_rad, std::acos(-1.0) / 2.0 + 0.1);
  EXPECT_EQ(r.metrics.saturation_fraction, 1.0);
}

TEST(SimClosedLoop, NonFiniteCommandStopsCleanly) {
  const Vehicle v = testVehicle();
  Scenario scenario;
  scenario.duration_s = 1.0;
  ClosedLoopSimulator sim(v, scenario);
  const HoverReference reference(Vec3::Zero(), 0.0, 1.0);
  ConstantController broken(Vec4(400.0, std::numeric_limits<double>::quiet_NaN(), 400.0, 400.0));
  SimulationLog log;
  const SimulationResult r = sim.run(broken, reference, &log);
  ASSERT_TRUE(r.metrics.diverged);
  EXPECT_EQ(r.cause, DivergenceCause::kNonFiniteCommand);
  EXPECT_EQ(r.metrics.diverged_at_s, 0.0);
  EXPECT_TRUE(log.rows.empty());
  for (double m : {r.metrics.rms_position_error_m, r.metrics.max_position_error_m,
                   r.metrics.rms_yaw_error_rad, r.metrics.max_tilt_rad,
                   r.metrics.saturation_fraction, r.metrics.rms_torque_Nm})
    EXPECT_TRUE(std::isfinite(m));
}

TEST(SimClosedLoop, SaturationAndTorqueMetrics) {
  Vehicle v = testVehicle();
  v.motor_time_constant_up_s = v.motor_time_constant_down_s = 0.0;
  Scenario scenario;
  scenario.duration_s = 0.2;
  scenario.divergence_position_error_m = 100.0;
  const HoverReference reference(Vec3::Zero(), 0.0, 0.2);
  // Every command above the limit: all steps saturated.
  {
    ClosedLoopSimulator sim(v, scenario);
    ConstantController above(Vec4::Constant(2.0 * v.rotor_speed_max_rad_s));
    EXPECT_EQ(sim.run(above, reference).metrics.saturation_fraction, 1.0);
  }
  // A yaw-only torque (CCW pair faster): |tau| = k_m * (2 w1^2 - 2 w3^2) at every instant after
  // the first (the first instant still has the initial hover rotors).
  {
    scenario.metrics_start_s = 0.01;
    ClosedLoopSimulator sim(v, scenario);
    const double w1 = 450.0, w3 = 400.0;
    ConstantController yaw(Vec4(w1, w1, w3, w3));
    const SimulationResult r = sim.run(yaw, reference);
    const double expected = v.drag_torque_coefficient * 2.0 * (w1 * w1 - w3 * w3);
    EXPECT_NEAR(r.metrics.rms_torque_Nm, expected, 1e-12);
    EXPECT_EQ(r.metrics.saturation_fraction, 0.0);
    EXPECT_GT(r.metrics.rms_yaw_error_rad, 0.0);
  }
}

TEST(SimClosedLoop, YawAndTiltMetricsMatchTheEulerAngles) {
  // Instantaneous rotors held at hover, a tilted and turned start, a short run: the attitude
  // barely moves, so the metrics equal the initial heading and tilt errors.
  Vehicle v = testVehicle();
  v.motor_time_constant_up_s = v.motor_time_constant_down_s = 0.0;
  Scenario scenario;
  scenario.duration_s = 0.002;  // one control step
  scenario.initial_error.attitude_B_rad = Vec3(0.2, -0.1, 0.3);
  ClosedLoopSimulator sim(v, scenario);
  const double psi_ref = 0.4;
  const HoverReference reference(Vec3::Zero(), psi_ref, 1.0);
  ConstantController hold(Vec4::Constant(v.hoverRotorSpeed()));
  const SimulationResult r = sim.run(hold, reference);
  const Mat3 R = sim.initialState(reference).body.q_WB.toRotationMatrix();
  const Vec3 xyz = eulerXyzFromRotation(R).xyz;
  EXPECT_NEAR(r.metrics.rms_yaw_error_rad, std::abs(xyz[2] - psi_ref), 1e-12);
  EXPECT_NEAR(r.metrics.max_tilt_rad, std::acos(std::cos(xyz[0]) * std::cos(xyz[1])), 1e-12);
}

TEST(SimClosedLoop, InitialStateFollowsTheReferenceAndTheError) {
  const Vehicle v = testVehicle();
  Scenario scenario;
  scenario.initial_error.attitude_B_rad = Vec3(0.1, 0.0, 0.0);
  scenario.initial_error.body_rate_B_rad_s = Vec3(0.0, 0.2, 0.0);
  scenario.initial_error.velocity_W_m_s = Vec3(0.0, 0.0, -0.5);
  ClosedLoopSimulator sim(v, scenario);
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.3, 1.0);
  const TruthState x = sim.initialState(reference);
  EXPECT_LT((x.body.p_W - Vec3(0.0, 0.0, 1.0)).norm(), 1e-15);
  EXPECT_LT((x.body.v_W - Vec3(0.0, 0.0, -0.5)).norm(), 1e-15);
  EXPECT_LT((x.body.w_B - Vec3(0.0, 0.2, 0.0)).norm(), 1e-15);
  const Quat expected = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ())) *
                        Quat(Eigen::AngleAxisd(0.1, Vec3::UnitX()));
  EXPECT_LT(x.body.q_WB.angularDistance(expected), 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x.rotor_speed_rad_s[i], v.hoverRotorSpeed(), 1e-9);
}

TEST(SimClosedLoop, MismatchBuildsTheTruthVehicle) {
  const Vehicle v = testVehicle();
  ModelMismatch m;
  m.mass_scale = 1.2;
  m.inertia_scale = 0.85;
  m.thrust_coefficient_scale = 1.1;
  m.com_offset_B_m = Vec3(0.01, -0.02, 0.0);
  m.motor_time_constant_scale = 0.0;
  const Vehicle truth = applyMismatch(v, m);
  EXPECT_DOUBLE_EQ(truth.mass_kg, 1.2 * v.mass_kg);
  EXPECT_LT((truth.inertia_kgm2 - 0.85 * v.inertia_kgm2).norm(), 1e-18);
  EXPECT_DOUBLE_EQ(truth.thrust_coefficient, 1.1 * v.thrust_coefficient);
  EXPECT_EQ(truth.motor_time_constant_up_s, 0.0);
  for (int i = 0; i < kNumRotors; ++i)
    EXPECT_EQ(truth.rotors[i].position_B, v.rotors[i].position_B - m.com_offset_B_m);
  // With the CoM moved, equal rotor speeds no longer balance: tau = -offset x thrust e3.
  const TruthModel model(truth);
  const RotorWrench w = model.rotorWrench(Vec4::Constant(400.0));
  const Vec3 expected = (-m.com_offset_B_m).cross(Vec3(0, 0, w.thrust_N));
  EXPECT_LT((w.torque_B_Nm.head<2>() - expected.head<2>()).norm(), 1e-12);

  // The simulator's truth is the nominal vehicle with the scenario's mismatch.
  Scenario scenario;
  scenario.mismatch = m;
  const ClosedLoopSimulator sim(v, scenario);
  EXPECT_DOUBLE_EQ(sim.truthVehicle().mass_kg, truth.mass_kg);
}

std::string scenarioError(const Scenario& s) {
  try {
    s.validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SimClosedLoop, BadScenariosAreRejectedWithTheKey) {
  Scenario s;
  EXPECT_EQ(scenarioError(s), "");
  s.controller_rate_hz = 300.0;
  EXPECT_NE(scenarioError(s).find("controller_rate"), std::string::npos) << scenarioError(s);
  s = {};
  s.controller_rate_hz = 2000.0;
  EXPECT_NE(scenarioError(s).find("controller_rate"), std::string::npos);
  s = {};
  s.duration_s = -1.0;
  EXPECT_NE(scenarioError(s).find("duration"), std::string::npos);
  s = {};
  s.mismatch.mass_scale = 0.0;
  EXPECT_NE(scenarioError(s).find("mismatch.mass_scale"), std::string::npos);
  s = {};
  s.divergence_position_error_m = std::numeric_limits<double>::infinity();
  EXPECT_NE(scenarioError(s).find("divergence_position_error"), std::string::npos);
  s = {};
  s.sensors.gyro.rate_hz = 5000.0;
  EXPECT_NE(scenarioError(s).find("sensors.gyro.rate"), std::string::npos);
  s = {};
  s.name.clear();
  EXPECT_NE(scenarioError(s).find("name"), std::string::npos);
  EXPECT_THROW(ClosedLoopSimulator(testVehicle(), s), ConfigError);
}

TEST(SimClosedLoop, ReferenceOutsideTheDomainIsAnError) {
  // A reference accelerating downward at 2 g asks for negative thrust at t = 0.
  class FallingReference final : public FlatReference {
   public:
    FlatOutputs sample(double) const override {
      FlatOutputs y;
      y.a_W = Vec3(0.0, 0.0, -2.0 * kGravity);
      return y;
    }
    double duration_s() const override { return 1.0; }
  };
  ClosedLoopSimulator sim(testVehicle(), Scenario{});
  TestController controller(testVehicle());
  EXPECT_THROW(sim.run(controller, FallingReference{}), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
