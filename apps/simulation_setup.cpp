#include "simulation_setup.hpp"

#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "cli.hpp"
#include "flemc/control/fl_emc_controller.hpp"
#include "flemc/control/indi_controller.hpp"
#include "flemc/control/se3_controller.hpp"
#include "flemc/planners/plan_request.hpp"
#include "flemc/planners/trajectory_file.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/figure_eight_reference.hpp"
#include "flemc/sim/hover_reference.hpp"

namespace flemc::cli {

namespace {

/// A trajectory.yaml written by `flemc plan`.
std::unique_ptr<FlatReference> trajectoryFileReference(const std::filesystem::path& file) {
  if (file.extension() != ".yaml" && file.extension() != ".yml") {
    throw CommandError(kExitUsageError,
                       "simulation.trajectory: " + file.string() +
                           ": expected the trajectory.yaml of `flemc plan` (the polynomials; "
                           "trajectory.csv holds samples, not a reference to fly)");
  }
  try {
    return std::make_unique<PlannedTrajectory>(readTrajectoryYaml(file));
  } catch (const TrajectoryFileError& e) {
    throw CommandError(kExitUsageError, std::string("simulation.trajectory: ") + e.what());
  }
}

/// The config's plan: section, planned as `flemc plan` would.
std::unique_ptr<FlatReference> plannedReference(const Config& config) {
  std::optional<PlanResult> planned;
  try {
    const PlanRequest request = planRequestFromConfig(config.plan, config.vehicle);
    planned = planTrajectory(request, config.vehicle);
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsageError, std::string("simulate: plan: ") + e.what());
  }
  const AllocationSummary& a = planned->allocation;
  if (a.status == AllocationStatus::kSolverFailure) {
    throw CommandError(kExitRuntimeFailure,
                       "simulate: plan: time allocation failed: " + a.message);
  }
  if (!a.feasibility.feasible) {
    std::cerr << "flemc: warning: the planned reference violates limits: "
              << a.feasibility.violations() << "\n";
  }
  return std::make_unique<PlannedTrajectory>(std::move(planned->trajectory));
}

}  // namespace

std::unique_ptr<FlatReference> makeSimulationReference(const Config& config,
                                                       const std::filesystem::path& config_dir) {
  const SimulationConfig& sim = config.simulation;
  if (sim.hover) {
    return std::make_unique<HoverReference>(sim.hover->position_W_m, sim.hover->psi_rad,
                                            sim.hover->duration_s);
  }
  if (sim.figure_eight) {
    const FigureEightSpec& f = *sim.figure_eight;
    return std::make_unique<FigureEightReference>(f.center_W_m, f.amplitude_m.head<2>(),
                                                  f.period_s, f.psi_rad, f.duration_s);
  }
  if (sim.trajectory) return trajectoryFileReference(config_dir / *sim.trajectory);
  if (config.plan.waypoints_m.empty()) {
    throw CommandError(kExitUsageError,
                       "simulation: no reference: give simulation.trajectory, hover or "
                       "figure_eight, or a plan: section with waypoints");
  }
  return plannedReference(config);
}

std::unique_ptr<Controller> makeController(ControllerKind kind, const Config& config,
                                           const Scenario& scenario) {
  switch (kind) {
    case ControllerKind::kFlEmc:
      return std::make_unique<FlEmcController>(config.controller.fl_emc, config.vehicle,
                                               scenario.controller_rate_hz);
    case ControllerKind::kSe3:
      return std::make_unique<Se3Controller>(config.controller.se3, config.vehicle,
                                             scenario.controller_rate_hz);
    case ControllerKind::kIndi:
      return std::make_unique<IndiController>(config.controller.indi, config.vehicle,
                                              scenario.controller_rate_hz);
  }
  throw CommandError(kExitRuntimeFailure,
                     "simulate: unknown controller " + std::string(enumName(kind)));
}

std::vector<SimulationRecord> flySimulationScenarios(const Config& config,
                                                     const FlatReference& reference,
                                                     bool keep_logs,
                                                     const FlightCallback& on_flight) {
  // Every controller is built for every scenario before anything runs: an option that only the
  // scenario's rate rules out (a filter above the Nyquist frequency) stops the command before
  // the first log is written.
  for (const Scenario& scenario : config.simulation.scenarios) {
    for (const ControllerKind kind : config.simulation.controllers) {
      try {
        makeController(kind, config, scenario);
      } catch (const std::invalid_argument& e) {
        throw CommandError(kExitUsageError, "simulate: scenario " + scenario.name + ": " + e.what());
      }
    }
  }
  std::vector<SimulationRecord> records;
  SimulationLog log;
  for (const Scenario& scenario : config.simulation.scenarios) {
    ClosedLoopSimulator simulator(config.vehicle, scenario);
    for (const ControllerKind kind : config.simulation.controllers) {
      SimulationRecord record{scenario.name, std::string(enumName(kind)), {}};
      if (keep_logs) log.reserve(simulator.logRowCount(reference));
      try {
        const std::unique_ptr<Controller> controller = makeController(kind, config, scenario);
        record.result = simulator.run(*controller, reference, keep_logs ? &log : nullptr);
      } catch (const std::invalid_argument& e) {
        throw CommandError(kExitUsageError, "simulate: scenario " + scenario.name + ": " + e.what());
      }
      if (on_flight) on_flight(record, keep_logs ? &log : nullptr);
      records.push_back(std::move(record));
    }
  }
  return records;
}

}  // namespace flemc::cli
