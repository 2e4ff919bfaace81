// Wind: Gauss-Markov turbulence statistics, 1 - cos gust shape, seeding, validation.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "flemc/schema/error.hpp"
#include "flemc/sim/wind.hpp"

namespace flemc {
namespace {

TEST(SimWind, TurbulenceHasTheRequestedIntensityAndCorrelationTime) {
  WindOptions options;
  options.mean_W_m_s = Vec3(4.0, 0.0, 0.0);
  options.turbulence.intensity_m_s = Vec3(0.8, 0.5, 0.2);
  options.turbulence.length_scale_m = 40.0;
  // A coarse step keeps consecutive samples weakly correlated, so the estimates are sharp.
  const double step_s = 1.0;
  WindModel wind(options, step_s, 99);
  // Correlation time L / V = 40 / 4 = 10 s; one-step autocorrelation exp(-1 / 10).
  const double a = std::exp(-step_s * 4.0 / 40.0);
  EXPECT_NEAR(wind.stepCorrelation(), a, 1e-15);

  constexpr int kSamples = 400000;
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero(), lag = Vec3::Zero();
  Vec3 previous = wind.windW() - options.mean_W_m_s;
  for (int i = 0; i < kSamples; ++i) {
    wind.advance();
    const Vec3 x = wind.windW() - options.mean_W_m_s;
    sum += x;
    sum2 += x.cwiseAbs2();
    lag += x.cwiseProduct(previous);
    previous = x;
  }
  const double n = kSamples;
  // AR(1) estimates: the variance estimate's relative standard error is
  // sqrt(2 (1 + a^2) / ((1 - a^2) n)) (~0.7 % here), the lag-1 correlation's sqrt((1 - a^2) / n);
  // the mean's standard error is sigma sqrt((1 + a) / ((1 - a) n)). Five of each.
  const double variance_rel_tol = 5.0 * std::sqrt(2.0 * (1 + a * a) / ((1 - a * a) * n));
  const double correlation_tol = 5.0 * std::sqrt((1 - a * a) / n);
  for (int axis = 0; axis < 3; ++axis) {
    const double sigma = options.turbulence.intensity_m_s[axis];
    const double mean = sum[axis] / n;
    const double variance = sum2[axis] / n - mean * mean;
    EXPECT_NEAR(mean, 0.0, 5.0 * sigma * std::sqrt((1 + a) / ((1 - a) * n))) << axis;
    EXPECT_NEAR(variance / (sigma * sigma), 1.0, variance_rel_tol) << axis;
    EXPECT_NEAR(lag[axis] / n / variance, a, correlation_tol) << axis;
  }
}

TEST(SimWind, CalmAirUsesTheAirspeedFloor) {
  WindOptions options;
  options.turbulence.intensity_m_s = Vec3::Constant(0.3);
  options.turbulence.length_scale_m = 5.0;
  options.turbulence.min_airspeed_m_s = 2.0;
  const WindModel wind(options, 1e-3, 1);
  EXPECT_NEAR(wind.stepCorrelation(), std::exp(-1e-3 * 2.0 / 5.0), 1e-15);
}

TEST(SimWind, GustFollowsOneMinusCosine) {
  WindOptions options;
  options.mean_W_m_s = Vec3(1.0, 0.0, 0.0);
  options.gusts.push_back({2.0, 1.0, Vec3(0.0, 3.0, -1.0)});
  const WindModel wind(options, 1e-3, 1);
  const Vec3 amplitude(0.0, 3.0, -1.0);
  EXPECT_EQ(wind.deterministicWindW(1.999), options.mean_W_m_s);
  EXPECT_EQ(wind.deterministicWindW(3.001), options.mean_W_m_s);
  EXPECT_LT((wind.deterministicWindW(2.5) - options.mean_W_m_s - amplitude).norm(), 1e-12);
  EXPECT_LT((wind.deterministicWindW(2.25) - options.mean_W_m_s - 0.5 * amplitude).norm(), 1e-12);
  EXPECT_LT((wind.deterministicWindW(2.0) - options.mean_W_m_s).norm(), 1e-12);
}

TEST(SimWind, SameSeedSameWindAndResetRestarts) {
  WindOptions options;
  options.turbulence.intensity_m_s = Vec3::Constant(1.0);
  WindModel a(options, 1e-3, 5), b(options, 1e-3, 5), c(options, 1e-3, 6);
  Vec3 first_a = a.windW();
  EXPECT_EQ(first_a, b.windW());
  EXPECT_NE(first_a, c.windW());
  for (int i = 0; i < 1000; ++i) {
    a.advance();
    b.advance();
    ASSERT_EQ(a.windW(), b.windW());
  }
  EXPECT_NEAR(a.time_s(), 1.0, 1e-12);
  a.reset(5);
  EXPECT_EQ(a.windW(), first_a);
  EXPECT_EQ(a.time_s(), 0.0);
}

TEST(SimWind, RejectsBadOptions) {
  WindOptions options;
  options.turbulence.length_scale_m = 0.0;
  EXPECT_THROW(options.validate(), ConfigError);
  options = {};
  options.turbulence.intensity_m_s.x() = -1.0;
  EXPECT_THROW(options.validate(), ConfigError);
  options = {};
  options.gusts.push_back({1.0, 0.0, Vec3::Zero()});
  try {
    options.validate();
    FAIL() << "accepted a zero-length gust";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("wind.gusts[0].duration"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flemc
