// SE(3) baseline (Lee, Leok, McClamroch 2010) in flemc's z-up world: the sign of every term,
// the flatness feed-forward on the reference, convergence in the simulator, options.
#include "flemc/control/se3_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/controller_test_references.hpp"
#include "control/controller_test_scenarios.hpp"
#include "flemc/model/rotations.hpp"
#include "flemc/schema/error.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/hover_reference.hpp"

namespace flemc {
namespace {

/// Measurements of a vehicle exactly in the state x (perfect sensors, all fresh).
Measurements perfect(double t_s, const Vec3& p_W, const Mat3& R_WB, const Vec3& w_B,
                     const Vec3& a_W) {
  Measurements m;
  m.t_s = t_s;
  m.has_position = m.has_attitude = m.has_gyro = m.has_accel = true;
  m.p_W = p_W;
  m.q_WB = Quat(R_WB);
  m.gyro_B = w_B;
  m.accel_B = R_WB.transpose() * (a_W - gravityW());
  return m;
}

/// The wrench the controller asked for, recovered from its rotor speeds (unsaturated).
Vec4 wrenchOf(const Vehicle& v, const RotorSpeeds& omega) {
  return v.allocationMatrix() * omega.cwiseAbs2();
}

struct SignCase {
  const char* what;
  Vec3 p_W = Vec3(0.0, 0.0, 1.0);
  Vec3 velocity_W = Vec3::Zero();  ///< seeds the estimator through the reference's velocity
  Mat3 R_WB = Mat3::Identity();
  Vec3 w_B = Vec3::Zero();
};

TEST(Se3Controller, EveryTermPushesTheRightWay) {
  // Hover reference at (0, 0, 1), psi = 0. One update from a perturbed state; the torque /
  // thrust must oppose the perturbation. z-up: tilting toward -x is a negative pitch torque
  // (R e3 = [s_theta, ...]), toward -y a positive roll torque (R e3 = [., -s_phi c_theta, .]).
  const Vehicle v;
  Se3Options options;
  options.ki_per_s3 = 0.0;
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, 1.0);
  const double hover_N = v.mass_kg * kGravity;

  const auto wrenchFor = [&](const SignCase& c) {
    Se3Controller controller(options, v, 500.0);
    controller.reset(reference);
    // The first update seeds the estimator with the measured position.
    const RotorSpeeds omega =
        controller.update(perfect(0.0, c.p_W, c.R_WB, c.w_B, Vec3::Zero()), reference);
    return wrenchOf(v, omega);
  };

  SignCase displaced_x{"displaced +x"};
  displaced_x.p_W.x() = 0.1;
  EXPECT_LT(wrenchFor(displaced_x)[2], 0.0) << displaced_x.what;  // pitch toward -x

  SignCase displaced_y{"displaced +y"};
  displaced_y.p_W.y() = 0.1;
  EXPECT_GT(wrenchFor(displaced_y)[1], 0.0) << displaced_y.what;  // roll toward -y

  SignCase low{"below the reference"};
  low.p_W.z() = 0.9;
  EXPECT_GT(wrenchFor(low)[0], hover_N) << low.what;
  SignCase high{"above the reference"};
  high.p_W.z() = 1.1;
  EXPECT_LT(wrenchFor(high)[0], hover_N) << high.what;

  SignCase rolled{"rolled +phi"};
  rolled.R_WB = rotationX(0.1);
  EXPECT_LT(wrenchFor(rolled)[1], 0.0) << rolled.what;
  SignCase yawed{"yawed +psi"};
  yawed.R_WB = rotationZ(0.1);
  EXPECT_LT(wrenchFor(yawed)[3], 0.0) << yawed.what;

  SignCase spinning{"rolling at +w_x"};
  spinning.w_B = Vec3(0.5, 0.0, 0.0);
  EXPECT_LT(wrenchFor(spinning)[1], 0.0) << spinning.what;
  SignCase yaw_rate{"yawing at +w_z"};
  yaw_rate.w_B = Vec3(0.0, 0.0, 0.5);
  EXPECT_LT(wrenchFor(yaw_rate)[3], 0.0) << yaw_rate.what;
}

TEST(Se3Controller, VelocityErrorAndIntegralPushTheRightWay) {
  const Vehicle v;
  Se3Options options;
  options.ki_per_s3 = 20.0;
  // Velocity: the first update seeds the estimator with the reference's velocity (+0.1 m/s in
  // y); the next one, against a hover reference at the same point, sees e_v = +0.1 m/s: the
  // law tilts toward -y (positive roll torque), more so with a larger k_v.
  const testing::SineReference moving({testing::SineAxis{}, testing::SineAxis{0.0, 0.1, 1.0, 0.0},
                                       testing::SineAxis{1.0, 0.0, 0.0, 0.0}},
                                      testing::SineAxis{}, 1.0);
  const HoverReference hover(Vec3(0.0, 0.0, 1.0), 0.0, 10.0);
  const auto rollTorque = [&](double kv) {
    Se3Options o = options;
    o.kv_per_s = kv;
    Se3Controller controller(o, v, 500.0);
    controller.reset(moving);
    const Measurements m =
        perfect(0.0, Vec3(0.0, 0.0, 1.0), Mat3::Identity(), Vec3::Zero(), Vec3::Zero());
    controller.update(m, moving);
    EXPECT_NEAR(controller.velocityEstimate().y(), 0.1, 1e-3);
    return wrenchOf(v, controller.update(m, hover))[1];
  };
  EXPECT_GT(rollTorque(options.kv_per_s), 0.0);
  EXPECT_GT(rollTorque(2.0 * options.kv_per_s), rollTorque(options.kv_per_s));

  // Integral: a constant +x offset; the integral adds a growing pull toward -x (pitch torque
  // more negative as time goes on, everything else equal).
  Se3Controller integrating(options, v, 500.0);
  Se3Options no_integral = options;
  no_integral.ki_per_s3 = 0.0;
  Se3Controller proportional(no_integral, v, 500.0);
  integrating.reset(hover);
  proportional.reset(hover);
  const Vec3 p(0.05, 0.0, 1.0);
  Vec4 w_int = Vec4::Zero();
  Vec4 w_prop = Vec4::Zero();
  for (int i = 0; i < 100; ++i) {
    const Measurements m = perfect(i * 0.002, p, Mat3::Identity(), Vec3::Zero(), Vec3::Zero());
    w_int = wrenchOf(v, integrating.update(m, hover));
    w_prop = wrenchOf(v, proportional.update(m, hover));
  }
  EXPECT_LT(w_int[2], w_prop[2]);
  EXPECT_LT(w_prop[2], 0.0);
}

TEST(Se3Controller, OnTheReferenceItCommandsTheFlatMapWrench) {
  // Estimator seeded on the reference, measurements of the reference state: e_x = e_v = 0,
  // R_d = R_ref, e_R = e_W = 0, and tau = w x J w + J w_d_dot = J u_B,ref: the flatness
  // feed-forward alone, equal to the flat map's torque and thrust (to round-off).
  const Vehicle v;
  const testing::SineReference reference = testing::aggressiveFigureEight(5.0);
  const double t = 1.3;
  const FlatOutputs y = reference.sample(t);
  const FlatMapResult ff = FlatMap(v.mass_kg, v.inertia_kgm2).evaluate(y);
  ASSERT_EQ(ff.status, DomainStatus::kInside);
  const Mat3 R_ref = rotationFromEulerXyz(ff.x.euler_xyz);

  // A reference that starts at t (so that reset() seeds the estimator with y's position and
  // velocity) -- the controller samples it at t_s = 0.
  struct Shifted final : FlatReference {
    const FlatReference& base;
    double t0;
    Shifted(const FlatReference& b, double t) : base(b), t0(t) {}
    FlatOutputs sample(double t_s) const override { return base.sample(t0 + t_s); }
    double duration_s() const override { return base.duration_s() - t0; }
  } shifted(reference, t);

  Se3Controller controller(Se3Options{}, v, 500.0);
  controller.reset(shifted);
  const RotorSpeeds omega = controller.update(perfect(0.0, y.r_W, R_ref, ff.x.w_B, y.a_W), shifted);
  EXPECT_LT(controller.attitudeError().norm(), 1e-12);
  const Vec4 expected = wrenchOf(v, Mixer(v, MixerPriority::kThrustFirst).mix(ff.thrust_N, ff.torque_B_Nm).rotor_speeds_rad_s);
  const Vec4 actual = wrenchOf(v, omega);
  EXPECT_NEAR(actual[0], expected[0], 1e-9 * expected[0]);
  for (int a = 1; a < 4; ++a) EXPECT_NEAR(actual[a], expected[a], 1e-9 * expected[0]);
}

SimulationResult fly(const Se3Options& options, const Vehicle& v, const Scenario& scenario,
                     const FlatReference& reference) {
  Se3Controller controller(options, v, scenario.controller_rate_hz);
  ClosedLoopSimulator sim(v, scenario);
  return sim.run(controller, reference);
}

TEST(Se3ClosedLoop, ConvergesFromASmallInitialErrorAndTracks) {
  // Lee's law proper (no integral term): exponential convergence with the position loop at
  // 5 rad/s and the estimator at 5 Hz; after 5 s the 0.4 m / 0.25 rad initial error is below
  // 1e-4 of itself. Default sensors and the rotor lag.
  const Vehicle v;
  const HoverReference hover(Vec3(0.0, 0.0, 1.0), 0.2, 6.0);
  for (Se3Heading heading : {Se3Heading::kEulerXyz, Se3Heading::kProjectedBodyX}) {
    Se3Options options;
    options.heading = heading;
    options.ki_per_s3 = 0.0;
    Scenario s = testing::defaultScenario(6.0);
    s.initial_error.position_W_m = Vec3(0.3, -0.2, 0.2);
    s.initial_error.attitude_B_rad = Vec3(0.1, -0.1, 0.2);
    s.metrics_start_s = 5.0;
    const SimulationResult r = fly(options, v, s, hover);
    ASSERT_FALSE(r.metrics.diverged) << enumName(heading);
    EXPECT_LT(r.metrics.max_position_error_m, 4e-5) << enumName(heading);
    EXPECT_LT(r.metrics.rms_yaw_error_rad, 2.5e-5) << enumName(heading);
  }
  // Tracking with the flatness feed-forward on the ideal truth: ~1e-5 m (the sample-and-hold
  // effects FL-EMC's mid-step evaluation removes are left here).
  const testing::SineReference eight = testing::gentleFigureEight(4.0);
  const SimulationResult r = fly(Se3Options{}, v, testing::idealScenario(4.0), eight);
  ASSERT_FALSE(r.metrics.diverged);
  EXPECT_LT(r.metrics.max_position_error_m, 1e-4);
}

TEST(Se3ClosedLoop, IntegralTermRemovesTheOffsetOfAMassError) {
  // Truth 20 % heavier: without the integral the hover settles where k_x e_z supplies the
  // missing thrust, e_z = -0.2 g / k_x (the controller's thrust m A_z must be 1.2 m g); with it
  // the offset goes away.
  const Vehicle v;
  const HoverReference hover(Vec3(0.0, 0.0, 1.0), 0.0, 10.0);
  Scenario s = testing::defaultScenario(10.0);
  s.mismatch.mass_scale = 1.2;
  s.metrics_start_s = 8.0;
  Se3Options proportional;
  proportional.ki_per_s3 = 0.0;
  const SimulationResult p = fly(proportional, v, s, hover);
  const double expected_offset = 0.2 * kGravity / proportional.kx_per_s2;
  EXPECT_NEAR(p.metrics.max_position_error_m, expected_offset, 1e-3 * expected_offset);
  const SimulationResult i = fly(Se3Options{}, v, s, hover);
  EXPECT_LT(i.metrics.max_position_error_m, 1e-3 * expected_offset);
}

TEST(Se3Options, ValidationNamesTheKey) {
  EXPECT_NO_THROW(Se3Options{}.validate());
  Se3Options o;
  o.kR_per_s2 = 0.0;
  try {
    o.validate();
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "controller.se3.kR");
  }
  EXPECT_THROW(Se3Controller(Se3Options{}, Vehicle{}, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
