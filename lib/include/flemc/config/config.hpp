#pragma once
// The root of a flemc configuration file: one member per section. Sections are config structs
// (schema/fields.hpp): defaults in member initialisers, fields listed once in visit().
//
// Adding a section (e.g. `plan:`) takes three lines here: include its header, add the member
// `PlanConfig plan;`, and add `v.field("plan", plan, "what it is");` to visit().

#include <filesystem>
#include <string>
#include <string_view>

#include "flemc/config/analyze.hpp"
#include "flemc/config/campaign.hpp"
#include "flemc/config/controller.hpp"
#include "flemc/config/identify.hpp"
#include "flemc/config/plan.hpp"
#include "flemc/config/simulation.hpp"
#include "flemc/config/tune.hpp"
#include "flemc/config/vehicle.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/schema/reader.hpp"

namespace flemc {

struct Config {
  Vehicle vehicle;
  PlanConfig plan;
  ControllerConfig controller;
  SimulationConfig simulation;
  TuneConfig tune;
  IdentifyConfig identify;
  AnalyzeConfig analyze;
  CampaignConfig campaign;

  template <class V>
  void visit(V& v) {
    v.field("vehicle", vehicle,
            "the vehicle: these keys, a preset name (crazyflie | hummingbird | iris) or vehicle "
            "file path, or {preset: NAME, <key>: <override>, ...}",
            Required{});
    v.field("plan", plan, "trajectory planning (flemc plan): waypoints, yaw, time allocation, limits");
    v.field("controller", controller,
            "controller gains and options: these keys, or a gains file path (gains.yaml from "
            "`flemc tune`), or {preset: FILE, <key>: <override>, ...}");
    v.field("simulation", simulation, "closed-loop simulation: controllers, reference, scenarios");
    v.field("tune", tune, "gain tuning (flemc tune): algorithms, budgets, parameters, cost, "
            "training and validation scenarios");
    v.field("identify", identify, "identification from a flight log (flemc identify)");
    v.field("analyze", analyze,
            "robustness analysis (flemc analyze): the uncertainty set and the stability map");
    v.field("campaign", campaign,
            "Monte Carlo campaign (flemc campaign): runs, seed, the uncertainty distribution");
  }
  /// Rules across sections: campaign.scenario names a simulation scenario.
  void check(const CheckContext& c) const;
};

/// Reads and validates a config file; throws ConfigError naming key, file and line.
Config loadConfigFile(const std::filesystem::path& file, const ConfigLoadOptions& options = {});
/// Same for text in memory (an embedded config); `name` stands for the file name in messages.
Config loadConfigString(std::string_view text, const std::string& name,
                        const ConfigLoadOptions& options = {});

/// The YAML of a config, every key documented; it loads back to the same Config.
std::string configToYaml(const Config& config, std::string_view header = {});
/// configToYaml(Config{}) with a header: what `flemc config --defaults` prints.
std::string defaultConfigYaml();

/// Checks a Config built or changed in code with the rules of the reader.
void validateConfig(const Config& config);

}  // namespace flemc
