#include "flemc/logs/log_summary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "flemc/logs/csv_table.hpp"
#include "flemc/logs/flight_log.hpp"
#include "flemc/logs/flight_log_csv.hpp"
#include "flemc/logs/input_file.hpp"
#include "flemc/logs/ulog_flight_log.hpp"
#include "flemc/logs/ulog_reader.hpp"

namespace flemc {
namespace {

constexpr double kMicrosecondsToSeconds = 1e-6;
constexpr std::size_t kMagicBytes = 7;

bool fileStartsWithULogMagic(const std::string& path) {
  checkInputFile(path, std::numeric_limits<std::size_t>::max(), "flight log");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::array<std::uint8_t, kMagicBytes> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  return in.gcount() == static_cast<std::streamsize>(head.size()) && hasULogMagic(head);
}

std::vector<std::string> availableSignals(const FlightLog& log) {
  std::vector<std::string> out;
  for (FlightSignal s : {FlightSignal::kPosition, FlightSignal::kVelocity, FlightSignal::kAttitude,
                         FlightSignal::kBodyRate, FlightSignal::kSpecificForce,
                         FlightSignal::kMotorCommand, FlightSignal::kRotorSpeed,
                         FlightSignal::kBatteryVoltage, FlightSignal::kAirborne})
    if (log.has(s)) {
      std::string name(flightSignalName(s));
      if (s == FlightSignal::kMotorCommand)
        name += " (" + std::string(motorCommandUnitName(log.motor_cmd_unit)) + ")";
      out.push_back(std::move(name));
    }
  return out;
}

// Airborne time straight from the land detector's messages: each message's state holds until
// the next one, the last until the end of the log.
double landDetectorAirborneSeconds(const ULogTopic& land, std::uint64_t origin_us, double end_s) {
  const std::vector<double> t = land.timesSeconds(origin_us);
  const std::vector<double>& landed = land.column("landed");
  double total = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double until = i + 1 < t.size() ? t[i + 1] : end_s;
    if (landed[i] < 0.5 && until > t[i]) total += until - t[i];
  }
  return total;
}

void summarizeULog(const std::string& path, const LogSummaryOptions& options, LogSummary& s) {
  s.kind = LogKind::kULog;
  ULogReadOptions read;
  read.topics = ulogFlightTopics();
  const ULogData ulog = readULog(path, read);
  s.bytes = ulog.file_size;
  s.bytes_parsed = ulog.bytes_parsed;
  s.parameters = ulog.parameters.size();
  s.log_messages = ulog.log_messages.size();
  s.dropouts = ulog.dropouts.size();
  s.dropout_s = ulog.totalDropoutSeconds();
  for (const char* key : {"sys_name", "ver_hw", "ver_sw_release_str", "sys_uuid"}) {
    auto it = ulog.info.find(key);
    if (it != ulog.info.end()) s.info.emplace_back(key, it->second.text);
  }
  for (const ULogIssue& issue : ulog.issues) s.warnings.push_back(issue.message);

  double last_s = 0.0;
  for (const ULogTopic& topic : ulog.topics) {
    TopicSummary ts;
    ts.name = topic.name;
    ts.multi_id = topic.multi_id;
    ts.messages = topic.message_count;
    // Messages never published carry timestamp 0; they say nothing about time.
    std::vector<double> t;
    for (std::uint64_t us : topic.timestamp_us)
      if (us != 0)
        t.push_back((static_cast<double>(us) - static_cast<double>(ulog.start_timestamp_us)) *
                    kMicrosecondsToSeconds);
    const std::vector<std::size_t> keep = strictlyIncreasingIndices(t);
    std::vector<double> tk(keep.size());
    for (std::size_t k = 0; k < keep.size(); ++k) tk[k] = t[keep[k]];
    if (!tk.empty()) {
      ts.first_s = tk.front();
      ts.last_s = tk.back();
      // A topic logged once holds a state published before logging began (its stamp may
      // be from another clock); the log's end comes from topics that were streaming.
      if (tk.size() > 1) last_s = std::max(last_s, ts.last_s);
      if (tk.size() > 1 && ts.last_s > ts.first_s)
        ts.mean_rate_hz = static_cast<double>(tk.size() - 1) / (ts.last_s - ts.first_s);
    }
    ts.gaps = findGaps(topic.name, tk, options.gap_factor);
    s.topics.push_back(std::move(ts));
  }
  s.duration_s = last_s;  // from the header timestamp (start of logging)

  try {
    ULogFlightLogOptions fl;
    fl.gap_factor = options.gap_factor;
    const FlightLog log = flightLogFromULog(ulog, fl);
    s.flight_signals = availableSignals(log);
    for (const std::string& w : log.warnings)
      if (std::find(s.warnings.begin(), s.warnings.end(), w) == s.warnings.end())
        s.warnings.push_back(w);
    if (log.has(FlightSignal::kAirborne)) {
      s.airborne_known = true;
      s.airborne_s = log.airborneSeconds();
      s.airborne_source = std::string(airborneSourceName(log.airborne_source)) + " (on the grid)";
    }
  } catch (const std::invalid_argument& e) {
    // The log lacks usable signals (an odd log is still summarised); any other exception is
    // a failure of the command, not a finding about the log.
    s.warnings.push_back(std::string("no flight signals: ") + e.what());
  }
  const ULogTopic* land = ulog.findTopic("vehicle_land_detected", 0);
  if (land != nullptr && land->columnIndex("landed") >= 0 && !land->timestamp_us.empty()) {
    s.airborne_known = true;
    s.airborne_s = landDetectorAirborneSeconds(*land, ulog.start_timestamp_us, s.duration_s);
    s.airborne_source = "vehicle_land_detected";
  }
}

std::string pickTimeColumn(const CsvTable& header_only, const LogSummaryOptions& options) {
  if (!options.time_column.empty()) return options.time_column;
  for (const char* name : {"t", "t_s", "time", "time_s", "timestamp", "timestamp_us"})
    if (header_only.has(name)) return name;
  return "";
}

void summarizeCsv(const std::string& path, const LogSummaryOptions& options, LogSummary& s) {
  s.kind = LogKind::kCsv;
  CsvReadOptions read;
  read.nan_rows = NanRowPolicy::kDrop;
  read.min_rows = 1;
  CsvTable table = readCsvTable(path, read);
  s.time_column = pickTimeColumn(table, options);
  if (!s.time_column.empty()) {
    // Re-check the time column now that we know it (duplicates or backwards steps throw).
    read.time_column = s.time_column;
    table = readCsvTable(path, read);
  }
  s.rows = table.rows();
  s.dropped_nan_rows = table.dropped_nan_rows;
  if (s.dropped_nan_rows > 0)
    s.warnings.push_back(path + ": " + std::to_string(s.dropped_nan_rows) +
                         " row(s) with NaN or empty cells dropped");
  for (std::size_t c = 0; c < table.names.size(); ++c) {
    const auto& col = table.columns[c];
    auto [lo, hi] = std::minmax_element(col.begin(), col.end());
    s.columns.push_back({table.names[c], col.empty() ? 0.0 : *lo, col.empty() ? 0.0 : *hi});
  }
  if (s.time_column.empty()) {
    s.warnings.push_back(path + ": no time column found (t, t_s, time, time_s, timestamp, "
                         "timestamp_us); rate and duration unknown");
  } else {
    s.time_scale_s = options.time_scale_s > 0.0 ? options.time_scale_s
                     : (s.time_column == "timestamp" || s.time_column == "timestamp_us")
                         ? kMicrosecondsToSeconds
                         : 1.0;
    std::vector<double> t = table.column(s.time_column);
    for (double& v : t) v *= s.time_scale_s;
    s.duration_s = t.size() > 1 ? t.back() - t.front() : 0.0;
    s.row_gaps = findGaps("csv rows", t, options.gap_factor);
    s.rate_hz = s.row_gaps.nominalRateHz();
  }
  const auto& canonical = canonicalFlightLogColumns();
  s.canonical = std::all_of(canonical.begin(), canonical.end(),
                            [&](const std::string& n) { return table.has(n); });
  if (s.canonical) {
    FlightLogCsvOptions fl;
    fl.gap_factor = options.gap_factor;
    const FlightLog log = flightLogFromCsvTable(table, fl);
    s.flight_signals = availableSignals(log);
    s.airborne_known = log.has(FlightSignal::kAirborne);
    s.airborne_s = log.airborneSeconds();
    s.airborne_source = airborneSourceName(log.airborne_source);
  }
}

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

}  // namespace

void LogSummaryOptions::validate() const {
  if (!(gap_factor > 1.0)) throw std::invalid_argument("log summary: gap_factor must exceed 1");
  if (!(time_scale_s >= 0.0 && std::isfinite(time_scale_s)))
    throw std::invalid_argument("log summary: time_scale_s must be >= 0 (0 = automatic)");
}

LogSummary summarizeLog(const std::string& path, const LogSummaryOptions& options) {
  options.validate();
  LogSummary s;
  s.path = path;
  if (fileStartsWithULogMagic(path)) {
    summarizeULog(path, options, s);
  } else {
    summarizeCsv(path, options, s);
  }
  return s;
}

std::string formatLogSummary(const LogSummary& s) {
  std::ostringstream o;
  o << s.path << ": " << (s.kind == LogKind::kULog ? "PX4 ULog" : "CSV table") << "\n";
  for (const auto& [key, value] : s.info) o << "  " << key << ": " << value << "\n";
  o << "  duration: " << fixed(s.duration_s, 3) << " s\n";
  o << "  airborne: ";
  if (s.airborne_known) {
    o << fixed(s.airborne_s, 3) << " s (" << s.airborne_source << ")\n";
  } else {
    o << "unknown\n";
  }
  if (s.kind == LogKind::kULog) {
    o << "  bytes: " << s.bytes_parsed << " of " << s.bytes << " parsed\n";
    o << "  parameters: " << s.parameters << ", logged messages: " << s.log_messages << "\n";
    o << "  dropouts: " << s.dropouts << " (" << fixed(s.dropout_s, 3) << " s lost)\n";
    o << "  topics (" << s.topics.size() << "):\n";
    o << "    " << std::left << std::setw(40) << "topic[instance]" << std::right << std::setw(8)
      << "msgs" << std::setw(10) << "mean Hz" << std::setw(10) << "nom. Hz" << std::setw(6)
      << "gaps" << std::setw(12) << "longest s" << "\n";
    for (const TopicSummary& t : s.topics) {
      o << "    " << std::left << std::setw(40) << (t.name + "[" + std::to_string(t.multi_id) + "]")
        << std::right << std::setw(8) << t.messages << std::setw(10) << fixed(t.mean_rate_hz, 1)
        << std::setw(10) << fixed(t.gaps.nominalRateHz(), 1) << std::setw(6) << t.gaps.gaps.size()
        << std::setw(12) << fixed(t.gaps.longest_gap_s, 3) << "\n";
    }
  } else {
    o << "  rows: " << s.rows;
    if (s.dropped_nan_rows > 0) o << " (" << s.dropped_nan_rows << " NaN rows dropped)";
    o << "\n";
    if (!s.time_column.empty()) {
      o << "  time column: " << s.time_column << " (x " << s.time_scale_s << " s)\n";
      o << "  rate: " << fixed(s.rate_hz, 2) << " Hz, gaps: " << s.row_gaps.gaps.size()
        << " (longest " << fixed(s.row_gaps.longest_gap_s, 3) << " s)\n";
    }
    o << "  canonical flight-log schema: " << (s.canonical ? "yes" : "no") << "\n";
    o << "  columns (" << s.columns.size() << "):\n";
    for (const ColumnSummary& c : s.columns)
      o << "    " << std::left << std::setw(32) << (c.name.empty() ? "(unnamed)" : c.name)
        << std::right << " [" << c.min << ", " << c.max << "]\n";
  }
  if (!s.flight_signals.empty()) {
    o << "  flight signals:";
    for (std::size_t i = 0; i < s.flight_signals.size(); ++i)
      o << (i ? ", " : " ") << s.flight_signals[i];
    o << "\n";
  }
  if (!s.warnings.empty()) {
    o << "  warnings (" << s.warnings.size() << "):\n";
    for (const std::string& w : s.warnings) o << "    " << w << "\n";
  }
  return o.str();
}

}  // namespace flemc
