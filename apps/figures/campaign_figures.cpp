// Figures of `flemc campaign`: the distribution of each controller's RMS position error over
// the runs that held (a histogram on a log axis), and the error against every drawn quantity
// that varied (which quantity drives the failures; a diverged run is drawn on the top edge).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "figures/figure_inputs.hpp"
#include "figures/figure_style.hpp"
#include "figures/figures.hpp"

namespace flemc::figures {

namespace fs = std::filesystem;

namespace {

constexpr const char* kRmsSuffix = "_rms_position_m";
constexpr const char* kDivergedSuffix = "_diverged";
constexpr int kHistogramBins = 40;
/// Panels of the sensitivity figure (the drawn quantities that varied, at most this many).
constexpr int kMaxPanels = 12;
constexpr double kMetresToMillimetres = 1e3;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::vector<Figure> campaignFigures(const fs::path& dir) {
  const CsvTable runs = readFigureCsv(dir / "runs.csv", {});
  std::vector<std::string> controllers, parameters;
  bool in_parameters = true;
  for (const std::string& name : runs.names) {
    if (name == "run") continue;
    if (endsWith(name, kRmsSuffix)) {
      controllers.push_back(name.substr(0, name.size() - std::string(kRmsSuffix).size()));
      in_parameters = false;
    } else if (in_parameters) {
      const std::vector<double>& v = runs.column(name);
      if (!v.empty() && *std::max_element(v.begin(), v.end()) > *std::min_element(v.begin(), v.end()))
        parameters.push_back(name);
    }
  }
  if (controllers.empty()) throw FigureError((dir / "runs.csv").string() + ": no controller columns");

  // Histogram of log10(RMS [mm]) over the held runs, shared bins for every controller.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, top = 0.0;
  for (const std::string& c : controllers) {
    const std::vector<double>& rms = runs.column(c + kRmsSuffix);
    const std::vector<double>& diverged = runs.column(c + kDivergedSuffix);
    for (std::size_t k = 0; k < rms.size(); ++k) {
      if (diverged[k] != 0.0 || !(rms[k] > 0.0)) continue;
      const double l = std::log10(kMetresToMillimetres * rms[k]);
      lo = std::min(lo, l);
      hi = std::max(hi, l);
      top = std::max(top, kMetresToMillimetres * rms[k]);
    }
  }
  if (!std::isfinite(lo)) lo = hi = 0.0;
  if (hi <= lo) hi = lo + 1.0;
  const double width = (hi - lo) / kHistogramBins;
  FigureTable histogram{"histogram.csv", {"rms_mm"}, {std::vector<double>(kHistogramBins)}};
  for (int b = 0; b < kHistogramBins; ++b)
    histogram.columns[0][b] = std::pow(10.0, lo + (b + 0.5) * width);
  std::string plot = "plot ";
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    std::vector<double> counts(kHistogramBins, 0.0);
    const std::vector<double>& rms = runs.column(controllers[i] + kRmsSuffix);
    const std::vector<double>& diverged = runs.column(controllers[i] + kDivergedSuffix);
    double failed = 0.0;
    for (std::size_t k = 0; k < rms.size(); ++k) {
      if (diverged[k] != 0.0) { ++failed; continue; }
      if (!(rms[k] > 0.0)) continue;
      const int b = std::clamp(static_cast<int>((std::log10(kMetresToMillimetres * rms[k]) - lo) / width),
                               0, kHistogramBins - 1);
      ++counts[b];
    }
    histogram.names.push_back(controllers[i]);
    histogram.columns.push_back(counts);
    plot += std::string(i ? ", " : "") + "'histogram.csv' using 1:" + std::to_string(i + 2) +
            " with steps lw 2 title " +
            gnuplotText(controllers[i] + " (" + std::to_string(static_cast<long long>(failed)) +
                        " diverged)");
  }
  Figure h;
  h.file_name = "campaign_rms_histogram.png";
  h.width_px = 1000;
  h.height_px = 600;
  h.script = "set title " + gnuplotText("RMS position error over the runs that held") +
             "\nset xlabel 'RMS position error [mm]'\nset ylabel 'runs'\nset logscale x\n"
             "set datafile separator ','\nset key top right\n" + plot + "\n";
  h.tables.push_back(std::move(histogram));
  std::vector<Figure> figures{h};
  if (parameters.empty()) return figures;

  // The error against each quantity that varied; diverged runs on the top edge.
  const double ceiling = std::max(top, 1e-3) * 2.0;
  const int panels = std::min<int>(kMaxPanels, static_cast<int>(parameters.size()));
  const int columns = std::min(panels, 3);
  const int rows = (panels + columns - 1) / columns;
  FigureTable scatter{"scatter.csv", {}, {}};
  for (int p = 0; p < panels; ++p) {
    scatter.names.push_back(parameters[p]);
    scatter.columns.push_back(runs.column(parameters[p]));
  }
  for (const std::string& c : controllers) {
    const std::vector<double>& rms = runs.column(c + kRmsSuffix);
    const std::vector<double>& diverged = runs.column(c + kDivergedSuffix);
    std::vector<double> mm(rms.size());
    for (std::size_t k = 0; k < rms.size(); ++k)
      mm[k] = diverged[k] != 0.0 ? ceiling : kMetresToMillimetres * rms[k];
    scatter.names.push_back(c);
    scatter.columns.push_back(mm);
  }
  std::string script = "set datafile separator ','\nset logscale y\nset yrange [*:" +
                       gnuplotNumber(ceiling * 1.2) + "]\nset ylabel 'RMS [mm]'\nset key top left\n"
                       "set multiplot layout " + std::to_string(rows) + "," +
                       std::to_string(columns) + " title " +
                       gnuplotText("RMS position error against each drawn quantity (top edge: "
                                   "diverged)") + "\n";
  for (int p = 0; p < panels; ++p) {
    script += "set xlabel " + gnuplotText(parameters[p]) + "\nplot ";
    for (std::size_t i = 0; i < controllers.size(); ++i)
      script += std::string(i ? ", " : "") + "'scatter.csv' using " + std::to_string(p + 1) +
                ":" + std::to_string(panels + 1 + static_cast<int>(i)) + " with points pt 7 ps 0.3 " +
                (p == 0 ? "title " + gnuplotText(controllers[i]) : std::string("notitle"));
    script += "\n";
  }
  script += "unset multiplot\n";
  Figure s;
  s.file_name = "campaign_sensitivity.png";
  s.width_px = 1400;
  s.height_px = 350 * rows;
  s.script = script;
  s.tables.push_back(std::move(scatter));
  figures.push_back(std::move(s));
  return figures;
}

std::vector<fs::path> writeCampaignFigures(const fs::path& dir) {
  return renderFigures(campaignFigures(dir), dir);
}

}  // namespace flemc::figures
