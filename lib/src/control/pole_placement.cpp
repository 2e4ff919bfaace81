#include "flemc/control/pole_placement.hpp"

#include <Eigen/LU>
#include <cassert>
#include <cmath>
#include <numbers>

namespace flemc {

EmcPolynomial monicPolynomialFromRoots(std::span<const double> roots) {
  const int n = static_cast<int>(roots.size());
  assert(n <= kMaxEmcStates);
  EmcPolynomial c = EmcPolynomial::Zero(n + 1);
  c(0) = 1.0;
  // Multiply by (z - root) one root at a time; degree grows from k to k + 1.
  for (int k = 0; k < n; ++k) {
    for (int j = k + 1; j >= 1; --j) c(j) = c(j - 1) - roots[k] * c(j);
    c(0) = -roots[k] * c(0);
  }
  return c;
}

EmcMatrix evaluatePolynomial(const EmcPolynomial& c, const EmcMatrix& M) {
  assert(M.rows() == M.cols());
  const int degree = static_cast<int>(c.size()) - 1;
  EmcMatrix result = c(degree) * EmcMatrix::Identity(M.rows(), M.cols());
  for (int k = degree - 1; k >= 0; --k) {
    result = (result * M).eval();
    result.diagonal().array() += c(k);
  }
  return result;
}

EmcRow placeStateFeedback(const EmcMatrix& A, const EmcVector& B,
                          std::span<const double> eigenvalues) {
  const int n = static_cast<int>(A.rows());
  assert(A.cols() == n && B.size() == n && static_cast<int>(eigenvalues.size()) == n);
  EmcMatrix controllability(n, n);
  EmcVector column = B;
  for (int k = 0; k < n; ++k) {
    controllability.col(k) = column;
    column = (A * column).eval();
  }
  const Eigen::PartialPivLU<EmcMatrix> lu(controllability);
  assert(std::abs(lu.determinant()) > 0.0 && "(A, B) not controllable");
  // e_n^T Ctrb^-1 = (Ctrb^-T e_n)^T
  EmcVector last = EmcVector::Zero(n);
  last(n - 1) = 1.0;
  const EmcVector selector = lu.transpose().solve(last);
  return selector.transpose() * evaluatePolynomial(monicPolynomialFromRoots(eigenvalues), A);
}

EmcVector placeOutputInjection(const EmcMatrix& A, const EmcRow& C,
                               std::span<const double> eigenvalues) {
  const EmcMatrix At = A.transpose();
  const EmcVector Ct = C.transpose();
  return placeStateFeedback(At, Ct, eigenvalues).transpose();
}

double eigenvalueFromBandwidth(double bandwidth_hz, double step_s) {
  return std::exp(-2.0 * std::numbers::pi * bandwidth_hz * step_s);
}

double bandwidthFromEigenvalue(double eigenvalue, double step_s) {
  return -std::log(eigenvalue) / (2.0 * std::numbers::pi * step_s);
}

}  // namespace flemc
