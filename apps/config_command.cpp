// flemc config --defaults | --check FILE
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "commands.hpp"
#include "flemc/config/config.hpp"
#include "flemc/planners/plan_request.hpp"
#include "flemc/schema/rules.hpp"
#include "flemc/schema/writer.hpp"
#include "flemc/sim/robustness_analysis.hpp"
#include "flemc/sim/robustness_report.hpp"
#include "flemc/tune/controller_designs.hpp"
#include "flemc/tune/tunable_controller.hpp"
#include "simulation_setup.hpp"

namespace flemc::cli {

namespace {

struct ConfigOptions {
  bool defaults = false;
  std::string check_file;
};

// Significant digits of the derived figures (they are for reading, not for reloading).
constexpr int kSummaryDigits = 6;
constexpr double kPercent = 100.0;

std::string number(double x) {
  std::ostringstream out;
  out << std::setprecision(kSummaryDigits) << x;
  return out.str();
}

/// The derived vehicle figures, as YAML comments (so the whole output stays a loadable config).
std::string vehicleSummary(const Vehicle& v) {
  const double hover = v.hoverRotorSpeed();
  const Vec3 tau = v.torqueLimits();
  std::ostringstream out;
  out << "# derived from the vehicle (not config keys):\n"
      << "#   hover_rotor_speed: " << number(hover) << " rad/s  ("
      << number(kPercent * hover / v.rotor_speed_max_rad_s) << " % of rotor_speed_max)\n"
      << "#   zeta_min: " << number(v.zetaMin()) << " m/s^2  (collective thrust / mass, rotors at "
      << "rotor_speed_min)\n"
      << "#   zeta_max: " << number(v.zetaMax()) << " m/s^2  (thrust-to-weight "
      << number(v.zetaMax() / kGravity) << ")\n"
      << "#   torque_limits: [" << number(tau.x()) << ", " << number(tau.y()) << ", "
      << number(tau.z()) << "] N m  (about x_B, y_B, z_B, each alone)\n";
  return out.str();
}

/// The FL-EMC design's margins on the first scenario's sensors, as one YAML comment line.
std::string marginsSummary(const Config& config) {
  const Scenario scenario =
      config.simulation.scenarios.empty() ? Scenario{} : config.simulation.scenarios.front();
  try {
    const FlEmcDesign design(config.controller.fl_emc, scenario.controller_rate_hz,
                             vehicleRotorTimeConstant(config.vehicle));
    std::string out =
        "#   fl_emc " +
        marginsLine(flEmcMargins(design, nominalAnalysisConditions(scenario, config.vehicle)),
                    nullptr) +
        "  (flemc analyze: the whole analysis)\n";
    // With an identified disturbance model: where the predictor gains came from.
    if (config.controller.fl_emc.disturbance_model.identified.loaded()) {
      std::istringstream lines(describeDisturbanceDesign(design));
      for (std::string line; std::getline(lines, line);) out += "#   fl_emc " + line + "\n";
    }
    return out;
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsageError, std::string("controller.fl_emc: ") + e.what());
  }
}

/// The up-front rules of the commands beyond the reader's: `flemc plan`'s request (waypoints,
/// limits against the vehicle, allocation options) and the controllers `flemc simulate` builds
/// for each scenario. A config that passes them fails later only for what running it shows.
void checkCommandRules(const Config& config, const std::string& file) {
  if (!config.plan.waypoints_m.empty()) {
    try {
      (void)planRequestFromConfig(config.plan, config.vehicle);
    } catch (const std::invalid_argument& e) {
      throw CommandError(kExitUsageError, file + ": " + e.what());
    }
  }
  const SimulationConfig& sim = config.simulation;
  for (const Scenario& scenario : sim.scenarios) {
    // simulate's bound on a run, where the duration is known without planning.
    std::optional<double> duration_s;
    if (scenario.duration_s > 0.0) duration_s = scenario.duration_s;
    else if (sim.hover) duration_s = sim.hover->duration_s;
    else if (sim.figure_eight) duration_s = sim.figure_eight->duration_s;
    if (duration_s) {
      const double steps = std::round(*duration_s * scenario.controller_rate_hz);
      if (steps > sim.max_log_rows)
        throw CommandError(kExitUsageError,
                           file + ": simulation: scenario " + scenario.name + " would run " +
                               formatConfigNumber(steps) + " control steps, more than "
                               "simulation.max_log_rows " + std::to_string(sim.max_log_rows));
    }
    for (const ControllerKind kind : config.simulation.controllers) {
      try {
        (void)makeController(kind, config, scenario);
      } catch (const std::invalid_argument& e) {
        throw CommandError(kExitUsageError, file + ": simulation: scenario " + scenario.name +
                                                ", " + std::string(enumName(kind)) + ": " +
                                                e.what());
      }
    }
  }
}

/// `flemc tune`'s up-front rules, for a config that names training scenarios (one meant to be
/// tuned): every tuned controller can be tuned and its parameters exist within their bounds.
void checkTuneRules(const Config& config, const std::string& file) {
  if (config.tune.training.empty()) return;
  for (const ControllerKind kind : config.tune.controllers) {
    const auto& chosen = kind == ControllerKind::kFlEmc ? config.tune.parameters.fl_emc
                         : kind == ControllerKind::kSe3 ? config.tune.parameters.se3
                                                        : config.tune.parameters.indi;
    try {
      const std::unique_ptr<TunableController> design = makeTunableController(kind, config);
      (void)TunedParameters(*design, chosen);
    } catch (const std::invalid_argument& e) {
      throw CommandError(kExitUsageError, file + ": tune: " + std::string(enumName(kind)) + ": " +
                                              e.what());
    }
  }
}

void runConfig(const ConfigOptions& options) {
  if (options.defaults) {
    std::cout << defaultConfigYaml();
    return;
  }
  const Config config = loadConfigFile(options.check_file);
  checkCommandRules(config, options.check_file);
  checkTuneRules(config, options.check_file);
  std::cout << configToYaml(config, options.check_file +
                                        ": OK\nresolved configuration (presets expanded):")
            << "\n"
            << vehicleSummary(config.vehicle) << marginsSummary(config);
}

}  // namespace

void registerConfigCommand(CLI::App& app) {
  auto options = std::make_shared<ConfigOptions>();
  CLI::App* sub = app.add_subcommand("config", "Print the default config, or check a config file");
  CLI::Option* defaults =
      sub->add_flag("--defaults", options->defaults, "Print every key with its default as YAML");
  CLI::Option* check = sub->add_option("--check", options->check_file,
                                       "Validate FILE and print the resolved configuration")
                           ->type_name("FILE");
  defaults->excludes(check);
  sub->require_option(1);
  sub->callback([options] { runConfig(*options); });
}

}  // namespace flemc::cli
