// INDI (incremental nonlinear dynamic inversion with flatness feed-forward) against independent
// computations: the truth model's accelerations against the commanded ones, the simulator's
// tracking and disturbance rejection, options.
#include "flemc/control/indi_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "control/controller_test_references.hpp"
#include "control/controller_test_scenarios.hpp"
#include "flemc/schema/error.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "flemc/sim/truth_model.hpp"

namespace flemc {
namespace {

constexpr double kRate_hz = 500.0;

/// The vehicle with instantaneous rotors (truth and controller alike).
Vehicle instantRotors(Vehicle v = Vehicle{}) {
  v.motor_time_constant_up_s = v.motor_time_constant_down_s = 0.0;
  return v;
}

/// One control step of a hand-made loop: what the controller commanded, what the truth did
/// with it over the following step (its accelerations at the start of that step).
struct LoopSample {
  double t_s = 0.0;
  Vec3 alpha_c_B = Vec3::Zero();   ///< commanded angular acceleration
  Vec3 w_dot_B = Vec3::Zero();     ///< the truth's
  double f_c = 0.0;                ///< commanded specific force along z_B, (a_c - g_W) . R e3
  double f = 0.0;                  ///< the truth's, (v_dot - g_W) . R e3
};

/// The truth at the controller rate with perfect sensors (every sample fresh, no latency) and a
/// constant environment: the truth stepper and the truth model are the independent side.
std::vector<LoopSample> flyByHand(IndiController& controller, const Vehicle& truth_vehicle,
                                  const FlatReference& reference, const TruthEnvironment& env,
                                  double duration_s) {
  const double step_s = 1.0 / kRate_hz;
  const TruthStepper stepper(truth_vehicle, step_s);
  const TruthModel& model = stepper.model();
  const FlatOutputs y0 = reference.sample(0.0);
  const FlatMapResult start =
      FlatMap(truth_vehicle.mass_kg, truth_vehicle.inertia_kgm2).evaluate(y0);
  TruthState x;
  x.body.p_W = y0.r_W;
  x.body.v_W = y0.v_W;
  x.body.q_WB = Quat(rotationFromEulerXyzTrig(start.trig));
  x.body.w_B = start.x.w_B;
  x.rotor_speed_rad_s = model.rotorSpeedsForWrench({start.thrust_N, start.torque_B_Nm});
  controller.reset(reference);
  std::vector<LoopSample> samples;
  const int steps = static_cast<int>(std::lround(duration_s / step_s));
  for (int k = 0; k < steps; ++k) {
    const double t = k * step_s;
    const RotorWrench now = model.rotorWrench(x.rotor_speed_rad_s);
    Measurements m;
    m.t_s = t;
    m.has_position = m.has_attitude = m.has_gyro = m.has_accel = true;
    m.p_W = x.body.p_W;
    m.q_WB = x.body.q_WB;
    m.gyro_B = x.body.w_B;
    m.accel_B = model.specificForceB(x.body, now.thrust_N, env.wind_W_m_s);
    m.has_rotor_speed = true;
    m.rotor_speed_rad_s = x.rotor_speed_rad_s;
    const RotorSpeeds command = controller.update(m, reference);
    const RotorWrench applied = model.rotorWrench(model.clampRotorCommand(command));
    const RigidBodyDerivative d = model.derivative(x.body, applied, env);
    const Vec3 b3 = x.body.q_WB.toRotationMatrix().col(2);
    samples.push_back({t, controller.angularAccelerationCommand(), d.w_dot_B,
                       (controller.accelerationCommand() - gravityW()).dot(b3),
                       (d.v_dot_W - gravityW()).dot(b3)});
    stepper.step(x, command, env);
  }
  return samples;
}

struct InversionErrors {
  double angular_rad_s2 = 0.0;  ///< max |w_dot - alpha_c|
  double specific_m_s2 = 0.0;   ///< max |f - f_c|
};

InversionErrors inversionErrors(const std::vector<LoopSample>& samples, double from_s) {
  InversionErrors e;
  for (const LoopSample& s : samples) {
    if (s.t_s < from_s) continue;
    e.angular_rad_s2 = std::max(e.angular_rad_s2, (s.w_dot_B - s.alpha_c_B).norm());
    e.specific_m_s2 = std::max(e.specific_m_s2, std::abs(s.f - s.f_c));
  }
  return e;
}

TEST(IndiController, IncrementsReproduceTheCommandedAccelerationsOnTheTruth) {
  // Along a gentle figure-eight with a constant wind (3 m/s across, 2 m/s down) on a vehicle with
  // rotor drag (0.3 1/s: ~1 m/s^2 the controller does not model) and a constant 0.01 N m torque
  // (~1.4 rad/s^2 about x): with both increments the truth's angular acceleration equals the
  // commanded one and its specific force along z_B the commanded one, up to what the disturbance
  // changes within the filter's lag (2 zeta / w_n = 11 ms at 20 Hz). Without the increments the
  // same commands miss by the disturbance itself.
  Vehicle v = instantRotors();
  v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.3).asDiagonal();
  TruthEnvironment env;
  env.wind_W_m_s = Vec3(3.0, 0.0, -2.0);
  env.torque_disturbance_B_Nm = Vec3(0.01, 0.0, 0.0);
  const testing::SineReference eight = testing::gentleFigureEight(6.0);
  // What the filter's lag leaves of a disturbance changing at the rates of this reference
  // (measured 0.0096 rad/s^2 and 0.0017 m/s^2 with the defaults: < 5 % of the disturbance).
  constexpr double kAngularTolerance_rad_s2 = 0.1;
  constexpr double kSpecificForceTolerance_m_s2 = 0.02;
  // The filters start at the reference's equilibrium, not the disturbed one: skip their settling.
  constexpr double kSettle_s = 0.5;

  IndiController indi(IndiOptions{}, v, kRate_hz);
  const InversionErrors with = inversionErrors(flyByHand(indi, v, eight, env, 6.0), kSettle_s);
  EXPECT_LT(with.angular_rad_s2, kAngularTolerance_rad_s2);
  EXPECT_LT(with.specific_m_s2, kSpecificForceTolerance_m_s2);

  // The controller's vehicle believes in the hummingbird's rotor lag, the truth's rotors are
  // instantaneous: modelled, the actuator side of the increments is wrong; measured, it is the
  // truth's again.
  Vehicle lagging = v;
  lagging.motor_time_constant_up_s = Vehicle{}.motor_time_constant_up_s;
  lagging.motor_time_constant_down_s = Vehicle{}.motor_time_constant_down_s;
  IndiOptions sensed;
  sensed.measured_rotor_speeds = true;
  IndiController with_rpm(sensed, lagging, kRate_hz);
  const InversionErrors rpm = inversionErrors(flyByHand(with_rpm, v, eight, env, 6.0), kSettle_s);
  EXPECT_LT(rpm.angular_rad_s2, kAngularTolerance_rad_s2);
  EXPECT_LT(rpm.specific_m_s2, kSpecificForceTolerance_m_s2);
  IndiController modelled(IndiOptions{}, lagging, kRate_hz);
  const InversionErrors wrong =
      inversionErrors(flyByHand(modelled, v, eight, env, 6.0), kSettle_s);
  EXPECT_GT(wrong.angular_rad_s2, 2.0 * rpm.angular_rad_s2);  // measured: 0.055 against 0.0096

  IndiOptions plain;
  plain.thrust_increment = plain.torque_increment = false;
  IndiController ndi(plain, v, kRate_hz);
  const InversionErrors without = inversionErrors(flyByHand(ndi, v, eight, env, 6.0), kSettle_s);
  const double torque_as_acceleration = env.torque_disturbance_B_Nm.x() / v.inertia_kgm2(0, 0);
  EXPECT_GT(without.angular_rad_s2, 0.9 * torque_as_acceleration);
  EXPECT_GT(without.specific_m_s2, 0.5);  // the drag along z_B: 0.3 1/s at 2 m/s and more
}

SimulationResult fly(const IndiOptions& options, const Vehicle& v, const Scenario& scenario,
                     const FlatReference& reference) {
  IndiController controller(options, v, scenario.controller_rate_hz);
  ClosedLoopSimulator sim(v, scenario);
  return sim.run(controller, reference);
}

TEST(IndiClosedLoop, TracksAFigureEightBelowAMillimetreWithAnExactModel) {
  // Truth = the controller's model with instantaneous rotors, ideal sensors at the controller
  // rate: the aggressive figure-eight (3.4 m/s, 5.6 m/s^2) tracked to below 1 mm (measured with
  // the defaults: 0.18 mm RMS, 0.30 mm at most).
  const Vehicle v = instantRotors();
  Scenario s = testing::idealScenario(8.0);
  s.mismatch.motor_time_constant_scale = 1.0;  // the vehicle's own (zero) lag
  const SimulationResult r = fly(IndiOptions{}, v, s, testing::aggressiveFigureEight(8.0));
  ASSERT_FALSE(r.metrics.diverged);
  EXPECT_LT(r.metrics.max_position_error_m, 1e-3);
}

TEST(IndiClosedLoop, HoverHoldsInWindWithAMassError) {
  // 20 % mass error, 3 m/s wind with turbulence, rotor drag, sensor noise, the rotor lag: the
  // accelerometer increment cancels what the model misses, without an integral term.
  const Vehicle v;
  const HoverReference hover(Vec3(0.0, 0.0, 1.0), 0.0, 10.0);
  Scenario s = testing::windyHover(10.0);
  s.metrics_start_s = 3.0;
  const SimulationResult r = fly(IndiOptions{}, v, s, hover);
  ASSERT_FALSE(r.metrics.diverged);
  EXPECT_LT(r.metrics.max_position_error_m, 0.01);
}

TEST(IndiClosedLoop, AStepTorqueIsCancelledWithinTheFiltersSettlingTime) {
  // A 0.02 N m roll torque from t = 1 s (2.9 rad/s^2 on the hummingbird): with the torque
  // increment the vehicle is back on the reference after the transient (position within 1 mm
  // from t = 2 s); without it the attitude loop alone leaves a steady tilt and a drift that only
  // the position loop fights.
  const Vehicle v = instantRotors();
  const HoverReference hover(Vec3(0.0, 0.0, 1.0), 0.0, 4.0);
  Scenario s = testing::idealScenario(4.0);
  s.mismatch.motor_time_constant_scale = 1.0;
  s.torque_disturbance.torque_B_Nm = Vec3(0.02, 0.0, 0.0);
  s.torque_disturbance.start_s = 1.0;
  s.metrics_start_s = 2.0;
  const SimulationResult with = fly(IndiOptions{}, v, s, hover);
  ASSERT_FALSE(with.metrics.diverged);
  EXPECT_LT(with.metrics.max_position_error_m, 1e-3);
  IndiOptions ndi;
  ndi.torque_increment = false;
  const SimulationResult without = fly(ndi, v, s, hover);
  EXPECT_GT(without.metrics.max_position_error_m, 10.0 * with.metrics.max_position_error_m);
}

TEST(IndiClosedLoop, AGustOnADraggyVehicleIsRejectedBetterThanWithoutTheIncrement) {
  // Gusts (1 - cos, 0.3 s, 4 m/s) on a vehicle with 0.3 1/s rotor drag: a force of up to
  // 1.2 m/s^2 the model does not have. Along the thrust axis (an updraft) the accelerometer
  // increment cancels it within the filter's and the rotors' lag; across it (a side gust) the
  // thrust vector must tilt first, so the attitude loop's speed sets the rejection as well.
  // The PD outer loop alone (no increment) lets either through.
  Vehicle v;
  v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.3).asDiagonal();
  const HoverReference hover(Vec3(0.0, 0.0, 1.0), 0.0, 4.0);
  struct GustCase {
    const char* what;
    Vec3 amplitude_W_m_s;
    double max_ratio;  ///< with / without the increment, max position error
  };
  // Measured with the defaults: 0.19 (2.2 mm against 11.7 mm) and 0.44 (8.0 mm against 18 mm).
  for (const GustCase& c : {GustCase{"updraft", Vec3(0.0, 0.0, 4.0), 0.25},
                            GustCase{"side gust", Vec3(4.0, 0.0, 0.0), 0.7}}) {
    Scenario s = testing::defaultScenario(4.0);
    s.wind.gusts.push_back({1.0, 0.3, c.amplitude_W_m_s});
    const SimulationResult with = fly(IndiOptions{}, v, s, hover);
    IndiOptions no_thrust_increment;
    no_thrust_increment.thrust_increment = false;
    const SimulationResult without = fly(no_thrust_increment, v, s, hover);
    ASSERT_FALSE(with.metrics.diverged) << c.what;
    EXPECT_LT(with.metrics.max_position_error_m,
              c.max_ratio * without.metrics.max_position_error_m)
        << c.what;
  }
}

TEST(IndiOptions, ValidationNamesTheKey) {
  EXPECT_NO_THROW(IndiOptions{}.validate());
  const auto keyOf = [](const IndiOptions& o, double rate_hz) {
    try {
      o.validate(rate_hz);
    } catch (const ConfigError& e) {
      return e.keyPath();
    }
    return std::string("(accepted)");
  };
  IndiOptions o;
  o.kR_per_s2 = 0.0;
  EXPECT_EQ(keyOf(o, kRate_hz), "controller.indi.kR");
  o = IndiOptions{};
  o.kv_per_s = -1.0;
  EXPECT_EQ(keyOf(o, kRate_hz), "controller.indi.kv");
  o = IndiOptions{};
  o.filter_cutoff_hz = 250.0;  // the Nyquist frequency of 500 Hz
  EXPECT_EQ(keyOf(o, kRate_hz), "controller.indi.filter_cutoff");
  EXPECT_EQ(keyOf(o, 1000.0), "(accepted)");
  o = IndiOptions{};
  o.disturbance_feed_forward_hz = 300.0;
  EXPECT_EQ(keyOf(o, kRate_hz), "controller.indi.disturbance_feed_forward");
  o.disturbance_feed_forward_hz = 0.0;  // off
  EXPECT_EQ(keyOf(o, kRate_hz), "(accepted)");
  o.disturbance_feed_forward_hz = -1.0;
  EXPECT_EQ(keyOf(o, kRate_hz), "controller.indi.disturbance_feed_forward");
  EXPECT_THROW(IndiController(IndiOptions{}, Vehicle{}, -1.0), std::invalid_argument);
  o = IndiOptions{};
  o.max_thrust_fraction = 1.5;
  EXPECT_THROW(IndiController(o, Vehicle{}, kRate_hz), ConfigError);
}

}  // namespace
}  // namespace flemc
