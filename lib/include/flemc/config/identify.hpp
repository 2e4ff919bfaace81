#pragma once
// The `identify:` configuration section: which log, how to read it (canonical CSV, PX4 ULog, or
// a foreign CSV through a column map), which parameters to fit, how to validate. Plain data;
// flemc::optim turns it into the fit options (optim/identification.hpp).

#include <optional>
#include <string>
#include <vector>

#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

enum class LogFormat { kAuto, kCanonical, kColumnMap, kUlog };
template <>
struct EnumNames<LogFormat> {
  static constexpr std::array<std::pair<LogFormat, std::string_view>, 4> kNames{
      {{LogFormat::kAuto, "auto"}, {LogFormat::kCanonical, "canonical"},
       {LogFormat::kColumnMap, "columns"}, {LogFormat::kUlog, "ulog"}}};
};

/// One signal of a foreign CSV: source columns (a number instead of a name is a constant),
/// unit or scale/offset, frame.
struct SignalColumnsConfig {
  std::vector<std::string> columns;
  std::string unit;   ///< deg, rad, us, ms, s, mV, V, g, pwm_us, pwm_u16 (overrides scale/offset)
  double scale = 1.0;
  double offset = 0.0;
  std::string frame;  ///< world: z_up | ned; body: flu | frd; attitude: z_up | ned_frd

  template <class V>
  void visit(V& v) {
    v.field("columns", columns, "source column names (a number = a constant)", NonEmpty{});
    v.field("unit", unit, "named unit (sets scale and offset); empty = use scale/offset");
    v.field("scale", scale, "value = raw * scale + offset");
    v.field("offset", offset, "value = raw * scale + offset");
    v.field("frame", frame, "frame of the source (empty = flemc's)");
  }
};

enum class AttitudeColumns { kQuaternionWxyz, kQuaternionXyzw, kEulerZyx };
template <>
struct EnumNames<AttitudeColumns> {
  static constexpr std::array<std::pair<AttitudeColumns, std::string_view>, 3> kNames{
      {{AttitudeColumns::kQuaternionWxyz, "quaternion_wxyz"},
       {AttitudeColumns::kQuaternionXyzw, "quaternion_xyzw"},
       {AttitudeColumns::kEulerZyx, "euler_zyx"}}};
};

enum class RotorColumns { kCommand, kRotorSpeed };
template <>
struct EnumNames<RotorColumns> {
  static constexpr std::array<std::pair<RotorColumns, std::string_view>, 2> kNames{
      {{RotorColumns::kCommand, "command"}, {RotorColumns::kRotorSpeed, "rotor_speed"}}};
};

struct ColumnMapConfig {
  std::optional<SignalColumnsConfig> time, position, velocity, attitude, body_rate,
      specific_force, acceleration_world, angular_acceleration, rotor_input, battery_voltage,
      landed;
  AttitudeColumns attitude_form = AttitudeColumns::kQuaternionWxyz;
  RotorColumns rotor_input_kind = RotorColumns::kCommand;

  template <class V>
  void visit(V& v) {
    v.field("time", time, "sample time (scaled to s)");
    v.field("position", position, "position [m], 3 columns");
    v.field("velocity", velocity, "velocity [m/s], 3 columns");
    v.field("attitude", attitude, "attitude: 4 quaternion or 3 Euler (roll, pitch, yaw) columns");
    v.field("attitude_form", attitude_form, "how the attitude columns are given");
    v.field("body_rate", body_rate, "gyro [rad/s], 3 columns");
    v.field("specific_force", specific_force, "accelerometer [m/s^2], 3 columns");
    v.field("acceleration_world", acceleration_world,
            "kinematic acceleration in the world frame [m/s^2] (instead of specific_force)");
    v.field("angular_acceleration", angular_acceleration, "body angular acceleration [rad/s^2]");
    v.field("rotor_input", rotor_input, "4 rotor columns (commands scaled to 0..1, or speeds)");
    v.field("rotor_input_kind", rotor_input_kind, "what the rotor columns hold");
    v.field("battery_voltage", battery_voltage, "battery voltage [V]");
    v.field("landed", landed, "land detector: 1 = on the ground");
  }
};

struct AirborneConfig {
  bool use_land_detector = true;
  double min_altitude_m = 0.1;
  double min_thrust_fraction = 0.3;
  double margin_s = 0.2;
  template <class V>
  void visit(V& v) {
    v.field("use_land_detector", use_land_detector, "use the log's land detector when it has one");
    v.field("min_altitude", min_altitude_m,
            "airborne above the start altitude + this [m]; negative: no altitude test (a log that starts in the air)");
    v.field("min_thrust_fraction", min_thrust_fraction,
            "and with mean rotor input above this fraction of its 95th percentile", InRange{0.0, 0.99});
    v.field("margin", margin_s, "drop this long around take-off and landing [s]", NonNegative{});
  }
};

enum class LossKind { kNone, kHuber, kCauchy };
template <>
struct EnumNames<LossKind> {
  static constexpr std::array<std::pair<LossKind, std::string_view>, 3> kNames{
      {{LossKind::kNone, "none"}, {LossKind::kHuber, "huber"}, {LossKind::kCauchy, "cauchy"}}};
};

enum class ValidationMode { kFraction, kBlocks, kTimeRanges, kSecondLog };
template <>
struct EnumNames<ValidationMode> {
  static constexpr std::array<std::pair<ValidationMode, std::string_view>, 4> kNames{
      {{ValidationMode::kFraction, "fraction"}, {ValidationMode::kBlocks, "blocks"},
       {ValidationMode::kTimeRanges, "time_ranges"}, {ValidationMode::kSecondLog, "second_log"}}};
};

struct ValidationConfig {
  ValidationMode mode = ValidationMode::kFraction;
  double fit_fraction = 0.7;
  double block_s = 2.0;
  int validate_every = 3;
  std::vector<std::vector<double>> ranges_s;
  std::string log;  ///< second log (mode second_log), read like the first
  double open_loop_horizon_s = 0.5;
  template <class V>
  void visit(V& v) {
    v.field("mode", mode, "how the validation data is chosen");
    v.field("fit_fraction", fit_fraction, "fraction: first part of the airborne time that fits",
            InRange{0.05, 0.95});
    v.field("block", block_s, "blocks: block length [s]", Positive{});
    v.field("validate_every", validate_every, "blocks: every n-th block validates", AtLeast{2});
    v.field("ranges", ranges_s, "time_ranges: [[start, end], ...] in log time [s]");
    v.field("log", log, "second_log: path of the validation log");
    v.field("open_loop_horizon", open_loop_horizon_s, "k-step velocity prediction horizon [s]",
            Positive{});
  }
};

struct IdentifyConfig {
  std::string log;
  /// Several logs of one vehicle, fitted jointly and each on its own (exclusive with `log`).
  std::optional<std::vector<std::string>> logs;
  LogFormat format = LogFormat::kAuto;
  std::optional<ColumnMapConfig> columns;
  AirborneConfig airborne;
  std::vector<int> thrust_terms{2};     ///< powers of the rotor input in the per-rotor thrust map
  bool battery_scaling = false;
  bool axial_inflow_loss = false;
  std::string drag_axes = "xyz";
  bool accel_bias = true;
  bool wind = false;
  bool motor_lag = true;
  std::vector<double> motor_time_constant_range_s{0.005, 0.2};
  std::string residual_axes = "xyz";
  bool output_error = true;
  double window_s = 1.0;
  double velocity_noise_mps = 0.02;
  double specific_force_noise_mps2 = 0.1;
  LossKind loss = LossKind::kHuber;
  double loss_scale = 3.0;
  int max_iterations = 50;
  bool rotational = true;
  bool fit_drag_torque = false;
  bool gyro_bias = true;
  double angular_acceleration_noise_radps2 = 1.0;
  /// Refusal thresholds (flemc::LogRequirements documents the defaults).
  double min_airborne_s = 5.0;
  double min_input_rate_hz = 5.0;
  ValidationConfig validation;

  template <class V>
  void visit(V& v) {
    v.field("log", log,
            "flight log to identify from (relative to the config file); may be left out when "
            "`flemc identify --log FILE` names it");
    v.field("logs", logs,
            "several flight logs of one vehicle (relative to the config file), instead of `log`: "
            "fitted jointly (shared vehicle; each flight its own wind, accelerometer bias, "
            "battery gain and thrust scale) and each on its own, with the flight-to-flight spread");
    v.field("format", format, "auto: .ulg is ULog, a CSV with `columns` a foreign CSV, else canonical");
    v.field("columns", columns, "column map of a foreign CSV");
    v.field("airborne", airborne, "airborne selection when the log has no land detector");
    v.field("thrust_terms", thrust_terms,
            "powers 0..3 of the rotor input in the per-rotor thrust map (rotor speeds: [2])", NonEmpty{},
            InRange{0.0, 3.0});
    v.field("battery_scaling", battery_scaling, "fit thrust scaling with battery voltage");
    v.field("axial_inflow_loss", axial_inflow_loss, "fit thrust loss with axial airspeed");
    v.field("drag_axes", drag_axes, "body axes with linear rotor drag (subset of xyz)");
    v.field("accel_bias", accel_bias, "fit an accelerometer bias");
    v.field("wind", wind, "fit a constant wind");
    v.field("motor_lag", motor_lag,
            "fit motor time constants: up/down from commanded vs measured rotor speeds when both "
            "are logged, else one lag in the thrust path of the commands");
    v.field("motor_time_constant_range", motor_time_constant_range_s,
            "[min, max] of the motor time constant [s]", ExactSize{2}, Positive{});
    v.field("residual_axes", residual_axes, "axes used in the residuals (subset of xyz)");
    v.field("output_error", output_error, "refine by multiple-shooting output error");
    v.field("window", window_s, "multiple-shooting window [s]", Positive{});
    v.field("velocity_noise", velocity_noise_mps, "velocity residual scale [m/s]", Positive{});
    v.field("specific_force_noise", specific_force_noise_mps2,
            "specific-force residual scale [m/s^2]", Positive{});
    v.field("loss", loss, "robust loss");
    v.field("loss_scale", loss_scale, "robust-loss knee in residual-scale units", Positive{});
    v.field("max_iterations", max_iterations, "Ceres iterations per stage", AtLeast{1});
    v.field("rotational", rotational, "fit the inertia diagonal (needs body rates and geometry)");
    v.field("fit_drag_torque", fit_drag_torque,
            "also fit k_m/k_f (not separable from J_zz by yaw alone; flagged if so)");
    v.field("gyro_bias", gyro_bias, "fit a gyro bias from attitude increments");
    v.field("angular_acceleration_noise", angular_acceleration_noise_radps2,
            "angular-acceleration residual scale [rad/s^2]", Positive{});
    v.field("min_airborne", min_airborne_s,
            "refuse a log with less airborne time than this [s] (0 = no check)", NonNegative{});
    v.field("min_input_rate", min_input_rate_hz,
            "refuse a log whose rotor inputs update slower than this [Hz] (0 = no check)",
            NonNegative{});
    v.field("validation", validation, "fit on one part, validate on another");
  }
  template <class C>
  void check(C& c) const {
    auto subset = [](const std::string& s) {
      return !s.empty() && s.find_first_not_of("xyz") == std::string::npos;
    };
    c.require(subset(drag_axes) || drag_axes.empty(), "drag_axes", "must be a subset of xyz");
    c.require(!logs || !logs->empty(), "logs", "must name at least one log");
    c.require(!logs || log.empty(), "logs", "is exclusive with `log`: name one log or a list");
    c.require(subset(residual_axes), "residual_axes", "must be a non-empty subset of xyz");
    c.require(motor_time_constant_range_s.size() == 2 &&
                  motor_time_constant_range_s[1] > motor_time_constant_range_s[0],
              "motor_time_constant_range", "must be [min, max] with max > min");
  }
};

}  // namespace flemc
