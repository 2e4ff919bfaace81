// Figure of `flemc tune`: convergence (best cost against evaluations) per controller.
#include <cmath>
#include <string>
#include <vector>

#include "figures/figure_inputs.hpp"
#include "figures/figure_style.hpp"
#include "figures/figures.hpp"

namespace flemc::figures {

namespace fs = std::filesystem;

namespace {

struct TuneRun {
  std::string controller;
  fs::path history;
  double local_start = std::nan("");  ///< first evaluation of the local polish (NaN: none)
};

/// history.csv (one controller, named in summary.yaml) or history_<controller>.csv.
std::vector<TuneRun> findRuns(const fs::path& dir, const YAML::Node& controllers) {
  std::vector<TuneRun> runs;
  if (controllers && controllers.IsMap()) {
    for (const auto& c : controllers) {
      const std::string name = c.first.as<std::string>();
      TuneRun run{name, dir / ("history_" + name + ".csv")};
      if (!fs::exists(run.history)) run.history = dir / "history.csv";
      const YAML::Node global = c.second["global"];
      const YAML::Node local = c.second["local"];
      if (local && local["ran"] && local["ran"].as<bool>()) {
        const double global_evaluations = global ? yamlNumber(global, "evaluations") : 0.0;
        run.local_start = 1.0 + (std::isfinite(global_evaluations) ? global_evaluations : 0.0);
      }
      runs.push_back(run);
    }
  }
  if (runs.empty()) runs.push_back({"tuned", dir / "history.csv"});
  return runs;
}

}  // namespace

std::vector<Figure> tuneFigures(const fs::path& dir) {
  const YAML::Node summary = readFigureYaml(dir / "summary.yaml");
  const std::vector<TuneRun> runs = findRuns(dir, summary["controllers"]);
  Figure f;
  f.file_name = "tune_convergence.png";
  f.width_px = 1500;
  f.height_px = 650;
  std::string cost_plot, ratio_plot, arrows;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    // Rejected candidates (no finite cost) carry no point; best_cost goes on in the next row.
    const CsvTable h = readFigureCsv(runs[i].history, {"evaluation", "cost", "best_cost"},
                                     NanRowPolicy::kDrop);
    const std::vector<double>& best = h.column("best_cost");
    std::vector<double> ratio(best.size());
    for (std::size_t r = 0; r < best.size(); ++r) ratio[r] = best[r] / best.front();
    FigureTable table{"history" + std::to_string(i) + ".csv",
                      {"evaluation", "cost", "best_cost", "best_over_initial"},
                      {h.column("evaluation"), h.column("cost"), best, ratio}};
    const std::string file = gnuplotString(table.file_name);
    const std::string style = std::to_string(seriesStyle(i));
    const std::string label = controllerLabel(runs[i].controller);
    cost_plot += std::string(i ? ", " : "plot ") + file + " using 1:2 with points ls " + style +
                 " pt 7 ps 0.5 title " + gnuplotText(label + ": candidates") + ", " + file +
                 " using 1:3 with steps ls " + style + " lw 2.5 title " +
                 gnuplotText(label + ": best (" + shortNumber(best.front()) + " -> " +
                             shortNumber(best.back()) + ")");
    ratio_plot += std::string(i ? ", " : "plot ") + file + " using 1:4 with steps ls " + style +
                  " lw 2.5 title " + gnuplotText(label + ": " + shortNumber(ratio.back()) + " x");
    if (std::isfinite(runs[i].local_start)) {
      arrows += "set arrow from " + gnuplotNumber(runs[i].local_start) + ", graph 0 to " +
                gnuplotNumber(runs[i].local_start) + ", graph 1 nohead ls " + style + " lw 1 dt 3\n";
    }
    f.tables.push_back(std::move(table));
  }
  const YAML::Node status = summary["status"];
  f.script = "set multiplot layout 1,2 title " +
             gnuplotText("Tuning convergence" +
                         (status ? " (run " + status.as<std::string>() + ")" : std::string()) +
                         ": dotted line = start of the local polish") +
             " font ',14'\nset xlabel 'evaluation'\nset key top right\nset autoscale xfix\n" +
             arrows + "set title 'training cost'\nset ylabel 'cost'\nset logscale y\n" +
             cost_plot + "\nset title 'best cost relative to the initial gains'\n"
             "set ylabel 'best cost / initial cost'\nunset logscale y\nset yrange [0:*]\n"
             "set key bottom left\n" + ratio_plot + "\n";
  return {f};
}

std::vector<fs::path> writeTuneFigures(const fs::path& dir) {
  return renderFigures(tuneFigures(dir), dir);
}

}  // namespace flemc::figures
