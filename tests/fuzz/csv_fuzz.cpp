// Fuzz target: the CSV reader. Text -> parseCsvTable (every column, NaN rows dropped, and with
// a time column); a table that reads back must format (formatCsvTable) to text that reads to
// the same table.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fuzz_target.hpp"
#include "flemc/logs/csv_table.hpp"

namespace {

using flemc::fuzz::require;

bool sameValue(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

void roundTrip(const flemc::CsvTable& table) {
  std::string text;
  try {
    text = flemc::formatCsvTable(table.names, table.columns);
  } catch (const std::invalid_argument&) {
    return;  // a name that CSV cannot carry unquoted (comma, quote, line end)
  }
  flemc::CsvReadOptions options;
  options.nan_rows = flemc::NanRowPolicy::kDrop;
  options.min_rows = 1;
  std::istringstream in(text);
  flemc::CsvTable again;
  try {
    again = flemc::parseCsvTable(in, "formatted.csv", options);
  } catch (const flemc::CsvError& e) {
    // Formatting drops the comment and blank lines, never values: it must read back, except
    // for a header that only comments or blanks would follow (a single empty name).
    if (table.names.size() == 1 && table.names[0].empty()) return;
    std::fprintf(stderr, "%s\n", e.what());
    require(false, "a formatted table does not read back");
  }
  require(again.names == table.names, "names changed in the round trip");
  require(again.rows() == table.rows(), "row count changed in the round trip");
  for (std::size_t c = 0; c < table.columns.size(); ++c)
    for (std::size_t r = 0; r < table.rows(); ++r)
      require(sameValue(again.columns[c][r], table.columns[c][r]), "a value changed");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const char* time_column : {"", "t"}) {
    flemc::CsvReadOptions options;
    options.nan_rows = flemc::NanRowPolicy::kDrop;
    options.min_rows = 1;
    options.time_column = time_column;
    std::istringstream in(text);
    flemc::CsvTable table;
    try {
      table = flemc::parseCsvTable(in, "fuzz.csv", options);
    } catch (const flemc::CsvError&) {
      continue;  // refused with file:line: column: reason
    }
    require(table.columns.size() == table.names.size(), "columns and names differ");
    for (const auto& c : table.columns) require(c.size() == table.rows(), "ragged columns");
    roundTrip(table);
  }
  return 0;
}
