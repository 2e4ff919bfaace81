// FL-EMC controller closed loop on the simulator: exact tracking when truth = embedded model
// (second order in the step), disturbance estimation, both FL modes, every measurement set,
// saturation, the domain guard, the linear pre-check against simulation, options validation.
#include "flemc/control/fl_emc_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "control/controller_test_references.hpp"
#include "control/controller_test_scenarios.hpp"
#include "flemc/control/pole_placement.hpp"
#include "flemc/model/rotations.hpp"
#include "flemc/schema/error.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "flemc/sim/loop_conditions.hpp"

namespace flemc {
namespace {

SimulationResult fly(const FlEmcOptions& options, const Vehicle& vehicle, const Scenario& scenario,
                     const FlatReference& reference) {
  FlEmcController controller(options, vehicle, scenario.controller_rate_hz);
  ClosedLoopSimulator sim(vehicle, scenario);
  return sim.run(controller, reference);
}

/// The defaults for a truth with instantaneous rotors (idealScenario): no lag state, so the
/// embedded model is the truth's.
FlEmcOptions instantRotors() {
  FlEmcOptions options;
  options.rotor_time_constant_s = 0.0;
  return options;
}

TEST(FlEmcClosedLoop, TracksExactlyWhenTruthIsTheEmbeddedModelToSecondOrderInTheStep) {
  // Truth = the controller's model, no disturbance, started on the reference. What remains is
  // the sample-and-hold of the command: the rotors hold u_bar over a step while the FL terms
  // move, which the mid-step evaluation of B_r, h and the mid-step feed-forward cancel to
  // O(T^2). Measured: 2.6e-7 m max at 250 Hz, 6.5e-8 m at 500 Hz, 1.6e-8 m at 1 kHz (yaw
  // 3.3e-8, 8.2e-9, 2.0e-9 rad RMS). The bounds are 3x the 500 Hz figures; the ratio test proves
  // the order (first order would give 2, measured 4.0).
  const Vehicle v;
  const testing::SineReference reference = testing::gentleFigureEight(4.0);
  const FlEmcOptions options = instantRotors();
  const SimulationResult slow = fly(options, v, testing::idealScenario(4.0, 250.0), reference);
  const SimulationResult fast = fly(options, v, testing::idealScenario(4.0, 500.0), reference);
  ASSERT_FALSE(slow.metrics.diverged);
  ASSERT_FALSE(fast.metrics.diverged);
  EXPECT_LT(fast.metrics.max_position_error_m, 2e-7);
  EXPECT_LT(fast.metrics.rms_yaw_error_rad, 3e-8);
  EXPECT_GT(slow.metrics.max_position_error_m / fast.metrics.max_position_error_m, 3.0);
  EXPECT_GT(slow.metrics.rms_yaw_error_rad / fast.metrics.rms_yaw_error_rad, 3.0);
  EXPECT_EQ(fast.metrics.saturation_fraction, 0.0);
}

TEST(FlEmcClosedLoop, EveryMeasurementSetAndDisturbanceOrderTracksTheIdealTruth) {
  // All sets see exact data; the bounds are ~10x the worst measured (7.3e-8 m, 8.2e-9 rad).
  const Vehicle v;
  const testing::SineReference reference = testing::gentleFigureEight(3.0);
  for (PositionMeasurementSet set :
       {PositionMeasurementSet::kPosition, PositionMeasurementSet::kPositionAcceleration,
        PositionMeasurementSet::kPositionAccelerationJerk}) {
    for (int order : {1, 2}) {
      for (YawMeasurementSet yaw : {YawMeasurementSet::kAngle, YawMeasurementSet::kAngleRate}) {
        FlEmcOptions options = instantRotors();
        options.position_measurements = set;
        options.disturbance_order = order;
        options.yaw_measurements = yaw;
        const SimulationResult r = fly(options, v, testing::idealScenario(3.0), reference);
        SCOPED_TRACE(::testing::Message()
                     << enumName(set) << " order " << order << " " << enumName(yaw));
        ASSERT_FALSE(r.metrics.diverged) << describe(r.cause);
        EXPECT_LT(r.metrics.max_position_error_m, 7e-7);
        EXPECT_LT(r.metrics.rms_yaw_error_rad, 1e-7);
      }
    }
  }
}

TEST(FlEmcClosedLoop, LeavingTheKnownTermsToTheDisturbanceEstimateStillTracks) {
  // cancel_known_terms = false: h_r, h_psi become disturbance, which the predictor estimates
  // with its bandwidth, so the error grows from 6.5e-8 m to 3.1e-4 m on this trajectory.
  const Vehicle v;
  const testing::SineReference reference = testing::gentleFigureEight(6.0);
  const FlEmcOptions cancel = instantRotors();
  FlEmcOptions keep = instantRotors();
  keep.cancel_known_terms = false;
  const SimulationResult with = fly(cancel, v, testing::idealScenario(6.0), reference);
  const SimulationResult without = fly(keep, v, testing::idealScenario(6.0), reference);
  ASSERT_FALSE(without.metrics.diverged);
  EXPECT_LT(without.metrics.max_position_error_m, 1e-3);
  EXPECT_GT(without.metrics.max_position_error_m, 100.0 * with.metrics.max_position_error_m);
}

TEST(FlEmcClosedLoop, EstimatesAConstantTorqueDisturbanceAndRejectsIt) {
  // A body torque tau_d adds d = J^-1 tau_d to w_dot. At hover (R = I, zeta = g) the report's
  // eq. fl_com_d gives d_r = [zeta d_y, -zeta d_x, 0] and d_psi = d_z: the estimates converge to
  // them (the predictor at 5 Hz leaves ~1e-9 of the step after 6 s; measured: relative 1e-6,
  // position error 5e-10 m) and the vehicle holds its position. Default sensors, rotor lag.
  const Vehicle v;
  Scenario scenario = testing::defaultScenario(8.0);
  scenario.torque_disturbance.torque_B_Nm = Vec3(0.002, -0.001, 0.0005);
  scenario.metrics_start_s = 6.0;
  FlEmcController controller(FlEmcOptions{}, v, scenario.controller_rate_hz);
  ClosedLoopSimulator sim(v, scenario);
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, 8.0);
  const SimulationResult r = sim.run(controller, reference);
  ASSERT_FALSE(r.metrics.diverged);
  EXPECT_LT(r.metrics.max_position_error_m, 1e-7);
  EXPECT_LT(r.metrics.rms_yaw_error_rad, 1e-7);
  const Vec3 d_B = v.inertia_kgm2.inverse() * scenario.torque_disturbance.torque_B_Nm;
  const ControllerTelemetry t = controller.telemetry();
  constexpr double kRelative = 1e-4;  // 100x the measured agreement
  EXPECT_NEAR(t.disturbance_W.x(), kGravity * d_B.y(), kRelative * kGravity * std::abs(d_B.y()));
  EXPECT_NEAR(t.disturbance_W.y(), -kGravity * d_B.x(), kRelative * kGravity * std::abs(d_B.x()));
  EXPECT_NEAR(t.disturbance_W.z(), 0.0, kRelative * kGravity * std::abs(d_B.x()));
  EXPECT_NEAR(t.disturbance_psi, d_B.z(), kRelative * std::abs(d_B.z()));
}

TEST(FlEmcClosedLoop, WindyHoverWithMassErrorStaysWithinACentimetre) {
  // The hover figure: 20 % mass error, 3 m/s wind + turbulence through rotor drag,
  // sensor noise. Measured 1.0 mm RMS after the transient; the issue asks for < 1 cm.
  Vehicle v;
  v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.1).asDiagonal();
  Scenario scenario = testing::windyHover(8.0);
  scenario.metrics_start_s = 3.0;
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.3, 8.0);
  const SimulationResult r = fly(FlEmcOptions{}, v, scenario, reference);
  ASSERT_FALSE(r.metrics.diverged);
  EXPECT_LT(r.metrics.rms_position_error_m, 2e-3);
}

TEST(FlEmcClosedLoop, LargeInitialErrorSaturatesThrustAndRecovers) {
  // 2 m below and 0.5 m beside the hover point: the climb asks for more than the thrust range,
  // zeta clamps (anti-windup) and the loop recovers without overshooting into divergence.
  const Vehicle v;
  Scenario scenario = testing::defaultScenario(8.0);
  scenario.initial_error.position_W_m = Vec3(0.5, 0.0, -2.0);
  scenario.metrics_start_s = 6.0;
  FlEmcController controller(FlEmcOptions{}, v, scenario.controller_rate_hz);
  ClosedLoopSimulator sim(v, scenario);
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, 8.0);
  bool clamped = false;
  // Step the controller by hand once to see the clamp (the runner only reports fractions).
  {
    FlEmcController probe(FlEmcOptions{}, v, scenario.controller_rate_hz);
    probe.reset(reference);
    Measurements m;
    m.has_position = m.has_attitude = m.has_gyro = m.has_accel = true;
    m.p_W = Vec3(0.0, 0.0, -1.0);
    m.accel_B = Vec3(0.0, 0.0, kGravity);
    for (int i = 0; i < 500 && !clamped; ++i) {
      m.t_s = i / scenario.controller_rate_hz;
      probe.update(m, reference);
      clamped = probe.detailedTelemetry().thrust_clamped;
    }
  }
  EXPECT_TRUE(clamped);
  const SimulationResult r = sim.run(controller, reference);
  ASSERT_FALSE(r.metrics.diverged) << describe(r.cause);
  EXPECT_LT(r.metrics.max_position_error_m, 1e-3);
}

TEST(FlEmcController, OutsideTheDomainHoldsTheLastCommandAndNeverReturnsNaN) {
  const Vehicle v;
  FlEmcController controller(FlEmcOptions{}, v, 500.0);
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, 1.0);
  controller.reset(reference);
  Measurements m;
  m.has_position = m.has_attitude = m.has_gyro = m.has_accel = true;
  m.p_W = Vec3(0.0, 0.0, 1.0);
  m.accel_B = Vec3(0.0, 0.0, kGravity);
  const RotorSpeeds valid = controller.update(m, reference);
  ASSERT_TRUE(valid.allFinite());
  EXPECT_FALSE(controller.telemetry().outside_domain);

  // Rolled past pi/2: B_r is singular there (|phi| >= pi/2).
  m.t_s = 0.002;
  m.q_WB = Quat(Eigen::AngleAxisd(1.8, Vec3::UnitX()));
  const RotorSpeeds held = controller.update(m, reference);
  EXPECT_TRUE(controller.telemetry().outside_domain);
  EXPECT_EQ(held, valid);

  // Garbage samples are ignored (treated as missing), the command stays finite.
  m.t_s = 0.004;
  m.q_WB = Quat(std::nan(""), 0.0, 0.0, 0.0);
  m.p_W = Vec3::Constant(std::numeric_limits<double>::infinity());
  m.gyro_B = Vec3::Constant(std::nan(""));
  const RotorSpeeds after = controller.update(m, reference);
  EXPECT_TRUE(after.allFinite());
  // The last attitude held is still the rolled one.
  EXPECT_TRUE(controller.telemetry().outside_domain);
}

TEST(FlEmcStabilityCheck, AgreesWithTheSimulator) {
  // The default design is stable with the default sensors and the real rotor lag. A vertical
  // control bandwidth of 3 Hz designed without the lag state is not (the rotor lag eats the
  // phase margin); with the lag in the embedded model the same bandwidth is. The check says so
  // and the simulator confirms all three.
  const Vehicle v;
  Scenario scenario = testing::defaultScenario(6.0);
  scenario.initial_error.position_W_m = Vec3(0.05, -0.05, 0.1);
  const FlEmcLoopConditions conditions = loopConditionsFromScenario(scenario, v);
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, 6.0);
  const auto check = [&](const FlEmcOptions& options) {
    return checkFlEmcStability(
        FlEmcDesign(options, scenario.controller_rate_hz, vehicleRotorTimeConstant(v)),
        conditions);
  };

  const FlEmcOptions good;
  EXPECT_TRUE(check(good).stable());
  const SimulationResult good_run = fly(good, v, scenario, reference);
  EXPECT_FALSE(good_run.metrics.diverged);
  EXPECT_LT(good_run.metrics.max_position_error_m, 0.2);

  FlEmcOptions lag_blind = instantRotors();
  lag_blind.vertical.control.bandwidth_hz = 3.0;
  const FlEmcStability bad_check = check(lag_blind);
  EXPECT_FALSE(bad_check.stable());
  EXPECT_EQ(bad_check.worst_group, ChannelGroup::kVertical);
  const SimulationResult bad_run = fly(lag_blind, v, scenario, reference);
  EXPECT_TRUE(bad_run.metrics.diverged || bad_run.metrics.max_position_error_m > 1.0);

  FlEmcOptions lag_aware = good;
  lag_aware.vertical.control.bandwidth_hz = 3.0;
  EXPECT_TRUE(check(lag_aware).stable());
  const SimulationResult aware_run = fly(lag_aware, v, scenario, reference);
  EXPECT_FALSE(aware_run.metrics.diverged);
  EXPECT_LT(aware_run.metrics.max_position_error_m, 0.2);

  // Without the rotor lag the lag-blind design is stable: the check is not just conservative.
  FlEmcLoopConditions no_lag = conditions;
  no_lag.rotor_time_constant_s = 0.0;
  EXPECT_TRUE(checkFlEmcStability(FlEmcDesign(lag_blind, scenario.controller_rate_hz, 0.0),
                                  no_lag)
                  .stable());
}

TEST(FlEmcStabilityCheck, ConditionsFromAScenario) {
  const Vehicle v;
  Scenario s;
  s.sensors.gyro.enabled = false;
  s.sensors.position.latency_s = 0.01;
  s.mismatch.mass_scale = 1.25;
  s.mismatch.inertia_scale = 0.8;
  s.mismatch.motor_time_constant_scale = 2.0;
  const FlEmcLoopConditions c = loopConditionsFromScenario(s, v);
  EXPECT_EQ(c.position_rate_hz, s.sensors.position.rate_hz);
  EXPECT_EQ(c.gyro_rate_hz, 0.0);
  EXPECT_EQ(c.position_latency_s, 0.01);
  EXPECT_DOUBLE_EQ(c.rotor_time_constant_s,
                   v.motor_time_constant_up_s + v.motor_time_constant_down_s);
  EXPECT_DOUBLE_EQ(c.plant_gain[static_cast<int>(ChannelGroup::kVertical)], 0.8);
  // Horizontal: k_f / J with the accelerometer, k_f^2 / (J m) = 1 / (0.8 x 1.25) without.
  EXPECT_DOUBLE_EQ(c.plant_gain[static_cast<int>(ChannelGroup::kHorizontal)], 1.25);
  Scenario no_accelerometer = s;
  no_accelerometer.sensors.accelerometer.enabled = false;
  EXPECT_DOUBLE_EQ(loopConditionsFromScenario(no_accelerometer, v)
                       .plant_gain[static_cast<int>(ChannelGroup::kHorizontal)],
                   1.0);
  // Without a gyro the jerk output is never corrected: its block is marginally stable at best.
  FlEmcOptions jerk;
  jerk.position_measurements = PositionMeasurementSet::kPositionAccelerationJerk;
  EXPECT_FALSE(checkFlEmcStability(FlEmcDesign(jerk, 500.0, vehicleRotorTimeConstant(v)), c).stable());
}

TEST(FlEmcOptions, UnsetControlBandwidthsAreDerivedFromTheRotorLag) {
  // min(0.8 Hz, 1 / (2 pi tau) / 4): the crazyflie's 72 ms gives 0.5526 Hz, the hummingbird's
  // 18.75 ms the 0.8 Hz cap, instantaneous rotors the cap.
  EXPECT_NEAR(derivedControlBandwidth(0.072), 1.0 / (2.0 * std::numbers::pi * 0.072) / 4.0, 1e-15);
  EXPECT_DOUBLE_EQ(derivedControlBandwidth(0.01875), kMaxDerivedControlBandwidth_hz);
  EXPECT_DOUBLE_EQ(derivedControlBandwidth(0.0), kMaxDerivedControlBandwidth_hz);
  const double T = 0.002;
  const FlEmcDesign slow_rotors(FlEmcOptions{}, 1.0 / T, 0.072);
  ASSERT_TRUE(slow_rotors.options().horizontal.control.bandwidth_hz.has_value());
  EXPECT_DOUBLE_EQ(*slow_rotors.options().vertical.control.bandwidth_hz,
                   derivedControlBandwidth(0.072));
  EXPECT_DOUBLE_EQ(slow_rotors.group(ChannelGroup::kHorizontal).controlEigenvalues()[0],
                   eigenvalueFromBandwidth(derivedControlBandwidth(0.072), T));
  // An explicit bandwidth is kept; the yaw default is explicit.
  FlEmcOptions explicit_gains;
  explicit_gains.horizontal.control.bandwidth_hz = 1.1;
  const FlEmcDesign kept(explicit_gains, 1.0 / T, 0.072);
  EXPECT_DOUBLE_EQ(*kept.options().horizontal.control.bandwidth_hz, 1.1);
  EXPECT_DOUBLE_EQ(*kept.options().yaw.control.bandwidth_hz, 2.0);
  // Predictor bandwidths are not derived: unset is refused, naming the key.
  FlEmcOptions no_predictor;
  no_predictor.vertical.predictor.bandwidth_hz.reset();
  try {
    (void)FlEmcDesign(no_predictor, 1.0 / T, 0.072);
    ADD_FAILURE() << "an unset predictor bandwidth was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller.fl_emc.vertical.predictor.bandwidth"),
              std::string::npos)
        << e.what();
  }
}

TEST(FlEmcOptions, BandwidthsSpreadAndExplicitEigenvaluesMapToThePlacedOnes) {
  const double T = 0.002;
  PoleSet poles{2.0, 1.5, {}};
  const auto lambda = poles.eigenvalues(4, T);
  for (int k = 0; k < 4; ++k) {
    const double f_k = 2.0 * std::pow(1.5, k - 1.5);
    EXPECT_DOUBLE_EQ(lambda[k], std::exp(-2.0 * std::numbers::pi * f_k * T));
  }
  FlEmcOptions options;
  options.horizontal.control.complementary_eigenvalues = {0.01, 0.02, 0.03, 0.04};
  options.yaw.predictor.complementary_eigenvalues = {0.1, 0.2, 0.3};
  const FlEmcDesign design(options, 1.0 / T, /*vehicle_rotor_time_constant_s=*/0.0);
  const auto control = design.group(ChannelGroup::kHorizontal).controlEigenvalues();
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(control[k], 1.0 - 0.01 * (k + 1));
  const auto yaw = design.group(ChannelGroup::kYaw).predictorEigenvalues();
  ASSERT_EQ(yaw.size(), 3u);
  EXPECT_DOUBLE_EQ(yaw[2], 0.7);
  const auto vertical = design.group(ChannelGroup::kVertical).predictorEigenvalues();
  EXPECT_DOUBLE_EQ(vertical[0],
                   eigenvalueFromBandwidth(*options.vertical.predictor.bandwidth_hz, T));
}

void expectOptionsError(const FlEmcOptions& options, const std::string& key,
                        const std::string& fragment) {
  try {
    options.validate();
    ADD_FAILURE() << "expected a ConfigError at " << key;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(FlEmcOptions, ValidationNamesTheKey) {
  EXPECT_NO_THROW(FlEmcOptions{}.validate());
  FlEmcOptions o;
  o.horizontal.predictor.complementary_eigenvalues = {0.1, 0.1};
  expectOptionsError(o, "controller.fl_emc.horizontal.predictor.complementary_eigenvalues",
                     "must have 5 entries (one per pole), got 2");
  o = {};
  o.disturbance_order = 2;
  o.yaw.predictor.complementary_eigenvalues = {0.1, 0.1, 0.1};
  expectOptionsError(o, "controller.fl_emc.yaw.predictor.complementary_eigenvalues",
                     "must have 4 entries");
  o = {};
  o.disturbance_order = 3;
  expectOptionsError(o, "controller.fl_emc.disturbance_order", "in [1.0, 2.0]");
  o = {};
  o.vertical.control.bandwidth_hz = -1.0;
  expectOptionsError(o, "controller.fl_emc.vertical.control.bandwidth", "> 0");
  o = {};
  o.yaw.control.complementary_eigenvalues = {0.5, 2.5};
  expectOptionsError(o, "controller.fl_emc.yaw.control.complementary_eigenvalues[1]", "< 2");
  EXPECT_THROW(FlEmcController(FlEmcOptions{}, Vehicle{}, 0.0), std::invalid_argument);
}

TEST(FlEmcClosedLoop, CompensatedSensorLatencyRemovesTheLatencyError) {
  // Truth = the controller's model (ideal scenario) on a moving reference with heading motion,
  // every sensor late by a different amount (position 10 ms, attitude 4 ms, gyro 2 ms,
  // accelerometer 6 ms: 5, 2, 1 and 3 control steps). Uncompensated, the predictors take late
  // samples for current ones: a tracking error of the order of speed x latency. With the
  // latencies in measurement_latency the predictors run D steps in the past and every derived
  // output is assembled from parts of the same instant; the error falls to micrometres, what
  // the late attitude and rates still cost the decoupling and the known terms (the attitude is
  // rotated on by the gyro, exact for a constant rate).
  const Vehicle v;
  constexpr double kDuration = 8.0;
  // Bounds: 3x the measured figures below (uncompensated: half of it, a lower bound).
  constexpr double kNoLatencyBoundM = 1.5e-7;
  constexpr double kUncompensatedAtLeastM = 5e-3;
  constexpr double kCompensatedBoundM = 4e-6;
  constexpr double kCompensatedYawBoundRad = 5e-7;
  const testing::SineReference reference = testing::gentleFigureEight(kDuration);
  Scenario ideal = testing::idealScenario(kDuration);
  // After the start transient (no sample arrives in the first D steps, and the seed holds the
  // reference D steps back while the truth is on it now).
  ideal.metrics_start_s = 4.0;
  Scenario late = ideal;
  late.sensors.position.latency_s = 0.010;
  late.sensors.attitude.latency_s = 0.004;
  late.sensors.gyro.latency_s = 0.002;
  late.sensors.accelerometer.latency_s = 0.006;
  FlEmcOptions compensating = instantRotors();
  compensating.measurement_latency = {0.010, 0.004, 0.002, 0.006};
  const SimulationResult no_latency = fly(instantRotors(), v, ideal, reference);
  const SimulationResult uncompensated = fly(instantRotors(), v, late, reference);
  const SimulationResult compensated = fly(compensating, v, late, reference);
  ASSERT_FALSE(no_latency.metrics.diverged);
  ASSERT_FALSE(uncompensated.metrics.diverged);
  ASSERT_FALSE(compensated.metrics.diverged) << describe(compensated.cause);
  // Measured (RMS from 4 s on): no latency 4.4e-8 m, uncompensated 1.1e-2 m, compensated
  // 1.4e-6 m (yaw 1.7e-7 rad): the latency's error is gone to 1e-4 of itself; what is left is
  // the late attitude and rates in the decoupling matrix and the known terms.
  EXPECT_LT(no_latency.metrics.rms_position_error_m, kNoLatencyBoundM);
  EXPECT_GT(uncompensated.metrics.rms_position_error_m, kUncompensatedAtLeastM);
  EXPECT_LT(compensated.metrics.rms_position_error_m, kCompensatedBoundM);
  EXPECT_LT(compensated.metrics.rms_yaw_error_rad, kCompensatedYawBoundRad);
}

TEST(FlEmcOptions, LatencyBeyondTheCompensatedDelayIsRejectedNamingTheKey) {
  FlEmcOptions options;
  options.measurement_latency.gyro_s = 0.1;  // 50 steps at 500 Hz
  try {
    FlEmcController controller(options, Vehicle{}, 500.0);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller.fl_emc.measurement_latency.gyro"),
              std::string::npos)
        << e.what();
  }
  FlEmcController fine(options, Vehicle{}, 200.0);  // 20 steps at 200 Hz
  EXPECT_EQ(fine.design().delays().position[3], 20);
  EXPECT_EQ(fine.design().delays().yaw[1], 20);
  EXPECT_EQ(fine.design().delays().position[0], 0);
}

}  // namespace
}  // namespace flemc
