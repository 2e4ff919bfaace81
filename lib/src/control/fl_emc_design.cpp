#include "flemc/control/fl_emc_design.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "flemc/control/pole_placement.hpp"
#include "flemc/control/stated_latency.hpp"
#include "flemc/model/types.hpp"

namespace flemc {
namespace {

constexpr int kYawChainOrder = 2;
// Where an identified specific force (position chains) or angular acceleration (the yaw
// chain's input) acts: chain derivative 2.
constexpr int kAccelerationDerivative = 2;

FlEmcOptions validated(const FlEmcOptions& options, double control_rate_hz) {
  if (!(control_rate_hz > 0.0) || !std::isfinite(control_rate_hz)) {
    throw std::invalid_argument("FL-EMC design: controller rate must be positive, got " +
                                std::to_string(control_rate_hz) + " Hz");
  }
  options.validate();
  if (options.disturbance_model.file && !options.disturbance_model.identified.loaded()) {
    throw std::invalid_argument("controller.fl_emc.disturbance_model.file: '" +
                                *options.disturbance_model.file +
                                "' was not read (configs read it when they are loaded)");
  }
  const MeasurementLatency& l = options.measurement_latency;
  const std::pair<const char*, double> latencies[] = {{"position", l.position_s},
                                                       {"attitude", l.attitude_s},
                                                       {"gyro", l.gyro_s},
                                                       {"accelerometer", l.accelerometer_s}};
  for (const auto& [key, latency_s] : latencies) {
    const double steps = std::round(latency_s * control_rate_hz);
    if (steps > kMaxCompensatedDelay) {
      throw std::invalid_argument(
          std::string("controller.fl_emc.measurement_latency.") + key + ": " +
          std::to_string(latency_s) + " s is " + std::to_string(static_cast<long>(steps)) +
          " control steps at " + std::to_string(control_rate_hz) + " Hz, more than the " +
          std::to_string(kMaxCompensatedDelay) + " the predictor compensates");
    }
  }
  return options;
}

/// The eigenvalues with `lag_eigenvalue` inserted at index `at` when there is a lag state.
std::array<double, kMaxEmcStates> withLagEigenvalue(std::array<double, kMaxEmcStates> values,
                                                    int count, int at, bool lag,
                                                    double lag_eigenvalue) {
  if (!lag) return values;
  for (int k = count; k > at; --k) values[k] = values[k - 1];
  values[at] = lag_eigenvalue;
  return values;
}

EmcChannelDesign makeGroup(const ChannelGroupOptions& group, int chain_order,
                           const MeasuredDerivatives& measured, DisturbanceOrder disturbance,
                           const std::array<int, kMaxChainOrder>& delay_by_derivative,
                           double step_s, double rotor_time_constant_s,
                           const std::optional<DisturbanceBlockNoise>& kalman) {
  EmbeddedModelSpec spec;
  spec.chain_order = chain_order;
  spec.disturbance_order = disturbance;
  spec.measured = measured;
  spec.step_s = step_s;
  spec.actuator_time_constant_s = rotor_time_constant_s;
  for (int j = 0; j < measured.count; ++j) {
    spec.delay_steps[j] = delay_by_derivative[measured.index[j]];
  }
  const bool lag = spec.hasLag();
  const int lag_states = lag ? 1 : 0;
  const double lag_eigenvalue = lag ? std::exp(-step_s / rotor_time_constant_s) : 0.0;
  const int num_states = chain_order + lag_states + stateCount(disturbance);
  const auto control =
      withLagEigenvalue(group.control.eigenvalues(chain_order, step_s), chain_order,
                        chain_order, lag, lag_eigenvalue);
  const auto predictor = withLagEigenvalue(
      group.predictor.eigenvalues(num_states - lag_states, step_s), num_states - lag_states,
      chain_order, lag, lag_eigenvalue);
  return EmcChannelDesign(spec, std::span(control.data(), chain_order + lag_states),
                          std::span(predictor.data(), num_states), kalman);
}

/// The variance of the samples of the group's highest measured derivative (the output that
/// corrects the disturbance block): position r; acceleration R f_B + g_W (accelerometer noise,
/// and the attitude error tilting gravity, g sigma_att); jerk R [w_y f_z, -w_x f_z, chi] (gyro
/// noise times the specific force, about g in flight); heading psi; heading rate b_psi w_B (gyro,
/// near level).
double lastOutputVariance(ChannelGroup group, int derivative, const SensorNoiseStatement& n) {
  const auto sq = [](double x) { return x * x; };
  if (group == ChannelGroup::kYaw) {
    return derivative == 0 ? sq(n.attitude_rad) : sq(n.gyro_rad_s);
  }
  switch (derivative) {
    case 0:
      return sq(n.position_m);
    case 2:
      return sq(n.accelerometer_m_s2) + sq(kGravity * n.attitude_rad);
    default:
      return sq(kGravity * n.gyro_rad_s);
  }
}

/// Indices into kIdentifiedDisturbanceChannels of the channels behind a group.
struct GroupChannels {
  std::array<int, 2> index{};
  int count = 0;
};
GroupChannels identifiedChannelsOf(ChannelGroup group) {
  switch (group) {
    case ChannelGroup::kHorizontal:
      return {{0, 1}, 2};  // specific_force_x, _y: x and y share one design
    case ChannelGroup::kVertical:
      return {{2, 0}, 1};  // specific_force_z
    case ChannelGroup::kYaw:
      return {{5, 0}, 1};  // angular_acceleration_z
  }
  return {};
}

}  // namespace

GroupDisturbanceDesign groupDisturbanceDesign(const FlEmcOptions& options, ChannelGroup group,
                                              double step_s) {
  GroupDisturbanceDesign out;
  out.order = options.disturbanceOrder();
  const DisturbanceModelOptions& model = options.disturbance_model;
  if (!model.identified.loaded()) return out;
  const GroupChannels channels = identifiedChannelsOf(group);
  // x and y share one design: the larger intensity (the faster filter), the higher order.
  const IdentifiedDisturbanceChannel* chosen = nullptr;
  int order = 1;
  for (int k = 0; k < channels.count; ++k) {
    const IdentifiedDisturbanceChannel& c = model.identified.channel(channels.index[k]);
    if (c.white()) continue;
    order = std::max(order, c.emc_disturbance_order);
    if (chosen == nullptr || c.intensity > chosen->intensity) {
      chosen = &c;
      out.channel = channels.index[k];
    }
  }
  if (chosen == nullptr) return out;  // white: the bandwidth design, documented
  out.order = static_cast<DisturbanceOrder>(order);
  const MeasuredDerivatives measured = group == ChannelGroup::kYaw
                                           ? measuredDerivatives(options.yaw_measurements)
                                           : measuredDerivatives(options.position_measurements);
  DisturbanceBlockNoise noise;
  const int last_output = measured.index[measured.count - 1];
  noise.measurement_variance = lastOutputVariance(group, last_output, model.sensor_noise);
  // The identified driving noise over one control step (a Gauss-Markov process's one-step
  // variance s^2 (1 - a^2) is q T to first order in T / tau) acts where the identified quantity
  // does: a specific force on the acceleration (chain derivative 2) of a position chain, an
  // angular acceleration on the yaw chain's input, i.e. on its disturbance d.
  const double identified_variance = chosen->intensity * step_s;
  const bool yaw = group == ChannelGroup::kYaw;
  const int chain_order = yaw ? kYawChainOrder : kMaxChainOrder;
  noise.extra_noise_derivative = kAccelerationDerivative;  // yaw: its chain order, so d
  noise.extra_noise_variance = identified_variance;
  // The embedded disturbance d proper (for a position chain the input-level error the residual
  // of the specific force does not show) keeps the group's predictor bandwidth f_p: a noise
  // through k integrators to the measured output (k = chain order - last measured derivative +
  // disturbance order) seen with measurement noise r puts the Kalman poles on a Butterworth
  // pattern of radius (q_c / r_c)^(1/2k) rad/s (q_c, r_c the continuous intensities: q_c = var
  // per step / T, r_c = r T), so q_c = (2 pi f_p)^(2k) r T gives radius 2 pi f_p.
  const int k = chain_order - last_output + stateCount(out.order);
  const PoleSet& predictor = yaw ? options.yaw.predictor
                                 : (group == ChannelGroup::kHorizontal ? options.horizontal.predictor
                                                                       : options.vertical.predictor);
  const double omega_p = 2.0 * std::numbers::pi * predictor.bandwidth_hz.value_or(0.0);
  noise.disturbance_variance =
      std::pow(omega_p, 2 * k) * noise.measurement_variance * step_s * step_s;
  noise.min_bandwidth_hz = model.min_bandwidth_hz;
  noise.max_bandwidth_hz = model.max_bandwidth_hz;
  out.kalman = noise;
  return out;
}

namespace {

OutputDelays latencyDelays(const MeasurementLatency& l, double step_s) {
  return outputDelaySteps(l.position_s, l.attitude_s, l.gyro_s, l.accelerometer_s, step_s);
}

}  // namespace

OutputDelays outputDelaySteps(double position_latency_s, double attitude_latency_s,
                              double gyro_latency_s, double accelerometer_latency_s,
                              double step_s) {
  const int attitude = latencySteps(attitude_latency_s, step_s);
  OutputDelays d;
  d.position = {latencySteps(position_latency_s, step_s), 0,
                std::max(attitude, latencySteps(accelerometer_latency_s, step_s)),
                std::max(attitude, latencySteps(gyro_latency_s, step_s))};
  d.yaw = {attitude, std::max(attitude, latencySteps(gyro_latency_s, step_s)), 0, 0};
  d.attitude_sensor = attitude;
  d.gyro_sensor = latencySteps(gyro_latency_s, step_s);
  d.accelerometer_sensor = latencySteps(accelerometer_latency_s, step_s);
  return d;
}

const char* describe(ChannelGroup group) {
  switch (group) {
    case ChannelGroup::kHorizontal:
      return "horizontal";
    case ChannelGroup::kVertical:
      return "vertical";
    case ChannelGroup::kYaw:
      return "yaw";
  }
  return "?";
}

double vehicleRotorTimeConstant(const Vehicle& vehicle) {
  return 0.5 * (vehicle.motor_time_constant_up_s + vehicle.motor_time_constant_down_s);
}

double derivedControlBandwidth(double rotor_time_constant_s) {
  if (!(rotor_time_constant_s > 0.0)) return kMaxDerivedControlBandwidth_hz;
  const double lag_bandwidth_hz = 1.0 / (2.0 * std::numbers::pi * rotor_time_constant_s);
  return std::min(kMaxDerivedControlBandwidth_hz, lag_bandwidth_hz / kLagToControlBandwidthRatio);
}

double designRotorTimeConstant(const FlEmcOptions& options, double vehicle_rotor_time_constant_s) {
  const double tau = options.rotor_time_constant_s.value_or(vehicle_rotor_time_constant_s);
  if (!(tau >= 0.0) || !std::isfinite(tau)) {
    throw std::invalid_argument(
        "controller.fl_emc.rotor_time_constant: the rotor lag must be non-negative, got " +
        std::to_string(tau) + " s");
  }
  return tau;
}

FlEmcOptions resolvedFlEmcOptions(const FlEmcOptions& options,
                                  double vehicle_rotor_time_constant_s) {
  FlEmcOptions o = options;
  const double control_hz =
      derivedControlBandwidth(designRotorTimeConstant(options, vehicle_rotor_time_constant_s));
  const std::pair<const char*, ChannelGroupOptions*> groups[] = {
      {"horizontal", &o.horizontal}, {"vertical", &o.vertical}, {"yaw", &o.yaw}};
  for (const auto& [name, group] : groups) {
    if (!group->control.bandwidth_hz) group->control.bandwidth_hz = control_hz;
    if (!group->predictor.bandwidth_hz && group->predictor.complementary_eigenvalues.empty()) {
      throw std::invalid_argument(std::string("controller.fl_emc.") + name +
                                  ".predictor.bandwidth: must be set (only control bandwidths "
                                  "are derived from the vehicle)");
    }
  }
  return o;
}

FlEmcDesign::FlEmcDesign(const FlEmcOptions& options, double control_rate_hz,
                         double vehicle_rotor_time_constant_s)
    : options_(validated(resolvedFlEmcOptions(options, vehicle_rotor_time_constant_s),
                         control_rate_hz)),
      step_s_(1.0 / control_rate_hz),
      rotor_time_constant_s_(designRotorTimeConstant(options_, vehicle_rotor_time_constant_s)),
      delays_(latencyDelays(options_.measurement_latency, step_s_)),
      groups_{makeDesignGroup(ChannelGroup::kHorizontal), makeDesignGroup(ChannelGroup::kVertical),
              makeDesignGroup(ChannelGroup::kYaw)} {}

EmcChannelDesign FlEmcDesign::makeDesignGroup(ChannelGroup g) const {
  const GroupDisturbanceDesign disturbance = groupDisturbanceDesign(options_, g, step_s_);
  switch (g) {
    case ChannelGroup::kHorizontal:
    case ChannelGroup::kVertical:
      return makeGroup(g == ChannelGroup::kHorizontal ? options_.horizontal : options_.vertical,
                       kMaxChainOrder, measuredDerivatives(options_.position_measurements),
                       disturbance.order, delays_.position, step_s_, rotor_time_constant_s_,
                       disturbance.kalman);
    case ChannelGroup::kYaw:
      break;
  }
  return makeGroup(options_.yaw, kYawChainOrder, measuredDerivatives(options_.yaw_measurements),
                   disturbance.order, delays_.yaw, step_s_, rotor_time_constant_s_,
                   disturbance.kalman);
}

std::string describeDisturbanceDesign(const FlEmcDesign& design) {
  const DisturbanceModelOptions& model = design.options().disturbance_model;
  std::ostringstream out;
  if (!model.identified.loaded()) {
    out << "predictor gains: pole placement from bandwidths (no disturbance_model)\n";
    return out.str();
  }
  out << "disturbance model: " << model.identified.source << "\n";
  for (int g = 0; g < kNumChannelGroups; ++g) {
    const auto group = static_cast<ChannelGroup>(g);
    const GroupDisturbanceDesign d = groupDisturbanceDesign(design.options(), group,
                                                            design.step_s());
    const KalmanBlockReport& k = design.group(group).kalmanBlock();
    out << "  " << describe(group) << ": order " << stateCount(d.order);
    if (!k.used) {
      out << ", predictor from bandwidths (identified channel white)\n";
      continue;
    }
    out << " from " << kIdentifiedDisturbanceChannels[d.channel]
        << ", Kalman predictor gain of states " << k.begin << ".." << k.begin + k.size - 1
        << " (q = " << model.identified.channel(d.channel).intensity
        << ", measurement variance " << d.kalman->measurement_variance
        << "), pole decay rates -ln|lambda| / (2 pi T) [Hz]:";
    for (int i = 0; i < k.size; ++i) {
      out << " " << bandwidthFromEigenvalue(std::abs(k.poles[i]), design.step_s());
    }
    if (k.clamped_poles > 0) {
      out << "; " << k.clamped_poles << " Kalman pole(s) outside [" << model.min_bandwidth_hz
          << ", " << model.max_bandwidth_hz << "] Hz moved onto the band";
    }
    if (!k.riccati_converged) out << "; the Riccati iteration did not settle";
    out << "\n";
  }
  return out.str();
}

double checkFlEmcGroupStability(const FlEmcDesign& design, const FlEmcLoopConditions& conditions,
                                ChannelGroup group) {
  const double T = design.step_s();
  // Outputs by chain derivative (position channels: r, -, a, s; yaw: psi, eta) and the sensor
  // behind each: its rate, and its latency (outputDelaySteps).
  const std::array<double, 4> position_rate{
      conditions.position_rate_hz, 0.0, conditions.accelerometer_rate_hz, conditions.gyro_rate_hz};
  const std::array<double, 4> yaw_rate{conditions.attitude_rate_hz, conditions.gyro_rate_hz, 0.0,
                                       0.0};
  const OutputDelays delays =
      outputDelaySteps(conditions.position_latency_s, conditions.attitude_latency_s,
                       conditions.gyro_latency_s, conditions.accelerometer_latency_s, T);
  const EmcChannelDesign& channel = design.group(group);
  const bool is_yaw = group == ChannelGroup::kYaw;
  ChannelLoopConditions loop;
  for (int j = 0; j < channel.model().num_outputs; ++j) {
    const int k = channel.model().spec.measured.index[j];
    loop.sample_rate_hz[j] = is_yaw ? yaw_rate[k] : position_rate[k];
    loop.delay_steps[j] = is_yaw ? delays.yaw[k] : delays.position[k];
  }
  loop.actuator_time_constant_s = conditions.rotor_time_constant_s;
  loop.plant_gain = conditions.plant_gain[static_cast<int>(group)];
  loop.plant_phase_rad = conditions.plant_phase_rad;
  loop.extra_delay_steps = conditions.extra_latency_s / T;
  return checkChannelStability(channel, loop).spectral_radius;
}

FlEmcStability checkFlEmcStability(const FlEmcDesign& design,
                                   const FlEmcLoopConditions& conditions) {
  FlEmcStability result;
  for (int g = 0; g < kNumChannelGroups; ++g) {
    const auto group = static_cast<ChannelGroup>(g);
    result.spectral_radius[g] = checkFlEmcGroupStability(design, conditions, group);
    if (g == 0 || result.spectral_radius[g] > result.worst_spectral_radius) {
      result.worst_spectral_radius = result.spectral_radius[g];
      result.worst_group = group;
    }
  }
  return result;
}

}  // namespace flemc
