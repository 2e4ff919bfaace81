#pragma once
// A dense quasi-Newton approximation B of a Hessian (Nocedal & Wright, "Numerical Optimization",
// 2nd ed.: BFGS update 6.19, Powell's damping 18.14-18.16, initial scaling 6.20). Used for the
// Lagrangian of ipopt time allocation: with N durations the dense N x N matrix is tiny, and
// handing it to ipopt as the "exact" Hessian spares the limited-memory update's extra KKT
// back-solves each iteration. Damping keeps B symmetric positive definite for any pair (s, y).

#include <cmath>

#include <Eigen/Core>

namespace flemc {

class DampedBfgs {
 public:
  /// B = identity of size n (the first pair then rescales it, see update()).
  explicit DampedBfgs(int n) : B_(Eigen::MatrixXd::Identity(n, n)), Bs_(n), r_(n) {}

  const Eigen::MatrixXd& matrix() const { return B_; }
  int updates() const { return updates_; }

  /// Updates B with the step s = x_new - x_old and the gradient change y. Returns false (B kept)
  /// when the step is zero or the pair carries no usable curvature.
  bool update(const Eigen::VectorXd& s, const Eigen::VectorXd& y) {
    const double ss = s.squaredNorm();
    if (!(ss > 0.0) || !s.allFinite() || !y.allFinite()) return false;
    const double sy = s.dot(y);
    if (updates_ == 0 && sy > 0.0) B_ *= y.squaredNorm() / sy;  // N&W 6.20, for B
    Bs_.noalias() = B_ * s;
    const double sBs = s.dot(Bs_);
    if (!(sBs > 0.0)) return false;
    // Powell: blend y with B s so that s'r >= kDampingFraction s'Bs (curvature kept positive).
    const double theta = sy >= kDampingFraction * sBs ? 1.0 : (1.0 - kDampingFraction) * sBs / (sBs - sy);
    r_ = theta * y + (1.0 - theta) * Bs_;
    const double sr = s.dot(r_);
    if (!(sr > 0.0)) return false;
    B_.noalias() -= (Bs_ / sBs) * Bs_.transpose();
    B_.noalias() += (r_ / sr) * r_.transpose();
    B_ = 0.5 * (B_ + B_.transpose()).eval();  // exact symmetry against round-off
    ++updates_;
    return true;
  }

 private:
  // Powell's damping threshold (N&W 18.15: 0.2).
  static constexpr double kDampingFraction = 0.2;
  Eigen::MatrixXd B_;
  Eigen::VectorXd Bs_, r_;
  int updates_ = 0;
};

}  // namespace flemc
