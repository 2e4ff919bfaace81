// Figures of `flemc simulate`: tracking error per scenario, reference and flown paths, rotors.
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

/// Rows plotted per log at most: more than a 1400-pixel-wide panel can show.
constexpr std::size_t kMaxPlotRows = 4000;
/// Pixel height of one scenario's panel in position_error.png (and of the title band).
constexpr int kErrorPanelPx = 300;
constexpr int kTitleBandPx = 80;
constexpr double kGravity_m_s2 = 9.81;

const std::vector<std::string> kLogColumns{"t",      "px",     "py",     "pz",   "px_ref",
                                           "py_ref", "pz_ref", "rpm1",   "rpm2", "rpm3",
                                           "rpm4"};

struct ControllerRun {
  std::string controller;
  double rms_position_error_m = 0.0;  ///< from metrics.yaml (NaN when absent)
  FigureTable table;                  ///< "run<i>.csv": see logTable()
};

struct ScenarioRuns {
  std::string scenario;
  std::vector<ControllerRun> runs;
};

}  // namespace

/// Plot table of one log: t, px, py, pz, px_ref, py_ref, pz_ref, position error norm [m],
/// rpm1..rpm4 [rad/s], collective thrust k_f sum(Omega^2) [N] (NaN without a vehicle).
FigureTable simulationLogTable(const CsvTable& log, const std::string& file_name,
                               const Vehicle* vehicle) {
  FigureTable table{file_name,
                    {"t", "px", "py", "pz", "px_ref", "py_ref", "pz_ref", "position_error_m",
                     "rpm1", "rpm2", "rpm3", "rpm4", "thrust_N"},
                    {}};
  const std::size_t n = log.rows();
  const std::size_t stride = std::max<std::size_t>(1, (n + kMaxPlotRows - 1) / kMaxPlotRows);
  std::vector<double> error(n), thrust(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = [&](const char* name) { return log.column(name)[i]; };
    error[i] = std::hypot(c("px") - c("px_ref"), c("py") - c("py_ref"), c("pz") - c("pz_ref"));
    double sum_squares = 0.0;
    for (const char* r : {"rpm1", "rpm2", "rpm3", "rpm4"}) sum_squares += c(r) * c(r);
    thrust[i] = vehicle ? vehicle->thrust_coefficient * sum_squares
                        : std::numeric_limits<double>::quiet_NaN();
  }
  for (const std::string& name : kLogColumns) {
    table.columns.push_back(everyNth(log.column(name), stride));
    if (name == "pz_ref") table.columns.push_back(everyNth(error, stride));
  }
  table.columns.push_back(everyNth(thrust, stride));
  return table;
}

namespace {

std::vector<ScenarioRuns> readRuns(const fs::path& dir, const Vehicle* vehicle) {
  const YAML::Node metrics = readFigureYaml(dir / "metrics.yaml");
  const YAML::Node scenarios = metrics["scenarios"];
  if (!scenarios || !scenarios.IsMap()) {
    throw FigureError("figures: " + (dir / "metrics.yaml").string() + ": no scenarios: map");
  }
  std::vector<ScenarioRuns> out;
  std::size_t logs = 0;
  for (const auto& s : scenarios) {
    ScenarioRuns runs{s.first.as<std::string>(), {}};
    for (const auto& c : s.second) {
      const std::string controller = c.first.as<std::string>();
      const fs::path log = dir / runs.scenario / controller / "log.csv";
      if (!fs::exists(log)) continue;
      const std::string name = "run" + std::to_string(runs.runs.size()) + ".csv";
      runs.runs.push_back({controller, yamlNumber(c.second, "rms_position_error_m"),
                           simulationLogTable(readFigureCsv(log, kLogColumns), name, vehicle)});
      ++logs;
    }
    if (!runs.runs.empty()) out.push_back(std::move(runs));
  }
  if (logs == 0) {
    throw FigureError("figures: no flight log under " + dir.string() +
                      " (simulation.write_logs is off?): nothing to plot");
  }
  return out;
}

std::string runTitle(const ControllerRun& run) {
  std::string title = controllerLabel(run.controller);
  if (std::isfinite(run.rms_position_error_m)) {
    title += " (RMS " + shortNumber(run.rms_position_error_m * 1000.0) + " mm)";
  }
  return gnuplotText(title);
}

Figure errorFigure(const std::vector<ScenarioRuns>& scenarios) {
  Figure f;
  f.file_name = "position_error.png";
  f.width_px = 1400;
  f.height_px = kTitleBandPx + kErrorPanelPx * static_cast<int>(scenarios.size());
  f.script = "set multiplot layout " + std::to_string(scenarios.size()) +
             ",1 title 'Position error per scenario and controller' font ',14'\n"
             "set logscale y\nset format y '10^{%L}'\nset autoscale xfix\n"
             "set xlabel 't [s]'\nset ylabel '|p - p_{ref}| [m]'\nset key top right horizontal\n"
             "set offsets 0, 0, graph 0.15, 0\n";
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    std::string plot;
    for (std::size_t r = 0; r < scenarios[s].runs.size(); ++r) {
      const ControllerRun& run = scenarios[s].runs[r];
      FigureTable table = run.table;
      std::string prefix("s");  // not "s" + to_string(): GCC 12 -Wrestrict false positive
      prefix += std::to_string(s);
      table.file_name.insert(0, prefix + "_");
      plot += (r ? ", " : "plot ") + gnuplotString(table.file_name) + " using 1:8 with lines ls " +
              std::to_string(seriesStyle(r)) + " title " + runTitle(run);
      f.tables.push_back(std::move(table));
    }
    f.script += "set title " + gnuplotText("scenario " + scenarios[s].scenario) + "\n" + plot + "\n";
  }
  return f;
}

Figure pathFigure(const ScenarioRuns& s) {
  Figure f;
  f.file_name = (fs::path(s.scenario) / "paths.png").string();
  f.width_px = 1500;
  f.height_px = 700;
  for (const auto& run : s.runs) f.tables.push_back(run.table);
  const auto view = [&](int x, int y) {
    std::string plot = "plot " + gnuplotString(s.runs.front().table.file_name) + " using " +
                       std::to_string(x + 3) + ":" + std::to_string(y + 3) + " with lines ls " +
                       std::to_string(kReferenceStyle) + " lw 2.5 title 'reference'";
    for (std::size_t r = 0; r < s.runs.size(); ++r) {
      plot += ", " + gnuplotString(s.runs[r].table.file_name) + " using " + std::to_string(x) +
              ":" + std::to_string(y) + " with lines ls " + std::to_string(seriesStyle(r)) +
              " title " + runTitle(s.runs[r]);
    }
    return plot + "\n";
  };
  std::vector<const std::vector<double>*> xs, ys;
  for (const auto& run : s.runs) {
    for (const std::size_t c : {1, 4}) xs.push_back(&run.table.columns[c]);  // px, px_ref
    for (const std::size_t c : {2, 5}) ys.push_back(&run.table.columns[c]);  // py, py_ref
  }
  f.script = "set multiplot layout 1,2 title " +
             gnuplotText("Scenario " + s.scenario + ": reference and flown paths") +
             " font ',14'\nset key below\n"
             "set title 'top view'\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n" +
             equalScaleRanges(xs, ys) + view(2, 3) +
             "set title 'side view (x-z)'\nset xlabel 'x [m]'\nset ylabel 'z [m]'\n"
             "set size ratio 0\nunset key\nset autoscale\n" + view(2, 4);
  return f;
}

Figure rotorFigure(const ScenarioRuns& s, const Vehicle* vehicle) {
  Figure f;
  f.file_name = (fs::path(s.scenario) / "rotors.png").string();
  f.width_px = vehicle ? 1500 : 900;
  f.height_px = kTitleBandPx + 320 * static_cast<int>(s.runs.size());
  for (const auto& run : s.runs) f.tables.push_back(run.table);
  f.script = "set multiplot layout " + std::to_string(s.runs.size()) + "," +
             (vehicle ? "2" : "1") + " title " +
             gnuplotText("Scenario " + s.scenario + ": rotors" +
                         (vehicle ? " against the vehicle's limits" : "")) +
             " font ',14'\nset xlabel 't [s]'\nset autoscale xfix\nset key top right horizontal\n"
             "set offsets 0, 0, graph 0.25, graph 0.05\n";
  for (const auto& run : s.runs) {
    const std::string file = gnuplotString(run.table.file_name);
    f.script += "set title " + gnuplotText(controllerLabel(run.controller) + ": rotor speeds") +
                "\nset ylabel '{/Symbol W} [rad/s]'\nplot ";
    for (int r = 1; r <= 4; ++r) {
      f.script += file + " using 1:" + std::to_string(8 + r) + " with lines ls " +
                  std::to_string(seriesStyle(static_cast<std::size_t>(r - 1))) + " lw 1 title '" +
                  "{/Symbol W}_" + std::to_string(r) + "', ";
    }
    if (vehicle) {
      f.script += gnuplotNumber(vehicle->rotor_speed_max_rad_s) + " with lines ls " +
                  std::to_string(kLimitStyle) + " title 'max " +
                  shortNumber(vehicle->rotor_speed_max_rad_s) + "', " +
                  gnuplotNumber(vehicle->rotor_speed_min_rad_s) + " with lines ls " +
                  std::to_string(kLimitStyle) + " dt 3 title 'min " +
                  shortNumber(vehicle->rotor_speed_min_rad_s) + "'\n";
      const double k = 4.0 * vehicle->thrust_coefficient;
      const double max_thrust = k * vehicle->rotor_speed_max_rad_s * vehicle->rotor_speed_max_rad_s;
      const double min_thrust = k * vehicle->rotor_speed_min_rad_s * vehicle->rotor_speed_min_rad_s;
      const double weight = vehicle->mass_kg * kGravity_m_s2;
      f.script += "set title " +
                  gnuplotText(controllerLabel(run.controller) + ": collective thrust") +
                  "\nset ylabel 'k_f {/Symbol S} {/Symbol W}_i^2 [N]'\nplot " + file +
                  " using 1:13 with lines ls 1 title 'thrust', " + gnuplotNumber(weight) +
                  " with lines ls " + std::to_string(kReferenceStyle) + " title 'weight " +
                  shortNumber(weight) + " N', " + gnuplotNumber(max_thrust) + " with lines ls " +
                  std::to_string(kLimitStyle) + " title 'max " + shortNumber(max_thrust) +
                  " N', " + gnuplotNumber(min_thrust) + " with lines ls " +
                  std::to_string(kLimitStyle) + " dt 3 title 'min " + shortNumber(min_thrust) +
                  " N'\n";
    } else {
      f.script.resize(f.script.size() - 2);  // the last ", "
      f.script += "\n";
    }
  }
  return f;
}

}  // namespace

std::vector<Figure> simulationFigures(const fs::path& dir, const Vehicle* vehicle) {
  const std::vector<ScenarioRuns> scenarios = readRuns(dir, vehicle);
  std::vector<Figure> figures{errorFigure(scenarios)};
  for (const auto& s : scenarios) {
    figures.push_back(pathFigure(s));
    figures.push_back(rotorFigure(s, vehicle));
  }
  return figures;
}

std::vector<fs::path> writeSimulationFigures(const fs::path& dir, const Vehicle* vehicle) {
  return renderFigures(simulationFigures(dir, vehicle), dir);
}

}  // namespace flemc::figures
