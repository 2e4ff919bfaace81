#pragma once
// A synthetic flight (synthetic_6dof.hpp) as a canonical FlightLog, the form `flemc simulate`
// writes: rotor-speed commands in m1..m4, measured rotor speeds in rpm1..rpm4 [rad/s].

#include "flemc/identify/identification_data.hpp"
#include "flemc/logs/flight_log.hpp"
#include "support/flight_logs.hpp"

namespace flemc::test {

inline FlightLog toFlightLog(const IdentificationData& d) {
  const Eigen::Index n = static_cast<Eigen::Index>(d.size());
  FlightLog log = rotorSpeedFlightLog(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    log.t_s[i] = d.t_s[k];
    log.p_W_m.row(i) = d.p_W[k].transpose();
    log.v_W_mps.row(i) = d.v_W[k].transpose();
    log.q_WB_wxyz.row(i) << d.q_WB[k].w(), d.q_WB[k].x(), d.q_WB[k].y(), d.q_WB[k].z();
    log.w_B_radps.row(i) = d.w_B[k].transpose();
    log.f_B_mps2.row(i) = d.f_B[k].transpose();
    log.motor_cmd.row(i) = d.rotor_command[k].transpose();
    log.rotor_speed_radps.row(i) = d.rotor_input[k].transpose();
  }
  return log;
}

}  // namespace flemc::test
