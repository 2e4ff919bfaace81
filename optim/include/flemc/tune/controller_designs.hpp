#pragma once
// The tunable designs of flemc's controllers (FL-EMC's interpretable numbers, SE(3)'s gains),
// built from a config's vehicle and controller section, and the way back: the controller
// section (gains.yaml) with tuned values.

#include <memory>
#include <string>
#include <vector>

#include "flemc/config/config.hpp"
#include "flemc/config/simulation.hpp"
#include "flemc/tune/tunable_controller.hpp"

namespace flemc {

/// The design of `kind` with the config's current values (the tuner's starting point). Throws
/// std::runtime_error when the controller is not available in this build.
std::unique_ptr<TunableController> makeTunableController(ControllerKind kind, const Config& config);

/// Full value lists (TunableController::parameters() order) of tuned designs.
struct DesignValues {
  ControllerKind kind = ControllerKind::kFlEmc;
  std::vector<double> values;
};

/// YAML of the config's controller section with these designs' values in place: what
/// gains.yaml holds, loadable as the controller: section of a config.
std::string tunedControllerYaml(const Config& config, const std::vector<DesignValues>& designs);

}  // namespace flemc
