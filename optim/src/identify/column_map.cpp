#include "flemc/identify/column_map.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "flemc/model/ned_frames.hpp"
#include "flemc/model/rotations.hpp"

namespace flemc {
namespace {

/// Standard gravity used to convert accelerations logged in g [m/s^2].
constexpr double kStandardGravity = 9.80665;
/// PWM range [us] and 16-bit duty range used by the named units.
constexpr double kPwmLowUs = 1000.0;
constexpr double kPwmSpanUs = 1000.0;
constexpr double kU16Max = 65535.0;

void requireSize(const SignalMap& s, std::size_t n, const char* what) {
  if (s.present() && s.columns.size() != n) {
    throw std::invalid_argument(std::string("identify.columns.") + what + ": expects " +
                                std::to_string(n) + " columns, got " +
                                std::to_string(s.columns.size()));
  }
}

void requireFrame(const SignalMap& s, std::initializer_list<const char*> allowed, const char* what) {
  if (s.frame.empty()) return;
  for (const char* a : allowed) {
    if (s.frame == a) return;
  }
  std::string list;
  for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
  throw std::invalid_argument(std::string("identify.columns.") + what + ": unknown frame '" +
                              s.frame + "' (expected one of " + list + ")");
}

/// Column values of a signal entry (a named column or a constant), scaled.
std::vector<double> values(const CsvTable& t, const SignalMap& s, std::size_t k) {
  const ColumnRef& ref = s.columns[k];
  std::vector<double> out(t.rows(), ref.constant);
  if (!ref.name.empty()) out = t.column(ref.name);
  for (double& v : out) v = v * s.scale + s.offset;
  return out;
}

std::vector<Vec3> vectors(const CsvTable& t, const SignalMap& s) {
  std::vector<Vec3> out(t.rows());
  for (std::size_t k = 0; k < 3; ++k) {
    const std::vector<double> c = values(t, s, k);
    for (std::size_t i = 0; i < c.size(); ++i) out[i][static_cast<Eigen::Index>(k)] = c[i];
  }
  return out;
}

bool isNed(const SignalMap& s) { return s.frame == "ned" || s.frame == "frd" || s.frame == "ned_frd"; }

}  // namespace

void applyUnit(const std::string& unit, SignalMap& s) {
  static const std::map<std::string, std::pair<double, double>> units{
      {"rad", {1.0, 0.0}}, {"deg", {std::numbers::pi / 180.0, 0.0}}, {"s", {1.0, 0.0}},
      {"ms", {1e-3, 0.0}}, {"us", {1e-6, 0.0}}, {"V", {1.0, 0.0}}, {"mV", {1e-3, 0.0}},
      {"g", {kStandardGravity, 0.0}}, {"mps2", {1.0, 0.0}},
      {"pwm_us", {1.0 / kPwmSpanUs, -kPwmLowUs / kPwmSpanUs}}, {"pwm_u16", {1.0 / kU16Max, 0.0}},
      {"rad_s", {1.0, 0.0}}, {"deg_s", {std::numbers::pi / 180.0, 0.0}}};
  const auto it = units.find(unit);
  if (it == units.end()) {
    std::string list;
    for (const auto& [name, v] : units) list += (list.empty() ? "" : ", ") + name;
    throw std::invalid_argument("identify.columns: unknown unit '" + unit + "' (known: " + list + ")");
  }
  s.scale = it->second.first;
  s.offset = it->second.second;
}

void ColumnMap::validate() const {
  if (!time.present()) throw std::invalid_argument("identify.columns.time: required");
  requireSize(time, 1, "time");
  requireSize(position, 3, "position");
  requireSize(velocity, 3, "velocity");
  requireSize(attitude, attitude_form == AttitudeForm::kEulerZyx ? 3 : 4, "attitude");
  requireSize(body_rate, 3, "body_rate");
  requireSize(specific_force, 3, "specific_force");
  requireSize(acceleration_world, 3, "acceleration_world");
  requireSize(angular_acceleration, 3, "angular_acceleration");
  requireSize(rotor_input, 4, "rotor_input");
  requireSize(battery_voltage, 1, "battery_voltage");
  requireSize(landed, 1, "landed");
  requireFrame(position, {"z_up", "ned"}, "position");
  requireFrame(velocity, {"z_up", "ned"}, "velocity");
  requireFrame(acceleration_world, {"z_up", "ned"}, "acceleration_world");
  requireFrame(body_rate, {"flu", "frd"}, "body_rate");
  requireFrame(specific_force, {"flu", "frd"}, "specific_force");
  requireFrame(angular_acceleration, {"flu", "frd"}, "angular_acceleration");
  requireFrame(attitude, {"z_up", "ned_frd"}, "attitude");
  if (specific_force.present() && acceleration_world.present()) {
    throw std::invalid_argument(
        "identify.columns: give specific_force (accelerometer) or acceleration_world, not both");
  }
}

std::vector<std::string> ColumnMap::sourceColumns() const {
  std::vector<std::string> out;
  for (const SignalMap* s : {&time, &position, &velocity, &attitude, &body_rate, &specific_force,
                             &acceleration_world, &angular_acceleration, &rotor_input,
                             &battery_voltage, &landed}) {
    for (const ColumnRef& c : s->columns) {
      if (!c.name.empty()) out.push_back(c.name);
    }
  }
  return out;
}

IdentificationData identificationDataFromTable(const CsvTable& t, const ColumnMap& map) {
  map.validate();
  // Fail early with the file and the column for every missing name.
  for (const std::string& name : map.sourceColumns()) (void)t.column(name);
  IdentificationData d;
  const std::size_t n = t.rows();
  d.resize(n);
  d.t_s = values(t, map.time, 0);
  auto world = [&](const SignalMap& s, std::vector<Vec3>& out, bool& has) {
    if (!s.present()) return;
    out = vectors(t, s);
    if (isNed(s)) for (Vec3& v : out) v = worldFromNed(v);
    has = true;
  };
  auto body = [&](const SignalMap& s, std::vector<Vec3>& out, bool& has) {
    if (!s.present()) return;
    out = vectors(t, s);
    if (isNed(s)) for (Vec3& v : out) v = bodyFromFrd(v);
    has = true;
  };
  world(map.position, d.p_W, d.has.position);
  world(map.velocity, d.v_W, d.has.velocity);
  body(map.body_rate, d.w_B, d.has.body_rate);
  body(map.specific_force, d.f_B, d.has.specific_force_B);
  body(map.angular_acceleration, d.dw_B, d.has.angular_acceleration_B);
  if (map.acceleration_world.present()) {
    bool dummy = false;
    world(map.acceleration_world, d.f_W, dummy);
    for (Vec3& a : d.f_W) a -= gravityW();
    d.has.specific_force_W = true;
  }
  if (map.attitude.present()) {
    d.has.attitude = true;
    if (map.attitude_form == AttitudeForm::kEulerZyx) {
      const std::vector<Vec3> rpy = vectors(t, map.attitude);
      for (std::size_t i = 0; i < n; ++i) {
        Mat3 R = rotationFromEulerZyx(rpy[i]);
        if (isNed(map.attitude)) {
          const Mat3 S = Vec3(1.0, -1.0, -1.0).asDiagonal();
          R = S * R * S;
        }
        d.q_WB[i] = Quat(R);
      }
    } else {
      std::vector<Vec4> q(n);
      for (std::size_t k = 0; k < 4; ++k) {
        const std::vector<double> c = values(t, map.attitude, k);
        for (std::size_t i = 0; i < n; ++i) q[i][static_cast<Eigen::Index>(k)] = c[i];
      }
      for (std::size_t i = 0; i < n; ++i) {
        Vec4 wxyz = map.attitude_form == AttitudeForm::kQuaternionWxyz
                        ? q[i]
                        : Vec4(q[i][3], q[i][0], q[i][1], q[i][2]);
        if (isNed(map.attitude)) wxyz = attitudeWxyzFromNedFrd(wxyz);
        d.q_WB[i] = Quat(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
      }
    }
  }
  if (map.rotor_input.present()) {
    d.has.rotor_input = true;
    d.rotor_input_kind = map.rotor_input_kind;
    for (std::size_t k = 0; k < 4; ++k) {
      const std::vector<double> c = values(t, map.rotor_input, k);
      for (std::size_t i = 0; i < n; ++i) d.rotor_input[i][static_cast<Eigen::Index>(k)] = c[i];
    }
  }
  if (map.battery_voltage.present()) {
    d.has.battery = true;
    d.battery_V = values(t, map.battery_voltage, 0);
  }
  if (map.landed.present()) {
    d.has.airborne_flag = true;
    const std::vector<double> landed = values(t, map.landed, 0);
    for (std::size_t i = 0; i < n; ++i) d.airborne[i] = landed[i] > 0.5 ? 0 : 1;
  }
  return d;
}

IdentificationData identificationDataFromFlightLog(const FlightLog& log) {
  IdentificationData d;
  const std::size_t n = static_cast<std::size_t>(log.size());
  d.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Index r = static_cast<Eigen::Index>(i);
    d.t_s[i] = log.t_s[r];
    if (log.has(FlightSignal::kPosition)) d.p_W[i] = log.p_W_m.row(r).transpose();
    if (log.has(FlightSignal::kVelocity)) d.v_W[i] = log.v_W_mps.row(r).transpose();
    if (log.has(FlightSignal::kAttitude)) {
      const auto q = log.q_WB_wxyz.row(r);
      d.q_WB[i] = Quat(q[0], q[1], q[2], q[3]);
    }
    if (log.has(FlightSignal::kBodyRate)) d.w_B[i] = log.w_B_radps.row(r).transpose();
    if (log.has(FlightSignal::kSpecificForce)) d.f_B[i] = log.f_B_mps2.row(r).transpose();
    if (log.has(FlightSignal::kBatteryVoltage)) d.battery_V[i] = log.battery_voltage_V[r];
    if (log.has(FlightSignal::kAirborne)) d.airborne[i] = log.airborne[r] ? 1 : 0;
  }
  d.has.position = log.has(FlightSignal::kPosition);
  d.has.velocity = log.has(FlightSignal::kVelocity);
  d.has.attitude = log.has(FlightSignal::kAttitude);
  d.has.body_rate = log.has(FlightSignal::kBodyRate);
  d.has.specific_force_B = log.has(FlightSignal::kSpecificForce);
  d.has.battery = log.has(FlightSignal::kBatteryVoltage);
  // Only a land detector counts as a verdict; a threshold guess is redone by detectAirborne().
  d.has.airborne_flag = log.has(FlightSignal::kAirborne) && log.airborne_source == AirborneSource::kLandDetector;
  const bool speeds = log.has(FlightSignal::kRotorSpeed);
  const bool commands = log.has(FlightSignal::kMotorCommand);
  if (speeds || (commands && log.motor_cmd_unit == MotorCommandUnit::kRotorSpeedRadPerS)) {
    d.has.rotor_input = true;
    d.rotor_input_kind = RotorInputKind::kRotorSpeed;
    const auto& src = speeds ? log.rotor_speed_radps : log.motor_cmd;
    for (std::size_t i = 0; i < n; ++i) d.rotor_input[i] = src.row(static_cast<Eigen::Index>(i)).transpose();
    if (speeds && commands && log.motor_cmd_unit == MotorCommandUnit::kRotorSpeedRadPerS) {
      // Commands kept beside the measured speeds for the motor-lag fit.
      d.has.rotor_command = true;
      for (std::size_t i = 0; i < n; ++i) {
        d.rotor_command[i] = log.motor_cmd.row(static_cast<Eigen::Index>(i)).transpose();
      }
    }
  } else if (commands) {
    d.has.rotor_input = true;
    d.rotor_input_kind = RotorInputKind::kNormalisedCommand;
    const bool pwm = log.motor_cmd_unit == MotorCommandUnit::kPwmMicroseconds;
    for (std::size_t i = 0; i < n; ++i) {
      Vec4 c = log.motor_cmd.row(static_cast<Eigen::Index>(i)).transpose();
      if (pwm) c = (c.array() - kPwmMinUs) / (kPwmMaxUs - kPwmMinUs);
      d.rotor_input[i] = c;
    }
  }
  return d;
}

}  // namespace flemc
