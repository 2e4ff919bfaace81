#pragma once
// The look every flemc figure shares, set by the runner before each figure's script:
//   line styles 1..4  data series (colour-blind-safe Okabe-Ito colours), e.g. one per controller
//   line style 9      a reference (black, dashed)
//   line style 10     a limit (red, dashed)
//   line style 11     measured data (grey points)
#include <string>
#include <string_view>

namespace flemc::figures {

inline constexpr int kSeriesStyles = 4;  ///< line styles 1..kSeriesStyles exist for series
inline constexpr int kReferenceStyle = 9;
inline constexpr int kLimitStyle = 10;
inline constexpr int kMeasuredStyle = 11;

/// gnuplot commands defining the styles above, the grid and the data format.
inline constexpr std::string_view kFigurePrologue =
    "set datafile separator comma\n"
    "set style line 1 lc rgb '#0072B2' lw 2\n"
    "set style line 2 lc rgb '#D55E00' lw 2\n"
    "set style line 3 lc rgb '#009E73' lw 2\n"
    "set style line 4 lc rgb '#CC79A7' lw 2\n"
    "set style line 9 lc rgb '#000000' lw 1.5 dt 2\n"
    "set style line 10 lc rgb '#C00000' lw 1.5 dt 2\n"
    "set style line 11 lc rgb '#909090' pt 7 ps 0.3\n"
    "set grid lc rgb '#d8d8d8' lw 1\n"
    "set key box opaque samplen 2\n";

/// Line style of the i-th series (0-based), cycling through the series styles.
inline int seriesStyle(std::size_t i) { return static_cast<int>(i % kSeriesStyles) + 1; }

/// How a controller's config name reads in a legend.
inline std::string controllerLabel(std::string_view name) {
  if (name == "fl_emc") return "FL-EMC";
  if (name == "se3") return "SE(3)";
  return std::string(name);
}

}  // namespace flemc::figures
