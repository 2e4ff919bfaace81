// flemc.read_log: a PX4 ULog or a canonical flight-log CSV as arrays named like the canonical
// log's columns.
#include <array>
#include <string>

#include "bindings.hpp"
#include "flemc/logs/flight_log.hpp"
#include "flemc/logs/flight_log_csv.hpp"
#include "flemc/logs/ulog_flight_log.hpp"

namespace flemc::python {
namespace {

namespace fs = std::filesystem;

/// Adds one column per matrix column under the given names (the log's storage is column-major:
/// each is a contiguous view).
template <class Matrix, std::size_t N>
void addColumns(py::dict& out, const Matrix& m, const std::array<const char*, N>& names,
                py::handle owner) {
  if (m.rows() == 0) return;
  for (std::size_t j = 0; j < N; ++j) {
    out[names[j]] = columnView(m.data() + j * static_cast<std::size_t>(m.rows()),
                               static_cast<std::size_t>(m.rows()), 1, owner);
  }
}

py::dict readLog(const fs::path& path) {
  FlightLog log = withoutGil([&] {
    return path.extension() == ".ulg" ? readULogFlightLog(path.string()) : readFlightLogCsv(path);
  });
  py::capsule owner = ownerCapsule(std::move(log));
  const FlightLog& l = *static_cast<const FlightLog*>(owner.get_pointer());
  py::dict out;
  const auto n = static_cast<std::size_t>(l.size());
  out["t"] = columnView(l.t_s.data(), n, 1, owner);
  addColumns(out, l.p_W_m, std::array{"px", "py", "pz"}, owner);
  addColumns(out, l.v_W_mps, std::array{"vx", "vy", "vz"}, owner);
  addColumns(out, l.q_WB_wxyz, std::array{"qw", "qx", "qy", "qz"}, owner);
  addColumns(out, l.w_B_radps, std::array{"wx", "wy", "wz"}, owner);
  addColumns(out, l.f_B_mps2, std::array{"ax", "ay", "az"}, owner);
  addColumns(out, l.motor_cmd, std::array{"m1", "m2", "m3", "m4"}, owner);
  addColumns(out, l.rotor_speed_radps, std::array{"rpm1", "rpm2", "rpm3", "rpm4"}, owner);
  if (l.battery_voltage_V.size() > 0) {
    out["battery_voltage"] = columnView(l.battery_voltage_V.data(), n, 1, owner);
  }
  if (l.airborne.size() > 0) {
    out["airborne"] = py::array_t<bool>(static_cast<py::ssize_t>(n), l.airborne.data());
  }
  for (std::size_t j = 0; j < l.extra_names.size(); ++j) {
    if (out.contains(l.extra_names[j])) continue;
    out[py::str(l.extra_names[j])] = columnView(l.extra.data() + j * n, n, 1, owner);
  }
  out["motor_command_unit"] = std::string(motorCommandUnitName(l.motor_cmd_unit));
  out["source"] = l.source;
  out["warnings"] = l.warnings;
  return out;
}

}  // namespace

void bindLogs(py::module_& m) {
  m.def("read_log", &readLog, py::arg("path"),
        "read_log(path) -> dict\n\n"
        "Reads a PX4 ULog (.ulg; its topics converted to flemc's frames and resampled on one "
        "time grid) or a canonical flight-log CSV (what flemc.simulate and `flemc simulate` "
        "write). Returns arrays named like the canonical log's columns, each present only when "
        "the log holds the signal: t [s]; px, py, pz [m], vx, vy, vz [m/s] in the world frame "
        "(z up); qw, qx, qy, qz = q_WB; wx, wy, wz body rates [rad/s]; ax, ay, az specific "
        "force in the body frame [m/s^2]; m1..m4 motor commands (unit in "
        "'motor_command_unit'); rpm1..rpm4 rotor speeds [rad/s]; battery_voltage [V]; "
        "airborne (bool); the log's further columns by name -- and 'source', 'warnings' (what "
        "the reader changed or could not do), 'motor_command_unit'. flemc.LogError for a file "
        "that cannot be read.");
}

}  // namespace flemc::python
