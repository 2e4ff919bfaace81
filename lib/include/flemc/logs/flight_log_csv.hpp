#pragma once
// The canonical flight-log CSV (written by `flemc simulate`, read by `identify`):
//   t,px,py,pz,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ax,ay,az,m1,m2,m3,m4,rpm1,rpm2,rpm3,rpm4
// t [s]; p, v in W (z up) [m, m/s]; q = R_WB (w, x, y, z); w = gyro body rate [rad/s];
// a = accelerometer specific force in B [m/s^2]; m1..m4 = commanded rotor speeds [rad/s];
// rpm1..rpm4 = actual rotor speeds, in rad/s despite the name. Further columns (references,
// disturbance estimates, ...) may follow and are kept as FlightLog extras.

#include <filesystem>
#include <string>
#include <vector>

#include "flemc/logs/csv_table.hpp"
#include "flemc/logs/flight_log.hpp"

namespace flemc {

/// The canonical columns in file order.
const std::vector<std::string>& canonicalFlightLogColumns();

struct FlightLogCsvOptions {
  NanRowPolicy nan_rows = NanRowPolicy::kReject;
  /// Fewest rows accepted [rows].
  std::size_t min_rows = 2;
  /// A row spacing longer than this many median spacings is reported as a gap [-]. 5 is far
  /// above the jitter of a fixed-rate writer and catches any lost stretch of samples.
  double gap_factor = 5.0;
  /// Keep the non-canonical columns as extras (they must then be numeric as well).
  bool keep_extra_columns = true;
  AirborneThresholdOptions airborne;

  void validate() const;
};

/// Builds a FlightLog from a table holding the canonical columns (CsvError names a missing
/// column or a row whose quaternion is not of unit norm).
FlightLog flightLogFromCsvTable(const CsvTable& table, const FlightLogCsvOptions& options = {});

/// Reads a canonical flight-log CSV (time strictly increasing, every canonical column present).
FlightLog readFlightLogCsv(const std::filesystem::path& path, const FlightLogCsvOptions& options = {});

/// The canonical CSV text of a log (extras appended). Throws std::invalid_argument naming the
/// signals the schema needs but the log lacks.
std::string formatFlightLogCsv(const FlightLog& log);

/// Writes formatFlightLogCsv(log) through a temporary file and a rename.
void writeFlightLogCsv(const std::filesystem::path& path, const FlightLog& log);

}  // namespace flemc
