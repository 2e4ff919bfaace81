#pragma once
// What `flemc simulate` (and later `flemc demo`) builds from a config: the reference the
// controllers track and the controllers themselves.

#include <filesystem>
#include <memory>

#include "flemc/config/config.hpp"
#include "flemc/config/simulation.hpp"
#include "flemc/control/controller.hpp"
#include "flemc/sim/scenario.hpp"

namespace flemc::cli {

/// The reference of config.simulation: a hover point, a figure-eight, a trajectory.yaml from
/// `flemc plan` (relative paths against config_dir), or, with none of these, the config's plan:
/// section planned as `flemc plan` does. Throws CommandError: exit 2 when the config or the
/// trajectory file cannot give a reference (the message names the file or key), 1 when the
/// planner's solver fails.
std::unique_ptr<FlatReference> makeSimulationReference(const Config& config,
                                                       const std::filesystem::path& config_dir);

/// A controller of the given kind for the config's vehicle (the nominal vehicle: the truth
/// differs by the scenario's mismatch) at the scenario's controller rate.
std::unique_ptr<Controller> makeController(ControllerKind kind, const Config& config,
                                           const Scenario& scenario);

}  // namespace flemc::cli
