#include "flemc/control/pole_placement.hpp"

#include <Eigen/LU>
#include <array>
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

EmcPolynomial monicPolynomialFromRoots(std::span<const std::complex<double>> roots) {
  const int n = static_cast<int>(roots.size());
  assert(n <= kMaxEmcStates);
  std::array<std::complex<double>, kMaxEmcStates + 1> c{};
  c[0] = 1.0;
  for (int k = 0; k < n; ++k) {
    for (int j = k + 1; j >= 1; --j) c[j] = c[j - 1] - roots[k] * c[j];
    c[0] = -roots[k] * c[0];
  }
  EmcPolynomial real(n + 1);
  for (int k = 0; k <= n; ++k) real(k) = c[k].real();
  return real;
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

namespace {

EmcRow placeStateFeedbackPolynomial(const EmcMatrix& A, const EmcVector& B,
                                    const EmcPolynomial& polynomial) {
  const int n = static_cast<int>(A.rows());
  assert(A.cols() == n && B.size() == n && polynomial.size() == n + 1);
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
  return selector.transpose() * evaluatePolynomial(polynomial, A);
}

}  // namespace

EmcRow placeStateFeedback(const EmcMatrix& A, const EmcVector& B,
                          std::span<const double> eigenvalues) {
  assert(static_cast<int>(eigenvalues.size()) == A.rows());
  return placeStateFeedbackPolynomial(A, B, monicPolynomialFromRoots(eigenvalues));
}

EmcVector placeOutputInjection(const EmcMatrix& A, const EmcRow& C,
                               const EmcPolynomial& polynomial) {
  const EmcMatrix At = A.transpose();
  const EmcVector Ct = C.transpose();
  return placeStateFeedbackPolynomial(At, Ct, polynomial).transpose();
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
