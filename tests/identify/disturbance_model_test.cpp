#include "flemc/identify/disturbance_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace flemc {
namespace {

TEST(DisturbanceModel, RecoversGaussMarkovUnderWhiteNoise) {
  // Exact discrete Gauss-Markov process (tau 0.5 s, sigma 0.3) plus white noise 0.1, 200 Hz.
  constexpr double kTau = 0.5, kSigma = 0.3, kNoise = 0.1, kStep = 0.005;
  constexpr int kSamples = 60000;  // 300 s: ~600 correlation times -> ~6 % spread on tau
  constexpr double kRelTol = 0.2;
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double a = std::exp(-kStep / kTau);
  std::vector<double> r(kSamples), t(kSamples);
  std::vector<char> mask(kSamples, 1);
  double d = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    d = a * d + kSigma * std::sqrt(1 - a * a) * unit(rng);
    r[static_cast<std::size_t>(i)] = d + kNoise * unit(rng);
    t[static_cast<std::size_t>(i)] = i * kStep;
  }
  const auto m = fitDisturbanceChannel(r, t, mask, "x", "m/s^2");
  EXPECT_EQ(m.kind, DisturbanceKind::kGaussMarkov);
  EXPECT_NEAR(m.correlation_time_s, kTau, kRelTol * kTau);
  EXPECT_NEAR(m.sigma, kSigma, kRelTol * kSigma);
  EXPECT_NEAR(m.white_noise_sigma, kNoise, kRelTol * kNoise);
  EXPECT_NEAR(m.intensity, 2 * kSigma * kSigma / kTau, 2 * kRelTol * 2 * kSigma * kSigma / kTau);
}

TEST(DisturbanceModel, RandomWalkAndWhiteAreRecognised) {
  constexpr double kStep = 0.01, kQ = 0.04;  // q [unit^2/s]
  constexpr int kSamples = 20000;
  std::mt19937 rng(3);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<double> walk(kSamples), white(kSamples), t(kSamples);
  std::vector<char> mask(kSamples, 1);
  double d = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    d += std::sqrt(kQ * kStep) * unit(rng);
    walk[static_cast<std::size_t>(i)] = d;
    white[static_cast<std::size_t>(i)] = unit(rng);
    t[static_cast<std::size_t>(i)] = i * kStep;
  }
  const auto w = fitDisturbanceChannel(walk, t, mask, "walk", "m/s^2");
  EXPECT_EQ(w.kind, DisturbanceKind::kRandomWalk) << w.correlation_time_s;
  EXPECT_NEAR(w.intensity, kQ, 0.1 * kQ);
  EXPECT_EQ(fitDisturbanceChannel(white, t, mask, "white", "m/s^2").kind, DisturbanceKind::kWhite);
}

}  // namespace
}  // namespace flemc

namespace flemc {
namespace {

TEST(DisturbanceModel, EmcOrderIsTwoForARandomDriftOneForAWalk) {
  constexpr double kStep = 0.01;
  constexpr int kSamples = 20000;
  std::mt19937 rng(5);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<double> walk(kSamples), drift(kSamples), t(kSamples);
  std::vector<char> mask(kSamples, 1);
  double w = 0.0, rate = 0.0, x = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    w += 0.02 * unit(rng);
    rate += 0.02 * unit(rng);  // integrated random walk = random drift
    x += kStep * rate;
    walk[static_cast<std::size_t>(i)] = w;
    drift[static_cast<std::size_t>(i)] = x;
    t[static_cast<std::size_t>(i)] = i * kStep;
  }
  EXPECT_EQ(fitDisturbanceChannel(walk, t, mask, "walk", "u").emc_disturbance_order, 1);
  EXPECT_EQ(fitDisturbanceChannel(drift, t, mask, "drift", "u").emc_disturbance_order, 2);
}

}  // namespace
}  // namespace flemc
