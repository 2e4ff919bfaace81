// Figures of `flemc identify`: the model against the data, and the residuals.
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

constexpr const char* kAxes = "xyz";
/// Histogram: bins over +-kHistogramRmsSpan residual RMS.
constexpr int kHistogramBins = 40;
constexpr double kHistogramRmsSpan = 4.0;
constexpr int kAxisPanelPx = 330;
constexpr int kTitleBandPx = 80;

/// Rows of residuals.csv whose `flag` column is 1, with a gap row where the flagged stretch
/// is interrupted. Columns: t, then for each axis meas, model, residual (10 columns).
FigureTable flaggedRows(const CsvTable& r, const std::string& flag, const std::string& file,
                        const std::string& meas, const std::string& model) {
  FigureTable out{file, {"t"}, {}};
  std::vector<const std::vector<double>*> sources{&r.column("t")};
  for (int a = 0; a < 3; ++a) {
    const std::string axis(1, kAxes[a]);
    for (const std::string& prefix : {meas, model}) {
      out.names.push_back(prefix + axis);
      sources.push_back(&r.column(prefix + axis));
    }
    out.names.push_back("residual_" + axis);
    sources.push_back(nullptr);  // meas - model
  }
  out.columns.assign(out.names.size(), {});
  const std::vector<double>& flags = r.column(flag);
  bool previous = false;
  for (std::size_t i = 0; i < r.rows(); ++i) {
    const bool in = flags[i] != 0.0;
    if (!in) {
      if (previous) {
        for (auto& c : out.columns) c.push_back(std::numeric_limits<double>::quiet_NaN());
      }
      previous = false;
      continue;
    }
    previous = true;
    for (std::size_t c = 0; c < sources.size(); ++c) {
      out.columns[c].push_back(sources[c] ? (*sources[c])[i]
                                          : (*sources[c - 2])[i] - (*sources[c - 1])[i]);
    }
  }
  if (!out.columns[0].empty() && std::isnan(out.columns[0].back())) {
    for (auto& c : out.columns) c.pop_back();  // no gap after the last stretch
  }
  return out;
}

struct AxisStats {
  double rms = 0.0;
  std::size_t count = 0;
};

AxisStats residualStats(const FigureTable& t, int axis) {
  AxisStats s;
  for (const double v : t.columns[static_cast<std::size_t>(3 * axis + 3)]) {
    if (std::isnan(v)) continue;
    s.rms += v * v;
    ++s.count;
  }
  s.rms = s.count ? std::sqrt(s.rms / static_cast<double>(s.count)) : 0.0;
  return s;
}

/// Histogram of one axis's residual as a density over kHistogramBins bins spanning
/// [-half_span, half_span] [1/(m/s^2)]; residuals outside count in the total, not in a bin.
std::vector<double> residualDensity(const FigureTable& t, int axis, double half_span) {
  std::vector<double> density(kHistogramBins, 0.0);
  const double width = 2.0 * half_span / kHistogramBins;
  std::size_t count = 0;
  for (const double v : t.columns[static_cast<std::size_t>(3 * axis + 3)]) {
    if (std::isnan(v)) continue;
    ++count;
    const double bin = std::floor((v + half_span) / width);
    if (bin >= 0.0 && bin < kHistogramBins) density[static_cast<std::size_t>(bin)] += 1.0;
  }
  for (double& d : density) d = count ? d / (static_cast<double>(count) * width) : 0.0;
  return density;
}

std::string column(int axis, int which) { return std::to_string(2 + 3 * axis + which); }

}  // namespace

std::vector<Figure> identifyFigures(const fs::path& dir) {
  const YAML::Node summary = readFigureYaml(dir / "identification.yaml");
  const CsvTable r = readFigureCsv(dir / "residuals.csv", {});
  const YAML::Node validation = summary["validation"]["specific_force"];
  std::vector<int> axes;
  for (int a = 0; a < 3; ++a) {
    if (validation && validation.IsMap() && validation[std::string(1, kAxes[a])]) axes.push_back(a);
  }
  if (axes.empty()) axes = {0, 1, 2};
  const YAML::Node frame_node = summary["translational"]["specific_force_frame"];
  const std::string frame = frame_node ? frame_node.as<std::string>() : "";

  const FigureTable fit = flaggedRows(r, "fit", "fit.csv", "f_meas_", "f_model_");
  const FigureTable val = flaggedRows(r, "validation", "validation.csv", "f_meas_", "f_model_");
  const std::string rows = std::to_string(axes.size());
  const int height = kTitleBandPx + kAxisPanelPx * static_cast<int>(axes.size());

  Figure fit_figure{"identify_fit.png", 1500, height, "", {fit, val}};
  fit_figure.script = "set multiplot layout " + rows + ",2 title " +
                      gnuplotText("Identification: specific force" +
                                  (frame.empty() ? "" : " (" + frame + " frame)") +
                                  ", model against the log") +
                      " font ',14'\nset key top right horizontal\n";
  Figure res_figure{"identify_residuals.png", 1500, height, "", {fit, val}};
  res_figure.script = "set multiplot layout " + rows + ",2 title " +
                      gnuplotText("Identification: specific-force residuals (measured - model)") +
                      " font ',14'\nset key top right horizontal\n";
  for (const int a : axes) {
    const std::string axis(1, kAxes[a]);
    const YAML::Node v = validation ? validation[axis] : YAML::Node();
    std::string scores;
    if (v && v.IsMap()) {
      scores = ": held-out R^2 " + shortNumber(yamlNumber(v, "r2"), 4) + ", RMSE " +
               shortNumber(yamlNumber(v, "rmse")) + " m/s^2";
    }
    fit_figure.script +=
        "set title 'f_" + axis + " over time" + scores + "'\nset xlabel 't [s]'\nset ylabel 'f_" +
        axis + " [m/s^2]'\nset autoscale xfix\nset offsets 0, 0, graph 0.2, 0\n"
        "plot 'fit.csv' using 1:" + column(a, 0) + " ls 11 with points title 'measured', "
        "'validation.csv' using 1:" + column(a, 0) + " ls 11 with points notitle, "
        "'fit.csv' using 1:" + column(a, 1) + " with lines ls 1 title 'model (fit part)', "
        "'validation.csv' using 1:" + column(a, 1) + " with lines ls 2 title 'model (held out)'\n"
        "set title 'f_" + axis + ": model against measured'\nset xlabel 'measured f_" + axis +
        " [m/s^2]'\nset ylabel 'model f_" + axis + " [m/s^2]'\nset autoscale x\n"
        "set offsets 0, 0, 0, 0\nset key top left\n"
        "plot 'fit.csv' using " + column(a, 0) + ":" + column(a, 1) +
        " with points ls 1 pt 7 ps 0.4 title 'fit part', 'validation.csv' using " + column(a, 0) +
        ":" + column(a, 1) + " with points ls 2 pt 7 ps 0.4 title 'held out', x with lines ls " +
        std::to_string(kReferenceStyle) + " title 'model = measured'\nset key top right\n";

    const AxisStats fs_stats = residualStats(fit, a);
    const AxisStats vs_stats = residualStats(val, a);
    const double rms = std::max(fs_stats.rms, vs_stats.rms);
    const double half_span = rms > 0.0 ? kHistogramRmsSpan * rms : 1.0;
    FigureTable histogram{"histogram_" + axis + ".csv",
                          {"residual", "fit_density", "validation_density"},
                          {{}, residualDensity(fit, a, half_span), residualDensity(val, a, half_span)}};
    const double width = 2.0 * half_span / kHistogramBins;
    for (int b = 0; b < kHistogramBins; ++b) histogram.columns[0].push_back(-half_span + (b + 0.5) * width);
    res_figure.tables.push_back(histogram);
    const std::string file = gnuplotString(histogram.file_name);
    const std::string variance = gnuplotNumber(vs_stats.rms * vs_stats.rms);
    res_figure.script +=
        "set title 'residual of f_" + axis + " over time'\nset xlabel 't [s]'\nset ylabel 'f_" +
        axis + " residual [m/s^2]'\nset autoscale xfix\nset offsets 0, 0, graph 0.2, 0\n"
        "plot 'fit.csv' using 1:" + column(a, 2) + " with lines ls 1 lw 1 title 'fit part (RMS " +
        shortNumber(fs_stats.rms) + ")', 'validation.csv' using 1:" + column(a, 2) +
        " with lines ls 2 lw 1 title 'held out (RMS " + shortNumber(vs_stats.rms) + ")', "
        "0 with lines ls 9 notitle\n"
        "set title 'histogram of the f_" + axis + " residual'\nset xlabel 'f_" + axis +
        " residual [m/s^2]'\nset ylabel 'density [1/(m/s^2)]'\n"
        "set xrange [" + gnuplotNumber(-half_span) + ":" + gnuplotNumber(half_span) +
        "]\nset offsets 0, 0, graph 0.2, 0\nset boxwidth " + gnuplotNumber(width) + "\n"
        "set style fill transparent solid 0.4 noborder\n"
        "plot " + file + " using 1:2 with boxes ls 1 title 'fit part', " + file +
        " using 1:3 with boxes ls 2 title 'held out', exp(-x**2 / (2 * " + variance +
        ")) / sqrt(2 * pi * " + variance + ") with lines ls 9 title 'normal, held-out RMS'\n"
        "unset xrange\nset autoscale x\nset style fill empty\n";
  }
  std::vector<Figure> figures{fit_figure, res_figure};
  if (r.has("dw_meas_x") && r.has("dw_model_x")) {
    const FigureTable rfit = flaggedRows(r, "fit", "fit.csv", "dw_meas_", "dw_model_");
    const FigureTable rval = flaggedRows(r, "validation", "validation.csv", "dw_meas_", "dw_model_");
    Figure rot{"identify_rotational.png", 1400, kTitleBandPx + 3 * kAxisPanelPx, "", {rfit, rval}};
    rot.script = "set multiplot layout 3,1 title 'Identification: angular acceleration, model "
                 "against the log' font ',14'\nset key top right horizontal\nset xlabel 't [s]'\n"
                 "set autoscale xfix\nset offsets 0, 0, graph 0.2, 0\n";
    for (int a = 0; a < 3; ++a) {
      const std::string axis(1, kAxes[a]);
      rot.script += "set title 'd{/Symbol w}_" + axis + "/dt'\nset ylabel 'd{/Symbol w}_" + axis +
                    "/dt [rad/s^2]'\nplot 'fit.csv' using 1:" + column(a, 0) +
                    " ls 11 with points title 'measured', 'validation.csv' using 1:" +
                    column(a, 0) + " ls 11 with points notitle, 'fit.csv' using 1:" +
                    column(a, 1) + " with lines ls 1 title 'model (fit part)', "
                    "'validation.csv' using 1:" + column(a, 1) +
                    " with lines ls 2 title 'model (held out)'\n";
    }
    figures.push_back(rot);
  }
  return figures;
}

std::vector<fs::path> writeIdentifyFigures(const fs::path& dir) {
  return renderFigures(identifyFigures(dir), dir);
}

}  // namespace flemc::figures
