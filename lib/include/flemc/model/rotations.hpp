#pragma once
// Attitude parameterisations and conversions, all in one place.
//
// The report's Euler sequence: R_WB = Rx(phi) * Ry(theta) * Rz(psi), angles [phi, theta, psi]
// ("XYZ" below). Its thrust direction R e3 = [s_theta, -s_phi c_theta, c_phi c_theta] does not
// depend on psi. This psi is NOT the yaw of the ZYX (yaw-pitch-roll) sequence used by PX4 and
// ROS, R = Rz(yaw) * Ry(pitch) * Rx(roll); convert with the functions here.
// Quaternions are Eigen's (stored x, y, z, w); the *Wxyz helpers give the (w, x, y, z) order
// used in every flemc file format.

#include <cmath>
#include <numbers>

#include "flemc/model/types.hpp"

namespace flemc {

/// Sines and cosines of the report's XYZ angles [phi, theta, psi]. The templated FL math works
/// from these so that callers who know them exactly (the flat map gets them from the thrust
/// direction) need no inverse trigonometry. Works for any Eigen-compatible scalar.
template <typename Scalar>
struct EulerXyzTrigT {
  Scalar s_phi = Scalar(0), c_phi = Scalar(1);
  Scalar s_theta = Scalar(0), c_theta = Scalar(1);
  Scalar s_psi = Scalar(0), c_psi = Scalar(1);
};

template <typename Scalar>
EulerXyzTrigT<Scalar> eulerXyzTrig(const Vec3T<Scalar>& xyz) {
  using std::cos;
  using std::sin;
  return {sin(xyz[0]), cos(xyz[0]), sin(xyz[1]), cos(xyz[1]), sin(xyz[2]), cos(xyz[2])};
}

/// R_WB = Rx(phi) Ry(theta) Rz(psi) written out from the sines and cosines.
template <typename Scalar>
Mat3T<Scalar> rotationFromEulerXyzTrig(const EulerXyzTrigT<Scalar>& t) {
  Mat3T<Scalar> R;
  R(0, 0) = t.c_theta * t.c_psi;
  R(0, 1) = -t.c_theta * t.s_psi;
  R(0, 2) = t.s_theta;
  R(1, 0) = t.c_phi * t.s_psi + t.s_phi * t.s_theta * t.c_psi;
  R(1, 1) = t.c_phi * t.c_psi - t.s_phi * t.s_theta * t.s_psi;
  R(1, 2) = -t.s_phi * t.c_theta;
  R(2, 0) = t.s_phi * t.s_psi - t.c_phi * t.s_theta * t.c_psi;
  R(2, 1) = t.s_phi * t.c_psi + t.c_phi * t.s_theta * t.s_psi;
  R(2, 2) = t.c_phi * t.c_theta;
  return R;
}

/// Cosine of theta below which the XYZ sequence is treated as singular (gimbal lock,
/// |theta| = pi/2): the Euler-rate matrix A is not defined there.
inline constexpr double kEulerSingularCos = 1e-9;

/// R = Rx(phi) Ry(theta) Rz(psi) from xyz = [phi, theta, psi] [rad].
Mat3 rotationFromEulerXyz(const Vec3& xyz);

/// Inverse of rotationFromEulerXyz with theta in [-pi/2, pi/2], phi and psi in [-pi, pi].
/// At gimbal lock (cos theta < kEulerSingularCos) psi is set to 0 and phi absorbs the rest,
/// so the returned angles still reproduce R (to O(cos theta)); `singular` tells the caller.
/// Near the lock phi and psi are individually ill-conditioned (their sum or difference is not):
/// R entries of size cos(theta) carry round-off ~1e-16, so expect ~1e-16 / cos(theta) rad.
/// `trig` holds the sines and cosines of xyz, read off R where it can (off the lock: s_theta =
/// R(0,2), c_theta = |(R(0,0), R(0,1))|, s_phi = -R(1,2) / c_theta, c_phi = R(2,2) / c_theta,
/// s_psi = -R(0,1) / c_theta, c_psi = R(0,0) / c_theta): eulerXyzTrig(xyz) to round-off without
/// its six sin/cos calls. At the lock they are those of the returned angles.
struct EulerXyzResult {
  Vec3 xyz = Vec3::Zero();
  EulerXyzTrigT<double> trig;
  bool singular = false;
};
EulerXyzResult eulerXyzFromRotation(const Mat3& R);

/// psi of R off the gimbal lock: R(0,1) = -c_theta s_psi, R(0,0) = c_theta c_psi with c_theta > 0
/// (inside the FL domain), so psi = atan2(-R(0,1), R(0,0)), eulerXyzFromRotation's xyz[2] there.
double headingXyz(const Mat3& R);

/// The heading psi = xyz[2] and the trig of eulerXyzFromRotation (the same numbers), without the
/// atan2 of phi and theta: what a controller holding R needs (the FL domain is decided by the
/// cosines, the rest of the attitude enters only through trig).
struct HeadingTrigResult {
  double psi = 0.0;  ///< [rad], in [-pi, pi]
  EulerXyzTrigT<double> trig;
  bool singular = false;
};
HeadingTrigResult headingTrigFromRotation(const Mat3& R);

/// The report's A(theta): d/dt [phi, theta, psi] = A * w_B. Defined for |theta| < pi/2; the caller
/// checks the domain (this function does not).
Mat3 eulerXyzRateMatrix(const Vec3& xyz);
/// The same from the sines and cosines (trig = eulerXyzTrig(xyz)) when the caller has them.
Mat3 eulerXyzRateMatrix(const EulerXyzTrigT<double>& trig);

/// Angle mapped to [-pi, pi]: std::remainder(angle, 2 pi) (planners/yaw.hpp's wrapAngle maps to
/// (-pi, pi] instead). An angle already in [-pi, pi] is its own remainder (exactly: the quotient
/// rounds to 0, ties to even), so it skips the library call, which costs tens of ns.
inline double remainderTwoPi(double angle_rad) {
  return std::abs(angle_rad) <= std::numbers::pi
             ? angle_rad
             : std::remainder(angle_rad, 2.0 * std::numbers::pi);
}

/// Sines and cosines of xyz + delta from those of xyz (trig = eulerXyzTrig(xyz)) by the angle
/// sums; sin and cos of each small delta by their Taylor series (exact to round-off for
/// |delta| <= kSmallAngleSeriesMax), of a larger one by std::sin / std::cos. eulerXyzTrig(xyz +
/// delta) to a few ulps, for a step of an attitude that is not worth six library calls.
EulerXyzTrigT<double> eulerXyzTrigAfterStep(const EulerXyzTrigT<double>& trig, const Vec3& delta);

/// Largest |angle| whose sine and cosine come from the Taylor series (smallAngleSincCos): the
/// first omitted terms, angle^11/11! and angle^10/10!, stay below 1e-19, far under half an ulp.
inline constexpr double kSmallAngleSeriesMax = 0.05;

/// sin(angle) / angle and cos(angle) from angle^2 by the Taylor series to angle^8 (sin to
/// angle^9). For |angle| <= kSmallAngleSeriesMax; no library call, no square root.
struct SincCos {
  double sinc = 1.0;  ///< sin(angle) / angle
  double c = 1.0;
};
inline SincCos smallAngleSincCos(double angle2) {
  // Horner in angle^2 with the coefficients +-1/k! (multiplications only: a division costs
  // several multiplications' latency).
  constexpr double kInv3 = 1.0 / 6.0, kInv5 = 1.0 / 120.0, kInv7 = 1.0 / 5040.0,
                   kInv9 = 1.0 / 362880.0;
  constexpr double kInv2 = 1.0 / 2.0, kInv4 = 1.0 / 24.0, kInv6 = 1.0 / 720.0,
                   kInv8 = 1.0 / 40320.0;
  const double a2 = angle2;
  return {1.0 + a2 * (-kInv3 + a2 * (kInv5 + a2 * (-kInv7 + a2 * kInv9))),
          1.0 + a2 * (-kInv2 + a2 * (kInv4 + a2 * (-kInv6 + a2 * kInv8)))};
}

/// The unit quaternion of the rotation vector phi (angle |phi| about phi / |phi|), exact at
/// phi = 0; for |phi| / 2 <= kSmallAngleSeriesMax from the series (no sqrt, sin or cos).
Quat quaternionFromRotationVector(const Vec3& phi);

/// R = Rz(yaw) Ry(pitch) Rx(roll) from zyx = [roll, pitch, yaw] [rad] (PX4/ROS convention).
Mat3 rotationFromEulerZyx(const Vec3& roll_pitch_yaw);
/// Inverse of rotationFromEulerZyx with pitch in [-pi/2, pi/2], roll and yaw in [-pi, pi]; at
/// gimbal lock (cos pitch < kEulerSingularCos) roll is set to 0 and yaw absorbs the rest.
struct EulerZyxResult {
  Vec3 roll_pitch_yaw = Vec3::Zero();
  bool singular = false;
};
EulerZyxResult eulerZyxFromRotation(const Mat3& R);

/// Unit quaternion from (w, x, y, z) as stored in files. The input is normalised; a zero,
/// NaN or infinite input throws std::invalid_argument (it is user data).
Quat quaternionFromWxyz(const Vec4& wxyz);
/// (w, x, y, z) of q, normalised, with the sign fixed so that q and -q (the same rotation) give
/// the same answer: w > 0, or w == 0 and the first non-zero of x, y, z positive.
Vec4 wxyzFromQuaternion(const Quat& q);
/// Shortcuts through the quaternion: R from (w, x, y, z) and (w, x, y, z) (sign as above) from R.
Mat3 rotationFromWxyz(const Vec4& wxyz);
Vec4 wxyzFromRotation(const Mat3& R);

/// Skew-symmetric matrix S(w) with S(w) v = w x v.
Mat3 skew(const Vec3& w);

/// Elementary rotations about x, y, z by angle [rad].
Mat3 rotationX(double angle);
Mat3 rotationY(double angle);
Mat3 rotationZ(double angle);

}  // namespace flemc
