#include "flemc/sim/scenario_reference.hpp"

namespace flemc {

ScenarioReference::ScenarioReference(const Scenario& scenario, const FlatReference& configured)
    : configured_(configured) {
  const ReferenceOverride& o = scenario.reference_override;
  if (o.kind == ReferenceKind::kConfigured) return;
  const FlatOutputs start = configured.sample(0.0);
  if (o.kind == ReferenceKind::kHover) {
    hover_.emplace(start.r_W, start.psi, configured.duration_s());
    return;
  }
  // A 1:2 Lissajous figure-eight centred on the start point, half as wide across as along.
  const Eigen::Vector2d amplitude_m(o.figure_eight_amplitude_m, 0.5 * o.figure_eight_amplitude_m);
  figure_eight_.emplace(start.r_W, amplitude_m, o.figure_eight_period_s, start.psi,
                        configured.duration_s());
}

const FlatReference& ScenarioReference::get() const {
  if (figure_eight_) return *figure_eight_;
  if (hover_) return *hover_;
  return configured_;
}

}  // namespace flemc
