#pragma once
// Writes a FlightLog as a PX4 ULog (.ulg, docs.px4.io "ULog File Format", version 1), so that a
// simulated flight opens in PX4's tools and goes through the same reader (ulog_flight_log.hpp)
// as a real one. The writer is the exact inverse of that reader:
//
//   vehicle_local_position   x,y,z,vx,vy,vz [m, m/s]  NED    <- p_W, v_W  (S = diag(1,-1,-1))
//   vehicle_attitude         q = R_NED_FRD (w,x,y,z)          <- q_WB
//   vehicle_angular_velocity xyz [rad/s]  FRD                 <- w_B
//   sensor_combined          gyro_rad [rad/s], accelerometer_m_s2 [m/s^2]  FRD <- w_B, f_B
//                            (accelerometer_timestamp_relative 0: both sampled together)
//   actuator_motors          control[0..3] = motor_cmd / motor_speed_max_radps (0..1)
//   esc_status               esc[k].esc_rpm (int32, as PX4) <- rotor speed k [rad/s],
//                            esc[k].actuator_function = Motor(k+1)
//
// Fields carry PX4's names and types (float32 for signals, uint64 timestamps in us since
// boot), restricted to what flemc's reader and a user's ULog tools need: every topic has
// `timestamp` and, where PX4 has one, `timestamp_sample` (equal here: the simulator logs the
// sample when it is taken). FlightLog t_s = 0 is written at start_timestamp_us.
//
// Each topic is written at its own rate: a sample of the FlightLog is logged for a topic when
// it is the first sample at or after the topic's next due time (as PX4's logger takes the
// latest message once its interval has passed). A rate above the log's own rate logs every
// sample.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "flemc/logs/flight_log.hpp"

namespace flemc {

/// Topics the writer can write, in the order their formats appear in the file.
const std::vector<std::string>& ulogWriterTopics();

/// Default logging rates [Hz] per topic: the intervals of PX4's logger default profile
/// (attitude 20 Hz, local position 10 Hz, ...; sensor_combined at PX4's default IMU rate,
/// esc_status at a slow ESC telemetry rate; see the definition).
const std::map<std::string, double>& ulogDefaultRatesHz();

struct ULogWriteOptions {
  /// Rate per topic [Hz]; a topic of ulogWriterTopics() missing here takes its default, a
  /// topic whose signal the FlightLog does not hold is not written.
  std::map<std::string, double> rates_hz = ulogDefaultRatesHz();
  /// Boot time of the log start [us]: PX4 timestamps count from boot and 0 means "not set".
  std::uint64_t start_timestamp_us = 1'000'000;
  /// Rotor speed of a full motor command [rad/s], to normalise rad/s commands into
  /// actuator_motors.control (0..1). 0: actuator_motors is not written.
  double motor_speed_max_radps = 0.0;
  /// Values of the info messages sys_name and ver_sw.
  std::string sys_name = "flemc";
  std::string ver_sw = "flemc simulate";

  /// Throws std::invalid_argument naming the topic or field: unknown topic, rate not positive
  /// and finite, motor_speed_max_radps negative or not finite.
  void validate() const;
};

/// The ULog bytes of `log`. Throws std::invalid_argument when the options are invalid, the log
/// has neither position nor attitude, starts before t = 0 or holds motor commands in a unit
/// other than rad/s while actuator_motors is asked for.
std::vector<std::uint8_t> ulogBytesFromFlightLog(const FlightLog& log,
                                                 const ULogWriteOptions& options = {});

/// Writes ulogBytesFromFlightLog(log, options) atomically (temporary file + rename).
void writeFlightLogULog(const std::filesystem::path& path, const FlightLog& log,
                        const ULogWriteOptions& options = {});

}  // namespace flemc
