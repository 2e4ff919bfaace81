#pragma once
// A deliberately straightforward dense reference for MinDerivativeProblem: every polynomial
// coefficient is an unknown, waypoints / boundary values / continuity of derivatives 1..k-1 are
// equality constraints with Lagrange multipliers, and the KKT system is solved by one dense LU.
// O(N^3) time, O(N^2) memory: used to verify the banded solver and as the benchmark baseline.

#include "flemc/planners/min_derivative.hpp"
#include "flemc/planners/piecewise_polynomial.hpp"

namespace flemc {

template <int Dim>
struct DenseMinDerivativeResult {
  double cost = 0.0;                    ///< J summed over the Dim outputs
  PiecewisePolynomial<Dim> polynomial;  ///< degree 2k-1, physical local-time coefficients
};

/// Solves the same QP as solveMinDerivative (problem must pass validate()).
template <int Dim>
DenseMinDerivativeResult<Dim> solveMinDerivativeDense(const MinDerivativeProblem<Dim>& problem);

}  // namespace flemc
