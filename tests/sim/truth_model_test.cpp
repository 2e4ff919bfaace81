// Truth model: conservation laws, equilibria, closed-form solutions and the RK4 order.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "flemc/model/vehicle.hpp"
#include "flemc/sim/truth_model.hpp"

namespace flemc {
namespace {

Vehicle testVehicle() {
  Vehicle v;
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  return v;
}

/// Advances the state `steps` times with a fixed command and environment.
void simulate(const TruthStepper& stepper, TruthState& x, const Vec4& command,
              const TruthEnvironment& env, int steps) {
  for (int i = 0; i < steps; ++i) stepper.step(x, command, env);
}

TEST(SimTruthModel, TorqueFreeBodyConservesAngularMomentumAndEnergy) {
  Vehicle v = testVehicle();
  v.inertia_kgm2 << 0.007, 0.0005, -0.0003,  //
      0.0005, 0.009, 0.0002,                  //
      -0.0003, 0.0002, 0.012;
  v.rotor_speed_min_rad_s = 0.0;
  const double h = 1e-3;
  const TruthStepper stepper(v, h);
  TruthState x;
  x.body.w_B = Vec3(3.0, -2.0, 5.0);
  x.body.q_WB = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  const Mat3& J = v.inertia_kgm2;
  const auto momentumW = [&](const TruthState& s) {
    return Vec3(s.body.q_WB.toRotationMatrix() * (J * s.body.w_B));
  };
  const auto energy = [&](const TruthState& s) { return 0.5 * s.body.w_B.dot(J * s.body.w_B); };
  const Vec3 L0 = momentumW(x);
  const double E0 = energy(x);
  const double duration_s = 10.0;
  simulate(stepper, x, Vec4::Zero(), {}, static_cast<int>(duration_s / h));
  // RK4's global error is bounded by ~(h |w|)^4 |w| T ~ 1e-7 relative here, and is observed at
  // ~3e-12 (the torque-free flow is benign); a wrong model (missing or sign-flipped w x Jw)
  // drifts by O(1).
  constexpr double kConservationTolerance = 1e-9;
  EXPECT_LT((momentumW(x) - L0).norm() / L0.norm(), kConservationTolerance);
  EXPECT_LT(std::abs(energy(x) - E0) / E0, kConservationTolerance);
  EXPECT_NEAR(x.body.q_WB.norm(), 1.0, 1e-15);
}

TEST(SimTruthModel, HoverIsAnEquilibrium) {
  const Vehicle v = testVehicle();
  const TruthStepper stepper(v, 1e-3);
  TruthState x;
  x.body.p_W = Vec3(1.0, -2.0, 3.0);
  x.rotor_speed_rad_s = Vec4::Constant(v.hoverRotorSpeed());
  simulate(stepper, x, x.rotor_speed_rad_s, {}, 10000);
  // Thrust equals weight up to round-off (1e-16 relative): 10 s of that drifts ~1e-13 m.
  constexpr double kHoverDriftTolerance_m = 1e-9;
  EXPECT_LT((x.body.p_W - Vec3(1.0, -2.0, 3.0)).norm(), kHoverDriftTolerance_m);
  EXPECT_LT(x.body.v_W.norm(), kHoverDriftTolerance_m);
  EXPECT_LT(x.body.w_B.norm(), kHoverDriftTolerance_m);
}

TEST(SimTruthModel, ConstantThrustGivesConstantAcceleration) {
  const Vehicle v = testVehicle();
  const TruthStepper stepper(v, 1e-3);
  for (const double speed : {0.0, 300.0, 600.0}) {
    TruthState x;
    x.body.q_WB = Quat(Eigen::AngleAxisd(0.3, Vec3(1.0, -0.5, 0.2).normalized()));
    x.body.v_W = Vec3(0.5, -1.0, 2.0);
    x.rotor_speed_rad_s = Vec4::Constant(speed);
    const Vec3 p0 = x.body.p_W, v0 = x.body.v_W;
    const Vec3 a = x.body.q_WB.toRotationMatrix().col(2) *
                       (4.0 * v.thrust_coefficient * speed * speed / v.mass_kg) +
                   gravityW();
    const double t = 2.0;
    simulate(stepper, x, x.rotor_speed_rad_s, {}, 2000);
    // RK4 integrates a quadratic in t exactly; only round-off (~1e-13) remains.
    constexpr double kExactTolerance_m = 1e-9;
    EXPECT_LT((x.body.p_W - (p0 + v0 * t + 0.5 * a * t * t)).norm(), kExactTolerance_m) << speed;
    EXPECT_LT((x.body.v_W - (v0 + a * t)).norm(), kExactTolerance_m) << speed;
  }
}

TEST(SimTruthModel, Rk4ErrorShrinksWithTheFourthPowerOfTheStep) {
  Vehicle v = testVehicle();
  v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.1).asDiagonal();
  v.inertia_kgm2 = Vec3(0.007, 0.009, 0.012).asDiagonal();
  TruthState x0;
  x0.body.w_B = Vec3(2.0, -1.0, 3.0);
  x0.body.v_W = Vec3(1.0, 0.5, -0.5);
  x0.rotor_speed_rad_s = Vec4::Constant(v.hoverRotorSpeed());
  const Vec4 command(500.0, 420.0, 460.0, 380.0);  // lagging rotors, net torque
  TruthEnvironment env;
  env.wind_W_m_s = Vec3(2.0, -1.0, 0.0);
  env.torque_disturbance_B_Nm = Vec3(1e-3, 0.0, -5e-4);
  const double duration_s = 0.4;
  const auto run = [&](double h) {
    const TruthStepper stepper(v, h);
    TruthState x = x0;
    simulate(stepper, x, command, env, static_cast<int>(std::lround(duration_s / h)));
    return x;
  };
  const auto distance = [](const TruthState& a, const TruthState& b) {
    return (a.body.p_W - b.body.p_W).norm() + (a.body.v_W - b.body.v_W).norm() +
           a.body.q_WB.angularDistance(b.body.q_WB) + (a.body.w_B - b.body.w_B).norm();
  };
  const TruthState reference = run(1e-3 / 16.0);
  const double e1 = distance(run(4e-3), reference);
  const double e2 = distance(run(2e-3), reference);
  const double e3 = distance(run(1e-3), reference);
  // Fourth order: each halving divides the error by 2^4 = 16 (observed 16.03, 16.01); the band
  // allows the O(h^5) remainder, a third-order method would give 8.
  constexpr double kMinRatio = 14.0;
  constexpr double kMaxRatio = 18.0;
  EXPECT_GT(e1 / e2, kMinRatio);
  EXPECT_LT(e1 / e2, kMaxRatio);
  EXPECT_GT(e2 / e3, kMinRatio);
  EXPECT_LT(e2 / e3, kMaxRatio);
}

TEST(SimTruthModel, RotorLagFollowsTheExactExponentialWithUpAndDownConstants) {
  const Vehicle v = testVehicle();
  const double h = 1e-3;
  const TruthStepper stepper(v, h);
  const double omega0 = 400.0;
  for (const double command : {600.0, 250.0}) {
    TruthState x;
    x.rotor_speed_rad_s = Vec4::Constant(omega0);
    const int steps = 37;
    simulate(stepper, x, Vec4::Constant(command), {}, steps);
    const double tau = command > omega0 ? v.motor_time_constant_up_s : v.motor_time_constant_down_s;
    const double expected = command + (omega0 - command) * std::exp(-steps * h / tau);
    // Products of per-step exponentials vs one exponential: round-off only.
    EXPECT_NEAR(x.rotor_speed_rad_s[0], expected, 1e-9) << command;
  }
}

TEST(SimTruthModel, ZeroTimeConstantsAndSpeedLimits) {
  Vehicle v = testVehicle();
  v.motor_time_constant_up_s = 0.0;
  v.motor_time_constant_down_s = 0.0;
  v.rotor_speed_min_rad_s = 100.0;
  const TruthStepper stepper(v, 1e-3);
  TruthState x;
  x.rotor_speed_rad_s = Vec4::Constant(400.0);
  stepper.step(x, Vec4(500.0, 2000.0, -5.0, 50.0), {});
  EXPECT_EQ(x.rotor_speed_rad_s, Vec4(500.0, v.rotor_speed_max_rad_s, 100.0, 100.0));
}

TEST(SimTruthModel, LinearDragRelaxesVelocityTowardsTheWind) {
  Vehicle v = testVehicle();
  const Vec3 drag_per_s(0.4, 0.25, 0.0);
  v.rotor_drag_per_s = drag_per_s.asDiagonal();
  const TruthStepper stepper(v, 1e-3);
  TruthState x;
  x.rotor_speed_rad_s = Vec4::Constant(v.hoverRotorSpeed());
  TruthEnvironment env;
  env.wind_W_m_s = Vec3(3.0, -2.0, 0.0);
  simulate(stepper, x, x.rotor_speed_rad_s, env, 3000);
  // Level attitude: v_dot_xy = -D (v - w), so v = w (1 - exp(-d t)) per axis.
  const double t = 3.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double expected = env.wind_W_m_s[axis] * (1.0 - std::exp(-drag_per_s[axis] * t));
    // RK4 on a linear ODE at d h = 4e-4: global error ~ (d h)^4 ~ 1e-14.
    EXPECT_NEAR(x.body.v_W[axis], expected, 1e-10) << axis;
  }
}

TEST(SimTruthModel, WrenchFollowsTheAllocationMatrixAndDisturbanceTorqueAdds) {
  const Vehicle v = testVehicle();
  const TruthModel model(v);
  const Vec4 speeds(410.0, 380.0, 395.0, 402.0);
  const RotorWrench w = model.rotorWrench(speeds);
  // Independent sum over rotors: thrust k_f W^2 along z_B at p_i, reaction -spin k_m W^2.
  double thrust = 0.0;
  Vec3 torque = Vec3::Zero();
  for (int i = 0; i < kNumRotors; ++i) {
    const double f = v.thrust_coefficient * speeds[i] * speeds[i];
    thrust += f;
    torque += v.rotors[i].position_B.cross(Vec3(0, 0, f));
    torque.z() -= static_cast<int>(v.rotors[i].spin) * v.drag_torque_coefficient * speeds[i] *
                  speeds[i];
  }
  EXPECT_NEAR(w.thrust_N, thrust, 1e-12);
  EXPECT_LT((w.torque_B_Nm - torque).norm(), 1e-12);
  EXPECT_LT((model.rotorSpeedsForWrench(w) - speeds).norm(), 1e-9);

  RigidBodyState x;
  TruthEnvironment env;
  env.torque_disturbance_B_Nm = Vec3(0.01, -0.02, 0.005);
  const RigidBodyDerivative d = model.derivative(x, {}, env);
  EXPECT_LT((v.inertia_kgm2 * d.w_dot_B - env.torque_disturbance_B_Nm).norm(), 1e-15);
}

TEST(SimTruthModel, SpecificForceIsThrustMinusDragInBody) {
  Vehicle v = testVehicle();
  v.rotor_drag_per_s = Vec3(0.3, 0.2, 0.1).asDiagonal();
  const TruthModel model(v);
  RigidBodyState x;
  x.q_WB = Quat(Eigen::AngleAxisd(0.5, Vec3::UnitZ()));
  x.v_W = Vec3(1.0, 0.0, 0.0);
  const double thrust_N = v.mass_kg * kGravity;
  const Vec3 f_B = model.specificForceB(x, thrust_N, Vec3::Zero());
  // Independently: the specific force is the acceleration minus gravity, rotated into B.
  const RigidBodyDerivative d =
      model.derivative(x, {thrust_N, Vec3::Zero()}, TruthEnvironment{});
  const Vec3 expected = x.q_WB.toRotationMatrix().transpose() * (d.v_dot_W - gravityW());
  EXPECT_LT((f_B - expected).norm(), 1e-14);
  EXPECT_LT((model.specificForceB(RigidBodyState{}, 0.0, Vec3::Zero())).norm(), 1e-15);
}

// The closed loop hands the stepper the wrench it returned: the same steps, bit for bit, with
// lagging and with instantaneous rotors (whose steps start at the command, not at x's speeds), and
// with a full inertia and drag matrix as well as diagonal ones.
TEST(SimTruthModel, SteppingWithTheReturnedWrenchIsTheSameStep) {
  for (const double tau_s : {0.03, 0.0}) {
    for (const bool full_matrices : {false, true}) {
      Vehicle v = testVehicle();
      v.motor_time_constant_up_s = v.motor_time_constant_down_s = tau_s;
      v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.1).asDiagonal();
      if (full_matrices) {
        v.inertia_kgm2(0, 1) = v.inertia_kgm2(1, 0) = 2e-4;
        v.rotor_drag_per_s(0, 2) = v.rotor_drag_per_s(2, 0) = 0.05;
      }
      const TruthStepper stepper(v, 1e-3);
      TruthEnvironment env;
      env.wind_W_m_s = Vec3(3.0, -1.0, 0.5);
      TruthState plain, cached;
      plain.body.v_W = cached.body.v_W = Vec3(1.0, 2.0, -0.5);
      plain.body.w_B = cached.body.w_B = Vec3(0.5, -1.0, 2.0);
      plain.rotor_speed_rad_s = cached.rotor_speed_rad_s = Vec4::Constant(v.hoverRotorSpeed());
      RotorWrench wrench = stepper.model().rotorWrench(cached.rotor_speed_rad_s);
      for (int i = 0; i < 200; ++i) {
        // A command that moves every rotor up and down, so both time constants act.
        const Vec4 command = v.hoverRotorSpeed() * Vec4(1.0 + 0.2 * std::sin(0.1 * i), 0.9,
                                                        1.1 - 0.1 * std::cos(0.2 * i), 1.0);
        stepper.step(plain, command, env);
        wrench = stepper.step(cached, command, env, wrench);
        ASSERT_EQ(cached.body.p_W, plain.body.p_W) << "step " << i;
        ASSERT_EQ(cached.body.v_W, plain.body.v_W) << "step " << i;
        ASSERT_EQ(cached.body.q_WB.coeffs(), plain.body.q_WB.coeffs()) << "step " << i;
        ASSERT_EQ(cached.body.w_B, plain.body.w_B) << "step " << i;
        ASSERT_EQ(cached.rotor_speed_rad_s, plain.rotor_speed_rad_s) << "step " << i;
        const RotorWrench at_end = stepper.model().rotorWrench(cached.rotor_speed_rad_s);
        ASSERT_EQ(wrench.thrust_N, at_end.thrust_N) << "step " << i;
        ASSERT_EQ(wrench.torque_B_Nm, at_end.torque_B_Nm) << "step " << i;
      }
    }
  }
}

TEST(SimTruthModel, RejectsUnphysicalVehicles) {
  Vehicle v = testVehicle();
  v.mass_kg = -1.0;
  EXPECT_THROW({ TruthModel m(v); }, std::invalid_argument);
  v = testVehicle();
  v.inertia_kgm2(0, 0) = -0.1;
  try {
    TruthModel m(v);
    FAIL() << "accepted an indefinite inertia";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("positive definite"), std::string::npos) << e.what();
  }
  v = testVehicle();
  v.rotor_speed_min_rad_s = 900.0;
  EXPECT_THROW({ TruthModel m(v); }, std::invalid_argument);
  EXPECT_THROW({ TruthStepper s(testVehicle(), 0.0); }, std::invalid_argument);
}

}  // namespace
}  // namespace flemc
