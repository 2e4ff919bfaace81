#include "simulation_setup.hpp"

#include <string>

#include "cli.hpp"
#include "flemc/core/figure_eight_reference.hpp"
#include "flemc/core/fl_emc_controller.hpp"
#include "flemc/core/hover_reference.hpp"
#include "flemc/core/se3_controller.hpp"

namespace flemc::cli {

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
  if (sim.trajectory) {
    const std::filesystem::path file = config_dir / *sim.trajectory;
    throw CommandError(kExitUsageError, "simulation.trajectory: reading trajectory files (" +
                                            file.string() + ") needs the planner (issue 3)");
  }
  throw CommandError(kExitUsageError,
                     "simulation: no reference: give simulation.trajectory, hover or figure_eight "
                     "(a plan: section needs the planner, issue 3)");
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
  }
  throw CommandError(kExitRuntimeFailure,
                     "simulate: unknown controller " + std::string(enumName(kind)));
}

}  // namespace flemc::cli
