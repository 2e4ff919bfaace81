// Rotations: XYZ (report) and ZYX Euler angles, quaternions, skew, and A(theta).
#include "flemc/model/rotations.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace flemc {
namespace {

using std::numbers::pi;

/// Round-off on compositions of a few 3x3 rotations with O(1) entries: ~10 ulps.
constexpr double kRotationTol = 1e-13;
/// Angles recovered by atan2 from O(1) matrix entries: a few ulps of pi.
constexpr double kAngleTol = 1e-12;
/// Near gimbal lock phi and psi come from R entries of size cos(theta) ~ 1e-8 whose round-off is
/// ~1e-16 (cos of a double near pi/2 is only accurate to ~1e-16 absolute): 1e-8 relative, so
/// ~1e-8 rad; 1e-7 leaves a factor of 10.
constexpr double kNearLockAngleTol = 1e-7;
/// Inside the singular band the reconstruction drops psi, an O(cos theta) = O(1e-9) effect.
constexpr double kSingularReconstructionTol = 10 * kEulerSingularCos;
/// Central differences of the Euler angles with step h = 1e-5 s: truncation h^2/6 * angle''' with
/// angle''' = O(10^2) rad/s^3 gives ~2e-9, round-off 1e-16/h ~ 1e-11 rad/s.
constexpr double kRateFdTol = 1e-7;
constexpr double kRateFdStep_s = 1e-5;

double wrapToPi(double a) { return std::remainder(a, 2.0 * pi); }

TEST(Rotations, RemainderTwoPiIsTheLibraryRemainder) {
  // The fast path (|angle| <= pi returned as is) against the library call, bit for bit, at the
  // boundaries, just past them, and far out.
  const double inf = std::numeric_limits<double>::infinity();
  for (const double a : {0.0, -0.0, 1e-300, 0.5, -3.0, pi, -pi, std::nextafter(pi, 4.0),
                         std::nextafter(-pi, -4.0), 2.0 * pi, 3.5, -7.0, 1e6, -123456.789}) {
    const double expected = std::remainder(a, 2.0 * pi);
    EXPECT_EQ(remainderTwoPi(a), expected) << a;
    EXPECT_EQ(std::signbit(remainderTwoPi(a)), std::signbit(expected)) << a;
  }
  EXPECT_TRUE(std::isnan(remainderTwoPi(std::nan(""))));
  EXPECT_TRUE(std::isnan(remainderTwoPi(inf)));
}

TEST(Rotations, ElementaryRotationsAreRightHanded) {
  // A rotation by +90 deg about x takes y to z, about y takes z to x, about z takes x to y.
  EXPECT_TRUE((rotationX(pi / 2) * Vec3::UnitY()).isApprox(Vec3::UnitZ(), kRotationTol));
  EXPECT_TRUE((rotationY(pi / 2) * Vec3::UnitZ()).isApprox(Vec3::UnitX(), kRotationTol));
  EXPECT_TRUE((rotationZ(pi / 2) * Vec3::UnitX()).isApprox(Vec3::UnitY(), kRotationTol));
}

TEST(Rotations, XyzIsRxRyRzAndThrustDirectionIgnoresPsi) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 xyz(angle(rng), angle(rng) / 2, angle(rng));
    const Mat3 R = rotationFromEulerXyz(xyz);
    EXPECT_LT((R - rotationX(xyz[0]) * rotationY(xyz[1]) * rotationZ(xyz[2])).norm(), kRotationTol);
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), kRotationTol);
    EXPECT_NEAR(R.determinant(), 1.0, kRotationTol);
    const double s_phi = std::sin(xyz[0]), c_phi = std::cos(xyz[0]);
    const double s_th = std::sin(xyz[1]), c_th = std::cos(xyz[1]);
    const Vec3 n(s_th, -s_phi * c_th, c_phi * c_th);  // DESIGN.md: R e3
    EXPECT_LT((R.col(2) - n).norm(), kRotationTol);
  }
}

TEST(Rotations, XyzRoundTripRandomAngles) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> full(-pi, pi);
  std::uniform_real_distribution<double> half(-pi / 2 + 1e-3, pi / 2 - 1e-3);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 xyz(full(rng), half(rng), full(rng));
    const EulerXyzResult back = eulerXyzFromRotation(rotationFromEulerXyz(xyz));
    ASSERT_FALSE(back.singular);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(wrapToPi(back.xyz[k] - xyz[k]), 0.0, kAngleTol) << "angle " << k;
    }
  }
}

TEST(Rotations, XyzRoundTripRandomRotations) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 1000; ++i) {
    const Vec4 wxyz(normal(rng), normal(rng), normal(rng), normal(rng));
    const Mat3 R = rotationFromWxyz(wxyz);
    const EulerXyzResult e = eulerXyzFromRotation(R);
    EXPECT_LT((rotationFromEulerXyz(e.xyz) - R).norm(), kRotationTol);
    EXPECT_LE(std::abs(e.xyz[1]), pi / 2);
    EXPECT_LE(std::abs(e.xyz[0]), pi);
    EXPECT_LE(std::abs(e.xyz[2]), pi);
  }
}

// The controller's cheaper read of R: the same heading and trig, bit for bit, on and off the lock.
TEST(Rotations, HeadingTrigIsEulerXyzWithoutPhiAndTheta) {
  std::mt19937_64 rng(14);
  std::normal_distribution<double> normal;
  const auto expectSame = [](const Mat3& R) {
    const EulerXyzResult e = eulerXyzFromRotation(R);
    const HeadingTrigResult h = headingTrigFromRotation(R);
    EXPECT_EQ(h.psi, e.xyz[2]);
    EXPECT_EQ(h.singular, e.singular);
    EXPECT_EQ(h.trig.s_phi, e.trig.s_phi);
    EXPECT_EQ(h.trig.c_phi, e.trig.c_phi);
    EXPECT_EQ(h.trig.s_theta, e.trig.s_theta);
    EXPECT_EQ(h.trig.c_theta, e.trig.c_theta);
    EXPECT_EQ(h.trig.s_psi, e.trig.s_psi);
    EXPECT_EQ(h.trig.c_psi, e.trig.c_psi);
  };
  for (int i = 0; i < 1000; ++i) {
    expectSame(rotationFromWxyz(Vec4(normal(rng), normal(rng), normal(rng), normal(rng))));
  }
  for (const double theta : {pi / 2, -pi / 2}) {
    const Mat3 lock = rotationFromEulerXyz(Vec3(0.3, theta, -0.4));
    ASSERT_TRUE(headingTrigFromRotation(lock).singular);
    expectSame(lock);
  }
}

TEST(Rotations, XyzNearAndAtGimbalLock) {
  const std::array<double, 2> signs{1.0, -1.0};
  for (const double sign : signs) {
    // 1e-8 rad from the lock: not singular, R reproduced, angles to the conditioning limit.
    const Vec3 near(0.3, sign * (pi / 2 - 1e-8), -0.7);
    const Mat3 R_near = rotationFromEulerXyz(near);
    const EulerXyzResult e_near = eulerXyzFromRotation(R_near);
    EXPECT_FALSE(e_near.singular);
    EXPECT_LT((rotationFromEulerXyz(e_near.xyz) - R_near).norm(), kRotationTol);
    EXPECT_NEAR(e_near.xyz[1], near[1], kAngleTol);
    EXPECT_NEAR(e_near.xyz[0], near[0], kNearLockAngleTol);
    EXPECT_NEAR(e_near.xyz[2], near[2], kNearLockAngleTol);

    // Exactly at the lock (and 0.1 kEulerSingularCos from it, inside the singular band):
    // psi = 0 reported, phi absorbs phi +- psi, R reproduced.
    const std::array<double, 2> offsets{0.0, 0.1 * kEulerSingularCos};
    for (const double offset : offsets) {
      const Vec3 at(0.3, sign * (pi / 2 - offset), -0.7);
      const Mat3 R_at = rotationFromEulerXyz(at);
      const EulerXyzResult e_at = eulerXyzFromRotation(R_at);
      EXPECT_TRUE(e_at.singular);
      EXPECT_EQ(e_at.xyz[2], 0.0);
      EXPECT_NEAR(e_at.xyz[1], sign * pi / 2, kSingularReconstructionTol);
      EXPECT_LT((rotationFromEulerXyz(e_at.xyz) - R_at).norm(), kSingularReconstructionTol);
      // At theta = +pi/2 only phi + psi is observable, at -pi/2 only phi - psi.
      EXPECT_NEAR(wrapToPi(e_at.xyz[0] - (at[0] + sign * at[2])), 0.0, kSingularReconstructionTol);
    }
  }
}

/// Sines and cosines read off R divide entries with round-off ~1e-16 by c_theta >= 1e-3: 1e-13,
/// with a factor of 10 for the entries' own error.
constexpr double kTrigFromRotationTol = 1e-12;
constexpr double kMinTestCosTheta = 1e-3;
/// The series and the angle sums are a few roundings each on O(1) numbers: 8 ulps of 1.
constexpr double kSeriesTol = 8 * std::numeric_limits<double>::epsilon();

void expectTrigNear(const EulerXyzTrigT<double>& a, const EulerXyzTrigT<double>& b, double tol,
                    const std::string& what) {
  EXPECT_NEAR(a.s_phi, b.s_phi, tol) << what;
  EXPECT_NEAR(a.c_phi, b.c_phi, tol) << what;
  EXPECT_NEAR(a.s_theta, b.s_theta, tol) << what;
  EXPECT_NEAR(a.c_theta, b.c_theta, tol) << what;
  EXPECT_NEAR(a.s_psi, b.s_psi, tol) << what;
  EXPECT_NEAR(a.c_psi, b.c_psi, tol) << what;
}

TEST(Rotations, XyzTrigFromRotationIsTheSinCosOfTheAngles) {
  // Random rotations: the sines and cosines read off R against std::sin / std::cos of the
  // angles recovered by atan2.
  std::mt19937_64 rng(17);
  std::normal_distribution<double> normal;
  int checked = 0;
  for (int i = 0; i < 1000; ++i) {
    const Mat3 R = rotationFromWxyz(Vec4(normal(rng), normal(rng), normal(rng), normal(rng)));
    const EulerXyzResult e = eulerXyzFromRotation(R);
    if (std::cos(e.xyz[1]) < kMinTestCosTheta) continue;
    ++checked;
    expectTrigNear(e.trig, eulerXyzTrig(e.xyz), kTrigFromRotationTol,
                   "sample " + std::to_string(i));
    EXPECT_LT((rotationFromEulerXyzTrig(e.trig) - R).norm(), kTrigFromRotationTol);
  }
  EXPECT_GT(checked, 900);
  // Near the lock phi and psi are as ill-conditioned as their angles; at the lock the trig is
  // exactly that of the returned angles.
  for (const double sign : {1.0, -1.0}) {
    const Vec3 near(0.3, sign * (pi / 2 - 1e-8), -0.7);
    const EulerXyzResult e_near = eulerXyzFromRotation(rotationFromEulerXyz(near));
    ASSERT_FALSE(e_near.singular);
    expectTrigNear(e_near.trig, eulerXyzTrig(near), kNearLockAngleTol, "near the lock");
    const EulerXyzResult e_at =
        eulerXyzFromRotation(rotationFromEulerXyz(Vec3(0.3, sign * pi / 2, -0.7)));
    ASSERT_TRUE(e_at.singular);
    const EulerXyzTrigT<double> expected = eulerXyzTrig(e_at.xyz);
    EXPECT_EQ(e_at.trig.s_phi, expected.s_phi);
    EXPECT_EQ(e_at.trig.c_phi, expected.c_phi);
    EXPECT_EQ(e_at.trig.s_theta, expected.s_theta);
    EXPECT_EQ(e_at.trig.c_theta, expected.c_theta);
    EXPECT_EQ(e_at.trig.s_psi, expected.s_psi);
    EXPECT_EQ(e_at.trig.c_psi, expected.c_psi);
  }
}

TEST(Rotations, SmallAngleSeriesIsTheLibrarySinCos) {
  // Over the whole series range, both ends and zero included, against std::sin / std::cos.
  constexpr int kSamples = 2001;
  for (int i = 0; i < kSamples; ++i) {
    const double a = kSmallAngleSeriesMax * (2.0 * i / (kSamples - 1) - 1.0);
    const SincCos series = smallAngleSincCos(a * a);
    EXPECT_NEAR(a * series.sinc, std::sin(a), kSeriesTol * std::abs(a)) << a;
    EXPECT_NEAR(series.c, std::cos(a), kSeriesTol) << a;
  }
  EXPECT_EQ(smallAngleSincCos(0.0).sinc, 1.0);
  EXPECT_EQ(smallAngleSincCos(0.0).c, 1.0);
}

TEST(Rotations, XyzTrigAfterStepIsTheTrigOfTheSum) {
  // Small steps (the series) and large ones (the library), of either sign.
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> full(-pi, pi);
  std::uniform_real_distribution<double> small(-kSmallAngleSeriesMax, kSmallAngleSeriesMax);
  std::uniform_real_distribution<double> large(-2.0, 2.0);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 xyz(full(rng), full(rng) / 2, full(rng));
    const Vec3 delta = i % 2 == 0 ? Vec3(small(rng), small(rng), small(rng))
                                  : Vec3(large(rng), small(rng), large(rng));
    expectTrigNear(eulerXyzTrigAfterStep(eulerXyzTrig(xyz), delta), eulerXyzTrig(Vec3(xyz + delta)),
                   kSeriesTol, "sample " + std::to_string(i));
  }
}

TEST(Rotations, QuaternionFromRotationVectorIsTheExponentialMap) {
  // Against Eigen's angle-axis quaternion, on both sides of the series threshold (|phi| / 2 =
  // kSmallAngleSeriesMax), and exactly the identity at zero.
  std::mt19937_64 rng(19);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 axis = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
    const double angle = 2.0 * kSmallAngleSeriesMax * (0.5 + i / 500.0);  // 0.05 .. 0.25 rad
    const Vec3 phi = angle * axis;
    const Quat q = quaternionFromRotationVector(phi);
    const Quat expected(Eigen::AngleAxisd(angle, axis));
    EXPECT_LT((q.coeffs() - expected.coeffs()).norm(), kSeriesTol) << angle;
    EXPECT_NEAR(q.norm(), 1.0, kSeriesTol) << angle;
  }
  const Quat identity = quaternionFromRotationVector(Vec3::Zero());
  EXPECT_EQ(identity.coeffs(), Quat::Identity().coeffs());
}

TEST(Rotations, ZyxRoundTripAndAgreementThroughR) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> full(-pi, pi);
  std::uniform_real_distribution<double> half(-pi / 2 + 1e-3, pi / 2 - 1e-3);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 rpy(full(rng), half(rng), full(rng));
    const Mat3 R = rotationFromEulerZyx(rpy);
    EXPECT_LT((R - rotationZ(rpy[2]) * rotationY(rpy[1]) * rotationX(rpy[0])).norm(),
              kRotationTol);
    const EulerZyxResult back = eulerZyxFromRotation(R);
    ASSERT_FALSE(back.singular);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(wrapToPi(back.roll_pitch_yaw[k] - rpy[k]), 0.0, kAngleTol) << "angle " << k;
    }
    // ZYX -> R -> XYZ -> R -> ZYX is the identity on the rotation.
    const EulerXyzResult xyz = eulerXyzFromRotation(R);
    const Mat3 R2 = rotationFromEulerXyz(xyz.xyz);
    EXPECT_LT((R2 - R).norm(), kRotationTol);
    const EulerZyxResult again = eulerZyxFromRotation(R2);
    EXPECT_LT((rotationFromEulerZyx(again.roll_pitch_yaw) - R).norm(), kRotationTol);
  }
}

TEST(Rotations, SingleAxisAnglesAgreeBetweenSequences) {
  // A pure rotation about one axis has the same angle in both sequences.
  const double a = 0.8;
  EXPECT_LT((eulerXyzFromRotation(rotationFromEulerZyx({a, 0, 0})).xyz - Vec3(a, 0, 0)).norm(),
            kAngleTol);
  EXPECT_LT((eulerXyzFromRotation(rotationFromEulerZyx({0, a, 0})).xyz - Vec3(0, a, 0)).norm(),
            kAngleTol);
  EXPECT_LT((eulerXyzFromRotation(rotationFromEulerZyx({0, 0, a})).xyz - Vec3(0, 0, a)).norm(),
            kAngleTol);
  // With roll and yaw together the two yaws differ: R = Rz(yaw) Rx(roll) != Rx(phi) Rz(psi).
  const Vec3 xyz = eulerXyzFromRotation(rotationFromEulerZyx({0.5, 0.0, 1.0})).xyz;
  EXPECT_GT(std::abs(xyz[2] - 1.0), 0.01);
}

TEST(Rotations, ZyxGimbalLock) {
  const std::array<double, 2> signs{1.0, -1.0};
  for (const double sign : signs) {
    const Vec3 rpy(0.4, sign * pi / 2, 1.1);
    const Mat3 R = rotationFromEulerZyx(rpy);
    const EulerZyxResult back = eulerZyxFromRotation(R);
    EXPECT_TRUE(back.singular);
    EXPECT_EQ(back.roll_pitch_yaw[0], 0.0);
    EXPECT_LT((rotationFromEulerZyx(back.roll_pitch_yaw) - R).norm(), kSingularReconstructionTol);
  }
}

TEST(Rotations, QuaternionConventionAndSign) {
  const double a = 0.9;
  // Eigen/Hamilton convention: (cos a/2, sin a/2 * axis) rotates by +a about the axis.
  EXPECT_LT((rotationFromWxyz({std::cos(a / 2), std::sin(a / 2), 0, 0}) - rotationX(a)).norm(),
            kRotationTol);
  EXPECT_LT((rotationFromWxyz({std::cos(a / 2), 0, std::sin(a / 2), 0}) - rotationY(a)).norm(),
            kRotationTol);
  EXPECT_LT((rotationFromWxyz({std::cos(a / 2), 0, 0, std::sin(a / 2)}) - rotationZ(a)).norm(),
            kRotationTol);

  std::mt19937_64 rng(15);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 500; ++i) {
    const Vec4 q(normal(rng), normal(rng), normal(rng), normal(rng));
    const Vec4 canonical = wxyzFromQuaternion(quaternionFromWxyz(q));
    // q and -q: same rotation, same canonical (w >= 0) representative, unit norm.
    EXPECT_LT((rotationFromWxyz(q) - rotationFromWxyz(-q)).norm(), kRotationTol);
    EXPECT_LT((wxyzFromQuaternion(quaternionFromWxyz(-q)) - canonical).norm(), kRotationTol);
    EXPECT_GE(canonical[0], 0.0);
    EXPECT_NEAR(canonical.norm(), 1.0, kRotationTol);
    EXPECT_LT((canonical - q.normalized() * (q[0] < 0 ? -1.0 : 1.0)).norm(), kRotationTol);
    // R -> wxyz -> R.
    const Mat3 R = rotationFromWxyz(q);
    EXPECT_LT((rotationFromWxyz(wxyzFromRotation(R)) - R).norm(), kRotationTol);
    EXPECT_LT((wxyzFromRotation(R) - canonical).norm(), kRotationTol);
    // Through Euler angles both ways.
    EXPECT_LT((wxyzFromRotation(rotationFromEulerXyz(eulerXyzFromRotation(R).xyz)) - canonical)
                  .norm(),
              kRotationTol);
  }
  // w == 0 (half-turn): the first non-zero of x, y, z is made positive.
  EXPECT_EQ(wxyzFromQuaternion(quaternionFromWxyz({0, -1, 0, 0})), Vec4(0, 1, 0, 0));
  EXPECT_EQ(wxyzFromQuaternion(quaternionFromWxyz({0, 0, -2, 0})), Vec4(0, 0, 1, 0));
}

TEST(Rotations, QuaternionRejectsInvalidInput) {
  EXPECT_THROW(quaternionFromWxyz(Vec4::Zero()), std::invalid_argument);
  EXPECT_THROW(quaternionFromWxyz(Vec4(std::nan(""), 0, 0, 1)), std::invalid_argument);
  EXPECT_THROW(quaternionFromWxyz(Vec4(INFINITY, 0, 0, 1)), std::invalid_argument);
}

TEST(Rotations, SkewIsTheCrossProduct) {
  const Vec3 w(0.3, -1.2, 2.5);
  const Vec3 v(-0.7, 0.4, 1.9);
  EXPECT_LT((skew(w) * v - w.cross(v)).norm(), kRotationTol);
  EXPECT_EQ(skew(w) + skew(w).transpose(), Mat3::Zero());  // exactly antisymmetric
}

TEST(Rotations, EulerRateMatrixMatchesFiniteDifferencesOfR) {
  // R(t) = R0 exp(S(w) t) solves R' = R S(w) for a constant body rate w. The Euler angles of
  // R(t) differentiated by central differences must equal A(theta) w.
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> full(-pi, pi);
  std::uniform_real_distribution<double> tilt(-1.4, 1.4);
  std::uniform_real_distribution<double> rate(-5.0, 5.0);
  for (int i = 0; i < 300; ++i) {
    const Vec3 xyz(full(rng), tilt(rng), full(rng));
    const Vec3 w(rate(rng), rate(rng), rate(rng));
    const Mat3 R0 = rotationFromEulerXyz(xyz);
    auto eulerAt = [&](double t) {
      const Mat3 R = R0 * Eigen::AngleAxisd(w.norm() * t, w.normalized()).toRotationMatrix();
      return eulerXyzFromRotation(R).xyz;
    };
    const Vec3 plus = eulerAt(kRateFdStep_s);
    const Vec3 minus = eulerAt(-kRateFdStep_s);
    Vec3 fd;
    for (int k = 0; k < 3; ++k) {
      fd[k] = wrapToPi(plus[k] - minus[k]) / (2 * kRateFdStep_s);
    }
    const Vec3 analytic = eulerXyzRateMatrix(xyz) * w;
    EXPECT_LT((fd - analytic).norm(), kRateFdTol * (1.0 + analytic.norm())) << "sample " << i;
  }
}

}  // namespace
}  // namespace flemc
