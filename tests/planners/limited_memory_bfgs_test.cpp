#include "flemc/planners/limited_memory_bfgs.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <gtest/gtest.h>

namespace flemc {
namespace {

// Round-off of at most kMemory O(n^2) updates of matrices with eigenvalues in [1, 10].
constexpr double kRoundOffTol = 1e-10;

Eigen::VectorXd randomVector(int n, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = normal(rng);
  return v;
}

/// A = Q diag(lambda) Q^T with lambda in [1, 10]; the columns of Q are A-conjugate directions.
struct Quadratic {
  Eigen::MatrixXd Q, A;
};

Quadratic randomQuadratic(int n, std::mt19937& rng) {
  Eigen::MatrixXd M(n, n);
  for (int c = 0; c < n; ++c) M.col(c) = randomVector(n, rng);
  Quadratic q;
  q.Q = M.householderQr().householderQ();
  q.A = q.Q * Eigen::VectorXd::LinSpaced(n, 1.0, 10.0).asDiagonal() * q.Q.transpose();
  return q;
}

TEST(LimitedMemoryBfgs, ConjugatePairsRecoverAQuadraticsHessian) {
  // BFGS updates keep every earlier secant equation when the steps are A-conjugate (N&W 6.4's
  // hereditary property), whatever B0 is: after n such pairs B s_i = A s_i for all i, so B = A.
  std::mt19937 rng(11);
  const int n = 6;
  const Quadratic q = randomQuadratic(n, rng);
  LimitedMemoryBfgs bfgs(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd s = (0.5 + i) * q.Q.col(i);
    ASSERT_TRUE(bfgs.update(s, q.A * s));
  }
  EXPECT_LE((bfgs.matrix() - q.A).norm(), kRoundOffTol * q.A.norm());
}

TEST(LimitedMemoryBfgs, OnlyTheLastPairsCount) {
  // Random (not conjugate) pairs make B depend on every pair used: after kMemory + 3 pairs it must
  // be exactly what the last kMemory alone give.
  std::mt19937 rng(13);
  const int n = 4;
  const Quadratic q = randomQuadratic(n, rng);
  std::vector<Eigen::VectorXd> steps;
  for (int k = 0; k < LimitedMemoryBfgs::kMemory + 3; ++k) steps.push_back(randomVector(n, rng));
  LimitedMemoryBfgs all(n), last(n);
  for (const Eigen::VectorXd& s : steps) ASSERT_TRUE(all.update(s, q.A * s));
  for (std::size_t k = 3; k < steps.size(); ++k) ASSERT_TRUE(last.update(steps[k], q.A * steps[k]));
  EXPECT_EQ(all.pairs(), LimitedMemoryBfgs::kMemory);
  EXPECT_EQ(all.matrix(), last.matrix());
  LimitedMemoryBfgs first(n);  // and the dropped pairs did matter
  for (std::size_t k = 0; k < static_cast<std::size_t>(LimitedMemoryBfgs::kMemory); ++k) {
    ASSERT_TRUE(first.update(steps[k], q.A * steps[k]));
  }
  EXPECT_GT((first.matrix() - last.matrix()).norm(), 1e3 * kRoundOffTol * q.A.norm());
}

TEST(LimitedMemoryBfgs, TheLatestPairScalesTheStartAndMeetsTheSecantEquation) {
  std::mt19937 rng(17);
  const int n = 5;
  const Quadratic q = randomQuadratic(n, rng);
  LimitedMemoryBfgs bfgs(n);
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd s = randomVector(n, rng), y = q.A * s;
    ASSERT_TRUE(bfgs.update(s, y));
    const Eigen::MatrixXd& B = bfgs.matrix();
    EXPECT_LE((B * s - y).norm(), kRoundOffTol * y.norm()) << "pair " << k;
    EXPECT_LE((B - B.transpose()).norm(), kRoundOffTol * B.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(B).eigenvalues().minCoeff(), 0.0);
  }
  // One pair: B = sigma I + rank two, sigma = s'y / s's; along a direction orthogonal to s and y
  // B acts as sigma I.
  LimitedMemoryBfgs one(n);
  const Eigen::VectorXd s = randomVector(n, rng), y = q.A * s;
  ASSERT_TRUE(one.update(s, y));
  Eigen::MatrixXd sy(n, 2);
  sy << s, y;
  const Eigen::MatrixXd basis = sy.householderQr().householderQ();
  const Eigen::VectorXd u = basis.col(2);  // orthogonal to s and y
  EXPECT_LE((one.matrix() * u - s.dot(y) / s.squaredNorm() * u).norm(), kRoundOffTol * q.A.norm());
}

TEST(LimitedMemoryBfgs, PairsWithoutCurvatureAreSkippedAndRepeatedSkipsReset) {
  std::mt19937 rng(19);
  const int n = 3;
  LimitedMemoryBfgs bfgs(n);
  const Eigen::VectorXd s = randomVector(n, rng);
  ASSERT_TRUE(bfgs.update(s, 2.0 * s));
  const Eigen::MatrixXd B = bfgs.matrix();
  EXPECT_FALSE(bfgs.update(s, -s));  // negative curvature
  EXPECT_EQ(bfgs.matrix(), B);
  EXPECT_EQ(bfgs.pairs(), 1);
  EXPECT_FALSE(bfgs.update(Eigen::VectorXd::Zero(n), s));  // second skip in a row: reset
  EXPECT_EQ(bfgs.pairs(), 0);
  EXPECT_EQ(bfgs.matrix(), Eigen::MatrixXd::Identity(n, n));
  EXPECT_FALSE(bfgs.update(s, Eigen::VectorXd::Constant(n, NAN)));
}

}  // namespace
}  // namespace flemc
