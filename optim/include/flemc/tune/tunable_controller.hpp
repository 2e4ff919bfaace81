#pragma once
// A controller design the tuner can vary: a handful of named numbers (FL-EMC's bandwidths,
// SE(3)'s gains) from which a fresh Controller is built. The tuner searches a chosen subset of
// them (TunedParameters); the rest keep the design's values.

#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/config/tune.hpp"
#include "flemc/control/controller.hpp"
#include "flemc/sim/scenario.hpp"
#include "flemc/tune/parameter_space.hpp"

namespace flemc {

/// One number a design offers to the tuner.
struct TunableParameter {
  std::string name;
  std::string description;  ///< what it is, with its unit
  double value = 0.0;       ///< the design's current value (the tuner starts here)
  double lower = 0.0;       ///< default search bounds (used when the config names none)
  double upper = 0.0;
  ParameterScale scale = ParameterScale::kLog;
  bool tuned_by_default = true;  ///< part of the default searched set
  /// The least value the design accepts at all: bounds a config chooses must not go below it.
  double lowest_allowed = -std::numeric_limits<double>::infinity();
};

class TunableController {
 public:
  virtual ~TunableController() = default;
  /// "fl_emc", "se3": the key under controller: and tune.parameters.
  virtual std::string_view name() const = 0;
  /// Every number offered, in a fixed order; values are the current design.
  virtual const std::vector<TunableParameter>& parameters() const = 0;
  /// Throws std::invalid_argument when these parameters cannot be tuned in the current design
  /// (e.g. an explicit setting would override them). Called once per run.
  virtual void checkTunable(const std::vector<std::string>& /*tuned_names*/) const {}
  /// Cheap pre-check before any simulation: the largest per-step spectral radius of the
  /// linearised closed loop with these values (same order as parameters()) under the scenario's
  /// rates and sensors; >= 1 is unstable. nullopt when the design has no such check.
  virtual std::optional<double> linearSpectralRadius(std::span<const double> /*values*/,
                                                     const Scenario& /*scenario*/) const {
    return std::nullopt;
  }
  /// A new controller with these values for the scenario (its controller rate). Must be safe to
  /// call from several threads at once.
  virtual std::unique_ptr<Controller> make(std::span<const double> values,
                                           const Scenario& scenario) const = 0;
};

/// The searched subset of a design's parameters: the space the optimiser sees and the map
/// back to the design's full value list.
class TunedParameters {
 public:
  /// From the config's list (empty: the design's default set with its default bounds). Throws
  /// std::invalid_argument for an unknown name (listing the known ones), bounds the space
  /// rejects, a design value outside the bounds given for it, or what design.checkTunable
  /// refuses.
  TunedParameters(const TunableController& design, const std::vector<TuneParameterConfig>& chosen);

  const ParameterSpace& space() const { return space_; }
  /// The starting point: each searched parameter's `initial` from the config, else the
  /// design's value.
  const ParameterValues& initial() const { return initial_; }
  /// The design's full value list with the searched ones replaced by `values`.
  std::vector<double> fullValues(const ParameterValues& values) const;

 private:
  ParameterSpace space_;
  ParameterValues initial_;
  std::vector<std::size_t>
      full_index_;            ///< searched parameter i is design parameter full_index_[i]
  std::vector<double> base_;  ///< the design's values
};

}  // namespace flemc
