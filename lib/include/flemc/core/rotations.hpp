#pragma once
// Attitude parameterisations and conversions, all in one place.
//
// The report's Euler sequence: R_WB = Rx(phi) * Ry(theta) * Rz(psi), angles [phi, theta, psi]
// ("XYZ" below). Its thrust direction R e3 = [s_theta, -s_phi c_theta, c_phi c_theta] does not
// depend on psi. This psi is NOT the yaw of the ZYX (yaw-pitch-roll) sequence used by PX4 and
// ROS, R = Rz(yaw) * Ry(pitch) * Rx(roll); convert with the functions here.
// Quaternions are Eigen's (stored x, y, z, w); the *Wxyz helpers give the (w, x, y, z) order
// used in every flemc file format.

#include "flemc/core/types.hpp"

namespace flemc {

/// Cosine of theta below which the XYZ sequence is treated as singular (gimbal lock,
/// |theta| = pi/2): the Euler-rate matrix A is not defined there.
inline constexpr double kEulerSingularCos = 1e-9;

/// R = Rx(phi) Ry(theta) Rz(psi) from xyz = [phi, theta, psi] [rad].
Mat3 rotationFromEulerXyz(const Vec3& xyz);

/// Inverse of rotationFromEulerXyz with theta in [-pi/2, pi/2], phi and psi in (-pi, pi].
/// At gimbal lock (|cos theta| < kEulerSingularCos) psi is set to 0 and phi absorbs the rest,
/// so the returned angles still reproduce R; `singular` tells the caller.
struct EulerXyzResult {
  Vec3 xyz = Vec3::Zero();
  bool singular = false;
};
EulerXyzResult eulerXyzFromRotation(const Mat3& R);

/// The report's A(theta): d/dt [phi, theta, psi] = A * w_B. Defined for |theta| < pi/2; the caller
/// checks the domain (this function does not).
Mat3 eulerXyzRateMatrix(const Vec3& xyz);

/// R = Rz(yaw) Ry(pitch) Rx(roll) from zyx = [roll, pitch, yaw] [rad] (PX4/ROS convention).
Mat3 rotationFromEulerZyx(const Vec3& roll_pitch_yaw);
/// Inverse of rotationFromEulerZyx; at gimbal lock (|pitch| = pi/2) roll is set to 0.
struct EulerZyxResult {
  Vec3 roll_pitch_yaw = Vec3::Zero();
  bool singular = false;
};
EulerZyxResult eulerZyxFromRotation(const Mat3& R);

/// Unit quaternion from/to (w, x, y, z) as stored in files.
Quat quaternionFromWxyz(const Vec4& wxyz);
Vec4 wxyzFromQuaternion(const Quat& q);

/// Skew-symmetric matrix S(w) with S(w) v = w x v.
Mat3 skew(const Vec3& w);

/// Elementary rotations about x, y, z by angle [rad].
Mat3 rotationX(double angle);
Mat3 rotationY(double angle);
Mat3 rotationZ(double angle);

}  // namespace flemc
