// flemc analyze CONFIG -o DIR: the robustness of the config's FL-EMC design on its vehicle: the
// gain, phase and delay margins of every channel group's linearised loop (rotor lag, sample
// rates, sensor delays of the chosen scenario), the worst spectral radius over the analyze:
// uncertainty set, and a stability map over two of its axes. Writes DIR/analysis.yaml,
// DIR/margins.csv and DIR/stability_map.csv (with --plot DIR/stability_map.png).
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "commands.hpp"
#include "figures/figures.hpp"
#include "figures/plot_option.hpp"
#include "flemc/config/config.hpp"
#include "flemc/logs/atomic_file.hpp"
#include "flemc/logs/output_folder.hpp"
#include "flemc/sim/robustness_analysis.hpp"
#include "flemc/sim/robustness_report.hpp"

namespace flemc::cli {
namespace {

namespace fs = std::filesystem;

struct AnalyzeOptions {
  std::string config_file;
  std::string out_dir = "out/analyze";
  std::string scenario;  ///< the simulation scenario whose sensors and rate are analysed
  bool plot = false;
};

const Scenario& chosenScenario(const Config& config, const std::string& name) {
  const auto& scenarios = config.simulation.scenarios;
  if (name.empty()) {
    if (scenarios.empty()) throw CommandError(kExitUsageError, "analyze: the config has no scenario");
    return scenarios.front();
  }
  for (const Scenario& s : scenarios) {
    if (s.name == name) return s;
  }
  std::string known;
  for (const Scenario& s : scenarios) known += (known.empty() ? "" : ", ") + s.name;
  throw CommandError(kExitUsageError, "analyze: --scenario " + name +
                                          ": no such scenario in simulation.scenarios (" + known +
                                          ")");
}

void runAnalyze(const AnalyzeOptions& options) {
  const Config config = loadConfigFile(options.config_file);
  const Scenario& scenario = chosenScenario(config, options.scenario);
  RobustnessReport report;
  std::vector<StabilityMapCell> map;
  try {
    const FlEmcDesign design(config.controller.fl_emc, scenario.controller_rate_hz,
                             vehicleRotorTimeConstant(config.vehicle));
    const FlEmcLoopConditions nominal = nominalAnalysisConditions(scenario, config.vehicle);
    report.margins = flEmcMargins(design, nominal);
    report.uncertainty = checkUncertaintySet(design, nominal, config.analyze.uncertainty);
    report.set = config.analyze.uncertainty;
    report.rotor_time_constant_s = design.rotorTimeConstant();
    report.control_rate_hz = scenario.controller_rate_hz;
    map = stabilityMap(design, nominal, config.analyze.uncertainty, config.analyze.map);
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsageError, std::string("analyze: ") + e.what());
  }
  OutputFolder out(options.out_dir, "analyze");  // the whole result appears at once, or none
  const fs::path& staging = out.staging();
  writeFileAtomically(staging / "analysis.yaml", robustnessYaml(report));
  writeFileAtomically(staging / "margins.csv", marginsCsv(report.margins));
  writeFileAtomically(staging / "stability_map.csv", stabilityMapCsv(map, config.analyze.map));
  const fs::path out_dir(options.out_dir);
  std::cout << "FL-EMC on " << config.vehicle.name << " at " << scenario.controller_rate_hz
            << " Hz, scenario " << scenario.name << " (rotor lag in the design: "
            << report.rotor_time_constant_s * 1e3 << " ms)\n"
            << robustnessTable(report) << marginsLine(report.margins, &report.uncertainty)
            << "\nwrote " << (out_dir / "analysis.yaml").string()
            << ", margins.csv, stability_map.csv\n";
  figures::plotAndPublish(out, options.plot, figures::writeAnalyzeFigures);
}

}  // namespace

void registerAnalyzeCommand(CLI::App& app) {
  auto options = std::make_shared<AnalyzeOptions>();
  CLI::App* sub = app.add_subcommand(
      "analyze",
      "Robustness of the FL-EMC design: gain, phase and delay margins per channel group, "
      "stability over the analyze: uncertainty set, and a stability map");
  sub->add_option("CONFIG", options->config_file,
                  "Config file (vehicle, controller.fl_emc, simulation scenarios, analyze:)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--out", options->out_dir,
                  "Output folder: analysis.yaml, margins.csv, stability_map.csv")
      ->capture_default_str();
  sub->add_option("--scenario", options->scenario,
                  "Simulation scenario whose sensors (rates, latencies) and controller rate are "
                  "analysed (default: the first)")
      ->type_name("NAME");
  figures::addPlotFlag(*sub, options->plot);
  sub->callback([options] { runAnalyze(*options); });
}

}  // namespace flemc::cli
