#include "flemc/planners/yaw.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "flemc/model/flat_map_math.hpp"
#include "flemc/model/rotations.hpp"
#include "flemc/planners/trajectory.hpp"

namespace flemc {
namespace {

constexpr double kPi = std::numbers::pi;
// Angle identities evaluated in double on O(1) values: a few ulps.
constexpr double kAngleTol = 1e-12;
// Richardson-extrapolated central differences (steps h, h/2) of the O(1..30) jets with h = 1e-3 s:
// O(h^4) truncation ~1e-12 times the 5th time derivative (up to ~1e4 in the blend), O(eps/h)
// rounding ~1e-13; 1e-6 relative (to 1 + |value|) separates a wrong chain rule (errors O(1))
// from discretisation.
constexpr double kFdStepS = 1e-3;
constexpr double kFdRelTol = 1e-6;

TEST(Yaw, WrapAndShortWayUnwrap) {
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, kAngleTol);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, kAngleTol);
  EXPECT_NEAR(wrapAngle(0.5 - 4 * kPi), 0.5, kAngleTol);
  const std::vector<double> in{3.0, -3.0, 0.0, 7.0};
  const std::vector<double> out = unwrapShortWay(in);
  EXPECT_DOUBLE_EQ(out[0], 3.0);
  EXPECT_NEAR(out[1], 3.0 + (2 * kPi - 6.0), kAngleTol);  // across +-pi: the short way is +0.28
  for (std::size_t i = 1; i < out.size(); ++i) {
    EXPECT_LE(std::abs(out[i] - out[i - 1]), kPi);
    EXPECT_NEAR(wrapAngle(out[i] - in[i]), 0.0, kAngleTol);  // same heading
  }
}

TEST(Yaw, ChordHeadingsFollowHorizontalChordsAndSkipVerticalOnes) {
  Eigen::Matrix3Xd w(3, 5);
  w << 0, 1, 1, 1, 0,
       0, 0, 0, 1, 1,
       0, 0, 2, 2, 2;  // east, up (vertical), north, west
  const std::vector<double> h = chordHeadings(w, 0.3);
  ASSERT_EQ(h.size(), 5u);
  EXPECT_NEAR(h[0], 0.0, kAngleTol);
  EXPECT_NEAR(h[1], 0.0, kAngleTol);          // east then vertical (inherits east)
  EXPECT_NEAR(h[2], kPi / 4, kAngleTol);      // bisector of east and north
  EXPECT_NEAR(h[3], 3 * kPi / 4, kAngleTol);  // bisector of north and west
  EXPECT_NEAR(h[4], kPi, kAngleTol);
  Eigen::Matrix3Xd vertical(3, 2);
  vertical << 0, 0, 0, 0, 0, 1;
  EXPECT_EQ(chordHeadings(vertical, 0.3), (std::vector<double>{0.3, 0.3}));
}

TEST(Yaw, PsiFromNoseHeadingPutsTheNoseOnTheHeading) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> acc(-8.0, 8.0), heading(-kPi, kPi);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 a(acc(rng), acc(rng), acc(rng));
    const double y = heading(rng);
    const TimeJet<double> psi =
        psiFromNoseHeading<double>(TimeJet<double>::constant(y), a, Vec3::Zero(), Vec3::Zero());
    const auto thrust = thrustVectorMath<double>(a);
    const auto att = flatAttitudeMath<double>(thrust, Vec3::Zero(), psi.v, 0.0);
    // Independent: the ZYX yaw of the resulting attitude (rotations.cpp).
    const double yaw_zyx = eulerZyxFromRotation(att.R_WB).roll_pitch_yaw[2];
    EXPECT_NEAR(wrapAngle(yaw_zyx - y), 0.0, 1e-9) << "trial " << trial;
    EXPECT_LE(std::abs(psi.v - y), kPi);
  }
}

/// A smooth flight through the blend speeds: starts at rest, turns, slows down again.
FlatOutputs flightAt(double t) {
  // r(t) = sum c_m t^m per axis, evaluated with its derivatives.
  const Eigen::Matrix<double, 3, 6> c = (Eigen::Matrix<double, 3, 6>() <<
      0.0, 0.0, 0.0, 0.8, -0.35, 0.04,
      0.0, 0.0, 0.0, 0.3, 0.10, -0.06,
      1.0, 0.0, 0.0, 0.2, -0.10, 0.01).finished();
  FlatOutputs y;
  Vec3* out[5] = {&y.r_W, &y.v_W, &y.a_W, &y.jerk_W, &y.snap_W};
  for (int q = 0; q < 5; ++q) {
    out[q]->setZero();
    for (int m = q; m < 6; ++m) {
      double f = 1.0;
      for (int i = 0; i < q; ++i) f *= m - i;
      *out[q] += c.col(m) * f * std::pow(t, m - q);
    }
  }
  return y;
}

TimeJet<double> fallbackAt(double t) { return {0.2 + 0.3 * t - 0.05 * t * t, 0.3 - 0.1 * t, -0.1}; }

TEST(Yaw, FollowVelocityJetsMatchTimeDifferences) {
  const FollowVelocityOptions options;
  const auto psiAt = [&](double t) { return followVelocityPsi(flightAt(t), fallbackAt(t), options); };
  bool saw_blend = false, saw_follow = false;
  for (double t = 0.05; t < 3.0; t += 0.01) {
    const double speed = flightAt(t).v_W.head<2>().norm();
    saw_blend |= speed > options.blend_start_speed_m_s && speed < options.full_follow_speed_m_s;
    saw_follow |= speed > options.full_follow_speed_m_s;
    const auto diff = [&](auto member) {
      const auto central = [&](double h) { return (member(psiAt(t + h)) - member(psiAt(t - h))) / (2 * h); };
      return (4.0 * central(kFdStepS / 2) - central(kFdStepS)) / 3.0;
    };
    const TimeJet<double> j = psiAt(t);
    EXPECT_NEAR(j.d1, diff([](const TimeJet<double>& p) { return p.v; }), kFdRelTol * (1 + std::abs(j.d1)))
        << "t " << t;
    EXPECT_NEAR(j.d2, diff([](const TimeJet<double>& p) { return p.d1; }), kFdRelTol * (1 + std::abs(j.d2)))
        << "t " << t;
    EXPECT_TRUE(std::isfinite(j.v) && std::isfinite(j.d1) && std::isfinite(j.d2));
  }
  EXPECT_TRUE(saw_blend);
  EXPECT_TRUE(saw_follow);
}

TEST(Yaw, FollowVelocityAtRestIsTheFallbackAndAlongVelocityWhenFast) {
  const FollowVelocityOptions options;
  FlatOutputs hover;  // at rest, level
  const TimeJet<double> f{0.7, 0.1, -0.2};
  const TimeJet<double> psi = followVelocityPsi(hover, f, options);
  EXPECT_DOUBLE_EQ(psi.v, 0.7);
  EXPECT_DOUBLE_EQ(psi.d1, 0.1);
  EXPECT_DOUBLE_EQ(psi.d2, -0.2);
  FlatOutputs cruise;
  cruise.v_W = Vec3(-2.0, -2.0, 0.0);  // level flight towards -135 deg
  const TimeJet<double> along = followVelocityPsi(cruise, f, options);
  EXPECT_NEAR(wrapAngle(along.v + 3 * kPi / 4), 0.0, kAngleTol);
  EXPECT_NEAR(along.d1, 0.0, kAngleTol);
}

}  // namespace
}  // namespace flemc
