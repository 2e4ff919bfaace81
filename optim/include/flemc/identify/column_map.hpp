#pragma once
// Foreign CSV logs: a column map says, for every signal the identifier uses, which source
// columns hold it, in which unit, and in which frame. Signals that are not listed are absent.
// A column entry may be a number instead of a name: a constant (e.g. a pitch the log lacks).
//
// Every value becomes value * scale + offset (per signal; `unit` sets the scale/offset of a
// named unit: deg, rad, deg_s, rad_s, us, ms, s, mV, V, g, mps2, pwm_us (1000..2000 us -> 0..1),
// pwm_u16 (0..65535 -> 0..1)). Frames: world vectors `z_up` (flemc W) or `ned`; body vectors `flu` or
// `frd`; attitude as a quaternion (order wxyz or xyzw; frame z_up, or ned_frd for PX4) or as Euler
// angles (roll, pitch, yaw) of the ZYX sequence.

#include <optional>
#include <string>
#include <vector>

#include "flemc/identify/identification_data.hpp"
#include "flemc/logs/csv_table.hpp"
#include "flemc/logs/flight_log.hpp"

namespace flemc {

/// One source entry: a column name, or a constant when `name` is empty.
struct ColumnRef {
  std::string name;
  double constant = 0.0;
};

struct SignalMap {
  std::vector<ColumnRef> columns;  ///< 1 (scalar), 3 (vector, Euler) or 4 (quaternion, rotors)
  double scale = 1.0;
  double offset = 0.0;
  std::string frame;               ///< see the file comment; empty = flemc's frame
  bool present() const { return !columns.empty(); }
};

enum class AttitudeForm { kQuaternionWxyz, kQuaternionXyzw, kEulerZyx };

struct ColumnMap {
  SignalMap time;                  ///< [s] after scaling
  SignalMap position;              ///< W [m]
  SignalMap velocity;              ///< W [m/s]
  SignalMap attitude;              ///< quaternion or Euler angles
  AttitudeForm attitude_form = AttitudeForm::kQuaternionWxyz;
  SignalMap body_rate;             ///< B [rad/s]
  SignalMap specific_force;        ///< B [m/s^2] (accelerometer)
  SignalMap acceleration_world;    ///< W kinematic acceleration [m/s^2] (specific force = a - g)
  SignalMap angular_acceleration;  ///< B [rad/s^2]
  SignalMap rotor_input;           ///< 4 columns
  RotorInputKind rotor_input_kind = RotorInputKind::kNormalisedCommand;
  SignalMap battery_voltage;       ///< [V]
  SignalMap landed;                ///< 1 = on the ground (inverted into the airborne flag)

  /// Throws std::invalid_argument naming the signal and the broken rule.
  void validate() const;
  /// Every source column the map reads (for CsvReadOptions::columns).
  std::vector<std::string> sourceColumns() const;
};

/// Scale and offset of a named unit; throws std::invalid_argument for an unknown name.
void applyUnit(const std::string& unit, SignalMap& signal);

/// Builds identification data from a foreign table. Throws CsvError when a mapped column is
/// missing (naming the file and the column). The result still needs sanitize().
IdentificationData identificationDataFromTable(const CsvTable& table, const ColumnMap& map);

/// Builds identification data from a FlightLog (canonical CSV or PX4 ULog). Rotor input: the
/// measured rotor speeds when present, else the motor commands (rotor-speed commands count as
/// speeds; PWM and normalised commands become commands in [0, 1]).
IdentificationData identificationDataFromFlightLog(const FlightLog& log);

}  // namespace flemc
