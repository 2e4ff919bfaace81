// Ackermann placement against an independent eigenvalue solver.
#include "flemc/control/pole_placement.hpp"

#include <gtest/gtest.h>

#include <array>
#include <numbers>
#include <random>

#include "control/emc_test_support.hpp"

namespace flemc {
namespace {

/// Requirement of the issue: placed gains give the requested eigenvalues to 1e-9. The systems
/// below have O(1) entries and distinct eigenvalues, where the solver is accurate to ~1e-14.
constexpr double kPlacementTolerance = 1e-9;

TEST(MonicPolynomialFromRoots, ExpandsTheProduct) {
  const std::array roots{1.0, 2.0, 3.0};
  const EmcPolynomial c = monicPolynomialFromRoots(roots);
  ASSERT_EQ(c.size(), 4);
  EXPECT_DOUBLE_EQ(c(0), -6.0);
  EXPECT_DOUBLE_EQ(c(1), 11.0);
  EXPECT_DOUBLE_EQ(c(2), -6.0);
  EXPECT_DOUBLE_EQ(c(3), 1.0);
}

TEST(EvaluatePolynomial, CayleyHamiltonGivesZero) {
  EmcMatrix M(2, 2);
  M << 1.0, 2.0, 3.0, 4.0;
  // Characteristic polynomial z^2 - 5 z - 2.
  EmcPolynomial c(3);
  c << -2.0, -5.0, 1.0;
  EXPECT_LT(evaluatePolynomial(c, M).cwiseAbs().maxCoeff(), 1e-14);
}

EmcMatrix randomMatrix(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  EmcMatrix M(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) M(i, j) = u(rng);
  }
  return M;
}

TEST(PlaceStateFeedback, RandomSystemsGetTheRequestedEigenvalues) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::array wanted{0.9, -0.4, 0.55, 0.1, -0.8, 0.3, 0.7};
  static_assert(wanted.size() == kMaxEmcStates, "one wanted eigenvalue per possible state");
  for (int n = 1; n <= kMaxEmcStates; ++n) {
    const EmcMatrix A = randomMatrix(n, rng);
    EmcVector B(n);
    for (int i = 0; i < n; ++i) B(i) = u(rng);
    const std::span<const double> eig(wanted.data(), n);
    const EmcRow K = placeStateFeedback(A, B, eig);
    testing::expectRealEigenvalues(A - B * K, eig, kPlacementTolerance);
  }
}

TEST(PlaceOutputInjection, RandomSystemsGetTheRequestedEigenvalues) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::array wanted{0.2, 0.7, -0.6, 0.45, 0.95, -0.1, 0.35};
  static_assert(wanted.size() == kMaxEmcStates, "one wanted eigenvalue per possible state");
  for (int n = 1; n <= kMaxEmcStates; ++n) {
    const EmcMatrix A = randomMatrix(n, rng);
    EmcRow C(n);
    for (int i = 0; i < n; ++i) C(i) = u(rng);
    const std::span<const double> eig(wanted.data(), n);
    const EmcVector L = placeOutputInjection(A, C, eig);
    testing::expectRealEigenvalues(A - L * C, eig, kPlacementTolerance);
  }
}

TEST(Bandwidth, EigenvalueRoundTripAndSmallStepApproximation) {
  const double T = 0.002;
  const double f = 3.0;
  const double lambda = eigenvalueFromBandwidth(f, T);
  EXPECT_NEAR(bandwidthFromEigenvalue(lambda, T), f, 1e-12);
  // gamma = 1 - lambda = 2 pi f T - (2 pi f T)^2 / 2 + ...: relative error ~ pi f T.
  const double gamma_approx = 2.0 * std::numbers::pi * f * T;
  EXPECT_NEAR((1.0 - lambda) / gamma_approx, 1.0, 2.0 * std::numbers::pi * f * T);
}

}  // namespace
}  // namespace flemc
