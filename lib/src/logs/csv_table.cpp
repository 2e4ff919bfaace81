#include "flemc/logs/csv_table.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "flemc/logs/atomic_file.hpp"

namespace flemc {
namespace {

std::string locate(const std::string& file, std::size_t line, const std::string& column) {
  std::ostringstream where;
  where << file;
  if (line > 0) where << ':' << line;
  where << ": ";
  if (!column.empty()) where << column << ": ";
  return where.str();
}

// "column 'name' (3)" for messages.
std::string columnLabel(const std::string& name, std::size_t index) {
  return "column '" + name + "' (" + std::to_string(index + 1) + ")";
}

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Splits one line into cells, honouring double quotes. Returns nullopt on an unclosed quote.
std::optional<std::vector<std::string>> splitLine(std::string_view line, char delimiter) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  bool was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cell += c;
      }
    } else if (c == '"' && trim(cell).empty()) {
      quoted = true;
      was_quoted = true;
      cell.clear();
    } else if (c == delimiter) {
      cells.push_back(was_quoted ? cell : std::string(trim(cell)));
      cell.clear();
      was_quoted = false;
    } else if (!(was_quoted && (c == ' ' || c == '\t' || c == '\r'))) {
      cell += c;
    }
  }
  if (quoted) return std::nullopt;
  cells.push_back(was_quoted ? cell : std::string(trim(cell)));
  return cells;
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           const auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; };
           return lower(x) == lower(y);
         });
}

// A cell's value: a number, NaN for missing values, nullopt when not numeric.
std::optional<double> parseCell(std::string_view cell) {
  if (cell.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (equalsIgnoreCase(cell, "true")) return 1.0;
  if (equalsIgnoreCase(cell, "false")) return 0.0;
  if (cell.front() == '+') cell.remove_prefix(1);
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (ptr != cell.data() + cell.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    return std::numeric_limits<double>::infinity();  // |value| beyond double: not finite
  }
  if (ec != std::errc()) return std::nullopt;
  return v;
}

bool skippable(std::string_view line) {
  line = trim(line);
  return line.empty() || line.front() == '#';
}

}  // namespace

CsvError::CsvError(std::string file, std::size_t line, std::string column, const std::string& what)
    : InputError(locate(file, line, column) + what),
      file_(std::move(file)),
      line_(line),
      column_(std::move(column)) {}

void CsvReadOptions::validate() const {
  if (min_rows == 0) throw std::invalid_argument("CsvReadOptions: min_rows must be at least 1");
  if (max_file_bytes == 0)
    throw std::invalid_argument("CsvReadOptions: max_file_bytes must be at least 1");
  if (delimiter == '"' || delimiter == '\n' || delimiter == '\r' || delimiter == '#')
    throw std::invalid_argument("CsvReadOptions: the delimiter cannot be a quote, '#' or a line end");
  std::unordered_map<std::string_view, int> listed;
  for (const std::string& c : columns)
    if (++listed[c] > 1)
      throw std::invalid_argument("CsvReadOptions: column '" + c + "' is listed twice");
}

int CsvTable::index(std::string_view name) const {
  auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

const std::vector<double>& CsvTable::column(std::string_view name) const {
  const int i = index(name);
  if (i < 0)
    throw CsvError(source, 0, "column '" + std::string(name) + "'", "no such column was read");
  return columns[static_cast<std::size_t>(i)];
}

CsvTable parseCsvTable(std::istream& in, const std::string& source, const CsvReadOptions& options) {
  options.validate();
  CsvTable table;
  table.source = source;

  std::string line;
  std::size_t line_no = 0;
  std::vector<std::string> header;
  std::size_t header_line = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (skippable(line)) {
      ++table.skipped_lines;
      continue;
    }
    auto cells = splitLine(line, options.delimiter);
    if (!cells) throw CsvError(source, line_no, "", "the header row has an unclosed quote");
    header = std::move(*cells);
    header_line = line_no;
    break;
  }
  if (header_line == 0) throw CsvError(source, 0, "", "no header row (the file has no data lines)");
  // Column index by name, linear in the header (a header may have 100 000 columns).
  std::unordered_map<std::string_view, std::size_t> header_index;
  header_index.reserve(header.size());
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i].empty()) continue;  // unnamed columns (pandas' index) may repeat
    const auto [it, inserted] = header_index.emplace(header[i], i);
    if (!inserted)
      throw CsvError(source, header_line, columnLabel(header[i], i),
                     "duplicate column name (also column " + std::to_string(it->second + 1) + ")");
  }
  const auto find_column = [&](const std::string& name) -> std::optional<std::size_t> {
    if (name.empty()) {
      auto it = std::find(header.begin(), header.end(), name);
      if (it == header.end()) return std::nullopt;
      return static_cast<std::size_t>(it - header.begin());
    }
    auto it = header_index.find(name);
    if (it == header_index.end()) return std::nullopt;
    return it->second;
  };

  // Which file columns are read.
  std::vector<std::string> wanted = options.columns;
  if (!wanted.empty() && !options.time_column.empty() &&
      std::find(wanted.begin(), wanted.end(), options.time_column) == wanted.end())
    wanted.push_back(options.time_column);
  std::vector<std::size_t> selected;
  if (wanted.empty()) {
    for (std::size_t i = 0; i < header.size(); ++i) selected.push_back(i);
  } else {
    std::string missing;
    for (const std::string& name : wanted) {
      if (const auto c = find_column(name)) {
        selected.push_back(*c);
      } else {
        missing += (missing.empty() ? "'" : ", '") + name + "'";
      }
    }
    if (!missing.empty()) {
      std::string available;
      for (std::size_t i = 0; i < header.size() && i < 40; ++i)
        available += (i ? ", " : "") + header[i];
      if (header.size() > 40) available += ", ...";
      throw CsvError(source, header_line, "", "missing column(s) " + missing +
                                                  "; the header has: " + available);
    }
    std::sort(selected.begin(), selected.end());
  }
  if (!options.time_column.empty() && !find_column(options.time_column))
    throw CsvError(source, header_line, "", "missing time column '" + options.time_column + "'");

  for (std::size_t c : selected) table.names.push_back(header[c]);
  table.columns.assign(selected.size(), {});
  std::vector<double> row(selected.size());

  while (std::getline(in, line)) {
    ++line_no;
    if (skippable(line)) {
      ++table.skipped_lines;
      continue;
    }
    auto cells = splitLine(line, options.delimiter);
    if (!cells) throw CsvError(source, line_no, "", "unclosed quote");
    if (cells->size() != header.size())
      throw CsvError(source, line_no, "",
                     "the row has " + std::to_string(cells->size()) + " cells, the header " +
                         std::to_string(header.size()));
    bool missing_value = false;
    for (std::size_t k = 0; k < selected.size(); ++k) {
      const std::size_t c = selected[k];
      const std::string& cell = (*cells)[c];
      auto value = parseCell(cell);
      if (!value)
        throw CsvError(source, line_no, columnLabel(header[c], c),
                       "'" + cell.substr(0, 40) + "' is not a number");
      if (!std::isfinite(*value)) {
        if (options.nan_rows == NanRowPolicy::kReject)
          throw CsvError(source, line_no, columnLabel(header[c], c),
                         "missing or non-finite value '" + cell.substr(0, 40) +
                             "' (NaN rows are rejected; they can be dropped instead)");
        missing_value = true;
      }
      row[k] = *value;
    }
    if (missing_value) {
      ++table.dropped_nan_rows;
      continue;
    }
    for (std::size_t k = 0; k < selected.size(); ++k) table.columns[k].push_back(row[k]);
    table.line_numbers.push_back(line_no);
  }

  if (!options.time_column.empty()) {
    const std::size_t k = static_cast<std::size_t>(table.index(options.time_column));
    const std::size_t file_col = selected[k];
    const std::vector<double>& t = table.columns[k];
    for (std::size_t i = 1; i < t.size(); ++i) {
      if (t[i] > t[i - 1]) continue;
      std::ostringstream what;
      what.precision(17);
      if (t[i] == t[i - 1]) {
        what << "duplicate timestamp " << t[i] << " (same as line " << table.line_numbers[i - 1] << ")";
      } else {
        what << "timestamp goes backwards: " << t[i] << " after " << t[i - 1] << " (line "
             << table.line_numbers[i - 1] << ")";
      }
      throw CsvError(source, table.line_numbers[i], columnLabel(options.time_column, file_col),
                     what.str());
    }
  }
  if (table.rows() < options.min_rows)
    throw CsvError(source, 0, "",
                   std::to_string(table.rows()) + " data row(s)" +
                       (table.dropped_nan_rows > 0
                            ? " after dropping " + std::to_string(table.dropped_nan_rows) + " NaN row(s)"
                            : std::string()) +
                       "; at least " + std::to_string(options.min_rows) + " needed");
  return table;
}

CsvTable readCsvTable(const std::filesystem::path& path, const CsvReadOptions& options) {
  if (auto problem = inputFileProblem(path, options.max_file_bytes, "CSV file"))
    throw CsvError(path.string(), 0, "", *problem);
  std::ifstream in(path);
  if (!in) throw CsvError(path.string(), 0, "", "cannot open the file");
  return parseCsvTable(in, path.string(), options);
}

std::string formatCsvTable(const std::vector<std::string>& names,
                           const std::vector<std::vector<double>>& columns) {
  if (names.size() != columns.size())
    throw std::invalid_argument("formatCsvTable: " + std::to_string(names.size()) + " names for " +
                                std::to_string(columns.size()) + " columns");
  const std::size_t rows = columns.empty() ? 0 : columns.front().size();
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c].size() != rows)
      throw std::invalid_argument("formatCsvTable: column '" + names[c] + "' has " +
                                  std::to_string(columns[c].size()) + " rows, the first " +
                                  std::to_string(rows));
  std::string out;
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (names[c].find_first_of(",\"\n") != std::string::npos)
      throw std::invalid_argument("formatCsvTable: column name '" + names[c] +
                                  "' holds a comma, quote or line end");
    // What the reader would change: surrounding blanks are trimmed, a header line that
    // starts with '#' (or is blank) is a comment.
    if (trim(names[c]) != names[c])
      throw std::invalid_argument("formatCsvTable: column name '" + names[c] +
                                  "' starts or ends with a blank");
    if (c == 0 && (names[c].starts_with('#') || (names.size() == 1 && names[c].empty())))
      throw std::invalid_argument("formatCsvTable: the first column name '" + names[c] +
                                  "' would make the header a comment or blank line");
    out += (c ? "," : "") + names[c];
  }
  out += '\n';
  std::array<char, 32> buf{};
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) out += ',';
      const double v = columns[c][r];
      if (std::isnan(v)) {
        out += "nan";
        continue;
      }
      auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
      out.append(buf.data(), ec == std::errc() ? end : buf.data());
    }
    out += '\n';
  }
  return out;
}

void writeCsvTable(const std::filesystem::path& path, const std::vector<std::string>& names,
                   const std::vector<std::vector<double>>& columns) {
  writeFileAtomically(path, formatCsvTable(names, columns));
}

void writeCsvTable(const std::filesystem::path& path, const CsvTable& table) {
  writeCsvTable(path, table.names, table.columns);
}

}  // namespace flemc
