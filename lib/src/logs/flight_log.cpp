#include "flemc/logs/flight_log.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flemc {
namespace {

// Unit quaternions read from files carry float rounding; a norm off by more than this is a
// wrong column, not rounding [-].
constexpr double kQuaternionNormTolerance = 1e-3;

template <typename M>
void checkRows(const FlightLog& log, const M& m, FlightSignal signal) {
  if (m.rows() != 0 && m.rows() != log.size())
    throw std::invalid_argument(log.source + ": " + std::string(flightSignalName(signal)) +
                                " has " + std::to_string(m.rows()) + " rows for " +
                                std::to_string(log.size()) + " samples");
  if (m.rows() != 0 && !m.allFinite())
    throw std::invalid_argument(log.source + ": " + std::string(flightSignalName(signal)) +
                                " holds a NaN or infinite value");
}

double median(std::vector<double> v) {
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::string_view flightSignalName(FlightSignal signal) {
  switch (signal) {
    case FlightSignal::kPosition: return "position";
    case FlightSignal::kVelocity: return "velocity";
    case FlightSignal::kAttitude: return "attitude";
    case FlightSignal::kBodyRate: return "body rate";
    case FlightSignal::kSpecificForce: return "specific force";
    case FlightSignal::kMotorCommand: return "motor commands";
    case FlightSignal::kRotorSpeed: return "rotor speeds";
    case FlightSignal::kBatteryVoltage: return "battery voltage";
    case FlightSignal::kAirborne: return "airborne flag";
  }
  return "?";
}

std::string_view motorCommandUnitName(MotorCommandUnit unit) {
  switch (unit) {
    case MotorCommandUnit::kNone: return "none";
    case MotorCommandUnit::kRotorSpeedRadPerS: return "rotor speed [rad/s]";
    case MotorCommandUnit::kNormalized: return "normalised 0..1";
    case MotorCommandUnit::kPwmMicroseconds: return "PWM [us]";
  }
  return "?";
}

std::string_view airborneSourceName(AirborneSource source) {
  switch (source) {
    case AirborneSource::kNone: return "unknown";
    case AirborneSource::kLandDetector: return "land detector";
    case AirborneSource::kThreshold: return "height/throttle threshold";
  }
  return "?";
}

bool FlightLog::has(FlightSignal signal) const {
  const Eigen::Index n = size();
  if (n == 0) return false;
  switch (signal) {
    case FlightSignal::kPosition: return p_W_m.rows() == n;
    case FlightSignal::kVelocity: return v_W_mps.rows() == n;
    case FlightSignal::kAttitude: return q_WB_wxyz.rows() == n;
    case FlightSignal::kBodyRate: return w_B_radps.rows() == n;
    case FlightSignal::kSpecificForce: return f_B_mps2.rows() == n;
    case FlightSignal::kMotorCommand: return motor_cmd.rows() == n;
    case FlightSignal::kRotorSpeed: return rotor_speed_radps.rows() == n;
    case FlightSignal::kBatteryVoltage: return battery_voltage_V.size() == n;
    case FlightSignal::kAirborne: return airborne.size() == n;
  }
  return false;
}

Eigen::VectorXd FlightLog::extraColumn(std::string_view name) const {
  auto it = std::find(extra_names.begin(), extra_names.end(), name);
  if (it == extra_names.end())
    throw std::out_of_range(source + ": no extra column '" + std::string(name) + "'");
  return extra.col(it - extra_names.begin());
}

double FlightLog::durationSeconds() const {
  return size() < 2 ? 0.0 : t_s[size() - 1] - t_s[0];
}

double FlightLog::airborneSeconds() const {
  if (!has(FlightSignal::kAirborne)) return 0.0;
  double total = 0.0;
  for (Eigen::Index i = 0; i + 1 < size(); ++i)
    if (airborne[i]) total += t_s[i + 1] - t_s[i];
  return total;
}

std::size_t FlightLog::gapCount() const {
  std::size_t n = 0;
  for (const GapReport& g : gaps) n += g.gaps.size();
  return n;
}

void FlightLog::validate() const {
  const Eigen::Index n = size();
  if (n == 0) throw std::invalid_argument(source + ": the flight log has no samples");
  if (!t_s.allFinite()) throw std::invalid_argument(source + ": a time is NaN or infinite");
  for (Eigen::Index i = 1; i < n; ++i)
    if (!(t_s[i] > t_s[i - 1]))
      throw std::invalid_argument(source + ": time does not strictly increase at sample " +
                                  std::to_string(i));
  checkRows(*this, p_W_m, FlightSignal::kPosition);
  checkRows(*this, v_W_mps, FlightSignal::kVelocity);
  checkRows(*this, q_WB_wxyz, FlightSignal::kAttitude);
  checkRows(*this, w_B_radps, FlightSignal::kBodyRate);
  checkRows(*this, f_B_mps2, FlightSignal::kSpecificForce);
  checkRows(*this, motor_cmd, FlightSignal::kMotorCommand);
  checkRows(*this, rotor_speed_radps, FlightSignal::kRotorSpeed);
  checkRows(*this, battery_voltage_V, FlightSignal::kBatteryVoltage);
  if (airborne.size() != 0 && airborne.size() != n)
    throw std::invalid_argument(source + ": the airborne flag has the wrong number of rows");
  if (in_gap.size() != 0 && in_gap.size() != n)
    throw std::invalid_argument(source + ": the gap mask has the wrong number of rows");
  if (motor_cmd.rows() != 0 && motor_cmd_unit == MotorCommandUnit::kNone)
    throw std::invalid_argument(source + ": motor commands without a unit");
  if (extra.cols() != static_cast<Eigen::Index>(extra_names.size()) ||
      (extra.cols() > 0 && extra.rows() != n))
    throw std::invalid_argument(source + ": extra columns do not match their names or the samples");
  for (Eigen::Index i = 0; i < q_WB_wxyz.rows(); ++i)
    if (std::abs(q_WB_wxyz.row(i).norm() - 1.0) > kQuaternionNormTolerance)
      throw std::invalid_argument(source + ": the attitude quaternion of sample " +
                                  std::to_string(i) + " is not of unit norm");
}

void AirborneThresholdOptions::validate() const {
  if (!(min_height_m > 0.0))
    throw std::invalid_argument("airborne threshold: min_height_m must be positive");
  if (!(ground_window_s > 0.0))
    throw std::invalid_argument("airborne threshold: ground_window_s must be positive");
  if (!(min_throttle_fraction >= 0.0 && min_throttle_fraction < 1.0))
    throw std::invalid_argument("airborne threshold: min_throttle_fraction must be in [0, 1)");
}

void detectAirborneByThreshold(FlightLog& log, const AirborneThresholdOptions& options) {
  options.validate();
  if (!log.has(FlightSignal::kPosition)) {
    log.airborne.resize(0);
    log.airborne_source = AirborneSource::kNone;
    log.warnings.push_back(log.source + ": no position, so the airborne time is unknown");
    return;
  }
  const Eigen::Index n = log.size();
  std::vector<double> start_z;
  for (Eigen::Index i = 0; i < n && log.t_s[i] - log.t_s[0] <= options.ground_window_s; ++i)
    start_z.push_back(log.p_W_m(i, 2));
  const double ground_z = median(start_z);

  const bool use_throttle = log.has(FlightSignal::kMotorCommand) &&
                            (log.motor_cmd_unit == MotorCommandUnit::kNormalized ||
                             log.motor_cmd_unit == MotorCommandUnit::kPwmMicroseconds);
  // Take-off: height above the start altitude (and throttle, when known). Landing: throttle
  // back to idle when known (the altitude estimate often drifts by decimetres in flight, so it
  // is a poor landing cue), else the height back below the threshold.
  log.airborne.resize(n);
  bool up = false;
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool high = log.p_W_m(i, 2) - ground_z > options.min_height_m;
    if (use_throttle) {
      double throttle = log.motor_cmd.row(i).mean();
      if (log.motor_cmd_unit == MotorCommandUnit::kPwmMicroseconds)
        throttle = (throttle - kPwmMinUs) / (kPwmMaxUs - kPwmMinUs);
      const bool thrusting = throttle > options.min_throttle_fraction;
      up = up ? thrusting : (thrusting && high);
    } else {
      up = high;
    }
    log.airborne[i] = up;
  }
  log.airborne_source = AirborneSource::kThreshold;
}

}  // namespace flemc
