#pragma once
// Several logs of one vehicle, each fitted on its own: the flight-to-flight spread of every
// fitted parameter beside the standard deviation a single fit reports. A single fit's sigma
// says how well that flight pins the value; the spread says what the next flight will show
// (battery state, wind, sensor bias and whatever else changes between flights).

#include <cstddef>
#include <string>
#include <vector>

#include "flemc/identify/parameter_uncertainty.hpp"

namespace flemc {

/// One parameter over the flights.
struct ParameterSpread {
  std::string name;
  /// Per flight, in the order given; NaN where the flight did not fit it or could not
  /// identify it.
  std::vector<double> values;
  std::size_t flights = 0;  ///< flights with a value
  double mean = 0.0;        ///< over the flights with a value (NaN when none)
  /// Sample standard deviation over the flights with a value (n - 1); NaN below two flights.
  double spread = 0.0;
  /// Median over the flights of the single-fit standard deviations (naive, and the larger of
  /// naive and Newey-West: ParameterEstimate::honestStdDev, `robust` in the YAML).
  double median_std_dev = 0.0;
  double median_honest_std_dev = 0.0;
  /// spread / median_honest_std_dev: how many single-fit sigmas the flights differ by.
  double spreadOverStdDev() const;
};

/// The spread of every parameter fitted in at least one of `fits` (matched by name, in the
/// order of the first fit that has them). Null entries count as flights without values.
std::vector<ParameterSpread> flightToFlightSpread(const std::vector<const UncertaintySummary*>& fits);

/// The spread as a YAML block (`indent` before every line): per parameter the flights' values,
/// mean, spread and median single-fit standard deviations.
std::string flightSpreadYaml(const std::vector<ParameterSpread>& spread, const std::string& indent);

/// One flight's outcome as the multi-log report lists it.
struct FlightOutcome {
  std::string source;  ///< the log
  std::string folder;  ///< its output folder, relative to the report
  bool accepted = false;
};

/// flights.yaml: the flights and the spread of the translational and rotational parameters.
std::string flightsYaml(const std::vector<FlightOutcome>& flights,
                        const std::vector<ParameterSpread>& translational,
                        const std::vector<ParameterSpread>& rotational);

}  // namespace flemc
