#include "flemc/planners/multisine.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace flemc {
namespace {

Multisine harmonics(int count, double base_hz, std::vector<double> phases) {
  Multisine m;
  for (int k = 1; k <= count; ++k) {
    m.frequencies_hz.push_back(k * base_hz);
    m.amplitudes.push_back(1.0);
  }
  m.phases_rad = std::move(phases);
  return m;
}

TEST(Multisine, DerivativesMatchCentralDifferences) {
  Multisine m;
  m.frequencies_hz = {0.3, 0.7, 1.1};
  m.amplitudes = {0.5, -0.2, 0.1};
  m.phases_rad = {0.1, 2.0, -1.0};
  // Central differences with h = 1e-4 s: truncation h^2 w^3 A / 6 < 1e-6 and round-off
  // 1e-16 / h per order; 1e-5 relative to each order's scale covers both.
  constexpr double kH = 1e-4;
  for (double t : {0.0, 0.37, 2.9}) {
    for (int q = 1; q <= 4; ++q) {
      const double fd = (m.evaluate(t + kH, q - 1) - m.evaluate(t - kH, q - 1)) / (2.0 * kH);
      const double scale = std::pow(2.0 * std::numbers::pi * 1.1, q);
      EXPECT_NEAR(m.evaluate(t, q), fd, 1e-5 * scale) << "t " << t << " order " << q;
    }
  }
}

TEST(Multisine, SchroederPhasesGiveALowCrestFactor) {
  constexpr int kComponents = 16;
  constexpr double kBaseHz = 0.1;
  constexpr double kPeriodS = 1.0 / kBaseHz;
  constexpr int kSamples = 20000;
  // All components in phase as cosines: the peak is the sum of the amplitudes at t = 0, a crest
  // factor of sqrt(2 K) (5.66 for 16 components).
  const Multisine aligned = harmonics(kComponents, kBaseHz, std::vector<double>(kComponents, std::numbers::pi / 2));
  EXPECT_NEAR(crestFactor(aligned, kPeriodS, kSamples), std::sqrt(2.0 * kComponents), 1e-6);
  // Schroeder's phases bring a flat spectrum's crest factor near that of one sinusoid
  // (sqrt 2 = 1.41; his paper reports about 1.6-1.7 for a few tens of components): below 2.
  const std::vector<double> phases = schroederPhases(std::vector<double>(kComponents, 1.0));
  const Multisine schroeder = harmonics(kComponents, kBaseHz, phases);
  EXPECT_LT(crestFactor(schroeder, kPeriodS, kSamples), 2.0);
  // The closed form for equal amplitudes, phi_j = -pi j (j - 1) / K (j from 1), modulo 2 pi.
  for (int j = 1; j <= kComponents; ++j) {
    const double expected = -std::numbers::pi * j * (j - 1) / kComponents;
    EXPECT_NEAR(std::remainder(phases[static_cast<std::size_t>(j - 1)] - expected, 2.0 * std::numbers::pi), 0.0, 1e-12);
  }
}

TEST(Multisine, SchroederPhasesOfAShapedSpectrumStayLowCrest) {
  // Amplitudes falling as 1/f (a position spectrum whose acceleration is flat): the general
  // formula keeps the crest factor near 2, against sum A / sqrt(sum A^2 / 2) = 4.0 when the
  // components peak together (cosines in phase).
  Multisine m = harmonics(12, 0.1, {});
  for (std::size_t j = 0; j < m.amplitudes.size(); ++j) m.amplitudes[j] = 1.0 / static_cast<double>(j + 1);
  Multisine aligned = m;
  aligned.phases_rad.assign(m.amplitudes.size(), std::numbers::pi / 2);
  double sum = 0.0, power = 0.0;
  for (double a : m.amplitudes) {
    sum += a;
    power += a * a;
  }
  EXPECT_NEAR(crestFactor(aligned, 10.0, 20000), sum / std::sqrt(power / 2.0), 1e-6);
  m.phases_rad = schroederPhases(m.amplitudes);
  EXPECT_LT(crestFactor(m, 10.0, 20000), 0.6 * crestFactor(aligned, 10.0, 20000));
}

}  // namespace
}  // namespace flemc
