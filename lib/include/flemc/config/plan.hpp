#pragma once
// The `plan:` configuration section (what `flemc plan` reads). Plain data with defaults; the
// planner library (flemc::planners) turns it into its problem and options. Angles in radians,
// yaw values are the report's psi (XYZ Euler angle; equal to the ZYX yaw at hover).
//
//   plan:
//     waypoints: [[0, 0, 1], [2, 0, 1.5], [2, 2, 1]]
//     yaw: {mode: waypoints, values: [0, 1.57, 3.14]}
//     time_allocation: {method: ipopt}
//     limits: {max_velocity: 3, max_tilt: 0.5}
//
// or, for an identification manoeuvre around a hover point (planners/excitation_design.hpp):
//
//   plan:
//     mode: excitation
//     excitation: {center: [0, 0, 1.5], duration: 30}

#include <array>
#include <numbers>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "flemc/model/types.hpp"
#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

/// Consecutive waypoints closer than this are "repeated" (a segment needs a direction) [m].
inline constexpr double kMinWaypointSpacingM = 1e-6;

enum class PlanYawMode { kConstant, kWaypoints, kFollowVelocity };
enum class PlanAllocationMethod { kFixed, kHeuristic, kNlopt, kIpopt };
enum class PlanObjective { kTime, kCostAndTime };
enum class PlanMode { kWaypoints, kExcitation };

template <>
struct EnumNames<PlanYawMode> {
  static constexpr std::array<std::pair<PlanYawMode, std::string_view>, 3> kNames{
      {{PlanYawMode::kConstant, "constant"},
       {PlanYawMode::kWaypoints, "waypoints"},
       {PlanYawMode::kFollowVelocity, "follow_velocity"}}};
};
template <>
struct EnumNames<PlanAllocationMethod> {
  static constexpr std::array<std::pair<PlanAllocationMethod, std::string_view>, 4> kNames{
      {{PlanAllocationMethod::kFixed, "fixed"},
       {PlanAllocationMethod::kHeuristic, "heuristic"},
       {PlanAllocationMethod::kNlopt, "nlopt"},
       {PlanAllocationMethod::kIpopt, "ipopt"}}};
};
template <>
struct EnumNames<PlanObjective> {
  static constexpr std::array<std::pair<PlanObjective, std::string_view>, 2> kNames{
      {{PlanObjective::kTime, "time"}, {PlanObjective::kCostAndTime, "cost_and_time"}}};
};

template <>
struct EnumNames<PlanMode> {
  static constexpr std::array<std::pair<PlanMode, std::string_view>, 2> kNames{
      {{PlanMode::kWaypoints, "waypoints"}, {PlanMode::kExcitation, "excitation"}}};
};

/// Channels of an excitation manoeuvre: x, y, z and yaw, each with its own harmonics.
inline constexpr int kExcitationChannels = 4;
/// Fewest polynomial knots per period of the highest frequency: below about 8 the minimum-snap
/// interpolant visibly departs from the sinusoid between the knots.
inline constexpr double kExcitationMinKnotsPerPeriod = 8.0;
/// Round-off allowance when counting harmonics f * duration at the band edges.
inline constexpr double kExcitationHarmonicSlack = 1e-9;

/// The identification manoeuvre of plan mode excitation: multisine position and yaw around a
/// hover point, tapered to rest at both ends, scaled until every plan limit holds.
struct PlanExcitationConfig {
  Vec3 center_m{0.0, 0.0, 1.0};
  double yaw_rad = 0.0;
  double duration_s = 30.0;
  double ramp_s = 2.0;
  double min_frequency_hz = 0.1;
  double max_frequency_hz = 1.0;
  Vec3 amplitude_m{1.0, 1.0, 0.5};
  double yaw_amplitude_rad = 1.0;
  double min_amplitude_fraction = 0.05;
  double rotor_margin = 0.1;
  double knot_interval_s = 0.05;
  double specific_force_noise_m_s2 = 0.05;
  double angular_acceleration_noise_rad_s2 = 1.0;
  double information_rate_hz = 50.0;
  int max_iterations = 60;

  template <class V>
  void visit(V& v) {
    v.field("center", center_m, "hover point the manoeuvre starts and ends at, at rest [m]");
    v.field("yaw", yaw_rad, "heading at the hover point (the report's psi) [rad]");
    v.field("duration", duration_s, "length of the manoeuvre [s]", Positive{});
    v.field("ramp", ramp_s,
            "taper at each end: the excitation grows from rest over this time and dies out "
            "over the last (C^4 smooth steps) [s]",
            Positive{});
    v.field("min_frequency", min_frequency_hz,
            "lowest frequency of the multisines (harmonics of 1 / duration) [Hz]", Positive{});
    v.field("max_frequency", max_frequency_hz, "highest frequency of the multisines [Hz]",
            Positive{});
    v.field("amplitude", amplitude_m,
            "largest excursion from the center per axis [m]; the design scales below it until "
            "every limit holds",
            NonNegative{});
    v.field("yaw_amplitude", yaw_amplitude_rad, "largest excursion of psi from yaw [rad]",
            NonNegative{});
    v.field("min_amplitude_fraction", min_amplitude_fraction,
            "the request fails (exit 1) when the limits leave less than this fraction of the "
            "amplitudes (a manoeuvre that small excites nothing)",
            InRange{0.0, 1.0});
    v.field("rotor_margin", rotor_margin,
            "fraction of the rotor range [min^2, max^2] of Omega^2 the nominal manoeuvre leaves "
            "free at each end, for the controller's feedback on a vehicle that differs from the "
            "nominal one (a saturated rotor spoils the torque the fit sees)",
            InRange{0.0, 0.45});
    v.field("knot_interval", knot_interval_s,
            "spacing of the points the minimum-derivative polynomial passes through (at least 8 "
            "per period of max_frequency) [s]",
            Positive{});
    v.field("specific_force_noise", specific_force_noise_m_s2,
            "accelerometer noise the information is weighted with (1 sigma) [m/s^2]",
            Positive{});
    v.field("angular_acceleration_noise", angular_acceleration_noise_rad_s2,
            "noise of the angular acceleration from gyro increments (1 sigma) [rad/s^2]",
            Positive{});
    v.field("information_rate", information_rate_hz,
            "samples per second of the Fisher information sum [Hz]", Positive{});
    v.field("max_iterations", max_iterations,
            "design search passes (each tries every channel's weight and spectral slope)",
            AtLeast{0});
  }
  /// Cross-field rules: two ramps fit in the duration with a period of min_frequency, the
  /// band is ordered and holds a harmonic for every channel, the knots resolve max_frequency.
  void check(const CheckContext& c) const;
};

struct PlanYawConfig {
  PlanYawMode mode = PlanYawMode::kConstant;
  double value_rad = 0.0;
  std::vector<double> values_rad;
  double blend_start_speed_m_s = 0.2;
  double full_follow_speed_m_s = 1.0;

  template <class V>
  void visit(V& v) {
    v.field("mode", mode,
            "constant: psi = value; waypoints: one psi per waypoint (values), each step the short "
            "way; follow_velocity: nose along the horizontal velocity");
    v.field("value", value_rad,
            "constant mode: psi [rad]; follow_velocity: heading when no segment has a horizontal "
            "direction");
    v.field("values", values_rad, "waypoints mode: psi at every waypoint [rad]");
    v.field("blend_start_speed", blend_start_speed_m_s,
            "follow_velocity: below this horizontal speed the nose keeps the fallback heading "
            "(chord directions) [m/s]",
            NonNegative{});
    v.field("full_follow_speed", full_follow_speed_m_s,
            "follow_velocity: above this horizontal speed the nose follows the velocity, with a "
            "smooth blend between [m/s]",
            Positive{});
  }
  void check(const CheckContext& c) const;
};

/// Derivatives of the position at the first or last waypoint (zero: at rest).
struct PlanBoundaryConfig {
  Vec3 velocity_m_s = Vec3::Zero();
  Vec3 acceleration_m_s2 = Vec3::Zero();
  Vec3 jerk_m_s3 = Vec3::Zero();

  template <class V>
  void visit(V& v) {
    v.field("velocity", velocity_m_s, "[m/s]");
    v.field("acceleration", acceleration_m_s2, "[m/s^2]");
    v.field("jerk", jerk_m_s3, "[m/s^3] (needs order.position >= 4)");
  }
};

/// Velocity and/or acceleration imposed at one interior waypoint.
struct PlanWaypointDerivativeConfig {
  int waypoint = 1;
  std::optional<Vec3> velocity_m_s;
  std::optional<Vec3> acceleration_m_s2;

  template <class V>
  void visit(V& v) {
    v.field("waypoint", waypoint, "index of an interior waypoint (1 .. count-2)", Required{});
    v.field("velocity", velocity_m_s, "velocity through the waypoint [m/s]");
    v.field("acceleration", acceleration_m_s2, "acceleration at the waypoint [m/s^2]");
  }
};

struct PlanTimeAllocationConfig {
  PlanAllocationMethod method = PlanAllocationMethod::kHeuristic;
  PlanObjective objective = PlanObjective::kTime;
  double rho = 100.0;
  int max_iterations = 0;
  int samples_per_segment = 16;

  template <class V>
  void visit(V& v) {
    v.field("method", method,
            "fixed: segment_times; heuristic: trapezoidal estimate scaled to the velocity and "
            "acceleration limits, then stretched until every limit holds; nlopt: J + rho sum T, "
            "limits as penalties; ipopt: hard limits");
    v.field("objective", objective, "ipopt's objective: time = sum T, cost_and_time = J + rho sum T");
    v.field("rho", rho, "weight of the total time in J + rho sum T", NonNegative{});
    v.field("max_iterations", max_iterations,
            "optimiser iterations (ipopt, per solve) / evaluations (nlopt); 0: automatic (ipopt "
            "200, 1000 above 65 segments; nlopt until its progress stalls). Stopped by it, ipopt "
            "returns the fastest point it evaluated that meets every limit on the dense check "
            "(converged: false)",
            AtLeast{0});
    v.field("samples_per_segment", samples_per_segment,
            "limit-search grid per segment for nlopt/ipopt (peaks are refined between)",
            AtLeast{2});
  }
};

struct PlanLimitsConfig {
  double max_velocity_m_s = 3.0;
  double max_acceleration_m_s2 = 5.0;
  double max_tilt_rad = 0.6;
  double max_body_rate_xy_rad_s = 6.0;
  double max_body_rate_z_rad_s = 3.0;

  template <class V>
  void visit(V& v) {
    v.field("max_velocity", max_velocity_m_s, "speed limit [m/s]", Positive{});
    v.field("max_acceleration", max_acceleration_m_s2, "acceleration limit [m/s^2]", Positive{});
    v.field("max_tilt", max_tilt_rad,
            "angle between thrust and vertical [rad], below pi/2 (the FL domain)", Positive{},
            Below{std::numbers::pi / 2});
    v.field("max_body_rate_xy", max_body_rate_xy_rad_s, "|(w_x, w_y)| limit [rad/s]", Positive{});
    v.field("max_body_rate_z", max_body_rate_z_rad_s, "|w_z| limit [rad/s]", Positive{});
  }
};

struct PlanOrderConfig {
  int position = 4;
  int yaw = 3;

  template <class V>
  void visit(V& v) {
    v.field("position", position, "k of int |r^(k)|^2: 3 jerk, 4 snap (degree 7), 5 crackle",
            InRange{3, 5});
    v.field("yaw", yaw, "k of int (psi^(k))^2: 2 acceleration, 3 jerk, 4 snap", InRange{2, 5});
  }
};

/// Highest trajectory.csv sample rate [Hz].
inline constexpr double kMaxPlanSampleRateHz = 10000.0;

struct PlanConfig {
  PlanMode mode = PlanMode::kWaypoints;
  PlanExcitationConfig excitation;
  std::vector<Vec3> waypoints_m;
  std::optional<std::vector<double>> segment_times_s;
  PlanYawConfig yaw;
  PlanBoundaryConfig start;
  PlanBoundaryConfig end;
  std::vector<PlanWaypointDerivativeConfig> waypoint_derivatives;
  PlanTimeAllocationConfig time_allocation;
  PlanLimitsConfig limits;
  PlanOrderConfig order;
  double sample_rate_hz = 100.0;
  int max_samples = 1000000;  ///< trajectory.csv rows; more is refused with the estimate

  template <class V>
  void visit(V& v) {
    v.field("mode", mode,
            "waypoints: a minimum-derivative trajectory through waypoints; excitation: an "
            "identification manoeuvre around a hover point (plan.excitation)");
    v.field("excitation", excitation,
            "mode excitation: multisine position and yaw chosen to make the identify parameters "
            "identifiable, within limits");
    v.field("waypoints", waypoints_m, "positions [x, y, z] the trajectory passes through [m]");
    v.field("segment_times", segment_times_s,
            "duration of each segment (one fewer than waypoints) [s]; used by method fixed",
            Positive{});
    v.field("yaw", yaw, "yaw mode and values");
    v.field("start", start, "derivatives at the first waypoint (default: at rest)");
    v.field("end", end, "derivatives at the last waypoint (default: at rest)");
    v.field("waypoint_derivatives", waypoint_derivatives,
            "velocity / acceleration imposed at interior waypoints");
    v.field("time_allocation", time_allocation, "how segment durations are chosen");
    v.field("limits", limits,
            "kinematic limits; thrust and torque limits come from the vehicle's rotors");
    v.field("order", order, "minimised derivative of position and yaw");
    v.field("sample_rate_hz", sample_rate_hz,
            "trajectory.csv sample rate [Hz] (at most 10 kHz, ten times a flight controller's)",
            Positive{}, InRange{0.0, kMaxPlanSampleRateHz});
    v.field("max_samples", max_samples,
            "largest trajectory.csv [rows] (1e6 rows: about 0.6 GB); a plan whose duration x "
            "sample_rate_hz exceeds it is refused before sampling",
            AtLeast{2.0});
  }
  /// Cross-field rules: at least two waypoints (when any are given), consecutive waypoints
  /// differ, segment_times has one entry per segment (and is given for method fixed), one yaw
  /// value per waypoint in waypoints mode, interior waypoint indices, jerk only with order >= 4.
  void check(const CheckContext& c) const;
};

}  // namespace flemc
