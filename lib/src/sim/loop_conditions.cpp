#include "flemc/sim/loop_conditions.hpp"

namespace flemc {
namespace {

double rateOf(bool enabled, double rate_hz) { return enabled ? rate_hz : 0.0; }

}  // namespace

double horizontalPlantGain(double thrust_coefficient_scale, double inertia_scale,
                           double mass_scale, bool accelerometer) {
  const double torque = thrust_coefficient_scale / inertia_scale;
  // Without an accelerometer the decoupling divides by the controller's zeta (the thrust it
  // commands over its model mass; T = m g / k_f-scale in equilibrium) instead of the truth's
  // (g): it over-steers by k_f / m.
  return accelerometer ? torque : torque * thrust_coefficient_scale / mass_scale;
}

FlEmcLoopConditions loopConditionsFromScenario(const Scenario& scenario, const Vehicle& nominal) {
  const SensorOptions& s = scenario.sensors;
  FlEmcLoopConditions c;
  c.position_rate_hz = rateOf(s.position.enabled, s.position.rate_hz);
  c.attitude_rate_hz = rateOf(s.attitude.enabled, s.attitude.rate_hz);
  c.gyro_rate_hz = rateOf(s.gyro.enabled, s.gyro.rate_hz);
  c.accelerometer_rate_hz = rateOf(s.accelerometer.enabled, s.accelerometer.rate_hz);
  c.position_latency_s = s.position.latency_s;
  c.attitude_latency_s = s.attitude.latency_s;
  c.gyro_latency_s = s.gyro.latency_s;
  c.accelerometer_latency_s = s.accelerometer.latency_s;
  const Vehicle truth = applyMismatch(nominal, scenario.mismatch);
  c.rotor_time_constant_s =
      0.5 * (truth.motor_time_constant_up_s + truth.motor_time_constant_down_s);
  const ModelMismatch& m = scenario.mismatch;
  c.plant_gain[static_cast<int>(ChannelGroup::kHorizontal)] =
      horizontalPlantGain(m.thrust_coefficient_scale, m.inertia_scale, m.mass_scale,
                          c.accelerometer_rate_hz > 0.0);
  c.plant_gain[static_cast<int>(ChannelGroup::kVertical)] =
      m.thrust_coefficient_scale / m.mass_scale;
  c.plant_gain[static_cast<int>(ChannelGroup::kYaw)] =
      m.drag_torque_coefficient_scale / m.inertia_scale;
  return c;
}

}  // namespace flemc
