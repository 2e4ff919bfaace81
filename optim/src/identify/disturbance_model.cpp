#include "flemc/identify/disturbance_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flemc {
namespace {
/// Lag ratio above which the lag is lengthened [-].
constexpr double kSlowRatio = 0.9;
}  // namespace

void DisturbanceOptions::validate() const {
  if (!(random_walk_fraction > 0.0 && random_walk_fraction <= 1.0)) {
    throw std::invalid_argument("disturbance: random_walk_fraction must be in (0, 1]");
  }
}

const char* disturbanceKindName(DisturbanceKind kind) {
  switch (kind) {
    case DisturbanceKind::kWhite: return "white";
    case DisturbanceKind::kGaussMarkov: return "gauss_markov";
    case DisturbanceKind::kRandomWalk: return "random_walk";
  }
  return "?";
}

DisturbanceChannelModel fitDisturbanceChannel(const std::vector<double>& r,
                                              const std::vector<double>& t,
                                              const std::vector<char>& mask,
                                              const std::string& channel, const std::string& unit,
                                              const DisturbanceOptions& options) {
  options.validate();
  DisturbanceChannelModel m;
  m.channel = channel;
  m.unit = unit;
  const std::size_t n = r.size();
  double mean = 0.0;
  std::vector<double> steps;
  double duration = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!mask[i]) continue;
    mean += r[i];
    ++m.samples;
    if (i + 1 < n && mask[i + 1]) {
      steps.push_back(t[i + 1] - t[i]);
      duration += t[i + 1] - t[i];
    }
  }
  if (m.samples < 10 || steps.empty()) return m;
  {
    // Persistence of the increments (white noise alone gives -0.5, a random walk 0, a drift > 0).
    double s01 = 0.0, s00 = 0.0;
    for (std::size_t i = 0; i + 2 < n; ++i) {
      if (!mask[i] || !mask[i + 1] || !mask[i + 2]) continue;
      const double d0 = r[i + 1] - r[i];
      const double d1 = r[i + 2] - r[i + 1];
      s01 += d0 * d1;
      s00 += d0 * d0;
    }
    m.increment_correlation = s00 > 0.0 ? s01 / s00 : 0.0;
    m.emc_disturbance_order = m.increment_correlation > kDriftIncrementCorrelation ? 2 : 1;
  }
  mean /= static_cast<double>(m.samples);
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  const double T = steps[steps.size() / 2];
  m.step_s = T;
  // Autocovariance at lag k over pairs inside one masked run.
  auto autocov = [&](std::size_t lag) {
    double s = 0.0;
    std::size_t c = 0;
    for (std::size_t i = 0; i + lag < n; ++i) {
      bool run = true;
      for (std::size_t j = i; j <= i + lag && run; ++j) run = mask[j] != 0;
      if (!run) continue;
      s += (r[i] - mean) * (r[i + lag] - mean);
      ++c;
    }
    return c > 0 ? s / static_cast<double>(c) : 0.0;
  };
  const double c0 = autocov(0);
  // Lags k and 2k, k grown until the correlation has visibly decayed (a slow process needs long
  // lags for its ratio to be measurable).
  std::size_t k = 1;
  double c1 = autocov(1), c2 = autocov(2);
  while (c1 > 0.0 && c2 / c1 > kSlowRatio && 20 * k < m.samples) {
    k *= 4;
    c1 = autocov(k);
    c2 = autocov(2 * k);
  }
  if (!(c1 > 0.0 && c2 > 0.0 && c0 > 0.0)) {
    m.kind = DisturbanceKind::kWhite;
    m.white_noise_sigma = std::sqrt(std::max(c0, 0.0));
    return m;
  }
  const double rho_k = std::min(c2 / c1, 1.0);
  const double var_d = std::min(c1 / rho_k, c0);
  const double rho = std::pow(rho_k, 1.0 / static_cast<double>(k));
  m.white_noise_sigma = std::sqrt(std::max(c0 - var_d, 0.0));
  const double tau = rho < 1.0 ? -T / std::log(rho) : INFINITY;
  if (tau > options.random_walk_fraction * duration) {
    // Random walk plus white noise n: increments D_i = w_i + n_i+1 - n_i have
    // var(D) = q T + 2 s_n^2 and cov(D_i, D_i+1) = -s_n^2.
    double s = 0.0, s1 = 0.0;
    std::size_t c = 0, c1n = 0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      if (!mask[i] || !mask[i + 1]) continue;
      const double d = r[i + 1] - r[i];
      s += d * d;
      ++c;
      if (i + 2 < n && mask[i + 2]) {
        s1 += d * (r[i + 2] - r[i + 1]);
        ++c1n;
      }
    }
    const double noise_var = std::max(-s1 / static_cast<double>(std::max<std::size_t>(c1n, 1)), 0.0);
    m.white_noise_sigma = std::sqrt(noise_var);
    const double inc_var =
        std::max(s / static_cast<double>(std::max<std::size_t>(c, 1)) - 2.0 * noise_var, 0.0);
    m.kind = DisturbanceKind::kRandomWalk;
    m.intensity = inc_var / T;
    m.discrete_pole = 1.0;
    m.discrete_noise_variance = m.intensity * T;
    m.sigma = std::sqrt(var_d);
    return m;
  }
  m.kind = DisturbanceKind::kGaussMarkov;
  m.sigma = std::sqrt(var_d);
  m.correlation_time_s = tau;
  m.intensity = 2.0 * var_d / tau;
  m.discrete_pole = std::exp(-T / tau);
  m.discrete_noise_variance = var_d * (1.0 - m.discrete_pole * m.discrete_pole);
  return m;
}

}  // namespace flemc
