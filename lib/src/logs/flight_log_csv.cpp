#include "flemc/logs/flight_log_csv.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "flemc/logs/atomic_file.hpp"

namespace flemc {
namespace {

// Quaternions written with float or 6-digit precision are unit to about 1e-6; a larger error
// means the columns are not a quaternion (wrong order, degrees, ...) [-].
constexpr double kUnitQuaternionTolerance = 1e-3;

constexpr int kQuaternionFirstColumn = 7;  // qw in canonicalFlightLogColumns()

template <int Cols>
Eigen::Matrix<double, Eigen::Dynamic, Cols> gather(const CsvTable& table,
                                                   const std::vector<std::string>& names,
                                                   int first) {
  Eigen::Matrix<double, Eigen::Dynamic, Cols> m(static_cast<Eigen::Index>(table.rows()), Cols);
  for (int c = 0; c < Cols; ++c) {
    const std::vector<double>& col = table.column(names[static_cast<std::size_t>(first + c)]);
    for (std::size_t r = 0; r < col.size(); ++r) m(static_cast<Eigen::Index>(r), c) = col[r];
  }
  return m;
}

template <typename M>
void appendColumns(std::vector<std::string>& names, std::vector<std::vector<double>>& cols,
                   const M& m, std::initializer_list<const char*> labels) {
  int c = 0;
  for (const char* label : labels) {
    names.emplace_back(label);
    cols.emplace_back(m.col(c).data(), m.col(c).data() + m.rows());
    ++c;
  }
}

}  // namespace

const std::vector<std::string>& canonicalFlightLogColumns() {
  static const std::vector<std::string> columns{
      "t",  "px", "py", "pz", "vx", "vy", "vz", "qw",   "qx",   "qy",   "qz",   "wx", "wy",
      "wz", "ax", "ay", "az", "m1", "m2", "m3", "m4",   "rpm1", "rpm2", "rpm3", "rpm4"};
  return columns;
}

void FlightLogCsvOptions::validate() const {
  if (min_rows < 2) throw std::invalid_argument("flight log CSV: min_rows must be at least 2");
  if (!(gap_factor > 1.0)) throw std::invalid_argument("flight log CSV: gap_factor must exceed 1");
  airborne.validate();
}

FlightLog flightLogFromCsvTable(const CsvTable& table, const FlightLogCsvOptions& options) {
  options.validate();
  const auto& names = canonicalFlightLogColumns();
  for (const std::string& name : names)
    if (!table.has(name))
      throw CsvError(table.source, 0, "column '" + name + "'",
                     "the canonical flight-log schema needs this column");
  FlightLog log;
  log.source = table.source;
  // File line of row i (0 when the table was not read from a file).
  const auto line_of = [&table](std::size_t i) {
    return i < table.line_numbers.size() ? table.line_numbers[i] : std::size_t{0};
  };
  const std::vector<double>& t = table.column("t");
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw CsvError(table.source, line_of(i), "column 't'",
                     "time does not strictly increase (previous row: line " +
                         std::to_string(line_of(i - 1)) + ")");
  log.t_s = Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  log.p_W_m = gather<3>(table, names, 1);
  log.v_W_mps = gather<3>(table, names, 4);
  log.q_WB_wxyz = gather<4>(table, names, kQuaternionFirstColumn);
  log.w_B_radps = gather<3>(table, names, 11);
  log.f_B_mps2 = gather<3>(table, names, 14);
  log.motor_cmd = gather<4>(table, names, 17);
  log.motor_cmd_unit = MotorCommandUnit::kRotorSpeedRadPerS;
  log.rotor_speed_radps = gather<4>(table, names, 21);
  for (Eigen::Index i = 0; i < log.size(); ++i) {
    const double norm = log.q_WB_wxyz.row(i).norm();
    if (std::abs(norm - 1.0) > kUnitQuaternionTolerance)
      throw CsvError(table.source, line_of(static_cast<std::size_t>(i)),
                     "columns qw..qz", "the quaternion has norm " + std::to_string(norm) +
                                           ", not 1");
    log.q_WB_wxyz.row(i) /= norm;
  }
  if (options.keep_extra_columns) {
    std::vector<int> extra;
    for (std::size_t c = 0; c < table.names.size(); ++c)
      if (std::find(names.begin(), names.end(), table.names[c]) == names.end())
        extra.push_back(static_cast<int>(c));
    log.extra.resize(log.size(), static_cast<Eigen::Index>(extra.size()));
    for (std::size_t k = 0; k < extra.size(); ++k) {
      const auto c = static_cast<std::size_t>(extra[k]);
      log.extra_names.push_back(table.names[c]);
      for (std::size_t r = 0; r < table.rows(); ++r)
        log.extra(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) = table.columns[c][r];
    }
  }
  if (table.dropped_nan_rows > 0)
    log.warnings.push_back(table.source + ": dropped " + std::to_string(table.dropped_nan_rows) +
                           " row(s) holding NaN values");
  GapReport gaps = findGaps("csv rows", t, options.gap_factor);
  const std::vector<bool> inside = insideGaps(gaps, t);
  log.in_gap.resize(log.size());
  for (Eigen::Index i = 0; i < log.size(); ++i) log.in_gap[i] = inside[static_cast<std::size_t>(i)];
  log.gaps.push_back(std::move(gaps));
  detectAirborneByThreshold(log, options.airborne);
  log.validate();
  return log;
}

FlightLog readFlightLogCsv(const std::filesystem::path& path, const FlightLogCsvOptions& options) {
  options.validate();
  CsvReadOptions csv;
  if (!options.keep_extra_columns) csv.columns = canonicalFlightLogColumns();
  csv.nan_rows = options.nan_rows;
  csv.time_column = canonicalFlightLogColumns().front();  // "t"
  csv.min_rows = options.min_rows;
  const CsvTable table = readCsvTable(path, csv);
  return flightLogFromCsvTable(table, options);
}

std::string formatFlightLogCsv(const FlightLog& log) {
  log.validate();
  std::string missing;
  for (FlightSignal s : {FlightSignal::kPosition, FlightSignal::kVelocity, FlightSignal::kAttitude,
                         FlightSignal::kBodyRate, FlightSignal::kSpecificForce,
                         FlightSignal::kMotorCommand, FlightSignal::kRotorSpeed})
    if (!log.has(s)) missing += (missing.empty() ? "" : ", ") + std::string(flightSignalName(s));
  if (!missing.empty())
    throw std::invalid_argument(log.source + ": the canonical flight-log CSV needs " + missing);
  if (log.motor_cmd_unit != MotorCommandUnit::kRotorSpeedRadPerS)
    throw std::invalid_argument(log.source + ": the canonical CSV holds motor commands as rotor "
                                "speeds [rad/s], this log has " +
                                std::string(motorCommandUnitName(log.motor_cmd_unit)));
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  names.emplace_back("t");
  cols.emplace_back(log.t_s.data(), log.t_s.data() + log.size());
  appendColumns(names, cols, log.p_W_m, {"px", "py", "pz"});
  appendColumns(names, cols, log.v_W_mps, {"vx", "vy", "vz"});
  appendColumns(names, cols, log.q_WB_wxyz, {"qw", "qx", "qy", "qz"});
  appendColumns(names, cols, log.w_B_radps, {"wx", "wy", "wz"});
  appendColumns(names, cols, log.f_B_mps2, {"ax", "ay", "az"});
  appendColumns(names, cols, log.motor_cmd, {"m1", "m2", "m3", "m4"});
  appendColumns(names, cols, log.rotor_speed_radps, {"rpm1", "rpm2", "rpm3", "rpm4"});
  for (std::size_t k = 0; k < log.extra_names.size(); ++k) {
    names.push_back(log.extra_names[k]);
    const auto c = static_cast<Eigen::Index>(k);
    cols.emplace_back(log.extra.col(c).data(), log.extra.col(c).data() + log.size());
  }
  return formatCsvTable(names, cols);
}

void writeFlightLogCsv(const std::filesystem::path& path, const FlightLog& log) {
  writeFileAtomically(path, formatFlightLogCsv(log));
}

}  // namespace flemc
