#pragma once
// The SE(3) baseline as a tunable design, its gains named by their key under controller.se3:
//   kx [1/s^2], kv [1/s], kR [1/s^2], kOmega [1/s], ki [1/s^3]   (searched by default)
//   estimator_bandwidth [Hz]                                     (on request)
//   measurement_latency.position, measurement_latency.attitude [s] (on request; the latencies
//     the controller states and compensates, see stated_latency.hpp)
// No linear pre-check: unstable gains show up as diverged runs (graded penalty).

#include <memory>

#include "flemc/control/se3_controller.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/tune/tunable_controller.hpp"

namespace flemc {

class Se3Tunable final : public TunableController {
 public:
  /// options: the configured gains (validated here); vehicle: the controller's vehicle.
  Se3Tunable(const Se3Options& options, const Vehicle& vehicle);

  std::string_view name() const override { return "se3"; }
  const std::vector<TunableParameter>& parameters() const override { return parameters_; }
  std::unique_ptr<Controller> make(std::span<const double> values,
                                   const Scenario& scenario) const override;

  /// The configured options with these values in place.
  Se3Options optionsWith(std::span<const double> values) const;

 private:
  Se3Options options_;
  Vehicle vehicle_;
  std::vector<TunableParameter> parameters_;
};

}  // namespace flemc
