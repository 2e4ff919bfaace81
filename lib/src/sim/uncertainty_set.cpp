#include "flemc/sim/uncertainty_set.hpp"

#include <string>
#include <utility>

namespace flemc {

void UncertainRange::check(const CheckContext& c) const {
  c.require(lower <= upper, {"lower", "upper"},
            "lower (" + std::to_string(lower) + ") must not exceed upper (" +
                std::to_string(upper) + ")");
}

double UncertainRange::at(int k, int points) const {
  if (points < 2) return lower;
  return lower + (upper - lower) * static_cast<double>(k) / (points - 1);
}

const UncertainRange& UncertaintySet::range(UncertaintyAxis axis) const {
  switch (axis) {
    case UncertaintyAxis::kMassScale:
      return mass_scale;
    case UncertaintyAxis::kInertiaScale:
      return inertia_scale;
    case UncertaintyAxis::kRotorLagScale:
      return rotor_lag_scale;
    case UncertaintyAxis::kUnstatedLatency:
      return unstated_latency_s;
    case UncertaintyAxis::kThrustCoefficientScale:
      return thrust_coefficient_scale;
  }
  return mass_scale;
}

void UncertaintySet::check(const CheckContext& c) const {
  const std::pair<const char*, const UncertainRange*> scales[] = {
      {"mass_scale", &mass_scale},
      {"inertia_scale", &inertia_scale},
      {"rotor_lag_scale", &rotor_lag_scale},
      {"thrust_coefficient_scale", &thrust_coefficient_scale}};
  for (const auto& [key, range] : scales) {
    c.require(range->lower > 0.0, key,
              "a scale must be positive, got lower = " + std::to_string(range->lower));
  }
  c.require(unstated_latency_s.lower >= 0.0, "unstated_latency",
            "a latency must be non-negative, got lower = " +
                std::to_string(unstated_latency_s.lower) + " s");
}

void StabilityMapOptions::check(const CheckContext& c) const {
  c.require(x != y, {"y", "x"}, "the map's two axes must differ");
}

}  // namespace flemc
