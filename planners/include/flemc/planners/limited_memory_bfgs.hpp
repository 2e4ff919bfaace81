#pragma once
// A limited-memory BFGS approximation B of a Hessian, formed as a dense matrix (Nocedal & Wright,
// "Numerical Optimization", 2nd ed., 7.2 and 7.3): B0 = sigma I with sigma = s'y / s's of the
// latest pair, then the BFGS update (6.19) with each of the last kMemory pairs (s, y), oldest
// first; pairs without positive curvature are skipped. The kind of approximation ipopt's
// limited-memory option builds (its initial scaling and skipping); used for the Lagrangian of
// ipopt time allocation, where with N durations the dense N x N matrix is tiny and handing it to
// ipopt as the "exact" Hessian spares the low-rank update's 2 x memory extra KKT back-solves per
// iteration.

#include <algorithm>
#include <cmath>
#include <deque>

#include <Eigen/Core>

namespace flemc {

class LimitedMemoryBfgs {
 public:
  /// Pairs kept. Measured on the 7- and 10-segment test plans (16 slightly perturbed starts
  /// each): 10 needs fewer iterations than ipopt's default 6 (17 instead of 20 on the 10-segment
  /// benchmark) and fails less often than 20 on follow_velocity plans (1 in 16 instead of 4).
  static constexpr int kMemory = 10;

  explicit LimitedMemoryBfgs(int n) : B_(Eigen::MatrixXd::Identity(n, n)), Bs_(n) {}

  /// The current approximation (identity until a pair is accepted).
  const Eigen::MatrixXd& matrix() const { return B_; }
  int pairs() const { return static_cast<int>(s_.size()); }

  /// Adds the step s = x_new - x_old and the gradient change y and rebuilds B. Returns false (B
  /// kept) for a pair without usable curvature; after kMaxSkips such pairs in a row the memory is
  /// cleared (B = identity), as ipopt does, since the old pairs then describe another region.
  bool update(const Eigen::VectorXd& s, const Eigen::VectorXd& y) {
    const double sy = s.dot(y);
    if (!s.allFinite() || !y.allFinite() || !(sy > kCurvatureTol * s.norm() * y.norm())) {
      if (++skips_ >= kMaxSkips) reset();
      return false;
    }
    skips_ = 0;
    s_.push_back(s);
    y_.push_back(y);
    if (static_cast<int>(s_.size()) > kMemory) {
      s_.pop_front();
      y_.pop_front();
    }
    rebuild();
    return true;
  }

  void reset() {
    s_.clear();
    y_.clear();
    skips_ = 0;
    B_.setIdentity();
  }

 private:
  // A pair is used when s'y > kCurvatureTol |s| |y| (the angle between s and y below ~90 deg by
  // a margin far above round-off): BFGS then keeps B positive definite.
  static constexpr double kCurvatureTol = 1e-8;
  // ipopt's limited_memory_max_skipping default.
  static constexpr int kMaxSkips = 2;
  // Bounds of the initial scaling sigma (ipopt's safeguards).
  static constexpr double kSigmaMin = 1e-8, kSigmaMax = 1e8;

  void rebuild() {
    const Eigen::VectorXd& s_last = s_.back();
    const double sigma = std::clamp(s_last.dot(y_.back()) / s_last.squaredNorm(), kSigmaMin, kSigmaMax);
    B_.setIdentity();
    B_ *= sigma;
    for (std::size_t i = 0; i < s_.size(); ++i) {
      Bs_.noalias() = B_ * s_[i];
      const double sBs = s_[i].dot(Bs_);
      B_.noalias() -= (Bs_ / sBs) * Bs_.transpose();
      B_.noalias() += (y_[i] / s_[i].dot(y_[i])) * y_[i].transpose();
    }
    B_ = 0.5 * (B_ + B_.transpose()).eval();  // exact symmetry against round-off
  }

  Eigen::MatrixXd B_;
  Eigen::VectorXd Bs_;
  std::deque<Eigen::VectorXd> s_, y_;
  int skips_ = 0;
};

}  // namespace flemc
