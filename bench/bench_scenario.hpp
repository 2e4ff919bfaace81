#pragma once
// The closed loop the benchmarks fly (issue 4's speed target): 10 s at hover, 500 Hz controller,
// 1 kHz physics (the Scenario defaults), an X quadrotor with rotor drag, realistic sensor noise
// and 3 m/s wind with turbulence: everything the simulator can do costs its time. One definition
// for bench/simulation.cpp and bench/controllers.cpp.

#include "flemc/model/vehicle.hpp"
#include "flemc/sim/scenario.hpp"

namespace flemc::bench {

inline constexpr double kDuration_s = 10.0;

inline Vehicle benchVehicle() {
  Vehicle v;
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.1).asDiagonal();
  return v;
}

inline Scenario benchScenario() {
  Scenario s;
  s.duration_s = kDuration_s;
  s.sensors.position.noise_sigma_m = 0.002;
  s.sensors.attitude.noise_sigma_rad = 0.002;
  s.sensors.gyro.noise_sigma_rad_s = 0.005;
  s.sensors.accelerometer.noise_sigma_m_s2 = 0.05;
  s.wind.mean_W_m_s = Vec3(3.0, 0.0, 0.0);
  s.wind.turbulence.intensity_m_s = Vec3::Constant(0.5);
  return s;
}

}  // namespace flemc::bench
