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

}  // namespace flemc
