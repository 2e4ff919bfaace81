#pragma once
// What a flight log holds, for `flemc log FILE`: so a user knows what can be identified before
// writing a config. ULog: topics and instances with message counts, rates and gaps, duration,
// airborne time, dropouts, reader issues. CSV: columns, rows, rate, duration, gaps, and for the
// canonical schema the airborne time. The command only prints formatLogSummary().

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "flemc/logs/time_series.hpp"

namespace flemc {

enum class LogKind { kULog, kCsv };

/// One ULog topic instance.
struct TopicSummary {
  std::string name;
  std::uint8_t multi_id = 0;
  std::size_t messages = 0;
  double first_s = 0.0;        ///< first timestamp, seconds since the log start
  double last_s = 0.0;
  double mean_rate_hz = 0.0;   ///< (messages - 1) / (last - first); 0 with < 2 messages
  GapReport gaps;              ///< nominal (median) rate and gaps on the topic's own stamps
};

/// One CSV column.
struct ColumnSummary {
  std::string name;
  double min = 0.0;
  double max = 0.0;
};

struct LogSummary {
  std::string path;
  LogKind kind = LogKind::kCsv;
  double duration_s = 0.0;
  bool airborne_known = false;
  double airborne_s = 0.0;
  std::string airborne_source;                 ///< e.g. "land detector"
  std::vector<std::string> flight_signals;     ///< FlightLog signals available
  std::vector<std::string> warnings;

  // ULog only
  std::vector<std::pair<std::string, std::string>> info;  ///< selected header info (sys_name, ...)
  std::vector<TopicSummary> topics;
  std::size_t parameters = 0;
  std::size_t log_messages = 0;
  std::size_t dropouts = 0;
  double dropout_s = 0.0;
  std::size_t bytes = 0;
  std::size_t bytes_parsed = 0;

  // CSV only
  std::vector<ColumnSummary> columns;
  std::size_t rows = 0;
  std::size_t dropped_nan_rows = 0;
  std::string time_column;                     ///< "" when none was found
  double time_scale_s = 1.0;                   ///< seconds per unit of the time column
  double rate_hz = 0.0;                        ///< nominal (median) row rate
  bool canonical = false;                      ///< holds the canonical flight-log columns
  GapReport row_gaps;
};

struct LogSummaryOptions {
  /// Gap threshold in median periods [-] (as the flight-log readers use by default).
  double gap_factor = 5.0;
  /// CSV time column; "" = the first of t, t_s, time, time_s, timestamp, timestamp_us present.
  std::string time_column;
  /// Seconds per unit of the CSV time column; 0 = automatic: 1e-6 for "timestamp" and
  /// "timestamp_us" (microseconds, as PX4- and ROS-derived CSVs write), else 1.
  double time_scale_s = 0.0;

  void validate() const;
};

/// Summarises a ULog (recognised by its magic bytes) or a CSV file. Throws (ULogError,
/// CsvError) when the file cannot be read at all; partial problems become warnings.
LogSummary summarizeLog(const std::string& path, const LogSummaryOptions& options = {});

/// Human-readable report of a summary (what `flemc log` prints).
std::string formatLogSummary(const LogSummary& summary);

}  // namespace flemc
