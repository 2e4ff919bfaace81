#pragma once
// The stated sensor latencies a design compensates, as tunable numbers (searched on request):
//   measurement_latency.position, measurement_latency.attitude [s], linear, 0 .. 20 ms.
// With an unstated latency drawn from a distribution, the best latency to state is near its
// middle, not 0. Shared by every design that compensates them (FL-EMC, SE(3), INDI), so the
// names, bounds and order are the same in every gains.yaml.

#include <array>
#include <span>
#include <string>
#include <vector>

#include "flemc/tune/tunable_controller.hpp"

namespace flemc {

/// Up to 20 ms: the largest latency of the analyze: default uncertainty set [s].
inline constexpr double kStatedLatencyMaxS = 0.02;
/// Number of stated-latency parameters (position, then attitude).
inline constexpr std::size_t kStatedLatencyParameters = 2;

/// Appends the two parameters at the design's current values; `compensation` says in the
/// description what compensates them ("the predictors compensate").
void appendStatedLatencyParameters(std::vector<TunableParameter>& parameters, double position_s,
                                   double attitude_s, const std::string& compensation);

/// The (position, attitude) latencies [s] from the last kStatedLatencyParameters of `values`.
std::array<double, kStatedLatencyParameters> statedLatenciesFrom(std::span<const double> values);

}  // namespace flemc
