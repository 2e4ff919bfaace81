#pragma once
// The uncertainty set of the robustness analysis (robustness_analysis.hpp): the truth's mass,
// inertia, rotor lag, unstated latency and thrust coefficient, each a closed interval sampled on
// a grid, and the two axes of the stability map. Config structs (schema/fields.hpp): the
// `analyze:` section (config/analyze.hpp) holds them.

#include <array>
#include <string_view>
#include <utility>

#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

/// A closed interval of one uncertain quantity.
struct UncertainRange {
  double lower = 1.0;
  double upper = 1.0;

  template <class V>
  void visit(V& v) {
    v.field("lower", lower, "smallest value");
    v.field("upper", upper, "largest value (>= lower)");
  }
  void check(const CheckContext& c) const;
  /// Point k of `points` evenly spaced from lower to upper (points >= 2; one point: lower).
  double at(int k, int points) const;
  bool operator==(const UncertainRange&) const = default;
};

/// The uncertain quantities, in the order of UncertaintyAxis.
enum class UncertaintyAxis {
  kMassScale,
  kInertiaScale,
  kRotorLagScale,
  kUnstatedLatency,
  kThrustCoefficientScale,
};
inline constexpr int kNumUncertaintyAxes = 5;

template <>
struct EnumNames<UncertaintyAxis> {
  static constexpr std::array<std::pair<UncertaintyAxis, std::string_view>, 5> kNames{
      {{UncertaintyAxis::kMassScale, "mass_scale"},
       {UncertaintyAxis::kInertiaScale, "inertia_scale"},
       {UncertaintyAxis::kRotorLagScale, "rotor_lag_scale"},
       {UncertaintyAxis::kUnstatedLatency, "unstated_latency"},
       {UncertaintyAxis::kThrustCoefficientScale, "thrust_coefficient_scale"}}};
};

/// Defaults: what users of a vehicle known "roughly" meet (mass and inertia within 30 %, rotor
/// lag within a factor of two, up to 20 ms of latency nobody stated, k_f within 15 %).
struct UncertaintySet {
  UncertainRange mass_scale{0.7, 1.3};
  UncertainRange inertia_scale{0.7, 1.3};
  UncertainRange rotor_lag_scale{0.5, 2.0};
  UncertainRange unstated_latency_s{0.0, 0.02};
  UncertainRange thrust_coefficient_scale{0.85, 1.15};
  int points = 5;

  template <class V>
  void visit(V& v) {
    v.field("mass_scale", mass_scale, "truth mass / the controller's mass (> 0)");
    v.field("inertia_scale", inertia_scale, "truth inertia / the controller's inertia (> 0)");
    v.field("rotor_lag_scale", rotor_lag_scale, "truth rotor lag / the vehicle's (> 0)");
    v.field("unstated_latency", unstated_latency_s,
            "latency of the position and attitude samples beyond what the controller states "
            "[s] (>= 0)");
    v.field("thrust_coefficient_scale", thrust_coefficient_scale,
            "truth k_f / nominal k_f (> 0)");
    v.field("points", points, "grid points per axis, ends included", InRange{2.0, 11.0});
  }
  /// Scales positive, latency non-negative.
  void check(const CheckContext& c) const;
  const UncertainRange& range(UncertaintyAxis axis) const;
  bool operator==(const UncertaintySet&) const = default;
};

/// The stability map: worst spectral radius over two axes, the others nominal.
struct StabilityMapOptions {
  UncertaintyAxis x = UncertaintyAxis::kMassScale;
  UncertaintyAxis y = UncertaintyAxis::kRotorLagScale;
  int points = 31;

  template <class V>
  void visit(V& v) {
    v.field("x", x, "horizontal axis of the map (an uncertainty key)");
    v.field("y", y, "vertical axis of the map (an uncertainty key)");
    v.field("points", points, "grid points per axis", InRange{2.0, 201.0});
  }
  void check(const CheckContext& c) const;
  bool operator==(const StabilityMapOptions&) const = default;
};

}  // namespace flemc
