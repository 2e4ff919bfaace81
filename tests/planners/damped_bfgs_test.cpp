#include "flemc/planners/damped_bfgs.hpp"

#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <gtest/gtest.h>

namespace flemc {
namespace {

// Round-off of a few O(n^2) updates of O(1..10) matrices.
constexpr double kRoundOffTol = 1e-10;
// n updates each after a Cholesky solve (condition ~1e2): error ~ n cond^2 eps ~ 1e-11; a wrong
// update formula is off by O(1).
constexpr double kConjugateStepsTol = 1e-8;

Eigen::MatrixXd randomSpd(int n, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n * n; ++i) M.data()[i] = normal(rng);
  return M * M.transpose() + Eigen::MatrixXd::Identity(n, n);
}

Eigen::VectorXd randomVector(int n, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = normal(rng);
  return v;
}

TEST(DampedBfgs, UndampedUpdateMeetsTheSecantEquation) {
  std::mt19937 rng(3);
  const int n = 6;
  const Eigen::MatrixXd A = randomSpd(n, rng);
  DampedBfgs bfgs(n);
  for (int k = 0; k < 4; ++k) {
    const Eigen::VectorXd s = randomVector(n, rng);
    const Eigen::VectorXd y = A * s;  // curvature s'As > 0: no damping needed beyond the first
    ASSERT_TRUE(bfgs.update(s, y));
    const Eigen::MatrixXd& B = bfgs.matrix();
    EXPECT_LE((B * s - y).norm(), kRoundOffTol * y.norm()) << "update " << k;
    EXPECT_LE((B - B.transpose()).norm(), kRoundOffTol * B.norm());
  }
}

TEST(DampedBfgs, NegativeCurvatureIsDampedAndKeepsThePositiveDefiniteness) {
  std::mt19937 rng(5);
  const int n = 5;
  DampedBfgs bfgs(n);
  const Eigen::VectorXd s0 = randomVector(n, rng);
  ASSERT_TRUE(bfgs.update(s0, randomSpd(n, rng) * s0));
  const Eigen::MatrixXd B_old = bfgs.matrix();
  const Eigen::VectorXd s = randomVector(n, rng);
  const Eigen::VectorXd y = -B_old * s;  // s'y < 0: plain BFGS would lose definiteness
  ASSERT_TRUE(bfgs.update(s, y));
  const Eigen::MatrixXd& B = bfgs.matrix();
  // Powell's damping sets the new curvature along s to 0.2 of the old one (N&W 18.15).
  EXPECT_NEAR(s.dot(B * s), 0.2 * s.dot(B_old * s), kRoundOffTol * s.dot(B_old * s));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(B);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
}

TEST(DampedBfgs, RecoversAQuadraticsHessianWithExactLineSearches) {
  // BFGS with exact line searches on a strictly convex quadratic takes conjugate steps and its
  // matrix equals the Hessian after n of them (N&W theorem 6.4 for H = B^-1).
  // A well-conditioned A (eigenvalues in [1, 2]) keeps s'y above the damping threshold, so that
  // every update is plain BFGS, which the theorem is about.
  std::mt19937 rng(7);
  const int n = 6;
  const Eigen::MatrixXd Q = randomSpd(n, rng).householderQr().householderQ();
  const Eigen::VectorXd eigenvalues = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  const Eigen::MatrixXd A = Q * eigenvalues.asDiagonal() * Q.transpose();
  Eigen::VectorXd x = randomVector(n, rng);
  DampedBfgs bfgs(n);
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd g = A * x;
    const Eigen::VectorXd p = -bfgs.matrix().llt().solve(g);
    const double alpha = -g.dot(p) / p.dot(A * p);
    const Eigen::VectorXd s = alpha * p;
    ASSERT_TRUE(bfgs.update(s, A * s)) << "step " << k;
    x += s;
  }
  EXPECT_LE((bfgs.matrix() - A).norm(), kConjugateStepsTol * A.norm());
}

TEST(DampedBfgs, ZeroOrNonFiniteStepsAreRefused) {
  DampedBfgs bfgs(3);
  EXPECT_FALSE(bfgs.update(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)));
  EXPECT_FALSE(bfgs.update(Eigen::VectorXd::Ones(3), Eigen::VectorXd::Constant(3, NAN)));
  EXPECT_EQ(bfgs.updates(), 0);
  EXPECT_EQ(bfgs.matrix(), Eigen::MatrixXd::Identity(3, 3));
}

}  // namespace
}  // namespace flemc
