#pragma once
// The FL-EMC design: the three channel-group designs (horizontal x/y, vertical z, yaw) placed
// from FlEmcOptions at one controller rate, and the tuner's cheap linear stability pre-check of
// that design against the conditions of a loop (sensor rates and latencies, rotor lag, model
// mismatch; a simulation scenario's: sim/loop_conditions.hpp).

#include <array>
#include <optional>
#include <string>

#include "flemc/control/emc_channel.hpp"
#include "flemc/control/emc_stability.hpp"
#include "flemc/control/fl_emc_options.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc {

enum class ChannelGroup { kHorizontal = 0, kVertical = 1, kYaw = 2 };
inline constexpr int kNumChannelGroups = 3;
const char* describe(ChannelGroup group);

/// Measurement delay [control steps] of every chain derivative a channel group can measure:
/// position channels r, -, a, s; yaw psi, eta. Derived outputs (acceleration from the
/// accelerometer and the attitude, jerk and heading rate from the gyro and the attitude) take
/// the larger delay of their two sensors, because the controller holds the attitude between
/// samples.
struct OutputDelays {
  std::array<int, kMaxChainOrder> position{};
  std::array<int, kMaxChainOrder> yaw{};
  /// Each sensor's own delay (what a derived output's parts are aligned with).
  int attitude_sensor = 0;
  int gyro_sensor = 0;
  int accelerometer_sensor = 0;
};
/// Latencies [s] rounded to steps of step_s.
OutputDelays outputDelaySteps(double position_latency_s, double attitude_latency_s,
                              double gyro_latency_s, double accelerometer_latency_s,
                              double step_s);

/// The rotor lag the design uses when the options do not set one: the mean of the vehicle's
/// up and down motor time constants [s].
double vehicleRotorTimeConstant(const Vehicle& vehicle);

/// Derived control bandwidth [Hz] for a rotor lag tau [s]: min(kMaxDerivedControlBandwidth_hz,
/// f_lag / kLagToControlBandwidthRatio) with f_lag = 1 / (2 pi tau) (tau = 0: the maximum). A
/// slower rotor gets a slower position loop; measured on the robustness grid, the crazyflie's
/// 72 ms lag needs about 0.55 Hz to never diverge where SE(3) holds, and the 19 ms of the
/// hummingbird and the iris hold every cell at 0.8 Hz (experiments/robustness).
inline constexpr double kMaxDerivedControlBandwidth_hz = 0.8;
inline constexpr double kLagToControlBandwidthRatio = 4.0;
double derivedControlBandwidth(double rotor_time_constant_s);

/// The rotor lag of the design: options.rotor_time_constant_s, else the vehicle's (>= 0, else
/// std::invalid_argument naming the key).
double designRotorTimeConstant(const FlEmcOptions& options, double vehicle_rotor_time_constant_s);

/// The options with every unset bandwidth filled in: control loops with
/// derivedControlBandwidth(the design's rotor lag). An unset predictor bandwidth is refused
/// (std::invalid_argument naming the key).
FlEmcOptions resolvedFlEmcOptions(const FlEmcOptions& options,
                                  double vehicle_rotor_time_constant_s);

/// What the identified disturbance model (options.disturbance_model) makes of one group: its
/// disturbance order and, for a non-white identified channel, the Kalman design of the block that
/// holds the disturbance (emc_channel.hpp, DisturbanceBlockNoise). Horizontal takes
/// specific_force_x and _y (x and y share one design: the larger intensity, the higher order),
/// vertical specific_force_z, yaw angular_acceleration_z. Without a model, or for a white
/// channel: options.disturbance_order and the bandwidth placement.
struct GroupDisturbanceDesign {
  DisturbanceOrder order = DisturbanceOrder::kRandomWalk;
  std::optional<DisturbanceBlockNoise> kalman;
  int channel = -1;  ///< index into kIdentifiedDisturbanceChannels, -1 without a Kalman design
};
GroupDisturbanceDesign groupDisturbanceDesign(const FlEmcOptions& options, ChannelGroup group,
                                              double step_s);

class FlEmcDesign {
 public:
  /// Resolves the options (resolvedFlEmcOptions: options() holds the bandwidths used), validates
  /// them (ConfigError naming the key), control_rate_hz > 0 and the latencies
  /// within kMaxCompensatedDelay steps (std::invalid_argument naming the key), then places K and
  /// L for every group, with the latencies' delays in the channel specs and, when the rotor lag
  /// (options.rotor_time_constant_s, else vehicle_rotor_time_constant_s) is positive, a lag
  /// state in every channel whose control and predictor eigenvalue is the lag's own,
  /// exp(-T / tau): the design does not speed the rotors up, it stops fighting them.
  FlEmcDesign(const FlEmcOptions& options, double control_rate_hz,
              double vehicle_rotor_time_constant_s);

  const EmcChannelDesign& group(ChannelGroup g) const { return groups_[static_cast<int>(g)]; }
  const FlEmcOptions& options() const { return options_; }
  double step_s() const { return step_s_; }
  /// The compensated delays of options().measurement_latency.
  const OutputDelays& delays() const { return delays_; }
  /// The rotor lag in the embedded models [s] (0: none).
  double rotorTimeConstant() const { return rotor_time_constant_s_; }

 private:
  EmcChannelDesign makeDesignGroup(ChannelGroup g) const;

  FlEmcOptions options_;
  double step_s_;
  double rotor_time_constant_s_;
  OutputDelays delays_;
  std::array<EmcChannelDesign, kNumChannelGroups> groups_;
};

/// Which predictor gains came from where: one line per group (order, source channel, Kalman
/// poles [Hz], clamping), or one line saying there is no disturbance model.
std::string describeDisturbanceDesign(const FlEmcDesign& design);

/// What the linear pre-check assumes about the loop, per sensor and per group.
struct FlEmcLoopConditions {
  /// Sensor rates [Hz]; kSampleEveryStep or >= the controller rate: every step; 0: disabled.
  double position_rate_hz = kSampleEveryStep;
  double attitude_rate_hz = kSampleEveryStep;
  double gyro_rate_hz = kSampleEveryStep;
  double accelerometer_rate_hz = kSampleEveryStep;
  /// Sensor latencies [s], rounded to control steps. A derived output (acceleration, jerk,
  /// heading rate) takes the larger latency of its sensor and the attitude sensor.
  double position_latency_s = 0.0;
  double attitude_latency_s = 0.0;
  double gyro_latency_s = 0.0;
  double accelerometer_latency_s = 0.0;
  double rotor_time_constant_s = 0.0;  ///< first-order rotor lag seen by every channel [s]
  /// True command effectiveness / modelled, per group (horizontal, vertical, yaw).
  std::array<double, kNumChannelGroups> plant_gain{1.0, 1.0, 1.0};
  /// Phase of the loop gain, every group [rad] (margin analysis; 0 for a real plant).
  double plant_phase_rad = 0.0;
  /// Latency added to every sensor [s], not rounded (fractional steps interpolate).
  double extra_latency_s = 0.0;
};

struct FlEmcStability {
  /// Per-control-step spectral radius of each group's closed loop (< 1: stable).
  std::array<double, kNumChannelGroups> spectral_radius{};
  double worst_spectral_radius = 0.0;
  ChannelGroup worst_group = ChannelGroup::kHorizontal;
  /// 1 - worst spectral radius (negative when unstable).
  double margin() const { return 1.0 - worst_spectral_radius; }
  bool stable(double required_margin = 0.0) const { return margin() > required_margin; }
};

/// Linear closed loop of every group under `conditions` (emc_stability.hpp). Throws
/// std::invalid_argument for inconsistent conditions.
FlEmcStability checkFlEmcStability(const FlEmcDesign& design,
                                   const FlEmcLoopConditions& conditions);
/// The same for one group: its per-step spectral radius.
double checkFlEmcGroupStability(const FlEmcDesign& design, const FlEmcLoopConditions& conditions,
                                ChannelGroup group);

}  // namespace flemc
