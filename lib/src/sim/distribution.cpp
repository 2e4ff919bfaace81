#include "flemc/sim/distribution.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "flemc/schema/error.hpp"

namespace flemc {
namespace {

/// Standard normal CDF.
double normalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

/// The truncated law's draw in standard-normal units, by rejection: with at least
/// kMinTruncatedMass inside (checked), 10^6 tries fail with probability below e^-1000.
constexpr int kMaxRejectionTries = 1000000;

double truncatedStandardNormal(RandomSource& random, double z_lower, double z_upper) {
  for (int i = 0; i < kMaxRejectionTries; ++i) {
    const double z = random.normal();
    if (z >= z_lower && z <= z_upper) return z;
  }
  throw std::runtime_error("truncated normal: no draw inside the bounds");
}

}  // namespace

void ScalarDistribution::check(const CheckContext& c) const {
  if (kind == DistributionKind::kFixed) {
    c.require(std::isfinite(value), "value", "must be finite");
    return;
  }
  c.require(std::isfinite(lower) && std::isfinite(upper), {"lower", "upper"},
            "bounds must be finite");
  c.require(lower <= upper, {"lower", "upper"},
            "lower (" + formatConfigNumber(lower) + ") must not exceed upper (" +
                formatConfigNumber(upper) + ")");
  if (kind == DistributionKind::kUniform) return;
  c.require(sigma > 0.0, "sigma", "a normal or log-normal distribution needs sigma > 0");
  double mu = mean, lo = lower, hi = upper;
  if (kind == DistributionKind::kLogNormal) {
    c.require(mean > 0.0, "mean", "the median of a log-normal distribution must be positive");
    c.require(lower > 0.0, "lower", "a log-normal distribution's bounds must be positive");
    mu = std::log(mean);
    lo = std::log(lower);
    hi = std::log(upper);
  }
  const double mass = normalCdf((hi - mu) / sigma) - normalCdf((lo - mu) / sigma);
  if (mass < kMinTruncatedMass) {
    std::string message = "the bounds [";
    message += formatConfigNumber(lower);
    message += ", ";
    message += formatConfigNumber(upper);
    message += "] hold only ";
    message += formatConfigNumber(mass);
    message += " of the distribution (at least ";
    message += formatConfigNumber(kMinTruncatedMass);
    message += " needed): move the bounds or the mean";
    c.require(false, {"lower", "upper"}, message);
  }
}

ScalarDistribution ScalarDistribution::widened(double factor, double floor) const {
  if (kind == DistributionKind::kFixed) return *this;
  ScalarDistribution w = *this;
  if (kind == DistributionKind::kLogNormal) {
    const double mu = std::log(mean);
    w.lower = std::max(floor, std::exp(mu - factor * (mu - std::log(lower))));
    w.upper = std::exp(mu + factor * (std::log(upper) - mu));
  } else {
    const double centre = kind == DistributionKind::kNormal ? mean : 0.5 * (lower + upper);
    w.lower = std::max(floor, centre - factor * (centre - lower));
    w.upper = centre + factor * (upper - centre);
  }
  w.sigma = sigma * factor;
  return w;
}

double ScalarDistribution::draw(RandomSource& random) const {
  switch (kind) {
    case DistributionKind::kFixed:
      return value;
    case DistributionKind::kUniform:
      return lower + (upper - lower) * random.uniform();
    case DistributionKind::kNormal:
      return mean + sigma * truncatedStandardNormal(random, (lower - mean) / sigma,
                                                    (upper - mean) / sigma);
    case DistributionKind::kLogNormal: {
      const double mu = std::log(mean);
      const double z = truncatedStandardNormal(random, (std::log(lower) - mu) / sigma,
                                               (std::log(upper) - mu) / sigma);
      return std::clamp(std::exp(mu + sigma * z), lower, upper);
    }
  }
  return value;
}

}  // namespace flemc
