#pragma once
// The canonical flight log (written by `flemc simulate`, read by `flemc identify`):
//   t,px,py,pz,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ax,ay,az,m1,m2,m3,m4,rpm1,rpm2,rpm3,rpm4
// t [s]; p [m], v [m/s] in W; q = q_WB (w, x, y, z); w = gyro [rad/s] and a = accelerometer
// specific force [m/s^2] in B, as measured; m = rotor speed commands and rpm = actual rotor
// speeds, both in rad/s despite the name. The simulator appends the reference and the
// controller's disturbance estimates (zero for controllers without an estimator):
//   px_ref,py_ref,pz_ref,yaw_ref,dist_x,dist_y,dist_z,dist_psi
// (yaw_ref is the report's XYZ heading psi [rad]; dist_* in m/s^4 and rad/s^2).

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/logs/flight_log.hpp"
#include "flemc/logs/ulog_writer.hpp"

namespace flemc {

/// Column indices of a simulation log row.
enum SimulationLogColumn : int {
  kLogT,
  kLogPx, kLogPy, kLogPz,
  kLogVx, kLogVy, kLogVz,
  kLogQw, kLogQx, kLogQy, kLogQz,
  kLogWx, kLogWy, kLogWz,
  kLogAx, kLogAy, kLogAz,
  kLogM1, kLogM2, kLogM3, kLogM4,
  kLogRpm1, kLogRpm2, kLogRpm3, kLogRpm4,
  kLogPxRef, kLogPyRef, kLogPzRef, kLogYawRef,
  kLogDistX, kLogDistY, kLogDistZ, kLogDistPsi,
  kLogColumnCount
};

/// Number of columns of the canonical schema (the prefix every log reader relies on).
inline constexpr int kCanonicalLogColumnCount = kLogRpm4 + 1;

inline constexpr std::array<std::string_view, kLogColumnCount> kSimulationLogColumnNames{
    "t",      "px",     "py",     "pz",     "vx",     "vy",     "vz",     "qw",    "qx",
    "qy",     "qz",     "wx",     "wy",     "wz",     "ax",     "ay",     "az",    "m1",
    "m2",     "m3",     "m4",     "rpm1",   "rpm2",   "rpm3",   "rpm4",   "px_ref", "py_ref",
    "pz_ref", "yaw_ref", "dist_x", "dist_y", "dist_z", "dist_psi"};

using SimulationLogRow = std::array<double, kLogColumnCount>;

/// Rows in time order. Reserve before a run: the simulator then appends without allocating.
struct SimulationLog {
  std::vector<SimulationLogRow> rows;
  void reserve(std::size_t n) { rows.reserve(n); }
  void clear() { rows.clear(); }
};

/// CSV text: the header line, then one line per row, numbers in shortest round-trip form.
std::string simulationLogCsv(const SimulationLog& log);
/// Writes simulationLogCsv(log) atomically (temporary file + rename); throws std::runtime_error.
void writeSimulationLogCsv(const SimulationLog& log, const std::filesystem::path& path);

/// The canonical columns as a FlightLog named `source` (motor commands as rotor speeds
/// [rad/s]; no airborne flag: the simulator does not land). Throws std::invalid_argument when
/// the log is empty or its times do not increase.
FlightLog flightLogFromSimulationLog(const SimulationLog& log, std::string source);
/// Writes the log as a PX4 ULog (ulog_writer.hpp) atomically; throws as the writer does.
void writeSimulationLogULog(const SimulationLog& log, const std::filesystem::path& path,
                            const ULogWriteOptions& options);

}  // namespace flemc
