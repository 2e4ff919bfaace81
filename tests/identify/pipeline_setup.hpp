#pragma once
// The set-up the identification pipeline tests share: identify a synthetic 6-DOF flight
// (synthetic_6dof.hpp) that starts in the air, with its noise levels known, from a prior
// 40 % heavy in inertia, 20 % low in k_f, without rotor drag and with a 20 ms motor lag.

#include <string>

#include "flemc/identify/identification.hpp"
#include "identify/synthetic_6dof.hpp"

namespace flemc::test {

inline IdentifyConfig pipelineConfig(const Synthetic6Dof& truth, const std::string& log) {
  IdentifyConfig c;
  c.log = log;
  c.airborne.min_altitude_m = -1.0;  // the flight starts in the air
  c.specific_force_noise_mps2 = truth.accel_noise_mps2;
  c.velocity_noise_mps = truth.velocity_noise_mps;
  c.output_error = false;
  return c;
}

inline Vehicle pipelinePrior(const Synthetic6Dof& truth) {
  Vehicle prior = truth.vehicle;
  prior.inertia_kgm2 *= 1.4;
  prior.thrust_coefficient *= 0.8;
  prior.rotor_drag_per_s.setZero();
  prior.motor_time_constant_up_s = prior.motor_time_constant_down_s = 0.02;
  return prior;
}

}  // namespace flemc::test
