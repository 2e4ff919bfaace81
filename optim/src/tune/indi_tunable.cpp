#include "flemc/tune/indi_tunable.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "flemc/tune/stated_latency_parameters.hpp"

namespace flemc {

namespace {

struct GainRef {
  const char* name;
  const char* description;
  double IndiOptions::*member;
  double lower;
  double upper;
  bool tuned_by_default;
};

// Default search bounds: about a decade around the defaults each way the rotors allow; the
// filter's cut-off stays below the Nyquist frequency of a 200 Hz controller.
constexpr std::array<GainRef, 6> kGains{{
    {"kx", "position gain per unit mass [1/s^2]", &IndiOptions::kx_per_s2, 2.0, 400.0, true},
    {"kv", "velocity gain per unit mass [1/s]", &IndiOptions::kv_per_s, 0.5, 60.0, true},
    {"kR", "attitude gain per unit inertia [1/s^2]", &IndiOptions::kR_per_s2, 20.0, 4000.0,
     true},
    {"kOmega", "body-rate gain per unit inertia [1/s]", &IndiOptions::kOmega_per_s, 2.0, 150.0,
     true},
    {"filter_cutoff", "cut-off of the INDI low-pass filter [Hz]", &IndiOptions::filter_cutoff_hz,
     2.0, 90.0, true},
    {"estimator_bandwidth", "position/velocity estimator bandwidth [Hz]",
     &IndiOptions::estimator_bandwidth_hz, 0.5, 40.0, false},
}};

}  // namespace

IndiTunable::IndiTunable(const IndiOptions& options, const Vehicle& vehicle)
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

IndiOptions IndiTunable::optionsWith(std::span<const double> values) const {
  if (values.size() != parameters_.size()) {
    throw std::invalid_argument("indi: expected " + std::to_string(parameters_.size()) +
                                " values, got " + std::to_string(values.size()));
  }
  IndiOptions o = options_;
  for (std::size_t i = 0; i < kGains.size(); ++i) o.*(kGains[i].member) = values[i];
  const auto [position_s, attitude_s] = statedLatenciesFrom(values);
  o.measurement_latency.position_s = position_s;
  o.measurement_latency.attitude_s = attitude_s;
  return o;
}

std::unique_ptr<Controller> IndiTunable::make(std::span<const double> values,
                                              const Scenario& scenario) const {
  return std::make_unique<IndiController>(optionsWith(values), vehicle_,
                                          scenario.controller_rate_hz);
}

}  // namespace flemc
