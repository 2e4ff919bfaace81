#pragma once
// The flight signals flemc needs, taken from a PX4 ULog and put on one time grid.
//
// Sources (instance 0 unless noted), converted to flemc frames by ned_frames.hpp:
//   position, velocity   vehicle_local_position.{x,y,z}, {vx,vy,vz}       NED  -> W (z up)
//   attitude             vehicle_attitude.q[0..3] = R_NED_FRD (w,x,y,z)    -> R_WB
//   body rate            vehicle_angular_velocity.xyz (or sensor_combined.gyro_rad)  FRD -> B
//   specific force       sensor_combined.accelerometer_m_s2, stamped timestamp +
//                        accelerometer_timestamp_relative                  FRD -> B
//   motor commands       actuator_motors.control[0..3] (normalised; NaN = motor disabled -> 0)
//                        or actuator_outputs[instance].output[channels] (PWM us)
//   rotor speeds         esc_status.esc[k].esc_rpm (ESC matched to motor k by its
//                        actuator_function when logged), rpm -> rad/s
//   battery voltage      battery_status.voltage_v (or voltage_filtered_v)
//   airborne             !vehicle_land_detected.landed, held between messages; without a land
//                        detector the height/throttle threshold of flight_log.hpp
// Each sample is stamped with its topic's `timestamp_sample` when logged (the sensor sample
// time), else `timestamp`. FlightLog::t_s is in seconds since the ULog header's start time.
//
// Resampling: the grid runs at grid_rate_hz over the time span every present grid signal
// covers (no extrapolation). Vectors are interpolated linearly, the attitude by slerp, the
// airborne flag held; battery voltage and the land detector are slow and event-driven, so they
// do not limit the span and take their end values outside it. Gaps longer than gap_factor x a
// topic's median period are reported per topic and marked in FlightLog::in_gap.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "flemc/logs/flight_log.hpp"
#include "flemc/logs/ulog_reader.hpp"

namespace flemc {

enum class BodyRateSource {
  kVehicleAngularVelocity,  ///< filtered, bias-corrected rates (falls back to sensor_combined)
  kSensorCombined,          ///< the gyro as sensor_combined logs it
};

struct ULogFlightLogOptions {
  /// Rate of the common grid [Hz]; 0 = the highest median rate among the kinematic topics used
  /// (position, attitude, body rate, specific force), at most max_grid_rate_hz.
  double grid_rate_hz = 0.0;
  /// Upper bound of the automatic grid rate [Hz] (PX4 logs IMU topics at up to ~1 kHz).
  double max_grid_rate_hz = 1000.0;
  /// Largest grid built [samples]: 1e7 is 2.8 h at 1 kHz (about 2 GB of signals); a longer
  /// span is refused with the estimate.
  double max_grid_samples = 1e7;
  /// Largest number of grid samples per logged sample of the densest kinematic signal [-]:
  /// a grid far finer than the data it is made from says the timestamps are corrupted (four
  /// samples at 1 ms and one 28 h later would ask for 1e8 samples).
  double max_grid_samples_per_logged_sample = 16.0;
  /// A sample spacing longer than this many median periods is a gap [-]. 5 stays clear of
  /// logger jitter (real logs show spacings up to 2x the median) and catches lost data.
  double gap_factor = 5.0;
  BodyRateSource body_rate_source = BodyRateSource::kVehicleAngularVelocity;
  /// Prefer actuator_motors (normalised) over actuator_outputs (PWM) when both are logged.
  bool prefer_actuator_motors = true;
  /// actuator_outputs instance holding the motors (0 = main outputs).
  std::uint8_t actuator_outputs_instance = 0;
  /// Output channels (0-based) of motors 1..4 in actuator_outputs / actuator_motors.
  std::array<int, 4> motor_output_channels{0, 1, 2, 3};
  /// Stamp samples with `timestamp_sample` when the topic logs it.
  bool use_sample_timestamps = true;
  AirborneThresholdOptions airborne;

  void validate() const;
};

/// Topics flightLogFromULog() reads (pass them to ULogReadOptions::topics to decode only these).
const std::vector<std::string>& ulogFlightTopics();

/// Extracts, converts and resamples the flight signals. Throws std::invalid_argument naming
/// the file when the log has neither position nor attitude, the signals share no time span or
/// the grid would pass max_grid_samples or max_grid_samples_per_logged_sample.
/// Reader issues, dropouts, dropped samples and gaps are listed in FlightLog::warnings.
FlightLog flightLogFromULog(const ULogData& ulog, const ULogFlightLogOptions& options = {});

/// Reads a .ulg (decoding only ulogFlightTopics()) and extracts its flight log.
FlightLog readULogFlightLog(const std::string& path, const ULogFlightLogOptions& options = {});

}  // namespace flemc
