// Mixer: exact inversion when unsaturated; when saturated, thrust > roll/pitch > yaw or roll/pitch
// > thrust > yaw priority.
#include "flemc/control/mixer.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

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

/// Both test vehicles with both priorities (the unsaturated and yaw behaviour is common).
std::vector<std::pair<Vehicle, MixerPriority>> everyVehicleAndPriority() {
  std::vector<std::pair<Vehicle, MixerPriority>> cases;
  for (const Vehicle& v : {testing::hummingbird(), testing::quadX()}) {
    for (const MixerPriority p : {MixerPriority::kThrustFirst, MixerPriority::kAttitudeFirst}) {
      cases.emplace_back(v, p);
    }
  }
  return cases;
}

TEST(Mixer, UnsaturatedMixInvertsTheAllocationMatrix) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& [v, priority] : everyVehicleAndPriority()) {
    const Mixer mixer(v, priority);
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
  for (const auto& [v, priority] : everyVehicleAndPriority()) {
    const Mixer mixer(v, priority);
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

/// Independent feasibility test: is there a collective thrust that carries roll/pitch torque
/// tau_xy with every rotor in its box? A dense scan of the thrust range, then the best scan point
/// refined, so it shares no formula with the mixer's interval arithmetic. kScanRelative: the
/// box may be missed by this fraction of Omega_max^2 (scan resolution after refinement).
constexpr double kScanRelative = 1e-9;
bool someThrustCarries(const Vehicle& v, const Vec3& torque_xy) {
  const Mat4 Minv = v.allocationMatrix().inverse();
  const double lo2 = v.rotor_speed_min_rad_s * v.rotor_speed_min_rad_s;
  const double hi2 = v.rotor_speed_max_rad_s * v.rotor_speed_max_rad_s;
  const double max_thrust = kNumRotors * v.thrust_coefficient * hi2;
  const auto violation = [&](double thrust) {
    const Vec4 w2 = Minv * Vec4(thrust, torque_xy.x(), torque_xy.y(), 0.0);
    return std::max((lo2 - w2.array()).maxCoeff(), (w2.array() - hi2).maxCoeff());
  };
  constexpr int kScan = 4000;
  double best = 0.0, best_violation = violation(0.0);
  for (int k = 1; k <= kScan; ++k) {
    const double t = max_thrust * k / kScan;
    if (violation(t) < best_violation) best_violation = violation(best = t);
  }
  // The violation is convex in the thrust (a max of affine functions): golden-section refine.
  double a = std::max(0.0, best - max_thrust / kScan), b = best + max_thrust / kScan;
  for (int k = 0; k < 200; ++k) {
    const double m1 = a + 0.382 * (b - a), m2 = a + 0.618 * (b - a);
    if (violation(m1) < violation(m2)) {
      b = m2;
    } else {
      a = m1;
    }
  }
  return violation(0.5 * (a + b)) <= kScanRelative * hi2;
}

TEST(Mixer, AttitudeFirstKeepsRollPitchByMovingTheThrust) {
  // A large roll torque at full thrust does not fit at the requested thrust but does at a lower
  // one: roll/pitch is delivered whole, the thrust gives way (and is flagged).
  for (const Vehicle& v : {testing::hummingbird(), testing::quadX()}) {
    const Mixer mixer(v, MixerPriority::kAttitudeFirst);
    const double thrust = 0.95 * mixer.thrustMax_N();
    const Vec3 limits = v.torqueLimits();
    const Vec3 torque(0.6 * limits.x(), 0.0, 0.0);
    ASSERT_TRUE(someThrustCarries(v, torque));
    const MixerResult r = mixer.mix(thrust, torque);
    EXPECT_TRUE(r.thrust_clamped);
    EXPECT_EQ(r.roll_pitch_scale, 1.0);
    EXPECT_LT(r.thrust_N, thrust);
    EXPECT_NEAR(r.torque_B_Nm.x(), torque.x(), kInversionTolerance * thrust);
    EXPECT_TRUE(anyRotorAtBound(r, v)) << "the thrust was not moved the least";
  }
}

TEST(Mixer, AttitudeFirstScalesRollPitchOnlyWhenNoThrustCarriesIt) {
  for (const Vehicle& v : {testing::hummingbird(), testing::quadX()}) {
    const Mixer mixer(v, MixerPriority::kAttitudeFirst);
    const double thrust = 1.5 * v.mass_kg * kGravity;
    const Vec3 limits = v.torqueLimits();
    const Vec3 torque(3.0 * limits.x(), 2.5 * limits.y(), 0.5 * limits.z());
    ASSERT_FALSE(someThrustCarries(v, Vec3(torque.x(), torque.y(), 0.0)));
    const MixerResult r = mixer.mix(thrust, torque);
    EXPECT_LT(r.roll_pitch_scale, 1.0);
    EXPECT_GT(r.roll_pitch_scale, 0.0);
    for (int a = 0; a < 2; ++a) {
      EXPECT_NEAR(r.torque_B_Nm[a], r.roll_pitch_scale * torque[a], kInversionTolerance * thrust);
    }
    // The largest scale: it fits, and a little more would not, at any thrust.
    const Vec3 achieved(r.roll_pitch_scale * torque.x(), r.roll_pitch_scale * torque.y(), 0.0);
    EXPECT_TRUE(someThrustCarries(v, achieved));
    EXPECT_FALSE(someThrustCarries(v, 1.001 * achieved));
    EXPECT_LE(std::abs(r.torque_B_Nm.z()), std::abs(torque.z()) * (1 + kInversionTolerance));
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

// Random requests around the saturation edge, in every direction. Roll/pitch is judged without
// yaw (yaw, added after it, may move a saturated rotor back off its bound): a scale below 1 means
// no thrust carries the whole request (checked by the independent scan), a moved thrust puts a
// rotor on its bound (moved the least), neither delivers the request exactly.
TEST(Mixer, AttitudeFirstScalesAreTheLargestFeasibleOnes) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int scaled = 0, thrust_moved = 0;
  for (const Vehicle& v : {testing::hummingbird(), testing::quadX()}) {
    const Mixer mixer(v, MixerPriority::kAttitudeFirst);
    const Vec3 limits = v.torqueLimits();
    for (int i = 0; i < 400; ++i) {
      const double thrust = v.mass_kg * kGravity * (1.0 + 0.5 * unit(rng));
      const Vec3 torque = 1.5 * limits.cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng)));
      const Vec3 torque_xy(torque.x(), torque.y(), 0.0);
      const MixerResult rp = mixer.mix(thrust, torque_xy);
      const MixerResult r = mixer.mix(thrust, torque);
      for (const double scale : {rp.roll_pitch_scale, r.yaw_scale}) {
        ASSERT_GE(scale, 0.0) << i;
        ASSERT_LE(scale, 1.0) << i;
      }
      EXPECT_EQ(r.roll_pitch_scale, rp.roll_pitch_scale) << i;  // roll/pitch before yaw
      if (rp.roll_pitch_scale < 1.0) {
        ++scaled;
        EXPECT_FALSE(someThrustCarries(v, torque_xy)) << i;
        EXPECT_TRUE(someThrustCarries(v, rp.roll_pitch_scale * torque_xy)) << i;
      } else if (rp.thrust_clamped) {
        ++thrust_moved;
        EXPECT_TRUE(anyRotorSquaredAtBound(rp, v)) << i;
        EXPECT_NEAR(rp.torque_B_Nm.x(), torque.x(), kInversionTolerance * thrust) << i;
      } else {
        expectWrench(rp, thrust, torque_xy, thrust);
      }
      if (r.yaw_scale < 1.0) {
        EXPECT_TRUE(anyRotorSquaredAtBound(r, v)) << i;
      } else {
        expectWrench(r, rp.thrust_N, Vec3(rp.torque_B_Nm.x(), rp.torque_B_Nm.y(), torque.z()),
                     thrust);
      }
    }
  }
  EXPECT_GT(scaled, 20);        // every branch was taken
  EXPECT_GT(thrust_moved, 20);
}

TEST(Mixer, ThrustFirstScalesRollPitchKeepingThrustAndDirection) {
  for (const Vehicle& v : {testing::hummingbird(), testing::quadX()}) {
    const Mixer mixer(v, MixerPriority::kThrustFirst);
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

// Thrust first: random requests around the saturation edge, in every direction: a scale below 1 puts a rotor on
// its bound (it is the largest feasible one), a scale of 1 delivers the request. Roll/pitch is
// judged without yaw (yaw, added after it, may move a saturated rotor back off its bound).
TEST(Mixer, ThrustFirstScalesAreTheLargestFeasibleOnes) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int saturated = 0;
  for (const Vehicle& v : {testing::hummingbird(), testing::quadX()}) {
    const Mixer mixer(v, MixerPriority::kThrustFirst);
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
  for (const MixerPriority priority : {MixerPriority::kThrustFirst, MixerPriority::kAttitudeFirst}) {
    const Mixer mixer(v, priority);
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
}

TEST(Mixer, SingularLayoutIsRejected) {
  Vehicle v;
  v.rotors = {};  // all rotors at the centre of mass
  EXPECT_THROW(Mixer(v, MixerPriority::kAttitudeFirst), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
