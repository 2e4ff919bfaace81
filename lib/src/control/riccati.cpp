#include "flemc/control/riccati.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace flemc {
namespace {

// Doubling steps: the k-th covers 2^k Riccati steps, so 64 cover far more than any slow pole
// of a configure-time design needs (a pole at 0.3 Hz and 500 Hz settles in ~1e4 steps).
constexpr int kMaxDoublings = 64;
// Relative change of P between doublings below which it has settled: a few ulps of its norm.
constexpr double kRelativeTolerance = 1e-14;

}  // namespace

EmcVector kalmanPredictorGain(const EmcMatrix& A, const EmcRow& c, const EmcMatrix& P, double r) {
  const double innovation_variance = (c * P * c.transpose())(0, 0) + r;
  return A * P * c.transpose() / innovation_variance;
}

RiccatiSolution solvePredictorRiccati(const EmcMatrix& A, const EmcRow& c, const EmcMatrix& Q,
                                      double r) {
  if (!(r > 0.0) || !std::isfinite(r)) {
    throw std::invalid_argument("Kalman design: the measurement-noise variance must be positive");
  }
  const int n = static_cast<int>(A.rows());
  // The predictor DARE is the control DARE of (A^T, c^T): X = F^T X (I + G X)^-1 F + H with
  // F = A^T, G = c^T c / r, H = Q. Doubling (Chu, Fan, Lin 2005):
  //   W = I + G H,  F' = F W^-1 F,  G' = G + F W^-1 G F^T,  H' = H + F^T H W^-1 F;  H -> X.
  EmcMatrix F = A.transpose();
  EmcMatrix G = c.transpose() * c / r;
  EmcMatrix H = Q;
  const EmcMatrix I = EmcMatrix::Identity(n, n);
  RiccatiSolution out;
  for (int k = 0; k < kMaxDoublings; ++k) {
    const Eigen::PartialPivLU<EmcMatrix> W(I + G * H);
    const EmcMatrix W_inv_F = W.solve(F);
    const EmcMatrix W_inv_G = W.solve(G);
    const EmcMatrix H_next = H + F.transpose() * H * W_inv_F;
    const EmcMatrix G_next = G + F * W_inv_G * F.transpose();
    const EmcMatrix F_next = F * W_inv_F;
    const double change = (H_next - H).norm();
    H = 0.5 * (H_next + H_next.transpose());  // keep it symmetric against round-off
    G = 0.5 * (G_next + G_next.transpose());
    F = F_next;
    out.iterations = k + 1;
    if (change <= kRelativeTolerance * H.norm()) {
      out.converged = true;
      break;
    }
  }
  out.P = H;
  out.L = kalmanPredictorGain(A, c, out.P, r);
  return out;
}

}  // namespace flemc
