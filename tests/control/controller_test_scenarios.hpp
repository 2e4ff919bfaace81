#pragma once
// Scenarios shared by the controller tests.
#include "flemc/sim/scenario.hpp"

namespace flemc::testing {

/// Truth = the controller's model: instantaneous rotors, no drag, no wind, no noise, every
/// sensor at the controller rate without latency.
inline Scenario idealScenario(double duration_s, double controller_rate_hz = 500.0) {
  Scenario s;
  s.name = "ideal";
  s.duration_s = duration_s;
  s.controller_rate_hz = controller_rate_hz;
  s.physics_rate_hz = 1000.0;
  s.mismatch.motor_time_constant_scale = 0.0;
  s.mismatch.rotor_drag_scale = 0.0;
  s.sensors.position.rate_hz = controller_rate_hz;
  s.sensors.attitude.rate_hz = controller_rate_hz;
  s.sensors.gyro.rate_hz = controller_rate_hz;
  s.sensors.accelerometer.rate_hz = controller_rate_hz;
  return s;
}

/// The default sensors (position 200 Hz, ...) and the vehicle's rotor lag, no noise or wind.
inline Scenario defaultScenario(double duration_s) {
  Scenario s;
  s.name = "default";
  s.duration_s = duration_s;
  return s;
}

/// An honest hover: 20 % mass error, 3 m/s wind with turbulence, rotor drag, sensor noise.
inline Scenario windyHover(double duration_s) {
  Scenario s = defaultScenario(duration_s);
  s.name = "windy_hover";
  s.mismatch.mass_scale = 1.2;
  s.wind.mean_W_m_s = Vec3(3.0, 0.0, 0.0);
  s.wind.turbulence.intensity_m_s = Vec3::Constant(0.5);
  s.sensors.position.noise_sigma_m = 0.002;
  s.sensors.attitude.noise_sigma_rad = 0.002;
  s.sensors.gyro.noise_sigma_rad_s = 0.005;
  s.sensors.accelerometer.noise_sigma_m_s2 = 0.05;
  return s;
}

}  // namespace flemc::testing
