#include "flemc/identify/flight_spread.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "flemc/schema/rules.hpp"
#include "report_text.hpp"

namespace flemc {
namespace {

using identify_text::yamlNumber;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

}  // namespace

double ParameterSpread::spreadOverStdDev() const {
  return median_honest_std_dev > 0.0 ? spread / median_honest_std_dev : kNaN;
}

std::vector<ParameterSpread> flightToFlightSpread(const std::vector<const UncertaintySummary*>& fits) {
  std::vector<std::string> names;
  for (const UncertaintySummary* f : fits) {
    if (f == nullptr) continue;
    for (const ParameterEstimate& p : f->parameters) {
      if (!p.fixed && std::find(names.begin(), names.end(), p.name) == names.end()) names.push_back(p.name);
    }
  }
  std::vector<ParameterSpread> out;
  for (const std::string& name : names) {
    ParameterSpread s;
    s.name = name;
    std::vector<double> present, sigma, honest;
    for (const UncertaintySummary* f : fits) {
      const ParameterEstimate* p = f != nullptr ? f->find(name) : nullptr;
      const bool has = p != nullptr && !p->fixed && p->identifiable && std::isfinite(p->value);
      s.values.push_back(has ? p->value : kNaN);
      if (!has) continue;
      present.push_back(p->value);
      if (std::isfinite(p->std_dev)) sigma.push_back(p->std_dev);
      if (std::isfinite(p->honestStdDev())) honest.push_back(p->honestStdDev());
    }
    s.flights = present.size();
    s.mean = kNaN;
    s.spread = kNaN;
    if (!present.empty()) {
      double sum = 0.0;
      for (double v : present) sum += v;
      s.mean = sum / static_cast<double>(present.size());
    }
    if (present.size() >= 2) {
      double ss = 0.0;
      for (double v : present) ss += (v - s.mean) * (v - s.mean);
      s.spread = std::sqrt(ss / static_cast<double>(present.size() - 1));
    }
    s.median_std_dev = median(sigma);
    s.median_honest_std_dev = median(honest);
    out.push_back(std::move(s));
  }
  return out;
}

std::string flightSpreadYaml(const std::vector<ParameterSpread>& spread, const std::string& indent) {
  std::ostringstream y;
  if (spread.empty()) y << indent << "{}\n";
  for (const ParameterSpread& s : spread) {
    y << indent << s.name << ": {values: [";
    for (std::size_t i = 0; i < s.values.size(); ++i) y << (i ? ", " : "") << yamlNumber(s.values[i]);
    y << "], flights: " << s.flights << ", mean: " << yamlNumber(s.mean) << ", spread: " << yamlNumber(s.spread)
      << ", median_std_dev: " << yamlNumber(s.median_std_dev)
      << ", median_std_dev_robust: " << yamlNumber(s.median_honest_std_dev)
      << ", spread_over_std_dev: " << yamlNumber(s.spreadOverStdDev()) << "}\n";
  }
  return y.str();
}

std::string flightsYaml(const std::vector<FlightOutcome>& flights,
                        const std::vector<ParameterSpread>& translational,
                        const std::vector<ParameterSpread>& rotational) {
  std::ostringstream y;
  y << "# flemc identify with identify.logs: each log fitted on its own (its folder holds its\n"
    << "# identification.yaml and, when accepted, vehicle.yaml); below the flight-to-flight\n"
    << "# spread (sample standard deviation over the flights) of every fitted parameter beside\n"
    << "# the median single-flight standard deviation (naive, and robust to correlated residuals).\n";
  y << "flights:\n";
  for (const FlightOutcome& f : flights) {
    y << "  - {source: \"" << f.source << "\", folder: " << f.folder
      << ", accepted: " << (f.accepted ? "true" : "false") << "}\n";
  }
  y << "translational:\n" << flightSpreadYaml(translational, "  ");
  y << "rotational:\n" << flightSpreadYaml(rotational, "  ");
  return y.str();
}

}  // namespace flemc
