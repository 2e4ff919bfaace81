#include "flemc/sim/simulation_log.hpp"

#include <cassert>
#include <charconv>
#include <cmath>

#include "flemc/logs/atomic_file.hpp"

namespace flemc {

std::string simulationLogCsv(const SimulationLog& log) {
  std::string out;
  // ~20 characters per number bounds the size; one allocation for the whole file.
  constexpr std::size_t kCharsPerNumber = 20;
  out.reserve((log.rows.size() + 1) * kLogColumnCount * kCharsPerNumber);
  for (int c = 0; c < kLogColumnCount; ++c) {
    if (c > 0) out += ',';
    out += kSimulationLogColumnNames[c];
  }
  out += '\n';
  char buffer[32];
  for (const SimulationLogRow& row : log.rows) {
    for (int c = 0; c < kLogColumnCount; ++c) {
      if (c > 0) out += ',';
      assert(std::isfinite(row[c]) && "the simulator logs finite values only");
      const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), row[c]);
      assert(ec == std::errc());
      out.append(buffer, end);
    }
    out += '\n';
  }
  return out;
}

void writeSimulationLogCsv(const SimulationLog& log, const std::filesystem::path& path) {
  writeFileAtomically(path, simulationLogCsv(log));
}

namespace {
// Copies the columns first..first+N-1 of every row into an N-column matrix.
template <int N>
Eigen::Matrix<double, Eigen::Dynamic, N> columnBlock(const SimulationLog& log, int first) {
  Eigen::Matrix<double, Eigen::Dynamic, N> m(static_cast<Eigen::Index>(log.rows.size()), N);
  for (std::size_t i = 0; i < log.rows.size(); ++i)
    for (int c = 0; c < N; ++c) m(static_cast<Eigen::Index>(i), c) = log.rows[i][static_cast<std::size_t>(first + c)];
  return m;
}
}  // namespace

FlightLog flightLogFromSimulationLog(const SimulationLog& log, std::string source) {
  FlightLog out;
  out.source = std::move(source);
  out.t_s = columnBlock<1>(log, kLogT);
  out.p_W_m = columnBlock<3>(log, kLogPx);
  out.v_W_mps = columnBlock<3>(log, kLogVx);
  out.q_WB_wxyz = columnBlock<4>(log, kLogQw);
  out.w_B_radps = columnBlock<3>(log, kLogWx);
  out.f_B_mps2 = columnBlock<3>(log, kLogAx);
  out.motor_cmd = columnBlock<4>(log, kLogM1);
  out.motor_cmd_unit = MotorCommandUnit::kRotorSpeedRadPerS;
  out.rotor_speed_radps = columnBlock<4>(log, kLogRpm1);
  out.validate();
  return out;
}

void writeSimulationLogULog(const SimulationLog& log, const std::filesystem::path& path,
                            const ULogWriteOptions& options) {
  writeFlightLogULog(path, flightLogFromSimulationLog(log, path.string()), options);
}

}  // namespace flemc
