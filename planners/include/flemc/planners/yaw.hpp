#pragma once
// Yaw planning. flemc's yaw flat output is the report's psi (R_WB = Rx(phi) Ry(theta) Rz(psi)),
// not the ZYX yaw of PX4/ROS. The modes:
//   constant         psi(t) = value (a polynomial of degree 0 in every segment);
//   waypoints        psi through one value per waypoint, unwrapped so that every step turns the
//                    short way (|step| <= pi), by a minimum-derivative polynomial (default
//                    minimum jerk);
//   follow_velocity  the nose (x_B projected on the horizontal plane, i.e. the ZYX yaw) points
//                    along the horizontal velocity, converted to psi with the tilt of the thrust
//                    direction at that instant. Near hover the heading blends into a fallback
//                    heading (a minimum-jerk polynomial through the headings of the horizontal
//                    chords between waypoints): below blend_start_speed the nose follows the
//                    fallback only, above full_follow_speed the velocity only, with a C^4
//                    polynomial blend between, so psi, psi_rate and psi_acc stay continuous
//                    (psi C^4 in the blend) and finite at rest.
// Here "heading" always means the ZYX yaw (nose direction) and "psi" the report's angle.

#include <numbers>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "flemc/model/types.hpp"
#include "flemc/planners/time_jet.hpp"

namespace flemc {

enum class YawMode { kConstant, kWaypoints, kFollowVelocity };

/// Wraps an angle to (-pi, pi].
double wrapAngle(double angle_rad);

/// Per-waypoint angles unwrapped so that every step is the short way: out[0] = in[0],
/// out[i] - out[i-1] = wrapAngle(in[i] - in[i-1]).
std::vector<double> unwrapShortWay(std::span<const double> angles_rad);

/// Horizontal chords shorter than this carry no direction [m].
inline constexpr double kMinHeadingChordM = 1e-6;

/// Fallback headings (ZYX yaw) at the waypoints for follow_velocity: the direction of the
/// horizontal chord leaving the waypoint (the arriving one at the last waypoint; the bisector
/// of both at interior waypoints), inheriting the neighbour's where a chord is vertical, and
/// `default_heading_rad` when no chord has a horizontal direction. Unwrapped the short way.
std::vector<double> chordHeadings(const Eigen::Matrix3Xd& waypoints_W, double default_heading_rad);

/// Squared norm of the blended heading vector below which its direction is undefined.
inline constexpr double kMinHeadingVectorNorm2 = 1e-12;

/// Blend speeds of follow_velocity [m/s]: the documented near-hover threshold.
struct FollowVelocityOptions {
  double blend_start_speed_m_s = 0.2;  ///< below: fallback heading only
  double full_follow_speed_m_s = 1.0;  ///< above: velocity heading only
  void validate() const;               ///< 0 <= start < full
};

/// Plain value of a scalar (double, or a dual with a public `v`).
inline double valueOfScalar(double x) { return x; }
template <typename S>
double valueOfScalar(const S& x) {
  return x.v;
}

/// Adds the multiple of 2 pi to `angle` that brings it within pi of `reference` (values only:
/// the derivatives are unchanged).
template <typename S>
TimeJet<S> unwrapNear(TimeJet<S> angle, const S& reference) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double diff = static_cast<double>(valueOfScalar(angle.v - reference));
  const double shift = -kTwoPi * std::floor((diff + std::numbers::pi) / kTwoPi);
  angle.v = angle.v + S(shift);
  return angle;
}

/// psi (report XYZ) whose nose heading (ZYX yaw) is `heading`, at the attitude whose thrust
/// direction is n = (a - g_W)/|a - g_W|: psi = atan2((1 - n_x^2) sin y + n_x n_y cos y, n_z cos y).
/// Derivatives through jerk and snap. Result unwrapped within pi of the heading.
template <typename S>
TimeJet<S> psiFromNoseHeading(const TimeJet<S>& heading, const Vec3T<S>& a_W, const Vec3T<S>& jerk_W,
                              const Vec3T<S>& snap_W) {
  TimeJet<S> t[3];
  for (int i = 0; i < 3; ++i) t[i] = {a_W[i] - S(gravityW()[i]), jerk_W[i], snap_W[i]};
  const TimeJet<S> zeta = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  const TimeJet<S> nx = t[0] / zeta, ny = t[1] / zeta, nz = t[2] / zeta;
  const TimeJet<S> sy = sin(heading), cy = cos(heading);
  const TimeJet<S> one = TimeJet<S>::constant(S(1.0));
  const TimeJet<S> psi = atan2((one - nx * nx) * sy + nx * ny * cy, nz * cy);
  return unwrapNear(psi, heading.v);
}

/// Nose heading (ZYX yaw) of follow_velocity from the velocity jet (v, a, jerk) and the fallback
/// heading jet, unwrapped within pi of the fallback.
template <typename S>
TimeJet<S> followVelocityHeading(const Vec3T<S>& v_W, const Vec3T<S>& a_W, const Vec3T<S>& jerk_W,
                                 const TimeJet<S>& fallback, const FollowVelocityOptions& options) {
  const TimeJet<S> vx{v_W[0], a_W[0], jerk_W[0]};
  const TimeJet<S> vy{v_W[1], a_W[1], jerk_W[1]};
  const S speed2 = vx.v * vx.v + vy.v * vy.v;
  const double lo = options.blend_start_speed_m_s;
  if (valueOfScalar(speed2) <= lo * lo) return fallback;
  const TimeJet<S> speed = sqrt(vx * vx + vy * vy);
  const double width = options.full_follow_speed_m_s - lo;
  const TimeJet<S> x = (1.0 / width) * (speed - TimeJet<S>::constant(S(lo)));
  const TimeJet<S> alpha = smoothstep9(x);
  const TimeJet<S> beta = TimeJet<S>::constant(S(1.0)) - alpha;
  const TimeJet<S> hx = alpha * (vx / speed) + beta * cos(fallback);
  const TimeJet<S> hy = alpha * (vy / speed) + beta * sin(fallback);
  // h = 0 needs the velocity exactly opposite the fallback at alpha = 1/2: keep the fallback.
  if (valueOfScalar(hx.v * hx.v + hy.v * hy.v) < kMinHeadingVectorNorm2) return fallback;
  return unwrapNear(atan2(hy, hx), fallback.v);
}

}  // namespace flemc
