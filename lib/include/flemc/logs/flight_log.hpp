#pragma once
// FlightLog: the one input type of `identify`, filled from the canonical flight-log CSV
// (flight_log_csv.hpp) or from a PX4 ULog (ulog_flight_log.hpp).
//
// All signals share one strictly increasing time vector t_s; a signal the source does not hold
// has zero rows (see has()). Frames follow DESIGN.md: world W z up, body B z along thrust
// (ned_frames.hpp converts PX4's NED/FRD). Units SI; rotor speeds rad/s.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "flemc/logs/time_series.hpp"

namespace flemc {

/// The signals a FlightLog may hold.
enum class FlightSignal {
  kPosition,        ///< p_W [m]
  kVelocity,        ///< v_W [m/s]
  kAttitude,        ///< q_WB (w, x, y, z)
  kBodyRate,        ///< w_B [rad/s] (gyro)
  kSpecificForce,   ///< f_B [m/s^2] (accelerometer)
  kMotorCommand,    ///< m1..m4 (unit in motor_cmd_unit)
  kRotorSpeed,      ///< rotor speeds [rad/s]
  kBatteryVoltage,  ///< [V]
  kAirborne,        ///< airborne flag per sample
};

/// Name of a signal for messages ("position", "body rate", ...).
std::string_view flightSignalName(FlightSignal signal);

/// What the motor command columns hold.
enum class MotorCommandUnit {
  kNone,               ///< no motor commands
  kRotorSpeedRadPerS,  ///< commanded rotor speed [rad/s] (flemc simulate)
  kNormalized,         ///< 0..1 (PX4 actuator_motors)
  kPwmMicroseconds,    ///< output pulse width [us] (PX4 actuator_outputs, typically 1000..2000)
};
std::string_view motorCommandUnitName(MotorCommandUnit unit);

/// Where the airborne flag came from.
enum class AirborneSource {
  kNone,          ///< not known (no land detector and no altitude)
  kLandDetector,  ///< PX4 vehicle_land_detected.landed (held between messages)
  kThreshold,     ///< height above the start altitude (and throttle when known), see below
};
std::string_view airborneSourceName(AirborneSource source);

struct FlightLog {
  using Matrix3Col = Eigen::Matrix<double, Eigen::Dynamic, 3>;
  using Matrix4Col = Eigen::Matrix<double, Eigen::Dynamic, 4>;
  using BoolArray = Eigen::Array<bool, Eigen::Dynamic, 1>;

  std::string source;               ///< file the log came from
  Eigen::VectorXd t_s;              ///< sample times, strictly increasing [s]
  Matrix3Col p_W_m;                 ///< position of the CoM in W [m]
  Matrix3Col v_W_mps;               ///< velocity in W [m/s]
  Matrix4Col q_WB_wxyz;             ///< attitude R_WB as a unit quaternion (w, x, y, z)
  Matrix3Col w_B_radps;             ///< body rate in B [rad/s]
  Matrix3Col f_B_mps2;              ///< specific force in B, as an accelerometer measures [m/s^2]
  Matrix4Col motor_cmd;             ///< motor commands m1..m4, unit in motor_cmd_unit
  MotorCommandUnit motor_cmd_unit = MotorCommandUnit::kNone;
  Matrix4Col rotor_speed_radps;     ///< measured rotor speeds [rad/s]
  Eigen::VectorXd battery_voltage_V;  ///< [V]
  BoolArray airborne;               ///< true while in the air
  AirborneSource airborne_source = AirborneSource::kNone;
  BoolArray in_gap;                 ///< true where a source signal had a gap (size() rows)
  std::vector<std::string> extra_names;  ///< further columns (CSV extras, PX4 extras)
  Eigen::MatrixXd extra;                 ///< size() x extra_names.size()
  std::vector<GapReport> gaps;           ///< one per source signal / topic
  std::vector<std::string> warnings;     ///< things the reader changed or could not do

  Eigen::Index size() const { return t_s.size(); }
  /// True when the signal has one row per sample.
  bool has(FlightSignal signal) const;
  /// Extra column by name, or throws std::out_of_range naming it and the source.
  Eigen::VectorXd extraColumn(std::string_view name) const;
  /// t_s.back() - t_s.front() [s] (0 for fewer than two samples).
  double durationSeconds() const;
  /// Time spent airborne [s]: the sum of the sample intervals that start airborne.
  double airborneSeconds() const;
  /// Number of gaps over all source signals.
  std::size_t gapCount() const;

  /// Checks the invariants (sizes, increasing finite time, finite values, unit quaternions);
  /// throws std::invalid_argument naming the broken rule and the source.
  void validate() const;
};

/// How the airborne flag is derived when there is no land detector.
struct AirborneThresholdOptions {
  /// Height above the start altitude above which the vehicle is airborne [m]. 0.3 m is above
  /// the altitude noise of a resting estimator and below any deliberate hover.
  double min_height_m = 0.3;
  /// The start altitude is the median altitude over this first part of the log [s]; the log is
  /// assumed to start on the ground.
  double ground_window_s = 1.0;
  /// With normalised or PWM motor commands, also require a mean throttle above this fraction
  /// of the command range [-]. 0.15 is below any hover throttle and above idle.
  double min_throttle_fraction = 0.15;

  void validate() const;
};

/// PWM range used to turn PWM commands into a 0..1 throttle fraction (PX4 defaults) [us].
inline constexpr double kPwmMinUs = 1000.0;
inline constexpr double kPwmMaxUs = 2000.0;

/// Fills log.airborne by the threshold rule: airborne from the first sample above min_height_m
/// over the start altitude (with the throttle above min_throttle_fraction when the commands are
/// normalised or PWM) until the throttle falls back (or, without a throttle, the height does).
/// Leaves the log without an airborne flag (source kNone, a warning) when there is no position.
void detectAirborneByThreshold(FlightLog& log, const AirborneThresholdOptions& options = {});

}  // namespace flemc
