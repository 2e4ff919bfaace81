// Mixer: exact inversion when unsaturated; thrust > roll/pitch > yaw priority when saturated.
#include "flemc/control/mixer.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "support/test_vehicles.hpp"

namespace flemc {
namespace {

/// Relative accuracy of M * (M^-1 w): a 4x4 solve with condition number ~1e2 after the
/// thrust/torque scaling, so ~1e-13 relative to the largest wrench component.
constexpr double kInversionTolerance = 1e-11;

void expectWrench(const MixerResult& r, double thrust, const Vec3& torque, double scale) {
  EXPECT_NEAR(r.thrust_N, thrust, kInversionTolerance * scale);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.torque_B_Nm[a], torque[a], kInversionTolerance * scale);
}

bool anyRotorAtBound(const MixerResult& r, const Vehicle& v) {
  constexpr double kAtBound = 1e-9;  // [rad/s]: the bound is reached up to round-off
  for (int i = 0; i < kNumRotors; ++i) {
    if (std::abs(r.rotor_speeds_rad_s[i] - v.rotor_speed_max_rad_s) < kAtBound ||
        std::abs(r.rotor_speeds_rad_s[i] - v.rotor_speed_min_rad_s) < kAtBound) {
      return true;
    }
  }
  return false;
}

TEST(Mixer, UnsaturatedMixInvertsTheAllocationMatrix) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Vehicle& v : {testing::hummingbird(), testing::quadX()}) {
    const Mixer mixer(v);
    const Mat4 M = v.allocationMatrix();
    const double hover = v.mass_kg * kGravity;
    for (int k = 0; k < 100; ++k) {
      // Small torques around hover stay well inside the rotor speed box.
      const double thrust = hover * (1.0 + 0.3 * u(rng));
      const Vec3 torque = 0.05 * v.torqueLimits().cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
      const MixerResult r = mixer.mix(thrust, torque);
      ASSERT_FALSE(r.saturated());
      Vec4 w2 = r.rotor_speeds_rad_s.cwiseAbs2();
      const Vec4 wrench = M * w2;
      expectWrench(r, thrust, torque, hover);
      EXPECT_NEAR(wrench[0], thrust, kInversionTolerance * hover);
      // Independent inverse: a dense solve of M x = wrench.
      const Vec4 expected = M.fullPivLu().solve(Vec4(thrust, torque.x(), torque.y(), torque.z()));
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(w2[i], expected[i], kInversionTolerance * expected.maxCoeff());
      }
    }
  }
}

TEST(Mixer, YawGivesWayFirst) {
  for (const Vehicle& v : {testing::hummingbird(), testing::quadX()}) {
    const Mixer mixer(v);
    const double hover = v.mass_kg * kGravity;
    const Vec3 limits = v.torqueLimits();
    const Vec3 torque(0.2 * limits.x(), -0.1 * limits.y(), 3.0 * limits.z());
    const MixerResult r = mixer.mix(hover, torque);
    EXPECT_TRUE(r.saturated());
    EXPECT_FALSE(r.thrust_clamped);
    EXPECT_EQ(r.roll_pitch_scale, 1.0);
    EXPECT_GT(r.yaw_scale, 0.0);
    EXPECT_LT(r.yaw_scale, 1.0);
    expectWrench(r, hover, Vec3(torque.x(), torque.y(), r.yaw_scale * torque.z()), hover);
    EXPECT_TRUE(anyRotorAtBound(r, v)) << "yaw was not reduced to the largest feasible value";
  }
}

TEST(Mixer, RollPitchIsScaledKeepingThrustAndDirection) {
  for (const Vehicle& v : {testing::hummingbird(), testing::quadX()}) {
    const Mixer mixer(v);
    const double thrust = 1.5 * v.mass_kg * kGravity;
    const Vec3 limits = v.torqueLimits();
    const Vec3 torque(2.0 * limits.x(), 1.5 * limits.y(), 0.5 * limits.z());
    const MixerResult r = mixer.mix(thrust, torque);
    EXPECT_FALSE(r.thrust_clamped);
    EXPECT_LT(r.roll_pitch_scale, 1.0);
    EXPECT_GT(r.roll_pitch_scale, 0.0);
    EXPECT_NEAR(r.thrust_N, thrust, kInversionTolerance * thrust);
    for (int a = 0; a < 2; ++a) {
      EXPECT_NEAR(r.torque_B_Nm[a], r.roll_pitch_scale * torque[a], kInversionTolerance * thrust);
    }
    EXPECT_LE(std::abs(r.torque_B_Nm.z()), std::abs(torque.z()) * (1 + kInversionTolerance));
    EXPECT_TRUE(anyRotorAtBound(r, v));
    // Roll/pitch had priority: with yaw dropped entirely, no more roll/pitch would fit.
    const MixerResult no_yaw = mixer.mix(thrust, Vec3(torque.x(), torque.y(), 0.0));
    EXPECT_NEAR(no_yaw.roll_pitch_scale, r.roll_pitch_scale, 1e-12);
  }
}

/// The same in Omega^2, where the mixer works: near a zero lower bound sqrt turns the round-off of
/// Omega^2 (~1e-16 of Omega_max^2) into ~1e-8 Omega_max of speed.
bool anyRotorSquaredAtBound(const MixerResult& r, const Vehicle& v) {
  constexpr double kAtBoundRelative = 1e-12;  // of Omega_max^2: a few ulps of the sums
  const double max2 = v.rotor_speed_max_rad_s * v.rotor_speed_max_rad_s;
  const double min2 = v.rotor_speed_min_rad_s * v.rotor_speed_min_rad_s;
  for (int i = 0; i < kNumRotors; ++i) {
    const double w2 = r.rotor_speeds_rad_s[i] * r.rotor_speeds_rad_s[i];
    if (std::abs(w2 - max2) < kAtBoundRelative * max2 ||
        std::abs(w2 - min2) < kAtBoundRelative * max2) {
      return true;
    }
  }
  return false;
}

// Random requests around the saturation edge, in every direction: a scale below 1 puts a rotor on
// its bound (it is the largest feasible one), a scale of 1 delivers the request. Roll/pitch is
// judged without yaw (yaw, added after it, may move a saturated rotor back off its bound).
TEST(Mixer, ScalesAreTheLargestFeasibleOnes) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int saturated = 0;
  for (const Vehicle& v : {testing::hummingbird(), testing::quadX()}) {
    const Mixer mixer(v);
    const Vec3 limits = v.torqueLimits();
    for (int i = 0; i < 2000; ++i) {
      const double thrust = v.mass_kg * kGravity * (1.0 + 0.5 * unit(rng));
      const Vec3 torque = 1.5 * limits.cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng)));
      const MixerResult rp = mixer.mix(thrust, Vec3(torque.x(), torque.y(), 0.0));
      const MixerResult r = mixer.mix(thrust, torque);
      ASSERT_FALSE(r.thrust_clamped) << i;
      for (const double scale : {rp.roll_pitch_scale, r.yaw_scale}) {
        ASSERT_GE(scale, 0.0) << i;
        ASSERT_LE(scale, 1.0) << i;
      }
      EXPECT_EQ(r.roll_pitch_scale, rp.roll_pitch_scale) << i;  // roll/pitch before yaw
      if (rp.roll_pitch_scale < 1.0) {
        ++saturated;
        EXPECT_TRUE(anyRotorSquaredAtBound(rp, v)) << i;
      } else {
        expectWrench(rp, thrust, Vec3(torque.x(), torque.y(), 0.0), thrust);
      }
      if (r.yaw_scale < 1.0) {
        EXPECT_TRUE(anyRotorSquaredAtBound(r, v)) << i;
      } else {
        expectWrench(r, thrust, Vec3(rp.torque_B_Nm.x(), rp.torque_B_Nm.y(), torque.z()), thrust);
      }
    }
  }
  EXPECT_GT(saturated, 100);  // both branches were taken
}

TEST(Mixer, ThrustOutsideTheRangeIsClampedAndFlagged) {
  const Vehicle v = testing::quadX();
  const Mixer mixer(v);
  const double max_thrust =
      kNumRotors * v.thrust_coefficient * v.rotor_speed_max_rad_s * v.rotor_speed_max_rad_s;
  const MixerResult high = mixer.mix(2.0 * max_thrust, Vec3::Zero());
  EXPECT_TRUE(high.thrust_clamped);
  EXPECT_NEAR(high.thrust_N, max_thrust, kInversionTolerance * max_thrust);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(high.rotor_speeds_rad_s[i], v.rotor_speed_max_rad_s, 1e-9);
  const MixerResult low = mixer.mix(-1.0, Vec3::Zero());
  EXPECT_TRUE(low.thrust_clamped);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(low.rotor_speeds_rad_s[i], v.rotor_speed_min_rad_s, 1e-9);
}

TEST(Mixer, SingularLayoutIsRejected) {
  Vehicle v;
  v.rotors = {};  // all rotors at the centre of mass
  EXPECT_THROW(Mixer{v}, std::invalid_argument);
}

}  // namespace
}  // namespace flemc
