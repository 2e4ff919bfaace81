#include "flemc/control/fl_emc_design.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace flemc {
namespace {

constexpr int kYawChainOrder = 2;

FlEmcOptions validated(const FlEmcOptions& options, double control_rate_hz) {
  if (!(control_rate_hz > 0.0) || !std::isfinite(control_rate_hz)) {
    throw std::invalid_argument("FL-EMC design: controller rate must be positive, got " +
                                std::to_string(control_rate_hz) + " Hz");
  }
  options.validate();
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
                           double step_s, double rotor_time_constant_s) {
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
                          std::span(predictor.data(), num_states));
}

int steps(double latency_s, double step_s) {
  return static_cast<int>(std::lround(latency_s / step_s));
}

OutputDelays latencyDelays(const MeasurementLatency& l, double step_s) {
  return outputDelaySteps(l.position_s, l.attitude_s, l.gyro_s, l.accelerometer_s, step_s);
}

}  // namespace

OutputDelays outputDelaySteps(double position_latency_s, double attitude_latency_s,
                              double gyro_latency_s, double accelerometer_latency_s,
                              double step_s) {
  const int attitude = steps(attitude_latency_s, step_s);
  OutputDelays d;
  d.position = {steps(position_latency_s, step_s), 0,
                std::max(attitude, steps(accelerometer_latency_s, step_s)),
                std::max(attitude, steps(gyro_latency_s, step_s))};
  d.yaw = {attitude, std::max(attitude, steps(gyro_latency_s, step_s)), 0, 0};
  d.attitude_sensor = attitude;
  d.gyro_sensor = steps(gyro_latency_s, step_s);
  d.accelerometer_sensor = steps(accelerometer_latency_s, step_s);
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
      groups_{makeGroup(options_.horizontal, kMaxChainOrder,
                        measuredDerivatives(options_.position_measurements),
                        options_.disturbanceOrder(), delays_.position, step_s_,
                        rotor_time_constant_s_),
              makeGroup(options_.vertical, kMaxChainOrder,
                        measuredDerivatives(options_.position_measurements),
                        options_.disturbanceOrder(), delays_.position, step_s_,
                        rotor_time_constant_s_),
              makeGroup(options_.yaw, kYawChainOrder,
                        measuredDerivatives(options_.yaw_measurements),
                        options_.disturbanceOrder(), delays_.yaw, step_s_,
                        rotor_time_constant_s_)} {}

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
