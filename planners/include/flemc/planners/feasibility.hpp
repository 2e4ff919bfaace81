#pragma once
// Dynamic limits of a plan and their evaluation at a sample of the trajectory, through the flat
// map: collective thrust zeta in [zeta_min, zeta_max] (rotor limits), body rates |w_xy| and
// |w_z|, tilt, speed, acceleration, and the angular-acceleration command u_B within the torque
// limits (|(J u_B)_i| <= tau_max_i). The values are generic in the scalar so the allocation
// solvers get exact gradients with ForwardDual; the check reports every limit with its margin.

#include <algorithm>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/model/flat_map_math.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/planners/trajectory.hpp"

namespace flemc {

/// Smallest collective thrust per unit mass a plan may command [m/s^2], even when the rotors
/// could idle lower: keeps the plan away from zeta = 0 where E is singular (det E = zeta^2).
inline constexpr double kPlanZetaFloor = 1.0;

struct DynamicLimits {
  double max_velocity_m_s = 5.0;        ///< |v| [m/s]
  double max_acceleration_m_s2 = 8.0;   ///< |a| [m/s^2]
  double max_tilt_rad = 0.7;            ///< angle between z_B and z_W, < pi/2 (inside D) [rad]
  double max_body_rate_xy_rad_s = 6.0;  ///< |(w_x, w_y)| [rad/s]
  double max_body_rate_z_rad_s = 3.0;   ///< |w_z| [rad/s]
  double min_zeta_m_s2 = kPlanZetaFloor;  ///< from the rotor limits (and kPlanZetaFloor)
  double max_zeta_m_s2 = 20.0;            ///< from the rotor limits [m/s^2]
  Vec3 max_torque_Nm = Vec3::Constant(1.0);  ///< |(J u_B)_i| [N m], Vehicle::torqueLimits()

  /// Kinematic limits as given, zeta and torque limits from the vehicle.
  static DynamicLimits forVehicle(const Vehicle& vehicle, double max_velocity_m_s,
                                  double max_acceleration_m_s2, double max_tilt_rad,
                                  double max_body_rate_xy_rad_s, double max_body_rate_z_rad_s);
  /// Throws std::invalid_argument naming the broken rule (all positive and finite, tilt < pi/2,
  /// zeta_min < g < zeta_max so that hovering is possible).
  void validate() const;
};

/// The constraint functions at one sample, in this order.
enum class LimitId {
  kZeta,         ///< zeta in [min_zeta, max_zeta]
  kBodyRateXy,   ///< w_x^2 + w_y^2 <= max^2
  kBodyRateZ,    ///< w_z in [-max, max]
  kTilt,         ///< n_z = cos(tilt) >= cos(max_tilt)
  kVelocity,     ///< |v|^2 <= max^2
  kAcceleration, ///< |a|^2 <= max^2
  kTorqueX,      ///< (J u_B)_x in [-max, max]
  kTorqueY,
  kTorqueZ,
};
inline constexpr int kNumLimits = 9;

/// Lower/upper bounds of the constraint functions, each divided by a scale so that the scaled
/// values are O(1) (what the solvers see). A missing lower bound is -infinity.
struct LimitBounds {
  std::array<double, kNumLimits> lower{};
  std::array<double, kNumLimits> upper{};
  std::array<double, kNumLimits> scale{};
  std::array<double, kNumLimits> hover{};  ///< scaled value at hover (zeta = g, at rest, level)
  static LimitBounds fromLimits(const DynamicLimits& limits);
  /// How far a scaled value has moved from hover towards the nearer bound it heads for: 0 at
  /// hover, 1 on the bound, > 1 beyond it.
  double closeness(int limit, double scaled_value) const;
  /// Scaled violation of the bounds (<= 0 when inside).
  double violation(int limit, double scaled_value) const {
    return std::max(scaled_value - upper[limit], lower[limit] - scaled_value);
  }
};

/// Constraint values (unscaled, LimitId order) from flat-map parts and the velocity.
template <typename S>
std::array<S, kNumLimits> limitValues(const FlatMapPartsT<S>& parts, const Vec3T<S>& v_W,
                                      const Vec3T<S>& a_W) {
  std::array<S, kNumLimits> g;
  g[static_cast<int>(LimitId::kZeta)] = parts.zeta;
  g[static_cast<int>(LimitId::kBodyRateXy)] = parts.w_B[0] * parts.w_B[0] + parts.w_B[1] * parts.w_B[1];
  g[static_cast<int>(LimitId::kBodyRateZ)] = parts.w_B[2];
  g[static_cast<int>(LimitId::kTilt)] = parts.cos_tilt;
  g[static_cast<int>(LimitId::kVelocity)] = v_W.squaredNorm();
  g[static_cast<int>(LimitId::kAcceleration)] = a_W.squaredNorm();
  for (int i = 0; i < 3; ++i) g[static_cast<int>(LimitId::kTorqueX) + i] = parts.torque_B_Nm[i];
  return g;
}

/// One row of the feasibility table: the extreme value over the checked samples.
struct LimitCheck {
  std::string name;        ///< e.g. "max_speed"
  std::string unit;        ///< e.g. "m/s"
  double value = 0.0;      ///< extreme over the samples (max, or min for zeta_min)
  double limit = 0.0;
  double margin = 0.0;     ///< (limit - value) / |limit| for upper limits, (value - limit)/|limit| for lower
  double t_s = 0.0;        ///< where the extreme occurs
  bool satisfied = true;   ///< margin >= -tolerance
};

struct FeasibilityReport {
  bool feasible = true;
  bool inside_domain = true;   ///< every sample inside the FL domain D
  std::string domain_message;  ///< the first sample outside D, if any
  std::vector<LimitCheck> checks;
  int samples = 0;
  /// Per segment: the factor its time would need to stretch by for the limits it breaks (1 when
  /// it breaks none; exact for a uniform stretch near rest, an estimate elsewhere), and whether
  /// every one of its samples is inside D. Lets a repair stretch where the limits are broken.
  std::vector<double> segment_stretch;
  std::vector<bool> segment_inside_domain;
  /// "max_speed 5.3 > 5 m/s at t = 2.1 s; ..." for the violated rows (empty when feasible).
  std::string violations() const;
};

/// Relative violation a check tolerates (the "within 1e-6 relative").
inline constexpr double kFeasibilityRelTol = 1e-6;

/// Checks every limit on `samples_per_segment` equally spaced points of every segment (plus the
/// end point) through the flat map.
FeasibilityReport checkFeasibility(const PlannedTrajectory& trajectory, const Vehicle& vehicle,
                                   const DynamicLimits& limits, int samples_per_segment,
                                   double rel_tol = kFeasibilityRelTol);

}  // namespace flemc
