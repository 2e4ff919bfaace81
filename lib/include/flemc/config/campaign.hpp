#pragma once
// The `campaign:` configuration section (flemc campaign): a Monte Carlo campaign flies the
// controllers over `runs` draws of the uncertainty distribution, along the simulation
// section's reference (hover, figure_eight, trajectory or the plan: section).
//
//   campaign:
//     runs: 1000                    # draws; each flown by every controller
//     seed: 1                       # run k is drawn from (seed, k) alone
//     controllers: [fl_emc, se3]    # empty: simulation.controllers
//     scenario: nominal             # the simulation scenario every run starts from (empty: the
//                                   # first): duration, rates, sensors, wind, mismatch
//     uncertainty:                  # keys of scenario_distribution.hpp
//       mass_scale: {distribution: uniform, lower: 0.8, upper: 1.2}
//       wind_speed: {distribution: uniform, lower: 0, upper: 6}

#include <cstdint>
#include <string>
#include <vector>

#include "flemc/config/simulation.hpp"
#include "flemc/schema/rules.hpp"
#include "flemc/sim/scenario.hpp"
#include "flemc/sim/scenario_distribution.hpp"

namespace flemc {

/// Most runs of one campaign: runs.csv holds a row of about 400 bytes per run (0.4 GB at the
/// limit), and the summary sorts every run's error in memory.
inline constexpr double kMaxCampaignRuns = 1e6;

struct CampaignConfig {
  int runs = 100;
  std::uint64_t seed = 1;
  std::vector<ControllerKind> controllers;
  std::string scenario;
  ScenarioDistribution uncertainty;
  int worst_cases = 10;
  int threads = 0;
  int checkpoint_every = 5000;

  template <class V>
  void visit(V& v) {
    v.field("runs", runs, "number of draws, each flown by every controller",
            InRange{1.0, kMaxCampaignRuns});
    v.field("seed", seed, "campaign seed: run k is drawn from (seed, k) alone");
    v.field("controllers", controllers,
            "controllers flown on every draw (fl_emc, se3, indi); empty: simulation.controllers");
    v.field("scenario", scenario,
            "name of the simulation scenario every run starts from (its duration, rates, "
            "sensors, wind and mismatch; the draws apply on top, name and seed are replaced per "
            "run); empty: the first of simulation.scenarios");
    v.field("uncertainty", uncertainty, "the distribution of what varies from run to run");
    v.field("worst_cases", worst_cases, "worst runs per controller listed in summary.yaml",
            InRange{0.0, 1000.0});
    v.field("threads", threads, "threads flying the runs; 0 = all cores", InRange{0.0, 1024.0});
    v.field("checkpoint_every", checkpoint_every,
            "runs between two published checkpoints (runs.csv and summary.yaml so far; "
            "--resume continues from the last)",
            InRange{1.0, kMaxCampaignRuns});
  }
  /// No controller twice.
  void check(const CheckContext& c) const;
};

/// The scenario every run of `campaign` starts from: the simulation scenario it names (or the
/// first). Throws std::out_of_range when there is none of that name (Config::check refuses such
/// a config).
const Scenario& campaignBaseScenario(const CampaignConfig& campaign,
                                     const SimulationConfig& simulation);
/// The controllers a campaign flies: its own list, else the simulation section's.
const std::vector<ControllerKind>& campaignControllers(const CampaignConfig& campaign,
                                                       const SimulationConfig& simulation);

}  // namespace flemc
