#pragma once
// FL-EMC as a tunable design: its interpretable numbers, named by their key under
// controller.fl_emc (so gains.yaml and the tune: section use the same words):
//   <group>.<loop>.bandwidth  [Hz], group horizontal | vertical | yaw, loop control | predictor
//   <group>.<loop>.spread     [-], ratio of neighbouring poles' bandwidths
//   measurement_latency.position, measurement_latency.attitude [s], the latencies the design
//     states (and its predictors compensate)
// The six bandwidths are searched by default; the spreads and latencies on request (robust
// tuning over an unstated latency: the latency to state). Disturbance order and
// measurement sets stay as configured (compare runs to choose them). The pre-check is the
// design's linear stability check under each scenario's sensor rates, latencies, rotor lag and
// mismatch (checkFlEmcStability).

#include <memory>

#include "flemc/control/fl_emc_options.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/tune/tunable_controller.hpp"

namespace flemc {

class FlEmcTunable final : public TunableController {
 public:
  /// options: the configured design (validated here: ConfigError naming the key); vehicle: the
  /// controller's (nominal) vehicle.
  FlEmcTunable(const FlEmcOptions& options, const Vehicle& vehicle);

  std::string_view name() const override { return "fl_emc"; }
  const std::vector<TunableParameter>& parameters() const override { return parameters_; }
  /// Rejects tuning a bandwidth or spread whose loop has explicit complementary_eigenvalues
  /// (they would override it).
  void checkTunable(const std::vector<std::string>& tuned) const override;
  std::optional<double> linearSpectralRadius(std::span<const double> values,
                                             const Scenario& scenario) const override;
  std::unique_ptr<Controller> make(std::span<const double> values,
                                   const Scenario& scenario) const override;

  /// The configured options with these values in place.
  FlEmcOptions optionsWith(std::span<const double> values) const;

 private:
  FlEmcOptions options_;
  Vehicle vehicle_;
  std::vector<TunableParameter> parameters_;
};

}  // namespace flemc
