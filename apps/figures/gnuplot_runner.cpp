#include "figures/gnuplot_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <utility>
#include <sstream>
#include <system_error>

#include "figures/figure_style.hpp"

extern char** environ;

namespace flemc::figures {

namespace fs = std::filesystem;

namespace {

/// The 8 bytes every PNG file starts with.
constexpr std::array<unsigned char, 8> kPngSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

/// Lines of gnuplot's output quoted in an error message (its first errors name the cause).
constexpr std::size_t kQuotedOutputChars = 2000;

bool hasPngSignature(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::array<char, kPngSignature.size()> head{};
  if (!in.read(head.data(), static_cast<std::streamsize>(head.size()))) return false;
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (static_cast<unsigned char>(head[i]) != kPngSignature[i]) return false;
  }
  return true;
}

std::string readText(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Removes the temporary folder on every exit path.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(fs::path path) : path_(std::move(path)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TemporaryFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// Runs `gnuplot script` with stdin from /dev/null and stdout+stderr into `log`; returns the
/// wait status. No shell is involved, so no path needs quoting.
int runGnuplot(const fs::path& gnuplot, const fs::path& script, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string program = gnuplot.string();
  std::string script_arg = script.string();
  char* argv[] = {program.data(), script_arg.data(), nullptr};
  pid_t pid = 0;
  const int spawn_error = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) {
    throw FigureError("cannot run " + program + ": " + std::strerror(spawn_error));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw FigureError("waiting for gnuplot failed: " + std::string(std::strerror(errno)));
  }
  return status;
}

}  // namespace

fs::path findGnuplot() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::string_view rest(path);
  while (true) {
    const std::size_t colon = rest.find(':');
    const std::string_view dir = rest.substr(0, colon);
    const fs::path candidate = fs::path(dir.empty() ? "." : std::string(dir)) / "gnuplot";
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
    if (colon == std::string_view::npos) return {};
    rest.remove_prefix(colon + 1);
  }
}

std::string gnuplotString(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') out += '\'';
    out += c == '\n' ? ' ' : c;
  }
  return out + "'";
}

std::string gnuplotText(std::string_view text) {
  std::string escaped;
  for (const char c : text) {
    if (std::strchr("_^{}@&~", c) != nullptr && c != '\0') escaped += '\\';
    escaped += c;
  }
  return gnuplotString(escaped);
}

std::string gnuplotNumber(double value) {
  if (std::isnan(value)) return "NaN";
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string equalScaleRanges(const std::vector<const std::vector<double>*>& x,
                             const std::vector<const std::vector<double>*>& y) {
  constexpr double kMinSpanShare = 0.25;  // of the wider axis: at most 4:1
  constexpr double kMargin = 0.05;        // share of the span left free on each side
  constexpr double kMinSpan = 0.1;        // [m]: a single point still gets a panel
  const auto extent = [](const std::vector<const std::vector<double>*>& series) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto* s : series) {
      for (const double v : *s) {
        if (std::isnan(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    return std::pair{lo, hi};
  };
  const auto [x_lo, x_hi] = extent(x);
  const auto [y_lo, y_hi] = extent(y);
  if (!std::isfinite(x_lo) || !std::isfinite(y_lo)) return "set size ratio -1\n";
  const double widest = std::max({x_hi - x_lo, y_hi - y_lo, kMinSpan});
  const auto range = [&](const char* axis, double lo, double hi) {
    const double span = std::max(hi - lo, kMinSpanShare * widest) * (1.0 + 2.0 * kMargin);
    const double mid = 0.5 * (lo + hi);
    return std::string("set ") + axis + "range [" + gnuplotNumber(mid - 0.5 * span) + ":" +
           gnuplotNumber(mid + 0.5 * span) + "]\n";
  };
  return range("x", x_lo, x_hi) + range("y", y_lo, y_hi) + "set size ratio -1\n";
}

std::string shortNumber(double value, int digits) {
  std::ostringstream out;
  out << std::setprecision(digits) << value;
  return out.str();
}

std::string figureTableText(const FigureTable& table) {
  if (table.names.size() != table.columns.size()) {
    throw std::invalid_argument("figure table " + table.file_name + ": " +
                                std::to_string(table.names.size()) + " names for " +
                                std::to_string(table.columns.size()) + " columns");
  }
  const std::size_t rows = table.columns.empty() ? 0 : table.columns.front().size();
  for (const auto& column : table.columns) {
    if (column.size() != rows) {
      throw std::invalid_argument("figure table " + table.file_name + ": columns differ in length");
    }
  }
  std::string out = "#";
  for (std::size_t c = 0; c < table.names.size(); ++c) out += (c ? "," : " ") + table.names[c];
  out += "\n";
  for (std::size_t r = 0; r < rows; ++r) {
    const bool gap = std::all_of(table.columns.begin(), table.columns.end(),
                                 [r](const std::vector<double>& c) { return std::isnan(c[r]); });
    if (gap && !table.columns.empty()) {
      out += '\n';
      continue;
    }
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      if (c) out += ',';
      out += gnuplotNumber(table.columns[c][r]);
    }
    out += '\n';
  }
  return out;
}

std::vector<fs::path> renderFigures(const std::vector<Figure>& figures, const fs::path& out_dir) {
  if (figures.empty()) return {};
  const fs::path gnuplot = findGnuplot();
  if (gnuplot.empty()) {
    throw FigureError(
        "gnuplot not found on PATH: install it (Debian: apt-get install gnuplot-nox) to write "
        "figures; the other outputs in " + out_dir.string() + " are written");
  }
  const TemporaryFolder temporary(out_dir / (".figures.tmp-" + std::to_string(::getpid())));
  std::string script;
  std::vector<fs::path> rendered;
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const Figure& figure = figures[i];
    const fs::path folder = temporary.path() / ("figure" + std::to_string(i));
    fs::create_directories(folder);
    for (const FigureTable& table : figure.tables) {
      std::ofstream(folder / table.file_name) << figureTableText(table);
    }
    rendered.push_back(folder / "figure.png");
    script += "reset session\n";
    script += "cd " + gnuplotString(fs::absolute(folder).string()) + "\n";
    script += "set terminal pngcairo enhanced size " + std::to_string(figure.width_px) + "," +
              std::to_string(figure.height_px) + " font 'DejaVu Sans,11'\n";
    script += "set output 'figure.png'\n";
    script += kFigurePrologue;
    script += figure.script;
    script += "\nunset multiplot\nset output\n";
  }
  const fs::path script_file = temporary.path() / "figures.gp";
  const fs::path log_file = temporary.path() / "gnuplot.log";
  std::ofstream(script_file) << script;
  const int status = runGnuplot(gnuplot, script_file, log_file);
  const std::string log = readText(log_file);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw FigureError(gnuplot.string() + " failed (" +
                      (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                         : std::string("killed by a signal")) +
                      "); no figure written. Its messages:\n" + log.substr(0, kQuotedOutputChars));
  }
  for (std::size_t i = 0; i < figures.size(); ++i) {
    std::error_code ec;
    if (fs::file_size(rendered[i], ec) == 0 || ec || !hasPngSignature(rendered[i])) {
      throw FigureError("gnuplot wrote no valid PNG for " + figures[i].file_name +
                        "; no figure written. Its messages:\n" + log.substr(0, kQuotedOutputChars));
    }
  }
  // Warnings (a data file without valid points, ...) mean a figure lacks something: show them.
  if (!log.empty()) std::cerr << "flemc: gnuplot: " << log.substr(0, kQuotedOutputChars);
  std::vector<fs::path> written;
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const fs::path target = out_dir / figures[i].file_name;
    fs::create_directories(target.parent_path());
    fs::rename(rendered[i], target);  // same file system: atomic
    written.push_back(target);
  }
  return written;
}

}  // namespace flemc::figures
