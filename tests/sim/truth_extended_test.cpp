// The truth model (quaternion rigid body, rotors) agrees with the report's extended model
// (Euler angles, zeta, chi) when the rotors are instantaneous and there is no drag or wind.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "flemc/model/extended_model.hpp"
#include "flemc/model/rotations.hpp"
#include "flemc/sim/truth_model.hpp"

namespace flemc {
namespace {

Vehicle instantVehicle() {
  Vehicle v;
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  v.inertia_kgm2 << 0.007, 0.0002, -0.0001,  //
      0.0002, 0.008, 0.0003,                  //
      -0.0001, 0.0003, 0.012;
  v.motor_time_constant_up_s = 0.0;
  v.motor_time_constant_down_s = 0.0;
  return v;
}

RigidBodyState bodyFromExtended(const ExtendedState& x) {
  RigidBodyState b;
  b.p_W = x.r_W;
  b.v_W = x.v_W;
  b.q_WB = Quat(rotationFromEulerXyz(x.euler_xyz));
  b.w_B = x.w_B;
  return b;
}

/// Sign-insensitive quaternion (w, x, y, z) of an Euler triple.
Vec4 wxyzFromEuler(const Vec3& xyz, const Quat& reference) {
  Quat q(rotationFromEulerXyz(xyz));
  if (q.dot(reference) < 0.0) q.coeffs() *= -1.0;
  return {q.w(), q.x(), q.y(), q.z()};
}

TEST(SimTruthExtended, DerivativesAgreeAtRandomStates) {
  const Vehicle v = instantVehicle();
  const TruthModel truth(v);
  const ExtendedModel extended(v.inertia_kgm2);
  std::mt19937_64 engine(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto random3 = [&](double scale) {
    return Vec3(scale * unit(engine), scale * unit(engine), scale * unit(engine));
  };
  constexpr int kStates = 1000;
  for (int i = 0; i < kStates; ++i) {
    ExtendedState x;
    x.r_W = random3(5.0);
    x.v_W = random3(3.0);
    x.euler_xyz = random3(1.2);  // inside D: |phi|, |theta| < 1.2 < pi/2
    x.w_B = random3(4.0);
    x.zeta = 5.0 + 10.0 * std::abs(unit(engine));
    x.chi = 3.0 * unit(engine);
    ExtendedInput u;
    u.u1_ddot = unit(engine);
    u.u_B = random3(20.0);
    const Vec14 xe_dot = extended.derivative(x, u);

    const RigidBodyState b = bodyFromExtended(x);
    const RotorWrench wrench{v.mass_kg * x.zeta, Vec3(v.inertia_kgm2 * u.u_B)};
    const RigidBodyDerivative d = truth.derivative(b, wrench, TruthEnvironment{});
    // Both are evaluations of O(10..100) quantities: agreement to round-off.
    constexpr double kRoundOff = 1e-10;
    EXPECT_LT((d.p_dot_W - xe_dot.segment<3>(ExtendedIndex::kR)).norm(), kRoundOff);
    EXPECT_LT((d.v_dot_W - xe_dot.segment<3>(ExtendedIndex::kV)).norm(), kRoundOff);
    EXPECT_LT((d.w_dot_B - xe_dot.segment<3>(ExtendedIndex::kW)).norm(), kRoundOff * 100.0);
    // Attitude: the quaternion rate equals the central difference of q(euler(t)) along the
    // Euler rates of the extended model (step 1e-6: truncation ~1e-12, round-off ~1e-10).
    const Vec3 euler_dot = xe_dot.segment<3>(ExtendedIndex::kEuler);
    constexpr double kFdStep = 1e-6;
    const Vec4 q_dot_fd = (wxyzFromEuler(x.euler_xyz + kFdStep * euler_dot, b.q_WB) -
                           wxyzFromEuler(x.euler_xyz - kFdStep * euler_dot, b.q_WB)) /
                          (2.0 * kFdStep);
    EXPECT_LT((d.q_dot_wxyz - q_dot_fd).norm(), 1e-8) << i;
  }
}

/// Smooth extended input: zeta(t) = g + a sin(w t) (so chi and u1_ddot follow) and a body
/// angular-acceleration command of a few rad/s^2.
struct SmoothInput {
  static constexpr double kAmplitude = 1.5;  ///< [m/s^2]
  static constexpr double kFrequency = 2.0;  ///< [rad/s]
  static double zeta(double t) { return kGravity + kAmplitude * std::sin(kFrequency * t); }
  static double chi(double t) { return kAmplitude * kFrequency * std::cos(kFrequency * t); }
  static ExtendedInput input(double t) {
    ExtendedInput u;
    u.u1_ddot = -kAmplitude * kFrequency * kFrequency * std::sin(kFrequency * t);
    u.u_B = Vec3(2.0 * std::sin(3.0 * t), -1.5 * std::cos(2.0 * t), 0.8 * std::sin(t));
    return u;
  }
};

TEST(SimTruthExtended, TrajectoriesAgreeUnderASmoothInput) {
  const Vehicle v = instantVehicle();
  const TruthModel truth(v);
  const ExtendedModel extended(v.inertia_kgm2);
  ExtendedState x0;
  x0.r_W = Vec3(0.5, -1.0, 2.0);
  x0.v_W = Vec3(1.0, 0.2, -0.3);
  x0.euler_xyz = Vec3(0.1, -0.2, 0.3);
  x0.w_B = Vec3(0.3, -0.2, 0.5);
  x0.zeta = SmoothInput::zeta(0.0);
  x0.chi = SmoothInput::chi(0.0);

  // Classic RK4 on both models with the input evaluated at the stage times.
  const double h = 1e-3;
  const int steps = 2000;  // 2 s
  Vec14 xe = x0.pack();
  RigidBodyState b = bodyFromExtended(x0);
  const auto f_ext = [&](const Vec14& x, double t) {
    return extended.derivative(ExtendedState::unpack(x), SmoothInput::input(t));
  };
  const auto f_truth = [&](const RigidBodyState& x, double t) {
    const RotorWrench w{v.mass_kg * SmoothInput::zeta(t),
                        Vec3(v.inertia_kgm2 * SmoothInput::input(t).u_B)};
    return truth.derivative(x, w, TruthEnvironment{});
  };
  const auto add = [](const RigidBodyState& x, const RigidBodyDerivative& k, double dt) {
    RigidBodyState out;
    out.p_W = x.p_W + dt * k.p_dot_W;
    out.v_W = x.v_W + dt * k.v_dot_W;
    const Vec4 q = Vec4(x.q_WB.w(), x.q_WB.x(), x.q_WB.y(), x.q_WB.z()) + dt * k.q_dot_wxyz;
    out.q_WB = Quat(q[0], q[1], q[2], q[3]);
    out.w_B = x.w_B + dt * k.w_dot_B;
    return out;
  };
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    const Vec14 e1 = f_ext(xe, t), e2 = f_ext(xe + 0.5 * h * e1, t + 0.5 * h),
                e3 = f_ext(xe + 0.5 * h * e2, t + 0.5 * h), e4 = f_ext(xe + h * e3, t + h);
    xe += h / 6.0 * (e1 + 2.0 * e2 + 2.0 * e3 + e4);
    const RigidBodyDerivative k1 = f_truth(b, t), k2 = f_truth(add(b, k1, 0.5 * h), t + 0.5 * h),
                              k3 = f_truth(add(b, k2, 0.5 * h), t + 0.5 * h),
                              k4 = f_truth(add(b, k3, h), t + h);
    RigidBodyState next = add(b, k1, h / 6.0);
    next = add(next, k2, h / 3.0);
    next = add(next, k3, h / 3.0);
    next = add(next, k4, h / 6.0);
    next.q_WB.normalize();
    b = next;
  }
  const ExtendedState xf = ExtendedState::unpack(xe);
  // Both integrations have O(h^4) global error (observed agreement ~1e-12 after 12 m of travel); the two models
  // differ only in coordinates, so any modelling difference would show at O(1e-3) or more.
  constexpr double kAgreement = 1e-8;
  EXPECT_LT((b.p_W - xf.r_W).norm(), kAgreement);
  EXPECT_LT((b.v_W - xf.v_W).norm(), kAgreement);
  EXPECT_LT((b.w_B - xf.w_B).norm(), kAgreement);
  EXPECT_LT((b.q_WB.toRotationMatrix() - rotationFromEulerXyz(xf.euler_xyz)).norm(), kAgreement);
  EXPECT_NEAR(xf.zeta, SmoothInput::zeta(steps * h), kAgreement);
}

TEST(SimTruthExtended, StepperWithConstantRotorsMatchesTheExtendedModel) {
  const Vehicle v = instantVehicle();
  const TruthStepper stepper(v, 1e-3);
  const ExtendedModel extended(v.inertia_kgm2);
  // Slightly unequal rotors: constant thrust and a small constant torque.
  const Vec4 speeds(405.0, 398.0, 401.0, 403.0);
  const RotorWrench w = stepper.model().rotorWrench(speeds);
  ExtendedState x0;
  x0.euler_xyz = Vec3(0.05, -0.08, 0.2);
  x0.w_B = Vec3(0.1, 0.0, -0.1);
  x0.zeta = w.thrust_N / v.mass_kg;
  x0.chi = 0.0;
  ExtendedInput u;
  u.u_B = v.inertia_kgm2.inverse() * w.torque_B_Nm;

  TruthState x;
  x.body = bodyFromExtended(x0);
  x.rotor_speed_rad_s = speeds;
  Vec14 xe = x0.pack();
  const double h = stepper.step_s();
  for (int i = 0; i < 1500; ++i) {
    stepper.step(x, speeds, TruthEnvironment{});
    const Vec14 e1 = extended.derivative(ExtendedState::unpack(xe), u);
    const Vec14 e2 = extended.derivative(ExtendedState::unpack(xe + 0.5 * h * e1), u);
    const Vec14 e3 = extended.derivative(ExtendedState::unpack(xe + 0.5 * h * e2), u);
    const Vec14 e4 = extended.derivative(ExtendedState::unpack(xe + h * e3), u);
    xe += h / 6.0 * (e1 + 2.0 * e2 + 2.0 * e3 + e4);
  }
  const ExtendedState xf = ExtendedState::unpack(xe);
  constexpr double kAgreement = 1e-8;  // as above: two O(h^4) integrations of the same motion
  EXPECT_LT((x.body.p_W - xf.r_W).norm(), kAgreement);
  EXPECT_LT((x.body.v_W - xf.v_W).norm(), kAgreement);
  EXPECT_LT((x.body.w_B - xf.w_B).norm(), kAgreement);
  EXPECT_LT((x.body.q_WB.toRotationMatrix() - rotationFromEulerXyz(xf.euler_xyz)).norm(),
            kAgreement);
}

}  // namespace
}  // namespace flemc
