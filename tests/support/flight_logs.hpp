#pragma once
// Flight logs for tests of several folders (logs, identify).
#include "flemc/logs/flight_log.hpp"

namespace flemc::test {

/// A log of n samples with every signal of `flemc simulate`'s (rotor-speed commands, measured
/// rotor speeds), uninitialised.
inline FlightLog rotorSpeedFlightLog(Eigen::Index n) {
  FlightLog log;
  log.t_s.resize(n);
  log.p_W_m.resize(n, 3);
  log.v_W_mps.resize(n, 3);
  log.q_WB_wxyz.resize(n, 4);
  log.w_B_radps.resize(n, 3);
  log.f_B_mps2.resize(n, 3);
  log.motor_cmd.resize(n, 4);
  log.rotor_speed_radps.resize(n, 4);
  log.motor_cmd_unit = MotorCommandUnit::kRotorSpeedRadPerS;
  return log;
}

}  // namespace flemc::test
