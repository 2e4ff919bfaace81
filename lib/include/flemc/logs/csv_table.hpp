#pragma once
// Numeric CSV tables: a header row of column names, then one row of numbers per line.
//
// Accepted cells: decimal or scientific numbers, `true`/`false` (1/0), and missing values: an
// empty cell or `nan` (any case). `inf` is read but counts as missing (not finite). Cells may be
// surrounded by spaces and by double quotes (RFC 4180 quoting, `""` for a quote inside). Lines
// that are empty or start with '#' are skipped; CRLF line ends are fine. An empty header cell
// (as pandas writes for its index column) gives a column named "".
//
// Every user-input problem throws CsvError with a message that names the file, the line
// (1-based, counting the header as line 1) and the column (name and 1-based number):
// missing requested columns, duplicate names, a row with the wrong number of cells, a
// non-numeric cell, a row with missing values (unless NaN rows are dropped, which is counted),
// a time column that does not strictly increase (duplicate or backwards), too few rows.

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/logs/input_file.hpp"

namespace flemc {

/// A problem with a CSV file's content, located by file, line and column where known.
class CsvError : public InputError {
 public:
  CsvError(std::string file, std::size_t line, std::string column, const std::string& what);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }        ///< 0 when the problem is not one line's
  const std::string& column() const { return column_; }  ///< "" when not one column's

 private:
  std::string file_;
  std::size_t line_;
  std::string column_;
};

/// What to do with a row that holds a missing (NaN/empty/inf) value in a column being read.
enum class NanRowPolicy {
  kReject,  ///< throw CsvError naming the first such cell
  kDrop,    ///< drop the row and count it in CsvTable::dropped_nan_rows
};

struct CsvReadOptions {
  /// Columns to read, by name; every one must exist. Empty: read every column (then every
  /// cell of the file must be numeric). Unlisted columns are not parsed at all.
  std::vector<std::string> columns;
  NanRowPolicy nan_rows = NanRowPolicy::kReject;
  /// If not empty: this column must exist and strictly increase from row to row.
  std::string time_column;
  /// Fewest data rows accepted (after dropping NaN rows) [rows]; 2 lets a rate be computed.
  std::size_t min_rows = 2;
  char delimiter = ',';
  /// Largest file readCsvTable() reads [bytes] (1 GiB); devices and pipes are refused.
  std::size_t max_file_bytes = std::size_t{1} << 30;

  /// Throws std::invalid_argument naming the broken rule.
  void validate() const;
};

/// A table of numeric columns read from a CSV file.
struct CsvTable {
  std::string source;                        ///< file name (for messages)
  std::vector<std::string> names;            ///< names of the columns read, in file order
  std::vector<std::vector<double>> columns;  ///< columns[c][row]
  std::vector<std::size_t> line_numbers;     ///< file line of each kept row (1-based)
  std::size_t dropped_nan_rows = 0;          ///< rows dropped by NanRowPolicy::kDrop
  std::size_t skipped_lines = 0;             ///< blank and '#' comment lines

  std::size_t rows() const { return line_numbers.size(); }
  /// Column index by name, or -1.
  int index(std::string_view name) const;
  bool has(std::string_view name) const { return index(name) >= 0; }
  /// Column by name; throws CsvError naming the file and the column when absent.
  const std::vector<double>& column(std::string_view name) const;
};

/// Parses CSV text from a stream; `source` names it in messages.
CsvTable parseCsvTable(std::istream& in, const std::string& source,
                       const CsvReadOptions& options = {});

/// Reads a CSV file. Throws CsvError when it cannot be opened or its content is bad.
CsvTable readCsvTable(const std::filesystem::path& path, const CsvReadOptions& options = {});

/// CSV text for a table: the header, then one row per sample, numbers in the shortest form
/// that reads back to the same double. Throws std::invalid_argument when the columns do not
/// all have the same length or do not match the names, or a name would not read back as
/// itself (a comma, quote or line end; surrounding blanks; a first name starting with '#').
std::string formatCsvTable(const std::vector<std::string>& names,
                           const std::vector<std::vector<double>>& columns);

/// Writes a table through a temporary file and a rename (see atomic_file.hpp).
void writeCsvTable(const std::filesystem::path& path, const std::vector<std::string>& names,
                   const std::vector<std::vector<double>>& columns);
void writeCsvTable(const std::filesystem::path& path, const CsvTable& table);

}  // namespace flemc
