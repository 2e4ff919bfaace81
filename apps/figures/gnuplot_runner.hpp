#pragma once
// Runs gnuplot on figure descriptions. A figure is a gnuplot script plus the numeric tables it
// plots; the runner writes both into a temporary folder inside the output folder, runs one
// gnuplot process for all figures (pngcairo terminal), checks its exit status and each PNG's
// signature, and only then renames the PNGs into place: a failed run leaves no figure behind
// and no half-written one.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace flemc::figures {

/// Figures could not be made: gnuplot missing or failing, or an input file unusable.
class FigureError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A numeric table a figure's script plots: comma-separated values under a '#' header line.
struct FigureTable {
  std::string file_name;  ///< name the script reads it by, e.g. "path.csv"
  std::vector<std::string> names;
  /// columns[c][row]. NaN is written as NaN (no point); a row NaN in every column is written
  /// as an empty line, where gnuplot breaks a line (a gap in the data).
  std::vector<std::vector<double>> columns;
};

struct Figure {
  std::string file_name;  ///< PNG path relative to the output folder, e.g. "plan_path.png"
  int width_px = 1400;
  int height_px = 800;
  /// gnuplot commands run after the terminal, output and shared styles are set (see
  /// figure_style.hpp); they read the tables by file name (the working folder holds them).
  std::string script;
  std::vector<FigureTable> tables;
};

/// The gnuplot executable on PATH, or an empty path when there is none.
std::filesystem::path findGnuplot();

/// CSV text of a table as the scripts read it: "# a,b" then one row per line.
std::string figureTableText(const FigureTable& table);

/// Renders every figure into `out_dir` (which must exist) and returns the files written, in
/// the order given. Throws FigureError naming the cause (gnuplot missing: says how to install
/// it; gnuplot failing: its messages) and then writes no figure at all.
std::vector<std::filesystem::path> renderFigures(const std::vector<Figure>& figures,
                                                 const std::filesystem::path& out_dir);

/// A gnuplot single-quoted string literal for `text` (a quote doubles inside).
std::string gnuplotString(std::string_view text);
/// Like gnuplotString, for text shown in an enhanced-mode label (titles, keys): the markup
/// characters _ ^ { } @ & ~ of a name such as "windy_seed1" are escaped to print as written.
std::string gnuplotText(std::string_view text);
/// A number in the shortest form that reads back to the same double.
std::string gnuplotNumber(double value);
/// gnuplot commands for a map view of (x, y) points with equal scales on both axes ("size
/// ratio -1"); an axis whose span is tiny (a hover, a straight line) is widened to a quarter
/// of the other's, so the panel stays readable instead of degenerating to a line.
std::string equalScaleRanges(const std::vector<const std::vector<double>*>& x,
                             const std::vector<const std::vector<double>*>& y);
/// A number for reading in a label: `digits` significant digits.
std::string shortNumber(double value, int digits = 3);

}  // namespace flemc::figures
