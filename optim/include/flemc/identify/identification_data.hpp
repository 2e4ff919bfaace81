#pragma once
// Time-aligned arrays that the identifier fits: one sample per row, every signal on the same
// time grid, with flags for the signals a log does not have. Built from a canonical flight log
// or a foreign CSV through a column map (column_map.hpp); checked and cleaned by sanitize().
//
// Frames (DESIGN.md): W is z-up, B has z along the thrust. Rotor inputs are either rotor speeds
// [rad/s] or normalised commands in [0, 1] (RotorInputKind).

#include <array>
#include <string>
#include <vector>

#include "flemc/model/types.hpp"

namespace flemc {

enum class RotorInputKind {
  kRotorSpeed,         ///< rotor speeds Omega_i [rad/s]
  kNormalisedCommand,  ///< normalised motor commands in [0, 1] (PWM or duty mapped by the column map)
};

/// Which signals a data set carries. Absent signals hold zeros of the right size.
struct SignalPresence {
  bool position = false;        ///< p_W
  bool velocity = false;        ///< v_W
  bool attitude = false;        ///< q_WB
  bool body_rate = false;       ///< w_B (gyro)
  bool specific_force_B = false;  ///< accelerometer, body frame
  bool specific_force_W = false;  ///< specific force in W (from an estimator's acceleration)
  bool angular_acceleration_B = false;  ///< logged body angular acceleration
  bool rotor_input = false;     ///< rotor speeds or commands
  bool rotor_command = false;   ///< commanded rotor speeds beside measured ones (motor-lag fit)
  bool battery = false;         ///< battery voltage
  bool airborne_flag = false;   ///< a land detector's verdict
};

struct IdentificationData {
  std::vector<double> t_s;                ///< strictly increasing sample times [s]
  std::vector<Vec3> p_W;                  ///< position [m]
  std::vector<Vec3> v_W;                  ///< velocity [m/s]
  std::vector<Quat> q_WB;                 ///< attitude (unit quaternions)
  std::vector<Vec3> w_B;                  ///< body rate [rad/s]
  std::vector<Vec3> f_B;                  ///< specific force in B [m/s^2]
  std::vector<Vec3> f_W;                  ///< specific force in W [m/s^2] (a_W - g_W)
  std::vector<Vec3> dw_B;                 ///< logged angular acceleration in B [rad/s^2]
  std::vector<Vec4> rotor_input;          ///< rotor speeds [rad/s] or commands [0, 1]
  std::vector<Vec4> rotor_command;        ///< commanded rotor speeds [rad/s] when speeds are the input
  std::vector<double> battery_V;          ///< battery voltage [V]
  std::vector<char> airborne;             ///< 1 where the vehicle flies (land detector or thresholds)
  RotorInputKind rotor_input_kind = RotorInputKind::kRotorSpeed;
  SignalPresence has;

  std::size_t size() const { return t_s.size(); }
  /// Resizes every array to n samples (absent signals too, so indexing is always valid).
  void resize(std::size_t n);
  /// Copy of the rows [begin, end).
  IdentificationData slice(std::size_t begin, std::size_t end) const;
  /// Number of airborne samples.
  std::size_t airborneCount() const;
};

/// What sanitize() found and did: every dropped row is counted by reason.
struct DataQualityReport {
  std::size_t rows_in = 0;
  std::size_t rows_out = 0;
  std::size_t dropped_non_finite = 0;    ///< a NaN or infinity in a used signal
  std::size_t dropped_duplicate_time = 0;
  std::size_t dropped_non_monotonic = 0;  ///< time going backwards
  std::size_t gaps = 0;                  ///< intervals longer than gap_factor x median step
  double largest_gap_s = 0.0;
  double median_step_s = 0.0;
  std::vector<std::string> warnings;     ///< human-readable, one per finding
};

struct SanitizeOptions {
  /// A step longer than this multiple of the median step counts as a gap.
  double gap_factor = 3.0;
  void validate() const;
};

/// Drops rows with non-finite values in present signals, duplicate or backwards timestamps
/// (keeping the first occurrence), re-normalises quaternions, and reports gaps.
/// Throws std::invalid_argument when fewer than two rows remain.
DataQualityReport sanitize(IdentificationData& data, const SanitizeOptions& options = {});

/// Indices i where a gap (t_{i+1} - t_i > gap_factor * median step) starts.
std::vector<std::size_t> findGaps(const std::vector<double>& t_s, double gap_factor);

/// Thresholds used when the log has no land detector.
struct AirborneOptions {
  bool use_land_detector = true;     ///< use the log's flag when present
  double min_altitude_m = 0.1;       ///< above the first sample's altitude [m]; < 0 disables
  double min_thrust_fraction = 0.3;  ///< of the log's 95th-percentile rotor input (0 disables)
  double margin_s = 0.2;             ///< also drop this long around every take-off/landing [s]
  void validate() const;
};

/// Fills data.airborne (land detector if present and enabled, else thresholds) and returns the
/// number of airborne samples.
std::size_t detectAirborne(IdentificationData& data, const AirborneOptions& options);

/// Contiguous airborne index ranges [begin, end) at least min_length samples long.
std::vector<std::array<std::size_t, 2>> airborneSegments(const IdentificationData& data,
                                                          std::size_t min_length);

}  // namespace flemc
