#include "flemc/tune/stated_latency_parameters.hpp"

#include <cassert>

namespace flemc {

void appendStatedLatencyParameters(std::vector<TunableParameter>& parameters, double position_s,
                                   double attitude_s, const std::string& compensation) {
  const std::array<std::pair<const char*, double>, kStatedLatencyParameters> latencies{
      {{"position", position_s}, {"attitude", attitude_s}}};
  for (const auto& [sensor, value] : latencies) {
    parameters.push_back({std::string("measurement_latency.") + sensor,
                          std::string("stated ") + sensor + " sensor latency " + compensation +
                              " (rounded to control steps) [s]",
                          value, 0.0, kStatedLatencyMaxS, ParameterScale::kLinear, false, 0.0});
  }
}

std::array<double, kStatedLatencyParameters> statedLatenciesFrom(std::span<const double> values) {
  assert(values.size() >= kStatedLatencyParameters);
  const std::size_t first = values.size() - kStatedLatencyParameters;
  return {values[first], values[first + 1]};
}

}  // namespace flemc
