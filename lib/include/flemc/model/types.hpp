#pragma once
// Fixed-size linear-algebra aliases and physical constants shared by all of flemc.
// Conventions (DESIGN.md): SI units, world frame W with z up, body frame B with z along thrust.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace flemc {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using RowVec3 = Eigen::RowVector3d;
using Quat = Eigen::Quaterniond;

/// Scalar-generic fixed-size aliases for the templated math (e.g. a forward-mode dual number).
template <typename Scalar>
using Vec3T = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar>
using RowVec3T = Eigen::Matrix<Scalar, 1, 3>;
template <typename Scalar>
using Mat3T = Eigen::Matrix<Scalar, 3, 3>;

/// Standard gravity magnitude [m/s^2] (the report's g = [0 0 9.81]^T).
inline constexpr double kGravity = 9.81;

/// Gravity acceleration acting on the vehicle, expressed in W [m/s^2]: g_W = [0, 0, -9.81].
inline Vec3 gravityW() { return {0.0, 0.0, -kGravity}; }

}  // namespace flemc
