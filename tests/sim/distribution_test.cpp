// The campaign's scalar distributions: every draw inside its bounds, the moments of each law
// against its closed form, one seed one sequence, and bad parameters refused naming the key.
#include "flemc/sim/distribution.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "flemc/config/config.hpp"
#include "support/config_test_util.hpp"

namespace flemc {
namespace {

constexpr int kDraws = 200000;
/// Sample means within 5 standard errors: fails by chance with probability ~6e-7.
constexpr double kStandardErrors = 5.0;

struct Moments {
  double mean = 0.0;
  double variance = 0.0;
  double minimum = 1e300;
  double maximum = -1e300;
};

Moments sample(const ScalarDistribution& d, std::uint64_t seed = 7) {
  RandomSource r(seed);
  Moments m;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = d.draw(r);
    sum += x;
    sum2 += x * x;
    m.minimum = std::min(m.minimum, x);
    m.maximum = std::max(m.maximum, x);
  }
  m.mean = sum / kDraws;
  m.variance = sum2 / kDraws - m.mean * m.mean;
  return m;
}

double phi(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }
double Phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

TEST(ScalarDistribution, FixedIsItsValue) {
  RandomSource r(1);
  EXPECT_EQ(ScalarDistribution::fixed(1.25).draw(r), 1.25);
}

TEST(ScalarDistribution, UniformHasItsBoundsMeanAndVariance) {
  const ScalarDistribution d = ScalarDistribution::uniform(0.7, 1.3);
  const Moments m = sample(d);
  EXPECT_GE(m.minimum, 0.7);
  EXPECT_LE(m.maximum, 1.3);
  const double variance = 0.6 * 0.6 / 12.0;
  EXPECT_NEAR(m.mean, 1.0, kStandardErrors * std::sqrt(variance / kDraws));
  EXPECT_NEAR(m.variance, variance, 0.01 * variance);
}

TEST(ScalarDistribution, TruncatedNormalHasTheClosedFormMean) {
  // Mean of N(mu, s^2) truncated to [a, b]: mu + s (phi(alpha) - phi(beta)) / (Phi(beta) -
  // Phi(alpha)), alpha = (a - mu) / s, beta = (b - mu) / s. An asymmetric cut moves it.
  ScalarDistribution d;
  d.kind = DistributionKind::kNormal;
  d.mean = 1.0;
  d.sigma = 0.2;
  d.lower = 0.9;
  d.upper = 1.5;
  const double alpha = (d.lower - d.mean) / d.sigma, beta = (d.upper - d.mean) / d.sigma;
  const double z = Phi(beta) - Phi(alpha);
  const double mean = d.mean + d.sigma * (phi(alpha) - phi(beta)) / z;
  const double variance =
      d.sigma * d.sigma *
      (1.0 + (alpha * phi(alpha) - beta * phi(beta)) / z - std::pow((phi(alpha) - phi(beta)) / z, 2));
  const Moments m = sample(d);
  EXPECT_GE(m.minimum, d.lower);
  EXPECT_LE(m.maximum, d.upper);
  EXPECT_NEAR(m.mean, mean, kStandardErrors * std::sqrt(variance / kDraws));
  EXPECT_NEAR(m.variance, variance, 0.02 * variance);
}

TEST(ScalarDistribution, LogNormalHasItsMedianAndLogSigma) {
  ScalarDistribution d;
  d.kind = DistributionKind::kLogNormal;
  d.mean = 2.0;  // the median
  d.sigma = 0.3;
  d.lower = 1e-3;
  d.upper = 1e3;  // wide: the truncation removes ~0 of the mass
  RandomSource r(3);
  std::vector<double> logs(kDraws);
  double sum = 0.0;
  for (double& l : logs) {
    l = std::log(d.draw(r));
    sum += l;
  }
  const double mean_log = sum / kDraws;
  double var = 0.0;
  for (double l : logs) var += (l - mean_log) * (l - mean_log);
  var /= kDraws;
  EXPECT_NEAR(mean_log, std::log(2.0), kStandardErrors * 0.3 / std::sqrt(kDraws));
  EXPECT_NEAR(std::sqrt(var), 0.3, 0.01 * 0.3);
}

TEST(ScalarDistribution, OneSeedOneSequence) {
  const ScalarDistribution d = ScalarDistribution::uniform(-1.0, 1.0);
  RandomSource a(11), b(11), c(12);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = d.draw(a);
    EXPECT_EQ(x, d.draw(b));
    differs = differs || x != d.draw(c);
  }
  EXPECT_TRUE(differs);
}

void expectCampaignError(const std::string& uncertainty, const std::string& key,
                         const std::string& fragment) {
  const std::string text = "vehicle: hummingbird\ncampaign:\n  uncertainty:\n    " + uncertainty + "\n";
  testing::expectConfigError([&] { loadConfigString(text, "c.yaml"); }, key, 4, "c.yaml", fragment);
}

TEST(ScalarDistribution, BadParametersAreRefusedNamingTheKey) {
  expectCampaignError("mass_scale: {distribution: uniform, lower: 1.3, upper: 0.7}",
                      "campaign.uncertainty.mass_scale.lower", "must not exceed upper");
  expectCampaignError("mass_scale: {distribution: normal, mean: 1, sigma: 0, lower: 0.7, upper: 1.3}",
                      "campaign.uncertainty.mass_scale.sigma", "sigma > 0");
  expectCampaignError("rotor_lag_scale: {distribution: log_normal, mean: 1, sigma: 0.2, lower: 0, upper: 2}",
                      "campaign.uncertainty.rotor_lag_scale.lower", "must be positive");
  expectCampaignError("mass_scale: {distribution: normal, mean: 1, sigma: 0.01, lower: 1.2, upper: 1.3}",
                      "campaign.uncertainty.mass_scale.lower", "of the distribution");
  expectCampaignError("mass_scale: {distribution: uniform, lower: 0, upper: 1.3}",
                      "campaign.uncertainty.mass_scale", "must stay positive");
  expectCampaignError("wind_speed: {distribution: uniform, lower: -1, upper: 3}",
                      "campaign.uncertainty.wind_speed", "non-negative");
  expectCampaignError("mass_scale: {distribution: triangular}",
                      "campaign.uncertainty.mass_scale.distribution", "");
}

}  // namespace
}  // namespace flemc
