#pragma once
// Steady-state Kalman design for the small single-output systems of EMC: the discrete algebraic
// Riccati equation of the one-step predictor (prediction form, as the EMC state predictor runs:
// x^(i+1) = A x^ + B v + L (y - c x^)),
//   P = A P A^T - A P c^T (c P c^T + r)^-1 c P A^T + Q,      L = A P c^T (c P c^T + r)^-1,
// P the covariance of the prediction error, Q the process-noise covariance per step, r the
// measurement-noise variance. Runs at configure time, never per control step.

#include "flemc/control/emc_model.hpp"

namespace flemc {

struct RiccatiSolution {
  EmcMatrix P;      ///< stabilising solution (symmetric, positive semi-definite)
  EmcVector L;      ///< Kalman predictor gain A P c^T / (c P c^T + r)
  int iterations = 0;
  bool converged = false;
};

/// Solves the predictor DARE by the structure-preserving doubling algorithm (quadratic
/// convergence: the k-th iterate equals the Riccati recursion after 2^k steps from P = 0).
/// Needs (A, c) detectable, (A, Q^1/2) stabilisable and r > 0 (r <= 0: std::invalid_argument).
/// converged is false when the doubling did not settle within its iteration limit.
RiccatiSolution solvePredictorRiccati(const EmcMatrix& A, const EmcRow& c, const EmcMatrix& Q,
                                      double r);

/// The Kalman predictor gain of a given P: A P c^T / (c P c^T + r).
EmcVector kalmanPredictorGain(const EmcMatrix& A, const EmcRow& c, const EmcMatrix& P, double r);

}  // namespace flemc
