#pragma once
// The one place where PX4's frames meet flemc's (DESIGN.md: world z up, body z along thrust).
//
//   PX4 world: local NED (x north, y east, z down).    flemc world W: x north, y west, z up.
//   PX4 body:  FRD (x forward, y right, z down).         flemc body B:  FLU (x forward, y left, z up).
//
// Both changes are the same proper rotation S = diag(1, -1, -1) (pi about x), an involution
// (S = S^T = S^-1), so every function here is its own inverse:
//   vectors:   p_W = S p_NED,  v_W = S v_NED,  w_B = S w_FRD,  f_B = S f_FRD;
//   attitude:  R_WB = S R_NED_FRD S, i.e. the quaternion (w, x, y, z) -> (w, x, -y, -z);
//   yaw:       the ZYX yaw about z up is the negative of PX4's heading (north through east).
// x north is kept (rather than ENU's x east) so the two frames share the x axis and a yaw
// changes sign only.

#include "flemc/model/types.hpp"

namespace flemc {

/// Components of S = diag(1, -1, -1).
inline Vec3 flipYZ(const Vec3& v) { return {v.x(), -v.y(), -v.z()}; }

/// A world vector (position, velocity, acceleration) from NED to flemc's W (and back).
inline Vec3 worldFromNed(const Vec3& v_ned) { return flipYZ(v_ned); }
inline Vec3 nedFromWorld(const Vec3& v_w) { return flipYZ(v_w); }

/// A body vector (rate, specific force) from FRD to flemc's FLU body frame (and back).
inline Vec3 bodyFromFrd(const Vec3& v_frd) { return flipYZ(v_frd); }
inline Vec3 frdFromBody(const Vec3& v_b) { return flipYZ(v_b); }

/// Attitude quaternion (w, x, y, z) of R_NED_FRD (PX4 vehicle_attitude.q) to that of R_WB.
inline Vec4 attitudeWxyzFromNedFrd(const Vec4& q_ned_frd) {
  return {q_ned_frd[0], q_ned_frd[1], -q_ned_frd[2], -q_ned_frd[3]};
}
inline Vec4 nedFrdWxyzFromAttitude(const Vec4& q_wb) { return attitudeWxyzFromNedFrd(q_wb); }

/// Heading: PX4's yaw (about down, from north towards east) to the ZYX yaw about up in W.
inline double yawWorldFromNed(double yaw_ned_rad) { return -yaw_ned_rad; }

}  // namespace flemc
