// flemc simulate CONFIG -o DIR: every scenario of the config's simulation: section with every
// listed controller; writes DIR/<scenario>/<controller>/log.csv (and log.ulg, PX4 ULog, with
// simulation.ulog.write), DIR/metrics.yaml and
// DIR/metrics.csv and prints
// a side-by-side table.
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.hpp"
#include "commands.hpp"
#include "figures/figures.hpp"
#include "figures/plot_option.hpp"
#include "flemc/config/config.hpp"
#include "flemc/logs/atomic_file.hpp"
#include "flemc/logs/output_folder.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/simulation_log.hpp"
#include "flemc/sim/simulation_report.hpp"
#include "simulation_setup.hpp"

namespace flemc::cli {
namespace {

namespace fs = std::filesystem;

struct SimulateOptions {
  std::string config_file;
  std::string out_dir = "out/sim";
  bool plot = false;
  std::string trajectory_file;  ///< replaces the config's reference when given
  std::string gains_file;       ///< replaces the config's controller: section when given
};

/// The config with the command line's overrides applied.
Config loadWithOverrides(const SimulateOptions& options) {
  Config config = loadConfigFile(options.config_file);
  if (!options.trajectory_file.empty()) {
    // Relative to the working directory (a command-line path), not to the config.
    config.simulation.trajectory = fs::absolute(options.trajectory_file).string();
    config.simulation.hover.reset();
    config.simulation.figure_eight.reset();
  }
  if (!options.gains_file.empty()) config.controller = loadControllerFile(options.gains_file);
  return config;
}

void runSimulate(const SimulateOptions& options) {
  const Config config = loadWithOverrides(options);
  const fs::path config_dir = fs::absolute(options.config_file).parent_path();
  const std::unique_ptr<FlatReference> reference = makeSimulationReference(config, config_dir);
  const SimulationConfig& sim = config.simulation;
  OutputFolder out(options.out_dir, "simulate");  // locked before the work, published at the end
  const fs::path& out_dir = out.staging();

  // Every run is bounded before the first starts: its control steps are known from the duration.
  for (const Scenario& scenario : sim.scenarios) {
    const std::size_t rows = ClosedLoopSimulator(config.vehicle, scenario).logRowCount(*reference);
    if (rows > static_cast<std::size_t>(sim.max_log_rows))
      throw CommandError(kExitUsageError,
                         options.config_file + ": simulate: scenario " + scenario.name + " would run " +
                             std::to_string(rows) + " control steps (its log.csv rows), more than "
                             "simulation.max_log_rows " + std::to_string(sim.max_log_rows) +
                             ": shorten the duration or raise simulation.max_log_rows");
  }

  ULogWriteOptions ulog_options;
  ulog_options.rates_hz = sim.ulog.rates.byTopic();
  // actuator_motors.control is normalised: 1 is the vehicle's highest rotor speed.
  ulog_options.motor_speed_max_radps = config.vehicle.rotor_speed_max_rad_s;
  const std::vector<SimulationRecord> records = flySimulationScenarios(
      config, *reference, sim.write_logs, [&](const SimulationRecord& record, SimulationLog* log) {
        if (!log) return;
        const fs::path run_dir = out_dir / record.scenario / record.controller;
        writeSimulationLogCsv(*log, run_dir / "log.csv");
        if (sim.ulog.write) writeSimulationLogULog(*log, run_dir / "log.ulg", ulog_options);
      });
  writeFileAtomically(out_dir / "metrics.yaml", simulationMetricsYaml(records));
  writeFileAtomically(out_dir / "metrics.csv", simulationMetricsCsv(records));
  std::cout << simulationMetricsTable(records);
  std::cout << "wrote " << (fs::path(options.out_dir) / "metrics.yaml").string() << ", metrics.csv";
  if (sim.write_logs)
    std::cout << " and " << records.size() << " flight logs" << (sim.ulog.write ? " (csv and ulg)" : "");
  std::cout << "\n";
  figures::plotAndPublish(out, options.plot, [&](const fs::path& dir) {
    return figures::writeSimulationFigures(dir, &config.vehicle);
  });
  // A truth that became NaN is a failure of the run, not a result (the metrics and logs up to
  // that moment are published for inspection).
  for (const SimulationRecord& r : records) {
    if (r.result.cause == DivergenceCause::kNonFiniteState)
      throw CommandError(kExitRuntimeFailure,
                         "simulate: scenario " + r.scenario + ", " + r.controller +
                             ": the truth state became NaN or infinite at " +
                             std::to_string(r.result.simulated_s) +
                             " s (a vehicle the simulator cannot integrate at its step)");
  }
}

}  // namespace

void registerSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Simulate the configured controllers in closed loop over the scenarios");
  sub->add_option("CONFIG", options->config_file, "Config file with a simulation: section")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--out", options->out_dir,
                  "Output folder: <scenario>/<controller>/log.csv and metrics.yaml")
      ->capture_default_str();
  figures::addPlotFlag(*sub, options->plot);
  sub->add_option("--trajectory", options->trajectory_file,
                  "Reference: a trajectory.yaml from `flemc plan` (replaces the config's "
                  "simulation.trajectory, hover, figure_eight or plan: reference)")
      ->check(CLI::ExistingFile)
      ->type_name("FILE");
  addGainsOption(*sub, options->gains_file);
  sub->callback([options] { runSimulate(*options); });
}

}  // namespace flemc::cli
