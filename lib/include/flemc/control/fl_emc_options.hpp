#pragma once
// Options of the FL-EMC controller (the `controller.fl_emc` config section; gains.yaml holds the
// same keys). A handful of interpretable numbers define the whole controller: per channel group
// (horizontal x/y, vertical z, yaw) the eigenvalues of the control law and of the state
// predictor, each given as a bandwidth [Hz] (optionally spread) or as explicit complementary
// eigenvalues gamma_k = 1 - lambda_k. docs/controllers.md explains how they map to K and L.

#include <array>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "flemc/control/emc_model.hpp"
#include "flemc/control/identified_disturbance.hpp"
#include "flemc/control/mixer.hpp"
#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

/// What the position channels measure (each set includes the previous one).
enum class PositionMeasurementSet {
  kPosition,                  ///< position sensor only
  kPositionAcceleration,      ///< + acceleration a_W = R f_B + g_W from accelerometer and attitude
  kPositionAccelerationJerk,  ///< + jerk s_W = R [w_y f_z, -w_x f_z, chi] from gyro and attitude
};

/// What the yaw channel measures.
enum class YawMeasurementSet {
  kAngle,      ///< psi (report-XYZ) from the attitude sensor
  kAngleRate,  ///< + eta = b_psi(theta) w_B from the gyro
};

template <>
struct EnumNames<PositionMeasurementSet> {
  static constexpr std::array<std::pair<PositionMeasurementSet, std::string_view>, 3> kNames{
      {{PositionMeasurementSet::kPosition, "position"},
       {PositionMeasurementSet::kPositionAcceleration, "position_acceleration"},
       {PositionMeasurementSet::kPositionAccelerationJerk, "position_acceleration_jerk"}}};
};

template <>
struct EnumNames<YawMeasurementSet> {
  static constexpr std::array<std::pair<YawMeasurementSet, std::string_view>, 2> kNames{
      {{YawMeasurementSet::kAngle, "angle"}, {YawMeasurementSet::kAngleRate, "angle_rate"}}};
};

/// Measured chain derivatives of a position channel / of the yaw channel.
MeasuredDerivatives measuredDerivatives(PositionMeasurementSet set);
MeasuredDerivatives measuredDerivatives(YawMeasurementSet set);

/// The eigenvalues of one loop (control law or state predictor) of one channel group.
/// Without an explicit list, pole k of `count` (state order) gets the bandwidth
///   f_k = bandwidth * spread^(k - (count - 1) / 2)       (geometric, centred on `bandwidth`)
/// and the eigenvalue lambda_k = exp(-2 pi f_k T), i.e. gamma_k = 1 - lambda_k ~ 2 pi f_k T.
struct PoleSet {
  /// Unset: derived for the vehicle (a control loop only: fl_emc_design.hpp,
  /// derivedControlBandwidth).
  std::optional<double> bandwidth_hz = 1.0;
  double spread = 1.0;
  std::vector<double> complementary_eigenvalues;

  template <class V>
  void visit(V& v) {
    v.field("bandwidth", bandwidth_hz,
            "pole bandwidth f [Hz]: lambda = exp(-2 pi f T); unset (control loops only): derived "
            "from the rotor lag, min(0.8 Hz, 1 / (2 pi tau) / 4)",
            Positive{});
    v.field("spread", spread,
            "ratio of neighbouring poles' bandwidths, geometric about bandwidth; 1 = equal",
            Positive{});
    v.field("complementary_eigenvalues", complementary_eigenvalues,
            "explicit gamma_k = 1 - lambda_k per step, in state order; replaces bandwidth",
            Above{0.0}, Below{2.0});
  }

  /// lambda_0..lambda_{count-1} for control step step_s (count <= kMaxEmcStates); the bandwidth
  /// must be set (resolvedFlEmcOptions), or explicit eigenvalues given.
  std::array<double, kMaxEmcStates> eigenvalues(int count, double step_s) const;

  bool operator==(const PoleSet&) const = default;
};

/// The two loops of one channel group.
struct ChannelGroupOptions {
  PoleSet control;    ///< eig(A_c - B_c K): chain order poles (4 position, 2 yaw)
  PoleSet predictor;  ///< eig(A - L C): chain + disturbance order poles

  template <class V>
  void visit(V& v) {
    v.field("control", control, "control-law poles (chain order of them)");
    v.field("predictor", predictor,
            "state-predictor poles (chain order + disturbance order of them)");
  }

  bool operator==(const ChannelGroupOptions&) const = default;
};

/// The latency of each sensor as the controller believes it (the controller never reads the
/// simulated truth's sensor settings): the state predictors run that many control steps in the
/// past and predict forward over the commands since (emc_channel.hpp), so a known latency costs
/// no stability. Rounded to control steps; a derived output (acceleration, jerk, heading rate)
/// takes the larger latency of its sensor and the attitude sensor.
struct MeasurementLatency {
  double position_s = 0.0;
  double attitude_s = 0.0;
  double gyro_s = 0.0;
  double accelerometer_s = 0.0;

  template <class V>
  void visit(V& v) {
    v.field("position", position_s, "position sensor latency [s]", NonNegative{});
    v.field("attitude", attitude_s, "attitude sensor latency [s]", NonNegative{});
    v.field("gyro", gyro_s, "gyro latency [s]", NonNegative{});
    v.field("accelerometer", accelerometer_s, "accelerometer latency [s]", NonNegative{});
  }

  bool operator==(const MeasurementLatency&) const = default;
};

/// The noise of the controller's sensors, as the user states it (1 sigma; the controller never
/// reads the simulated truth's sensor settings). Only a Kalman design uses it.
struct SensorNoiseStatement {
  double position_m = 0.002;         ///< per world axis [m]
  double attitude_rad = 0.002;       ///< per body axis [rad]
  double gyro_rad_s = 0.005;         ///< per body axis [rad/s]
  double accelerometer_m_s2 = 0.05;  ///< per body axis [m/s^2]

  template <class V>
  void visit(V& v) {
    v.field("position", position_m, "position sensor noise per world axis [m]", Positive{});
    v.field("attitude", attitude_rad, "attitude sensor noise per body axis [rad]", Positive{});
    v.field("gyro", gyro_rad_s, "gyro noise per body axis [rad/s]", Positive{});
    v.field("accelerometer", accelerometer_m_s2, "accelerometer noise per body axis [m/s^2]",
            Positive{});
  }
  bool operator==(const SensorNoiseStatement&) const = default;
};

/// Band the predictor poles of a Kalman design are kept in [Hz]: the range the tuner searches
/// for predictor bandwidths (optim/tune, 0.3 to 40 Hz), the designs the robustness grid and the
/// linear pre-check have seen.
inline constexpr double kDefaultKalmanMinBandwidth_hz = 0.3;
inline constexpr double kDefaultKalmanMaxBandwidth_hz = 40.0;

/// The identified disturbance model the design takes (docs/controllers.md, "Identified
/// disturbance model"): per channel group the disturbance order and a steady-state Kalman gain of
/// the block that holds the disturbance, from the identified intensity and the sensor noise.
struct DisturbanceModelOptions {
  /// identification.yaml from `flemc identify`, relative to the config file; unset: none.
  std::optional<std::string> file;
  SensorNoiseStatement sensor_noise;
  double min_bandwidth_hz = kDefaultKalmanMinBandwidth_hz;
  double max_bandwidth_hz = kDefaultKalmanMaxBandwidth_hz;
  /// The file's content, filled in when the config is loaded (not a key).
  IdentifiedDisturbance identified;

  template <class V>
  void visit(V& v) {
    v.field("file", file,
            "identification.yaml from `flemc identify` (relative to the config file): its "
            "disturbance section sets each group's disturbance order and Kalman predictor gain",
            NonEmpty{});
    v.field("sensor_noise", sensor_noise,
            "your sensors' noise, the measurement noise of the Kalman design (1 sigma)");
    v.field("min_bandwidth", min_bandwidth_hz,
            "slowest Kalman predictor pole allowed [Hz]; slower ones are moved to it",
            Positive{});
    v.field("max_bandwidth", max_bandwidth_hz,
            "fastest Kalman predictor pole allowed [Hz]; faster ones are moved to it",
            Positive{});
  }
  bool operator==(const DisturbanceModelOptions&) const = default;
};

/// Defaults: the rotor lag is in the embedded models (the vehicle's, see rotor_time_constant_s),
/// and the x/y/z control bandwidths are derived from it (unset: derivedControlBandwidth, 0.8 Hz
/// for rotors faster than 50 ms, slower for slower rotors); predictor 5 Hz for x/y/z, 2 and
/// 6 Hz for yaw. Chosen on the robustness grid (experiments/robustness: three presets, truth
/// mass and inertia x0.7..x1.3, rotor lag x0.5..x2, wind up to 10 m/s, 10 ms of unstated
/// latency).
struct FlEmcOptions {
  ChannelGroupOptions horizontal{PoleSet{std::nullopt, 1.0, {}}, PoleSet{5.0, 1.0, {}}};
  ChannelGroupOptions vertical{PoleSet{std::nullopt, 1.0, {}}, PoleSet{5.0, 1.0, {}}};
  ChannelGroupOptions yaw{PoleSet{2.0, 1.0, {}}, PoleSet{6.0, 1.0, {}}};
  int disturbance_order = 1;  ///< 1: random walk, 2: random drift
  DisturbanceModelOptions disturbance_model;
  bool cancel_known_terms = true;
  PositionMeasurementSet position_measurements = PositionMeasurementSet::kPositionAcceleration;
  YawMeasurementSet yaw_measurements = YawMeasurementSet::kAngleRate;
  MeasurementLatency measurement_latency;
  /// First-order rotor lag the embedded models include [s]; unset: the vehicle's, the mean of
  /// its motor_time_constant_up and _down; 0: no lag state (the lag is left to the disturbance
  /// estimate).
  std::optional<double> rotor_time_constant_s;
  /// Which gives way first when the rotors saturate (control/mixer.hpp; yaw always first). Thrust
  /// first by default: measured on the robustness grid (experiments/robustness), attitude first
  /// holds fewer cells (85 % against 90 %).
  MixerPriority mixer_priority = MixerPriority::kThrustFirst;
  /// zeta (collective thrust / mass) is kept in [min_thrust_to_weight g, max_thrust_fraction
  /// zeta_max]: positive (FL domain) and below the rotors' limit with room for torque.
  double min_thrust_to_weight = 0.2;
  double max_thrust_fraction = 0.9;

  template <class V>
  void visit(V& v) {
    v.field("horizontal", horizontal, "x and y position channels (chains of 4)");
    v.field("vertical", vertical, "z position channel (chain of 4)");
    v.field("yaw", yaw, "heading channel (chain of 2)");
    v.field("disturbance_order", disturbance_order,
            "disturbance model: 1 = random walk, 2 = random drift (a group with an identified "
            "non-white disturbance_model takes the model's)",
            InRange{1.0, 2.0});
    v.field("disturbance_model", disturbance_model,
            "identified disturbance model: disturbance orders and Kalman predictor gains");
    v.field("cancel_known_terms", cancel_known_terms,
            "cancel h_r, h_psi computed from the measurements (false: left to the disturbance "
            "estimate)");
    v.field("position_measurements", position_measurements,
            "what corrects the position channels' predictors");
    v.field("yaw_measurements", yaw_measurements, "what corrects the yaw predictor");
    v.field("measurement_latency", measurement_latency,
            "sensor latencies the predictors compensate, rounded to control steps (at most 32) [s]");
    v.field("rotor_time_constant", rotor_time_constant_s,
            "rotor lag the embedded models include [s]; unset: the vehicle's mean of "
            "motor_time_constant_up and _down; 0: none",
            NonNegative{});
    v.field("mixer_priority", mixer_priority,
            "kept when the rotors saturate, after yaw has given way: attitude (roll/pitch "
            "torque before thrust) or thrust (thrust before roll/pitch)");
    v.field("min_thrust_to_weight", min_thrust_to_weight,
            "lowest collective thrust, as a fraction of the weight", InRange{0.01, 1.0});
    v.field("max_thrust_fraction", max_thrust_fraction,
            "highest collective thrust, as a fraction of the rotors' maximum", InRange{0.1, 1.0});
  }

  DisturbanceOrder disturbanceOrder() const {
    return static_cast<DisturbanceOrder>(disturbance_order);
  }

  /// Cross-field rules: explicit eigenvalue lists have the size of their loop; with a
  /// disturbance model no explicit predictor list, and min_bandwidth < max_bandwidth.
  void check(const CheckContext& c) const;
  void checkDisturbanceModel(const CheckContext& c) const;
  /// All rules; throws ConfigError naming the key under `path`.
  void validate(const std::string& path = "controller.fl_emc") const;

  bool operator==(const FlEmcOptions&) const = default;
};

}  // namespace flemc
