#pragma once
// What `flemc simulate` (and the Python module's flemc.simulate) builds from a config: the
// reference the controllers track, the controllers themselves, and the flights.

#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "flemc/config/config.hpp"
#include "flemc/config/simulation.hpp"
#include "flemc/control/controller.hpp"
#include "flemc/sim/scenario.hpp"
#include "flemc/sim/simulation_log.hpp"
#include "flemc/sim/simulation_report.hpp"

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

/// Called after each flight with its record and, when logs are kept, its log (else null). The
/// callee may move the log's rows away: the next flight reserves its own.
using FlightCallback = std::function<void(const SimulationRecord&, SimulationLog*)>;

/// Flies every scenario of config.simulation with every listed controller along `reference`,
/// scenario by scenario in the config's order (the order of metrics.yaml). Throws CommandError
/// (exit 2) naming the scenario when a scenario or controller cannot be built.
std::vector<SimulationRecord> flySimulationScenarios(const Config& config,
                                                     const FlatReference& reference,
                                                     bool keep_logs,
                                                     const FlightCallback& on_flight);

}  // namespace flemc::cli
