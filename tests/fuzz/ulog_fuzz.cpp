// Fuzz target: the ULog reader and the flight-log extraction. Bytes -> parseULog (all topics,
// and the flight topics only, as `flemc log` and `identify` read) -> flightLogFromULog. Either
// the bytes are refused (ULogError) or every result respects the reader's bounds.
#include <span>
#include <stdexcept>

#include "fuzz_target.hpp"
#include "flemc/logs/ulog_flight_log.hpp"
#include "flemc/logs/ulog_reader.hpp"

namespace {

using flemc::fuzz::require;

void checkBounds(const flemc::ULogData& log, const flemc::ULogReadOptions& options,
                 std::size_t size) {
  require(log.bytes_parsed <= size, "bytes_parsed exceeds the file");
  std::size_t columns = 0;
  for (const flemc::ULogTopic& t : log.topics) {
    require(t.columns.size() == t.column_names.size(), "columns and names differ");
    columns += t.columns.size();
    for (const auto& c : t.columns) require(c.size() <= size, "a column longer than the file");
  }
  require(columns <= options.max_decoded_columns, "more decoded columns than the limit");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  for (const bool flight_topics_only : {false, true}) {
    flemc::ULogReadOptions options;
    // The column cap is what bounds a layout bomb; a tenth of the default exercises it as well
    // and keeps the executions per second of mutated bombs high.
    options.max_decoded_columns = 20000;
    if (flight_topics_only) options.topics = flemc::ulogFlightTopics();
    flemc::ULogData log;
    try {
      log = flemc::parseULog(bytes, "fuzz.ulg", options);
    } catch (const flemc::ULogError&) {
      return 0;  // not a ULog: refused with a message
    }
    checkBounds(log, options, size);
    if (!flight_topics_only) continue;
    try {
      const flemc::FlightLog flight = flemc::flightLogFromULog(log);
      flemc::ULogFlightLogOptions defaults;
      require(static_cast<double>(flight.t_s.size()) <= defaults.max_grid_samples,
              "grid larger than max_grid_samples");
    } catch (const std::invalid_argument&) {
      // no usable flight signals: reported as such
    }
  }
  return 0;
}
