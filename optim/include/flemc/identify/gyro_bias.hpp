#pragma once
// Constant gyro bias b [rad/s] from attitude increments: over each window [t_b, t_e] of an
// airborne segment, the gyro (w - b) integrated on SO(3) must carry R_b to the logged R_e.
// The increments are preintegrated (a rotation per sample interval, one RK4 step on the
// quaternion along the cubic through the neighbouring rates), and the bias enters to first
// order through the preintegration Jacobian A = sum_i P(i+1 -> e)^T J_r(phi_i) h_i:
//   log(P(0)^T R_b^T R_e) = -A b.
// Summing the rates instead (log(R_b^T R_e) = sum (w - b) h) is exact only for rotations
// about a fixed axis: under simultaneous roll and pitch (coning) it leaves a spurious yaw
// bias, which the rotational fit turns into an inertia error of several of its sigmas.

#include <cstddef>

#include "flemc/identify/identification_data.hpp"

namespace flemc {

struct GyroBiasEstimate {
  bool fitted = false;          ///< false: fewer than three windows, or no attitude
  Vec3 bias_radps = Vec3::Zero();
  Vec3 std_radps = Vec3::Zero();  ///< from the scatter of the per-window estimates
  std::size_t windows = 0;
};

/// Least squares over windows of `window_s` seconds (each at least two samples) on the airborne
/// segments of `data`, which needs body rates and attitude.
GyroBiasEstimate estimateGyroBias(const IdentificationData& data, double window_s);

/// Body rate [rad/s] a fraction in [0, 1] of the way from sample k to k+1: the cubic through the
/// rates at k-1 .. k+2 where all four are airborne, else the straight line from k to k+1.
Vec3 bodyRateBetween(const IdentificationData& data, std::size_t k, double fraction);

/// exp: SO(3) of a rotation vector [rad]; and its right Jacobian (d exp(phi + d) =
/// exp(phi) exp(J_r(phi) d) to first order). Exposed for the tests.
Mat3 rotationOf(const Vec3& phi);
Mat3 rightJacobianSO3(const Vec3& phi);

}  // namespace flemc
