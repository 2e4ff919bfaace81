#pragma once
// The `analyze:` configuration section (flemc analyze): the uncertainty set the FL-EMC design's
// linearised loops are checked over, and the two axes of the stability map.
//
//   analyze:
//     uncertainty:
//       mass_scale: {lower: 0.7, upper: 1.3}          # truth / model
//       inertia_scale: {lower: 0.7, upper: 1.3}
//       rotor_lag_scale: {lower: 0.5, upper: 2.0}
//       unstated_latency: {lower: 0.0, upper: 0.02}   # [s], position and attitude, not stated
//       thrust_coefficient_scale: {lower: 0.85, upper: 1.15}
//       points: 5                                     # per axis, ends included
//     map: {x: mass_scale, y: rotor_lag_scale, points: 31}

#include "flemc/sim/uncertainty_set.hpp"

namespace flemc {

struct AnalyzeConfig {
  UncertaintySet uncertainty;
  StabilityMapOptions map;

  template <class V>
  void visit(V& v) {
    v.field("uncertainty", uncertainty, "the set the loops must be stable over");
    v.field("map", map, "axes of the stability map (flemc analyze --plot)");
  }
  bool operator==(const AnalyzeConfig&) const = default;
};

}  // namespace flemc
