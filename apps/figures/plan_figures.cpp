// Figures of `flemc plan`: the path with its waypoints, and the limits over time.
#include <cmath>
#include <string>
#include <vector>

#include "figures/figure_inputs.hpp"
#include "figures/figure_style.hpp"
#include "figures/figures.hpp"

namespace flemc::figures {

namespace fs = std::filesystem;

namespace {

/// Value of a sampled series at time t by linear interpolation (clamped at the ends).
double interpolate(const std::vector<double>& t, const std::vector<double>& v, double at) {
  if (at <= t.front()) return v.front();
  if (at >= t.back()) return v.back();
  std::size_t i = 1;
  while (t[i] < at) ++i;
  const double w = (at - t[i - 1]) / (t[i] - t[i - 1]);
  return v[i - 1] + w * (v[i] - v[i - 1]);
}

/// Waypoint numbers as labels; waypoints at the same place share one label ("1, 8").
std::string waypointLabels(const FigureTable& w, int x, int y) {
  constexpr double kSamePlace_m = 1e-6;
  const std::size_t n = w.columns[0].size();
  std::vector<bool> done(n, false);
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    if (done[i]) continue;
    std::string text = std::to_string(i + 1);
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = std::hypot(w.columns[2][i] - w.columns[2][j],
                                  w.columns[3][i] - w.columns[3][j],
                                  w.columns[4][i] - w.columns[4][j]);
      if (d < kSamePlace_m) {
        text += ", " + std::to_string(j + 1);
        done[j] = true;
      }
    }
    out += "set label " + gnuplotString(text) + " at " +
           gnuplotNumber(w.columns[static_cast<std::size_t>(x - 1)][i]) + "," +
           gnuplotNumber(w.columns[static_cast<std::size_t>(y - 1)][i]) +
           " offset 0.8,0.9 font ',10' front\n";
  }
  return out;
}

/// One quantity of plan_limits.png: its column, axis label and the limits of summary.yaml.
struct LimitPanel {
  std::string column;
  std::string title;
  std::string ylabel;
  std::vector<std::string> checks;  ///< summary.yaml feasibility entries drawn as limits
};

std::string limitLines(const YAML::Node& feasibility, const LimitPanel& panel) {
  std::string plots;
  for (const std::string& check : panel.checks) {
    const double limit = yamlNumber(feasibility[check], "limit");
    if (!std::isfinite(limit)) continue;
    const bool lower = check.rfind("min_", 0) == 0;
    const YAML::Node unit_node = feasibility[check]["unit"];
    const std::string unit = unit_node && unit_node.IsScalar() ? unit_node.as<std::string>() : "";
    plots += ", " + gnuplotNumber(limit) + " with lines ls " + std::to_string(kLimitStyle) +
             " title '" + (lower ? "lower limit " : "limit ") + shortNumber(limit) +
             (unit.empty() ? "" : " " + unit) + "'";
  }
  return plots;
}

/// The waypoints (columns x and y of waypoints.csv) as black dots.
std::string waypointPlot(int x, int y) {
  return "'waypoints.csv' using " + std::to_string(x) + ":" + std::to_string(y) +
         " with points pt 7 ps 1.6 lc rgb '#000000' title 'waypoints (numbered)'\n";
}

}  // namespace

std::vector<Figure> planFigures(const fs::path& plan_dir) {
  const CsvTable traj =
      readFigureCsv(plan_dir / "trajectory.csv",
                    {"t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "roll", "pitch", "wx",
                     "wy", "wz", "zeta"});
  const YAML::Node summary = readFigureYaml(plan_dir / "summary.yaml");
  const std::vector<double>& t = traj.column("t");
  const std::size_t n = traj.rows();

  // Waypoints: the trajectory passes through them at the segment boundaries.
  FigureTable waypoints{"waypoints.csv", {"index", "t", "x", "y", "z"}, {{}, {}, {}, {}, {}}};
  std::vector<double> boundaries{t.front()};
  if (const YAML::Node durations = summary["durations_s"]; durations && durations.IsSequence()) {
    for (const auto& d : durations) boundaries.push_back(boundaries.back() + d.as<double>());
  }
  for (std::size_t i = 0; i < boundaries.size(); ++i) {
    waypoints.columns[0].push_back(static_cast<double>(i + 1));
    waypoints.columns[1].push_back(boundaries[i]);
    for (std::size_t a = 0; a < 3; ++a) {
      waypoints.columns[2 + a].push_back(
          interpolate(t, traj.column(std::string(1, "xyz"[a])), boundaries[i]));
    }
  }

  FigureTable path{"path.csv", {"t", "x", "y", "z", "speed"}, {t, traj.column("x"),
                   traj.column("y"), traj.column("z"), std::vector<double>(n)}};
  FigureTable limits{"limits.csv",
                     {"t", "speed", "acceleration", "zeta", "tilt", "body_rate_xy", "body_rate_z"},
                     {t}};
  limits.columns.resize(limits.names.size(), std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = [&](const char* name) { return traj.column(name)[i]; };
    const double speed = std::hypot(c("vx"), c("vy"), c("vz"));
    path.columns[4][i] = speed;
    limits.columns[1][i] = speed;
    limits.columns[2][i] = std::hypot(c("ax"), c("ay"), c("az"));
    limits.columns[3][i] = c("zeta");
    // Tilt: angle between z_B and z_W; for ZYX Euler angles cos(tilt) = cos(roll) cos(pitch).
    limits.columns[4][i] = std::acos(std::cos(c("roll")) * std::cos(c("pitch")));
    limits.columns[5][i] = std::hypot(c("wx"), c("wy"));
    limits.columns[6][i] = std::abs(c("wz"));
  }

  const double total_time = yamlNumber(summary, "total_time_s");
  std::string title = "Planned trajectory: " + std::to_string(boundaries.size()) + " waypoints";
  if (std::isfinite(total_time)) title += ", " + gnuplotNumber(std::round(total_time * 100) / 100) + " s";
  if (summary["time_allocation"]) title += " (" + summary["time_allocation"].as<std::string>() + ")";

  Figure path_figure;
  path_figure.file_name = "plan_path.png";
  path_figure.width_px = 1500;
  path_figure.height_px = 750;
  path_figure.tables = {path, waypoints};
  path_figure.script =
      "set multiplot title " + gnuplotText(title) + " font ',14'\n"
      "set palette defined (0 '#2c7bb6', 0.5 '#ffd24d', 1 '#d7191c')\n"
      "set cblabel 'speed [m/s]'\n"
      "set origin 0,0\nset size 0.5,0.95\n" +
      equalScaleRanges({&path.columns[1]}, {&path.columns[2]}) +
      "set title 'top view'\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
      "set key below\n" + waypointLabels(waypoints, 3, 4) +
      "plot 'path.csv' using 2:3:5 with lines lw 3 lc palette title 'path (colour: speed)', " +
      waypointPlot(3, 4) +
      "unset colorbox\nset size ratio 0\nset autoscale\n"
      "set origin 0.5,0.475\nset size 0.5,0.475\n"
      "set title 'side view (x-z)'\nset xlabel 'x [m]'\nset ylabel 'z [m]'\nunset key\n"
      "unset label\n" + waypointLabels(waypoints, 3, 5) +
      "plot 'path.csv' using 2:4:5 with lines lw 3 lc palette notitle, " + waypointPlot(3, 5) +
      "set origin 0.5,0\nset size 0.5,0.475\n"
      "set title 'side view (y-z)'\nset xlabel 'y [m]'\nset ylabel 'z [m]'\n"
      "unset label\n" + waypointLabels(waypoints, 4, 5) +
      "plot 'path.csv' using 3:4:5 with lines lw 3 lc palette notitle, " + waypointPlot(4, 5);

  const YAML::Node feasibility = summary["feasibility"];
  const std::vector<LimitPanel> panels{
      {"speed", "speed", "|v| [m/s]", {"max_speed"}},
      {"acceleration", "acceleration", "|a| [m/s^2]", {"max_acceleration"}},
      {"zeta", "collective thrust per mass", "{/Symbol z} [m/s^2]", {"min_zeta", "max_zeta"}},
      {"tilt", "tilt", "tilt [rad]", {"max_tilt"}},
      {"body_rate_xy", "roll-pitch body rate", "|({/Symbol w}_x, {/Symbol w}_y)| [rad/s]",
       {"max_body_rate_xy"}},
      {"body_rate_z", "yaw body rate", "|{/Symbol w}_z| [rad/s]", {"max_body_rate_z"}},
  };
  Figure limit_figure;
  limit_figure.file_name = "plan_limits.png";
  limit_figure.width_px = 1500;
  limit_figure.height_px = 1000;
  limit_figure.tables = {limits, waypoints};
  std::string script = "set multiplot layout 3,2 title " +
                       gnuplotText(title + ": against the limits (dotted: waypoint times)") +
                       " font ',14'\nset key top right horizontal\nset xlabel 't [s]'\n"
                       "set yrange [0:*]\nset autoscale xfix\nset offsets 0, 0, graph 0.3, 0\n";
  for (const double b : boundaries) {
    script += "set arrow from " + gnuplotNumber(b) + ", graph 0 to " + gnuplotNumber(b) +
              ", graph 1 nohead dt 3 lc rgb '#808080'\n";
  }
  for (std::size_t p = 0; p < panels.size(); ++p) {
    script += "set title " + gnuplotString(panels[p].title) + "\nset ylabel " +
              gnuplotString(panels[p].ylabel) + "\nplot 'limits.csv' using 1:" +
              std::to_string(p + 2) + " with lines ls 1 title 'planned'" +
              limitLines(feasibility, panels[p]) + "\n";
  }
  limit_figure.script = script;
  return {path_figure, limit_figure};
}

std::vector<fs::path> writePlanFigures(const fs::path& plan_dir) {
  return renderFigures(planFigures(plan_dir), plan_dir);
}

}  // namespace flemc::figures
