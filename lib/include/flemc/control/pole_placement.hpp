#pragma once
// Exact single-input / single-output pole placement for the small systems of EMC (Ackermann's
// formula on fixed-maximum-size matrices). Runs at configure time, never per control step.
//
// Use it in well-scaled coordinates (the normalised coordinates of emc_model.hpp): Ackermann
// inverts the controllability matrix, whose conditioning is that of the coordinates.

#include <complex>
#include <span>

#include "flemc/control/emc_model.hpp"

namespace flemc {

/// Coefficients c_0..c_n (ascending powers, c_n = 1) of prod_k (z - root_k).
using EmcPolynomial = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxEmcStates + 1, 1>;
EmcPolynomial monicPolynomialFromRoots(std::span<const double> roots);

/// The same for roots that may be complex: they must come in conjugate pairs (as the eigenvalues
/// of a real matrix do), so the coefficients are real (their imaginary round-off is dropped).
EmcPolynomial monicPolynomialFromRoots(std::span<const std::complex<double>> roots);

/// p(M) = sum_k c_k M^k for a square M (Horner).
EmcMatrix evaluatePolynomial(const EmcPolynomial& c, const EmcMatrix& M);

/// K (1 x n) such that eig(A - B K) = eigenvalues (n of them, real). (A, B) must be controllable
/// (asserted): K = e_n^T [B, AB, ..., A^(n-1) B]^-1 p(A).
EmcRow placeStateFeedback(const EmcMatrix& A, const EmcVector& B,
                          std::span<const double> eigenvalues);

/// L (n x 1) such that the characteristic polynomial of A - L C is `polynomial` (monic, degree
/// n); (A, C) must be observable (asserted).
EmcVector placeOutputInjection(const EmcMatrix& A, const EmcRow& C,
                               const EmcPolynomial& polynomial);

/// L (n x 1) such that eig(A - L C) = eigenvalues; (A, C) must be observable (asserted).
/// The dual of placeStateFeedback: L = p(A) [C; CA; ...; CA^(n-1)]^-1 e_n.
EmcVector placeOutputInjection(const EmcMatrix& A, const EmcRow& C,
                               std::span<const double> eigenvalues);

/// Discrete eigenvalue of a continuous pole at -2 pi f: lambda = exp(-2 pi f T). Its complement
/// gamma = 1 - lambda ~ 2 pi f T for f T << 1.
double eigenvalueFromBandwidth(double bandwidth_hz, double step_s);
/// The bandwidth whose eigenvalue is lambda (inverse of eigenvalueFromBandwidth, 0 < lambda < 1).
double bandwidthFromEigenvalue(double eigenvalue, double step_s);

}  // namespace flemc
