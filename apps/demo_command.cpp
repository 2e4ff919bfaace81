// flemc demo [CONFIG] [-o DIR]: the whole pipeline on one config (default data/configs/demo.yaml):
// plan -> simulate FL-EMC and SE(3) -> tune both -> simulate with the tuned gains -> identify
// the vehicle back from the simulated log. Each stage is the flemc sub-command a user would
// type (printed before it runs), so the demo doubles as a tour of the commands; the closing
// table is read back from the files the stages wrote.
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "commands.hpp"
#include "flemc/config/config.hpp"
#include "flemc/config/vehicle.hpp"
#include "flemc/logs/output_folder.hpp"
#include "flemc/sim/scenario.hpp"

namespace flemc::cli {

namespace {

namespace fs = std::filesystem;

struct DemoOptions {
  std::string config_file = defaultDemoConfigFile();
  std::string output_dir = "out/demo";
  bool plot = true;
};

/// One row of the closing summary: stage, quantity, value.
struct SummaryRow {
  std::string stage;
  std::string quantity;
  std::string value;
};

constexpr double kMillimetresPerMetre = 1000.0;
constexpr double kPercent = 100.0;

std::string formatNumber(double x, int digits = 4) {
  std::ostringstream out;
  out << std::setprecision(digits) << x;
  return out.str();
}

std::string quoteForDisplay(const std::string& arg) {
  return arg.find_first_of(" \t'\"") == std::string::npos ? arg : "'" + arg + "'";
}

/// Runs `flemc <args>` in this process; a failing stage stops the demo with its exit code.
void runStage(const std::string& stage, const std::vector<std::string>& args) {
  std::cout << "\n== " << stage << ": flemc";
  for (const std::string& a : args) std::cout << " " << quoteForDisplay(a);
  std::cout << "\n" << std::flush;
  const int code = runFlemc(args);
  if (code != kExitOk) {
    throw CommandError(static_cast<ExitCode>(code), "demo: stage " + stage + " failed (exit " +
                                                        std::to_string(code) + ", see above)");
  }
}

/// A stage's output file, parsed; a missing or malformed file is a runtime failure naming it.
YAML::Node readOutput(const fs::path& file) {
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw CommandError(kExitRuntimeFailure, "demo: cannot read " + file.string() + ": " + e.what());
  }
}

double number(const YAML::Node& node) {
  return node && node.IsScalar() && node.Scalar() != "null" ? node.as<double>() : std::nan("");
}

void vehicleRows(const Vehicle& v, std::vector<SummaryRow>& rows) {
  rows.push_back({"vehicle", "name, mass [kg]", v.name + ", " + formatNumber(v.mass_kg)});
  rows.push_back({"vehicle", "hover rotor speed [rad/s]", formatNumber(v.hoverRotorSpeed())});
}

void planRows(const fs::path& dir, std::vector<SummaryRow>& rows) {
  const YAML::Node s = readOutput(dir / "summary.yaml");
  rows.push_back({"plan", "segments, duration [s]",
                  formatNumber(number(s["segments"])) + ", " + formatNumber(number(s["total_time_s"]))});
  rows.push_back({"plan", "solve time [ms]", formatNumber(number(s["solve_time_ms"]))});
  rows.push_back({"plan", "feasible", s["feasible"] ? s["feasible"].as<std::string>() : "?"});
}

/// RMS position error per scenario and controller, before and after tuning.
void trackingRows(const fs::path& before_dir, const fs::path& after_dir,
                  std::vector<SummaryRow>& rows) {
  const YAML::Node before = readOutput(before_dir / "metrics.yaml")["scenarios"];
  const YAML::Node after = readOutput(after_dir / "metrics.yaml")["scenarios"];
  for (const auto& scenario : before) {
    const std::string name = scenario.first.as<std::string>();
    for (const auto& controller : scenario.second) {
      const std::string kind = controller.first.as<std::string>();
      const auto describe = [](const YAML::Node& m) {
        if (!m) return std::string("?");
        if (m["diverged"].as<bool>()) return "diverged at " + formatNumber(number(m["diverged_at_s"])) + " s";
        return formatNumber(kMillimetresPerMetre * number(m["rms_position_error_m"]));
      };
      rows.push_back({"track", name + " " + kind + " rms pos [mm] default -> tuned",
                      describe(controller.second) + " -> " + describe(after[name][kind])});
    }
  }
}

void tuneRows(const fs::path& dir, std::vector<SummaryRow>& rows) {
  const YAML::Node s = readOutput(dir / "summary.yaml");
  for (const auto& c : s["controllers"]) {
    const std::string kind = c.first.as<std::string>();
    const YAML::Node& r = c.second;
    rows.push_back({"tune", kind + " training cost initial -> tuned",
                    formatNumber(number(r["initial"]["training_cost"])) + " -> " +
                        formatNumber(number(r["tuned"]["training_cost"]))});
    if (r["tuned"]["validation_cost"]) {
      rows.push_back({"tune", kind + " validation cost initial -> tuned",
                      formatNumber(number(r["initial"]["validation_cost"])) + " -> " +
                          formatNumber(number(r["tuned"]["validation_cost"]))});
    }
    rows.push_back({"tune", kind + " evaluations, wall [s]",
                    formatNumber(number(r["evaluations"])) + ", " +
                        formatNumber(number(r["wall_time_s"]), 3)});
  }
}

/// Identified against the truth the log was simulated with (nominal vehicle + mismatch).
void identifyRows(const fs::path& dir, const Vehicle& truth, std::vector<SummaryRow>& rows) {
  const Vehicle id = loadVehicleFile(dir / "vehicle.yaml");
  const auto row = [&](const std::string& what, double identified, double true_value) {
    const double error = true_value != 0.0 ? kPercent * (identified / true_value - 1.0) : 0.0;
    rows.push_back({"identify", what + " identified / true",
                    formatNumber(identified) + " / " + formatNumber(true_value) + " (" +
                        (error >= 0.0 ? "+" : "") + formatNumber(error, 2) + " %)"});
  };
  row("k_f/m [N/(kg (rad/s)^2)]", id.thrust_coefficient / id.mass_kg,
      truth.thrust_coefficient / truth.mass_kg);
  const char* axes = "xyz";
  // A log fixes forces and torques per unit mass only: vehicle.yaml keeps the prior's mass, so
  // k_f/m and J/m are what can be compared with the truth.
  for (int a = 0; a < 3; ++a) {
    row(std::string("J_") + axes[a] + axes[a] + "/m [m^2]", id.inertia_kgm2(a, a) / id.mass_kg,
        truth.inertia_kgm2(a, a) / truth.mass_kg);
  }
  for (int a = 0; a < 3; ++a) {
    if (truth.rotor_drag_per_s(a, a) == 0.0) continue;
    row(std::string("D_") + axes[a] + axes[a] + " [1/s]", id.rotor_drag_per_s(a, a),
        truth.rotor_drag_per_s(a, a));
  }
  row("motor time constant up [s]", id.motor_time_constant_up_s, truth.motor_time_constant_up_s);
}

void printSummary(const std::vector<SummaryRow>& rows) {
  std::size_t stage_width = 5;
  std::size_t quantity_width = 8;
  for (const SummaryRow& r : rows) {
    stage_width = std::max(stage_width, r.stage.size());
    quantity_width = std::max(quantity_width, r.quantity.size());
  }
  const auto line = [&](const std::string& a, const std::string& b, const std::string& c) {
    std::cout << std::left << std::setw(static_cast<int>(stage_width) + 2) << a
              << std::setw(static_cast<int>(quantity_width) + 2) << b << c << "\n";
  };
  line("stage", "quantity", "value");
  line(std::string(stage_width, '-'), std::string(quantity_width, '-'), "-----");
  for (const SummaryRow& r : rows) line(r.stage, r.quantity, r.value);
}

void runDemo(const DemoOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Config config = loadConfigFile(options.config_file);
  if (config.simulation.scenarios.empty()) {
    throw CommandError(kExitUsageError, "demo: " + options.config_file +
                                            ": simulation.scenarios is empty (identify needs a "
                                            "simulated flight)");
  }
  // The stages write into the demo's staging folder, published whole when all have finished.
  OutputFolder folder(options.output_dir, "demo");
  const fs::path& out = folder.staging();
  const fs::path plan_dir = out / "plan";
  const fs::path sim_dir = out / "simulate";
  const fs::path tune_dir = out / "tune";
  const fs::path tuned_dir = out / "simulate-tuned";
  const fs::path identify_dir = out / "identify";
  const Scenario& flown = config.simulation.scenarios.front();
  const fs::path flown_log = sim_dir / flown.name / "fl_emc" / "log.csv";
  std::cout << "flemc demo: config " << options.config_file << ", outputs under "
            << options.output_dir << " (staged in " << out.string()
            << " until every stage has finished)\n";

  const std::string& cfg = options.config_file;
  std::vector<std::string> plot;
  if (options.plot) plot.push_back("--plot");
  const auto with = [&](std::vector<std::string> args) {
    args.insert(args.end(), plot.begin(), plot.end());
    return args;
  };
  const std::string trajectory = (plan_dir / "trajectory.yaml").string();
  runStage("plan", with({"plan", cfg, "-o", plan_dir.string()}));
  runStage("simulate", with({"simulate", cfg, "--trajectory", trajectory, "-o", sim_dir.string()}));
  runStage("tune", with({"tune", cfg, "-o", tune_dir.string()}));
  runStage("simulate tuned",
           with({"simulate", cfg, "--trajectory", trajectory, "--gains",
                 (tune_dir / "gains.yaml").string(), "-o", tuned_dir.string()}));
  runStage("identify",
           with({"identify", cfg, "--log", flown_log.string(), "-o", identify_dir.string()}));

  std::vector<SummaryRow> rows;
  vehicleRows(config.vehicle, rows);
  planRows(plan_dir, rows);
  trackingRows(sim_dir, tuned_dir, rows);
  tuneRows(tune_dir, rows);
  identifyRows(identify_dir, applyMismatch(config.vehicle, flown.mismatch), rows);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rows.push_back({"demo", "wall time [s]", formatNumber(wall_s, 3)});
  folder.publish();
  std::cout << "\n== summary (identified from "
            << (fs::path(options.output_dir) / fs::relative(flown_log, out)).string() << ")\n";
  printSummary(rows);
}

}  // namespace

void registerDemoCommand(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  CLI::App* sub = app.add_subcommand(
      "demo",
      "Run the whole pipeline on a config (plan, simulate, tune, simulate tuned, identify) and "
      "print one summary table");
  sub->add_option("CONFIG", options->config_file,
                  "Config with vehicle:, plan:, controller:, simulation:, tune: and identify: "
                  "sections")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", options->output_dir,
                  "Folder for every output: plan/, simulate/, tune/, simulate-tuned/, identify/")
      ->capture_default_str();
  sub->add_flag("!--no-plot", options->plot, "Skip the figures (written by default)");
  sub->callback([options] { runDemo(*options); });
}

}  // namespace flemc::cli
