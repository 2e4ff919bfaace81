#pragma once
// The space a tuner searches: named scalar parameters, each with bounds and a scale.
// The optimiser works in unit coordinates u in [0, 1]^n; a log-scale parameter maps
// u -> lower * (upper/lower)^u, a linear one u -> lower + u (upper - lower). Searching in log
// space makes "twice as fast" the same step whether the number is 0.5 or 50.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/config/tune.hpp"  // ParameterScale

namespace flemc {

/// "linear" or "log"; throws std::invalid_argument naming the accepted words otherwise.
ParameterScale parseParameterScale(std::string_view word);
std::string_view toString(ParameterScale scale);

/// One searched number. Units are the parameter's own (documented where it is defined).
struct ParameterSpec {
  std::string name;
  double lower = 0.0;
  double upper = 1.0;
  ParameterScale scale = ParameterScale::kLog;
  /// Throws std::invalid_argument naming the parameter and the broken rule: empty name,
  /// non-finite bounds, lower >= upper, or a non-positive bound on a log scale.
  void validate() const;
};

/// Parameter values in physical units, in the order of the space's specs.
using ParameterValues = std::vector<double>;

class ParameterSpace {
 public:
  ParameterSpace() = default;
  /// Validates every spec and rejects duplicate names (std::invalid_argument).
  explicit ParameterSpace(std::vector<ParameterSpec> specs);

  std::size_t size() const { return specs_.size(); }
  bool empty() const { return specs_.empty(); }
  const std::vector<ParameterSpec>& specs() const { return specs_; }
  const ParameterSpec& spec(std::size_t i) const { return specs_.at(i); }
  std::vector<std::string> names() const;

  /// Index of a parameter; throws std::invalid_argument listing the known names if unknown.
  std::size_t index(std::string_view name) const;
  bool contains(std::string_view name) const;

  /// Physical values -> unit coordinates. Throws std::invalid_argument naming the parameter if
  /// a value is outside its bounds (or the sizes differ).
  std::vector<double> toUnit(const ParameterValues& values) const;
  /// Unit coordinates -> physical values; u is clamped to [0, 1] first (optimisers may step a
  /// rounding error outside), and the end points map exactly to the bounds.
  ParameterValues fromUnit(const std::vector<double>& unit) const;
  /// Throws std::invalid_argument naming the first parameter outside its bounds.
  void checkInside(const ParameterValues& values) const;

 private:
  std::vector<ParameterSpec> specs_;
};

}  // namespace flemc
