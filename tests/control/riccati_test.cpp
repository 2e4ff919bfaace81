// The predictor Riccati equation against independent computations: the scalar closed form, the
// plain Riccati recursion run to its fixed point, and the equation's residual.
#include "flemc/control/riccati.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "flemc/control/emc_model.hpp"

namespace flemc {
namespace {

// Doubling converges to round-off of P (relative ~1e-15); the comparisons below leave three
// orders of magnitude for the conditioning of the small systems used.
constexpr double kRelativeTolerance = 1e-10;

/// One step of the Riccati recursion of the predictor, written out in full.
EmcMatrix riccatiStep(const EmcMatrix& A, const EmcRow& c, const EmcMatrix& Q, double r,
                      const EmcMatrix& P) {
  const double s = (c * P * c.transpose())(0, 0) + r;
  const EmcVector APc = A * P * c.transpose();
  return A * P * A.transpose() - APc * APc.transpose() / s + Q;
}

/// The recursion from P = 0 until it stops moving (the brute-force solution).
EmcMatrix bruteForceRiccati(const EmcMatrix& A, const EmcRow& c, const EmcMatrix& Q, double r) {
  constexpr int kMaxSteps = 2000000;
  EmcMatrix P = EmcMatrix::Zero(A.rows(), A.cols());
  for (int k = 0; k < kMaxSteps; ++k) {
    const EmcMatrix next = riccatiStep(A, c, Q, r, P);
    const double change = (next - P).norm();
    P = next;
    if (change <= 1e-16 * P.norm()) break;
  }
  return P;
}

/// The block of a position channel corrected by the accelerometer, [a, s, d], in the design's
/// normalised coordinates (a, T s, T^2 d): O(1) entries.
EmcMatrix accelerationBlock() {
  EmcMatrix A(3, 3);
  A << 1.0, 1.0, 0.5,  //
      0.0, 1.0, 1.0,   //
      0.0, 0.0, 1.0;
  return A;
}

TEST(PredictorRiccati, ScalarRandomWalkMatchesTheClosedForm) {
  // x(i+1) = x + w, y = x + v: P = P - P^2 / (P + r) + q, so P^2 = q (P + r).
  const double q = 0.3;
  const double r = 2.0;
  EmcMatrix A = EmcMatrix::Identity(1, 1);
  EmcRow c = EmcRow::Ones(1);
  EmcMatrix Q = EmcMatrix::Constant(1, 1, q);
  const RiccatiSolution s = solvePredictorRiccati(A, c, Q, r);
  const double P = 0.5 * (q + std::sqrt(q * q + 4.0 * q * r));
  EXPECT_TRUE(s.converged);
  EXPECT_NEAR(s.P(0, 0), P, kRelativeTolerance * P);
  EXPECT_NEAR(s.L(0), P / (P + r), kRelativeTolerance);
}

TEST(PredictorRiccati, ChainBlockMatchesTheRecursionAndZeroesTheResidual) {
  const EmcMatrix A = accelerationBlock();
  EmcRow c = EmcRow::Zero(3);
  c(0) = 1.0;
  for (const double q_over_r : {1e-6, 1e-3, 1.0}) {
    EmcMatrix Q = EmcMatrix::Zero(3, 3);
    Q(2, 2) = q_over_r;
    const double r = 1.0;
    const RiccatiSolution s = solvePredictorRiccati(A, c, Q, r);
    ASSERT_TRUE(s.converged) << q_over_r;
    const EmcMatrix brute = bruteForceRiccati(A, c, Q, r);
    EXPECT_LT((s.P - brute).norm(), kRelativeTolerance * brute.norm()) << q_over_r;
    const EmcMatrix residual = riccatiStep(A, c, Q, r, s.P) - s.P;
    EXPECT_LT(residual.norm(), kRelativeTolerance * s.P.norm()) << q_over_r;
    // The gain formula, and a stable prediction error.
    const double innovation = s.P(0, 0) + r;
    const EmcVector L = A * s.P.col(0) / innovation;
    EXPECT_LT((s.L - L).norm(), kRelativeTolerance * L.norm());
    const Eigen::EigenSolver<EmcMatrix> eig(A - s.L * c, false);
    EXPECT_LT(eig.eigenvalues().cwiseAbs().maxCoeff(), 1.0) << q_over_r;
    // Symmetric and positive semi-definite.
    EXPECT_LT((s.P - s.P.transpose()).norm(), 1e-14 * s.P.norm());
    const Eigen::SelfAdjointEigenSolver<EmcMatrix> spd(s.P, Eigen::EigenvaluesOnly);
    EXPECT_GE(spd.eigenvalues().minCoeff(), -1e-12 * s.P.norm());
  }
}

TEST(PredictorRiccati, RefusesANonPositiveMeasurementNoise) {
  EmcMatrix A = EmcMatrix::Identity(1, 1);
  EmcRow c = EmcRow::Ones(1);
  EmcMatrix Q = EmcMatrix::Constant(1, 1, 1.0);
  EXPECT_THROW(solvePredictorRiccati(A, c, Q, 0.0), std::invalid_argument);
  EXPECT_THROW(solvePredictorRiccati(A, c, Q, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
