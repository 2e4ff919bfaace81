// Seeded random numbers: the standard engine, our normal transform's statistics, determinism.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "flemc/sim/random.hpp"

namespace flemc {
namespace {

TEST(SimRandom, EngineIsTheStandardMt19937_64) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 is fixed by the
  // standard, so every conforming library produces the same stream.
  std::mt19937_64 engine;
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ULL);
}

TEST(SimRandom, OwnEngineMatchesTheStandardEngine) {
  Mt19937_64 own;
  for (int i = 0; i < 9999; ++i) own();
  EXPECT_EQ(own(), 9981545732273789042ULL);  // the standard's check value, as above
  // Several refills of the state (312 words each), seeds with high and low bits set.
  for (const std::uint64_t seed :
       {0ULL, 1ULL, 42ULL, 0xffffffffffffffffULL, 0x9e3779b97f4a7c15ULL}) {
    std::mt19937_64 standard(seed);
    own.seed(seed);
    for (int i = 0; i < 5000; ++i) ASSERT_EQ(own(), standard()) << "seed " << seed << " draw " << i;
  }
}

TEST(SimRandom, NormalSamplesHaveUnitVarianceAndGaussianTails) {
  RandomSource rng(42);
  constexpr int kSamples = 200000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  int beyond_two_sigma = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double x = rng.normal();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    beyond_two_sigma += std::abs(x) > 2.0;
  }
  const double n = kSamples;
  const double mean = sum / n;
  const double variance = sum2 / n - mean * mean;
  // Five standard errors: mean ~ 1/sqrt(n), variance ~ sqrt(2/n), fourth moment ~ sqrt(96/n),
  // tail fraction ~ sqrt(p(1-p)/n) with p = P(|x| > 2) = 0.0455.
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(variance, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  const double p = 0.0455;
  EXPECT_NEAR(beyond_two_sigma / n, p, 5.0 * std::sqrt(p * (1 - p) / n));
}

TEST(SimRandom, NormalCdfMatchesAtPointsAcrossBoxesWedgesAndTail) {
  // Points in the bulk, in the outer layers and beyond the ziggurat's tail start r = 3.654.
  const std::array<double, 12> points{-4.0, -3.7, -3.0, -2.0, -1.0, -0.3, 0.0, 0.7, 1.5, 2.5, 3.7, 4.2};
  RandomSource rng(9);
  constexpr int kSamples = 400000;
  std::array<int, points.size()> below{};
  for (int i = 0; i < kSamples; ++i) {
    const double x = rng.normal();
    for (std::size_t k = 0; k < points.size(); ++k) below[k] += x < points[k];
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double p = 0.5 * std::erfc(-points[k] / std::sqrt(2.0));  // Phi(points[k])
    // Five binomial standard errors, plus one count for the far tail where p n ~ 10.
    const double tolerance = 5.0 * std::sqrt(p * (1.0 - p) / kSamples) + 1.0 / kSamples;
    EXPECT_NEAR(static_cast<double>(below[k]) / kSamples, p, tolerance) << points[k];
  }
}

TEST(SimRandom, UniformIsOnTheUnitInterval) {
  RandomSource rng(7);
  constexpr int kSamples = 100000;
  double sum = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  // Mean 1/2, standard error sqrt(1/12/n); five of them.
  EXPECT_NEAR(sum / kSamples, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / kSamples));
}

TEST(SimRandom, SameSeedSameStreamAndDerivedStreamsDiffer) {
  RandomSource a(123), b(123), c(124);
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    EXPECT_NE(x, c.normal());
  }
  EXPECT_NE(deriveSeed(1, RandomStream::kGyro), deriveSeed(1, RandomStream::kAccelerometer));
  EXPECT_NE(deriveSeed(1, RandomStream::kGyro), deriveSeed(2, RandomStream::kGyro));
  a.reseed(123);
  RandomSource fresh(123);
  EXPECT_EQ(a.normal(), fresh.normal());
}

}  // namespace
}  // namespace flemc
