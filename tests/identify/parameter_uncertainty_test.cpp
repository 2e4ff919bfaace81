// The standard deviation robust to correlated residuals covers the error actually made where
// the naive one (independent residuals) does not: a straight-line fit through a slowly varying
// regressor with AR(1) noise, repeated over independent noise draws.
#include "flemc/identify/parameter_uncertainty.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <ceres/ceres.h>

namespace flemc {
namespace {

struct LineResidual {
  double x, y;
  template <class T>
  bool operator()(const T* theta, T* r) const {
    r[0] = theta[0] + theta[1] * x - y;
    return true;
  }
};

/// Least-squares line y = offset + slope x through the samples, and its uncertainty analysis.
struct LineFit {
  std::array<double, 2> theta{0.0, 0.0};  ///< offset, slope
  UncertaintySummary uncertainty;
};

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit fit;
  ceres::Problem problem;
  for (std::size_t i = 0; i < x.size(); ++i) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<LineResidual, 1, 2>(new LineResidual{x[i], y[i]}), nullptr,
        fit.theta.data());
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  fit.uncertainty = analyseUncertainty(problem, fit.theta.data(), {"offset", "slope"}, {false, false}, {});
  return fit;
}

constexpr int kTrials = 200;
constexpr int kSamples = 2000;
constexpr double kNoiseCorrelation = 0.95;  // AR(1) coefficient per sample: ~20-sample memory
constexpr double kTrueSlope = 2.0;
// Share of trials whose slope error lies inside +-2 sigma: 95.4 % for a correct sigma. The
// binomial spread over 200 trials is 1.5 %; the plug-in bandwidth costs a few % more. Naive
// sigma on AR(1) noise with rho = 0.95 is ~sqrt((1 - rho) / (1 + rho)) = 0.16 of the truth, so
// it covers about a third.
constexpr double kRobustCoverageMin = 0.85;
constexpr double kNaiveCoverageMax = 0.60;

TEST(ParameterUncertainty, CorrelatedResidualsAreCoveredByTheRobustSigma) {
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  int naive_covered = 0, robust_covered = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<double> x(kSamples), y(kSamples);
    double e = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      x[static_cast<std::size_t>(i)] = std::sin(0.01 * i) + 0.3 * std::sin(0.037 * i + trial);
      e = kNoiseCorrelation * e + std::sqrt(1.0 - kNoiseCorrelation * kNoiseCorrelation) * unit(rng);
      y[static_cast<std::size_t>(i)] = 0.5 + kTrueSlope * x[static_cast<std::size_t>(i)] + 0.1 * e;
    }
    const LineFit fit = fitLine(x, y);
    const UncertaintySummary& u = fit.uncertainty;
    const ParameterEstimate& slope = u.parameters[1];
    ASSERT_TRUE(std::isfinite(slope.std_dev_hac));
    EXPECT_GT(u.hac_bandwidth_blocks, 0);
    const double error = std::abs(fit.theta[1] - kTrueSlope);
    naive_covered += error <= 2.0 * slope.std_dev;
    robust_covered += error <= 2.0 * slope.honestStdDev();
  }
  const double naive = static_cast<double>(naive_covered) / kTrials;
  const double robust = static_cast<double>(robust_covered) / kTrials;
  RecordProperty("naive_coverage", std::to_string(naive));
  RecordProperty("robust_coverage", std::to_string(robust));
  EXPECT_LT(naive, kNaiveCoverageMax) << "naive coverage " << naive;
  EXPECT_GT(robust, kRobustCoverageMin) << "robust coverage " << robust;
}

TEST(ParameterUncertainty, IndependentResidualsKeepTheNaiveSigma) {
  // White noise: the robust sigma agrees with the naive one (within the estimator's spread).
  std::mt19937 rng(3);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<double> x(kSamples), y(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    x[static_cast<std::size_t>(i)] = std::sin(0.01 * i);
    y[static_cast<std::size_t>(i)] = 0.5 + kTrueSlope * x[static_cast<std::size_t>(i)] + 0.1 * unit(rng);
  }
  const UncertaintySummary u = fitLine(x, y).uncertainty;
  // A Bartlett estimate of a white score's variance is within ~20 % at 2000 samples.
  constexpr double kWhiteAgreement = 0.2;
  EXPECT_NEAR(u.parameters[1].std_dev_hac / u.parameters[1].std_dev, 1.0, kWhiteAgreement);
}

}  // namespace
}  // namespace flemc
