#include "flemc/control/fl_emc_design.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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

EmcChannelDesign makeGroup(const ChannelGroupOptions& group, int chain_order,
                           const MeasuredDerivatives& measured, DisturbanceOrder disturbance,
                           const std::array<int, kMaxChainOrder>& delay_by_derivative,
                           double step_s) {
  EmbeddedModelSpec spec;
  spec.chain_order = chain_order;
  spec.disturbance_order = disturbance;
  spec.measured = measured;
  spec.step_s = step_s;
  for (int j = 0; j < measured.count; ++j) {
    spec.delay_steps[j] = delay_by_derivative[measured.index[j]];
  }
  const int num_states = chain_order + stateCount(disturbance);
  const auto control = group.control.eigenvalues(chain_order, step_s);
  const auto predictor = group.predictor.eigenvalues(num_states, step_s);
  return EmcChannelDesign(spec, std::span(control.data(), chain_order),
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

FlEmcDesign::FlEmcDesign(const FlEmcOptions& options, double control_rate_hz)
    : options_(validated(options, control_rate_hz)),
      step_s_(1.0 / control_rate_hz),
      delays_(latencyDelays(options_.measurement_latency, step_s_)),
      groups_{makeGroup(options_.horizontal, kMaxChainOrder,
                        measuredDerivatives(options_.position_measurements),
                        options_.disturbanceOrder(), delays_.position, step_s_),
              makeGroup(options_.vertical, kMaxChainOrder,
                        measuredDerivatives(options_.position_measurements),
                        options_.disturbanceOrder(), delays_.position, step_s_),
              makeGroup(options_.yaw, kYawChainOrder,
                        measuredDerivatives(options_.yaw_measurements),
                        options_.disturbanceOrder(), delays_.yaw, step_s_)} {}

FlEmcStability checkFlEmcStability(const FlEmcDesign& design,
                                   const FlEmcLoopConditions& conditions) {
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
  const std::array<int, 4>& position_delay = delays.position;
  const std::array<int, 4>& yaw_delay = delays.yaw;

  FlEmcStability result;
  for (int g = 0; g < kNumChannelGroups; ++g) {
    const auto group = static_cast<ChannelGroup>(g);
    const EmcChannelDesign& channel = design.group(group);
    const bool is_yaw = group == ChannelGroup::kYaw;
    ChannelLoopConditions loop;
    for (int j = 0; j < channel.model().num_outputs; ++j) {
      const int k = channel.model().spec.measured.index[j];
      loop.sample_rate_hz[j] = is_yaw ? yaw_rate[k] : position_rate[k];
      loop.delay_steps[j] = is_yaw ? yaw_delay[k] : position_delay[k];
    }
    loop.actuator_time_constant_s = conditions.rotor_time_constant_s;
    loop.plant_gain = conditions.plant_gain[g];
    result.spectral_radius[g] = checkChannelStability(channel, loop).spectral_radius;
    if (g == 0 || result.spectral_radius[g] > result.worst_spectral_radius) {
      result.worst_spectral_radius = result.spectral_radius[g];
      result.worst_group = group;
    }
  }
  return result;
}

}  // namespace flemc
