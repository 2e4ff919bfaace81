#pragma once
// Helpers shared by the EMC tests: eigenvalues of a small real matrix compared as sorted sets.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <span>
#include <vector>

namespace flemc::testing {

/// Expects the eigenvalues of M to be the real numbers `expected` (any order) within tolerance.
inline void expectRealEigenvalues(const Eigen::MatrixXd& M, std::span<const double> expected,
                                  double tolerance) {
  ASSERT_EQ(M.rows(), static_cast<Eigen::Index>(expected.size()));
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues();
  std::vector<std::complex<double>> actual(eig.data(), eig.data() + eig.size());
  std::sort(actual.begin(), actual.end(), [](auto a, auto b) { return a.real() < b.real(); });
  std::vector<double> want(expected.begin(), expected.end());
  std::sort(want.begin(), want.end());
  for (size_t k = 0; k < want.size(); ++k) {
    EXPECT_NEAR(actual[k].real(), want[k], tolerance) << "eigenvalue " << k;
    EXPECT_NEAR(actual[k].imag(), 0.0, tolerance) << "eigenvalue " << k;
  }
}

}  // namespace flemc::testing

namespace flemc::testing {

/// Cayley-Hamilton residual prod_k (M - root_k I), max-abs entry. Zero iff the characteristic
/// polynomial of a cyclic M (every single-output observable or single-input controllable loop)
/// has exactly these roots; unlike eigenvalues it stays well conditioned when roots cluster.
inline double characteristicResidual(const Eigen::MatrixXd& M, std::span<const double> roots) {
  Eigen::MatrixXd product = Eigen::MatrixXd::Identity(M.rows(), M.cols());
  for (double root : roots) {
    product = product * (M - root * Eigen::MatrixXd::Identity(M.rows(), M.cols()));
  }
  return product.cwiseAbs().maxCoeff();
}

}  // namespace flemc::testing
