#include "flemc/core/fl_emc_design.hpp"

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
  return options;
}

EmcChannelDesign makeGroup(const ChannelGroupOptions& group, int chain_order,
                           const MeasuredDerivatives& measured, DisturbanceOrder disturbance,
                           double step_s) {
  EmbeddedModelSpec spec;
  spec.chain_order = chain_order;
  spec.disturbance_order = disturbance;
  spec.measured = measured;
  spec.step_s = step_s;
  const int num_states = chain_order + stateCount(disturbance);
  const auto control = group.control.eigenvalues(chain_order, step_s);
  const auto predictor = group.predictor.eigenvalues(num_states, step_s);
  return EmcChannelDesign(spec, std::span(control.data(), chain_order),
                          std::span(predictor.data(), num_states));
}

int periodSteps(bool enabled, double rate_hz, double controller_rate_hz) {
  if (!enabled) return 0;
  return std::max(1, static_cast<int>(std::lround(controller_rate_hz / rate_hz)));
}

int latencySteps(double latency_s, double controller_rate_hz) {
  return static_cast<int>(std::lround(latency_s * controller_rate_hz));
}

}  // namespace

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
      groups_{makeGroup(options_.horizontal, kMaxChainOrder,
                        measuredDerivatives(options_.position_measurements),
                        options_.disturbanceOrder(), step_s_),
              makeGroup(options_.vertical, kMaxChainOrder,
                        measuredDerivatives(options_.position_measurements),
                        options_.disturbanceOrder(), step_s_),
              makeGroup(options_.yaw, kYawChainOrder,
                        measuredDerivatives(options_.yaw_measurements),
                        options_.disturbanceOrder(), step_s_)} {}

FlEmcLoopConditions FlEmcLoopConditions::fromScenario(const Scenario& scenario,
                                                      const Vehicle& nominal) {
  const double rate = scenario.controller_rate_hz;
  const SensorOptions& s = scenario.sensors;
  FlEmcLoopConditions c;
  c.position_period_steps = periodSteps(s.position.enabled, s.position.rate_hz, rate);
  c.attitude_period_steps = periodSteps(s.attitude.enabled, s.attitude.rate_hz, rate);
  c.gyro_period_steps = periodSteps(s.gyro.enabled, s.gyro.rate_hz, rate);
  c.accelerometer_period_steps =
      periodSteps(s.accelerometer.enabled, s.accelerometer.rate_hz, rate);
  c.position_latency_steps = latencySteps(s.position.latency_s, rate);
  c.attitude_latency_steps = latencySteps(s.attitude.latency_s, rate);
  c.gyro_latency_steps = latencySteps(s.gyro.latency_s, rate);
  c.accelerometer_latency_steps = latencySteps(s.accelerometer.latency_s, rate);
  const Vehicle truth = applyMismatch(nominal, scenario.mismatch);
  c.rotor_time_constant_s = 0.5 * (truth.motor_time_constant_up_s + truth.motor_time_constant_down_s);
  const ModelMismatch& m = scenario.mismatch;
  c.plant_gain[static_cast<int>(ChannelGroup::kHorizontal)] =
      m.thrust_coefficient_scale / m.inertia_scale;
  c.plant_gain[static_cast<int>(ChannelGroup::kVertical)] =
      m.thrust_coefficient_scale / m.mass_scale;
  c.plant_gain[static_cast<int>(ChannelGroup::kYaw)] =
      m.drag_torque_coefficient_scale / m.inertia_scale;
  return c;
}

FlEmcStability checkFlEmcStability(const FlEmcDesign& design,
                                   const FlEmcLoopConditions& conditions) {
  // Output j of each group and the sensor that delivers it (derived outputs also need the
  // attitude, which the controller holds between samples: the sensor of the derivative sets the
  // rate, the slower latency of the two applies).
  const auto positionGroup = [&](ChannelGroup g) {
    ChannelLoopConditions c;
    c.sample_period_steps = {conditions.position_period_steps,
                             conditions.accelerometer_period_steps,
                             conditions.gyro_period_steps, 0};
    const PositionMeasurementSet set = design.options().position_measurements;
    int latency = conditions.position_latency_steps;
    if (set != PositionMeasurementSet::kPosition) {
      latency = std::max({latency, conditions.accelerometer_latency_steps,
                          conditions.attitude_latency_steps});
    }
    if (set == PositionMeasurementSet::kPositionAccelerationJerk) {
      latency = std::max(latency, conditions.gyro_latency_steps);
    }
    c.measurement_delay_steps = latency;
    c.actuator_time_constant_s = conditions.rotor_time_constant_s;
    c.plant_gain = conditions.plant_gain[static_cast<int>(g)];
    return c;
  };
  ChannelLoopConditions yaw;
  yaw.sample_period_steps = {conditions.attitude_period_steps, conditions.gyro_period_steps, 0,
                             0};
  yaw.measurement_delay_steps =
      design.options().yaw_measurements == YawMeasurementSet::kAngleRate
          ? std::max(conditions.attitude_latency_steps, conditions.gyro_latency_steps)
          : conditions.attitude_latency_steps;
  yaw.actuator_time_constant_s = conditions.rotor_time_constant_s;
  yaw.plant_gain = conditions.plant_gain[static_cast<int>(ChannelGroup::kYaw)];

  const std::array<ChannelLoopConditions, kNumChannelGroups> loops{
      positionGroup(ChannelGroup::kHorizontal), positionGroup(ChannelGroup::kVertical), yaw};
  FlEmcStability result;
  for (int g = 0; g < kNumChannelGroups; ++g) {
    result.spectral_radius[g] =
        checkChannelStability(design.group(static_cast<ChannelGroup>(g)), loops[g])
            .spectral_radius;
    if (g == 0 || result.spectral_radius[g] > result.worst_spectral_radius) {
      result.worst_spectral_radius = result.spectral_radius[g];
      result.worst_group = static_cast<ChannelGroup>(g);
    }
  }
  return result;
}

}  // namespace flemc
