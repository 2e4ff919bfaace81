#pragma once
// Robustness of the FL-EMC design, from its linearised loops (control/emc_stability.hpp): per
// channel group the classical margins of the loop as designed, and the worst spectral radius
// over an uncertainty set of the truth (mass, inertia, rotor lag, unstated latency, k_f).
//
// Margins are those of the periodic sampled loop with the rotor lag and the sensor delays, each
// found as the first crossing of spectral radius 1 when one perturbation grows from nominal
// (a coarse scan, then bisection):
// - gain margin: the loop gain factor g (upper > 1, lower < 1) on the plant input;
// - phase margin: the phase phi of a unit complex gain e^(i phi) on the plant input (the loop
//   with that gain is complex; stable for every |phi| below the margin);
// - delay margin: extra latency on every sensor [s], fractional steps by linear interpolation.
// A margin beyond the search range is reported as infinite.

#include <array>
#include <vector>

#include "flemc/sim/uncertainty_set.hpp"
#include "flemc/control/fl_emc_design.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/sim/scenario.hpp"

namespace flemc {

/// Search ranges of the margins.
inline constexpr double kMaxGainMarginSearched = 100.0;
inline constexpr double kMaxDelayMarginSearched_s = 0.25;

struct ChannelMargins {
  double spectral_radius = 0.0;     ///< nominal loop (< 1: stable)
  double gain_margin_upper = 0.0;   ///< largest gain factor >= 1 keeping it stable
  double gain_margin_lower = 0.0;   ///< smallest gain factor <= 1 keeping it stable
  double phase_margin_rad = 0.0;
  double delay_margin_s = 0.0;
  bool stable() const { return spectral_radius < 1.0; }
};

struct FlEmcMargins {
  std::array<ChannelMargins, kNumChannelGroups> group{};
  /// The smallest delay margin over the groups and the group it belongs to.
  double delay_margin_s = 0.0;
  ChannelGroup delay_margin_group = ChannelGroup::kHorizontal;
  bool stable() const;
};

/// Margins of every group's loop under `conditions` (the nominal loop).
FlEmcMargins flEmcMargins(const FlEmcDesign& design, const FlEmcLoopConditions& conditions);

/// One point of the uncertainty set: a value per UncertaintyAxis.
using UncertaintyPoint = std::array<double, kNumUncertaintyAxes>;
/// Scales 1, latency 0.
UncertaintyPoint nominalUncertaintyPoint();

/// The loop conditions of `nominal` (the scenario's sensors on the controller's vehicle) moved
/// to an uncertainty point: the truth's mass, inertia, rotor lag and k_f scaled, the unstated
/// latency added to the position and attitude sensors (rounded to control steps).
FlEmcLoopConditions conditionsAt(const FlEmcLoopConditions& nominal, const UncertaintyPoint& u);

struct UncertaintyResult {
  double worst_spectral_radius = 0.0;
  ChannelGroup worst_group = ChannelGroup::kHorizontal;
  UncertaintyPoint worst_point = nominalUncertaintyPoint();
  int unstable_points = 0;
  /// Points where that group's loop is unstable (a point can count in several groups).
  std::array<int, kNumChannelGroups> unstable_points_per_group{};
  int points = 0;
  bool stable() const { return worst_spectral_radius < 1.0; }
};

/// Every point of the set's grid (points^5 of them).
UncertaintyResult checkUncertaintySet(const FlEmcDesign& design,
                                      const FlEmcLoopConditions& nominal,
                                      const UncertaintySet& set);

struct StabilityMapCell {
  double x = 0.0;
  double y = 0.0;
  double worst_spectral_radius = 0.0;
  ChannelGroup worst_group = ChannelGroup::kHorizontal;
};
/// The worst spectral radius over map.x x map.y (ranges from `set`), the other axes nominal;
/// row-major in y, then x.
std::vector<StabilityMapCell> stabilityMap(const FlEmcDesign& design,
                                           const FlEmcLoopConditions& nominal,
                                           const UncertaintySet& set,
                                           const StabilityMapOptions& map);

/// The conditions of the analysis: `scenario`'s sensors (rates, latencies) and the vehicle's
/// rotor lag, no mismatch (the uncertainty set adds it).
FlEmcLoopConditions nominalAnalysisConditions(const Scenario& scenario, const Vehicle& vehicle);

}  // namespace flemc
