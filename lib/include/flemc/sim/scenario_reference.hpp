#pragma once
// The reference one scenario flies: the simulation's configured one, or one a Monte Carlo draw
// chose instead (ReferenceOverride). The replacements start where the configured reference
// starts (a figure-eight through its start point, a hover at it), with its heading and its
// duration, so a run's length, metrics window and start state do not depend on the draw.

#include <optional>

#include "flemc/control/controller.hpp"
#include "flemc/sim/figure_eight_reference.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "flemc/sim/scenario.hpp"

namespace flemc {

class ScenarioReference {
 public:
  ScenarioReference(const Scenario& scenario, const FlatReference& configured);
  /// The reference to fly (the configured one unless the scenario overrides it).
  const FlatReference& get() const;

 private:
  const FlatReference& configured_;
  std::optional<FigureEightReference> figure_eight_;
  std::optional<HoverReference> hover_;
};

}  // namespace flemc
