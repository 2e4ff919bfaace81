#include "simulation_setup.hpp"

#include <string>

#include "cli.hpp"
#include "flemc/core/hover_reference.hpp"

namespace flemc::cli {

std::unique_ptr<FlatReference> makeSimulationReference(const Config& config,
                                                       const std::filesystem::path& config_dir) {
  const SimulationConfig& sim = config.simulation;
  if (sim.hover) {
    return std::make_unique<HoverReference>(sim.hover->position_W_m, sim.hover->psi_rad,
                                            sim.hover->duration_s);
  }
  if (sim.trajectory) {
    const std::filesystem::path file = config_dir / *sim.trajectory;
    throw CommandError(kExitUsageError, "simulation.trajectory: reading trajectory files (" +
                                            file.string() + ") needs the planner (issue 3)");
  }
  throw CommandError(kExitUsageError,
                     "simulation: no reference: give simulation.trajectory or simulation.hover "
                     "(a plan: section needs the planner, issue 3)");
}

std::unique_ptr<Controller> makeController(ControllerKind kind, const Config& /*config*/,
                                           const Scenario& /*scenario*/) {
  throw CommandError(kExitRuntimeFailure, "simulate: controller " +
                                              std::string(enumName(kind)) +
                                              " is not available yet (issue 4, control)");
}

}  // namespace flemc::cli
