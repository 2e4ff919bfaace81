#include "flemc/tune/se3_tunable.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "flemc/tune/stated_latency_parameters.hpp"

namespace flemc {

namespace {

struct GainRef {
  const char* name;
  const char* description;
  double Se3Options::*member;
  double lower;
  double upper;
  bool tuned_by_default;
};

// Default search bounds, a decade or more around the hand-picked defaults (kx 49, kv 12.6,
// kR 400, kOmega 36, ki 16, estimator 5 Hz) in each direction the rotors allow.
constexpr std::array<GainRef, 6> kGains{{
    {"kx", "position gain per unit mass [1/s^2]", &Se3Options::kx_per_s2, 2.0, 400.0, true},
    {"kv", "velocity gain per unit mass [1/s]", &Se3Options::kv_per_s, 0.5, 60.0, true},
    {"kR", "attitude gain per unit inertia [1/s^2]", &Se3Options::kR_per_s2, 20.0, 4000.0, true},
    {"kOmega", "body-rate gain per unit inertia [1/s]", &Se3Options::kOmega_per_s, 2.0, 150.0,
     true},
    {"ki", "position integral gain per unit mass [1/s^3]", &Se3Options::ki_per_s3, 0.1, 200.0,
     true},
    {"estimator_bandwidth", "position/velocity estimator bandwidth [Hz]",
     &Se3Options::estimator_bandwidth_hz, 0.5, 40.0, false},
}};

}  // namespace

Se3Tunable::Se3Tunable(const Se3Options& options, const Vehicle& vehicle)
    : options_(options), vehicle_(vehicle) {
  options_.validate();
  for (const auto& g : kGains) {
    parameters_.push_back({g.name, g.description, options_.*(g.member), g.lower, g.upper,
                           ParameterScale::kLog, g.tuned_by_default});
  }
  appendStatedLatencyParameters(parameters_, options_.measurement_latency.position_s,
                                options_.measurement_latency.attitude_s,
                                "the controller compensates");
}

Se3Options Se3Tunable::optionsWith(std::span<const double> values) const {
  if (values.size() != parameters_.size()) {
    throw std::invalid_argument("se3: expected " + std::to_string(parameters_.size()) + " values, got " +
                                std::to_string(values.size()));
  }
  Se3Options o = options_;
  for (std::size_t i = 0; i < kGains.size(); ++i) o.*(kGains[i].member) = values[i];
  const auto [position_s, attitude_s] = statedLatenciesFrom(values);
  o.measurement_latency.position_s = position_s;
  o.measurement_latency.attitude_s = attitude_s;
  return o;
}

std::unique_ptr<Controller> Se3Tunable::make(std::span<const double> values,
                                             const Scenario& scenario) const {
  return std::make_unique<Se3Controller>(optionsWith(values), vehicle_,
                                         scenario.controller_rate_hz);
}

}  // namespace flemc
