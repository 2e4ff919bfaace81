#include "flemc/planners/min_derivative.hpp"

#include <array>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace flemc {

namespace {

/// Constants of the degree 2K-1 Hermite interpolant on the unit interval. With end-point data
/// a = [p(0), p'(0), ..., p^(K-1)(0)] and b likewise at 1 (as K-vectors), the coefficients are
/// c_m = a_m / m! for m < K and c_hi = Ha a + Hb b for the K highest; its cost
/// int_0^1 (p^(K))^2 = c_hi^T P c_hi = x^T Qt x with x = [a; b].
template <int K>
struct HermiteConstants {
  Eigen::Matrix<double, K, K> Ha;
  Eigen::Matrix<double, K, K> Hb;
  Eigen::Matrix<double, K, K> P;
  Eigen::Matrix<double, 2 * K, 2 * K> Qt;
  Eigen::Matrix<double, K, 1> inv_factorial;

  HermiteConstants() {
    Eigen::Matrix<double, K, K> V;  // V(q, j) = d^q/ds^q s^(K+j) at s = 1
    Eigen::Matrix<double, K, K> W;  // W(q, m) = d^q/ds^q s^m at s = 1
    for (int q = 0; q < K; ++q) {
      for (int j = 0; j < K; ++j) {
        V(q, j) = fallingFactorial(K + j, q);
        W(q, j) = fallingFactorial(j, q);
      }
    }
    double f = 1.0;
    for (int m = 0; m < K; ++m) {
      if (m > 0) f *= m;
      inv_factorial[m] = 1.0 / f;
    }
    // Ha, Hb are rational with denominators dividing (K-1)! and Qt is an integer matrix (exact
    // arithmetic, checked offline for K = 2..5): round them so that the cancellation in the
    // products below (up to ~1e12 summing to ~1e7 for K = 5) leaves no error in the QP itself.
    const double denominator = 1.0 / inv_factorial[K - 1];
    const auto roundTo = [](auto& M, double den) {
      for (int i = 0; i < M.size(); ++i) {
        const double r = std::round(M.data()[i] * den);
        assert(std::abs(r - M.data()[i] * den) < 1e-6 * (1.0 + std::abs(r)));
        M.data()[i] = r / den;
      }
    };
    const Eigen::Matrix<double, K, K> V_inv = V.fullPivLu().inverse();
    Hb = V_inv;
    Ha = -V_inv * W * inv_factorial.asDiagonal();
    roundTo(Hb, denominator);
    roundTo(Ha, denominator);
    for (int i = 0; i < K; ++i) {
      for (int j = 0; j < K; ++j) {
        P(i, j) = fallingFactorial(K + i, K) * fallingFactorial(K + j, K) / (i + j + 1);
      }
    }
    Eigen::Matrix<double, K, 2 * K> H;
    H << Ha, Hb;
    Qt = H.transpose() * P * H;
    roundTo(Qt, 1.0);
  }

  static const HermiteConstants& get() {
    static const HermiteConstants constants;
    return constants;
  }
};

}  // namespace

void MinDerivativeWorkspace::reserve(int num_segments, int order, int dim) {
  const std::size_t waypoints = static_cast<std::size_t>(num_segments) + 1;
  const std::size_t f = static_cast<std::size_t>(order - 1);
  const std::size_t cols = std::max<std::size_t>(static_cast<std::size_t>(dim), 1);
  factor_.resize(std::max(factor_.size(), waypoints * f * f));
  gain_.resize(std::max(gain_.size(), waypoints * f * f));
  rhs_.resize(std::max(rhs_.size(), waypoints * f * cols));
  fixed_values_.resize(std::max(fixed_values_.size(), waypoints * f * cols));
  fixed_mask_.resize(std::max(fixed_mask_.size(), waypoints));
}

template <int Dim>
void MinDerivativeProblem<Dim>::validate() const {
  const auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (order < kMinDerivativeOrderMin || order > kMinDerivativeOrderMax) {
    fail("minimum-derivative order " + std::to_string(order) + " outside [" +
         std::to_string(kMinDerivativeOrderMin) + ", " + std::to_string(kMinDerivativeOrderMax) + "]");
  }
  const int n = numSegments();
  if (n < 1) fail("at least two waypoints (one segment) are needed");
  if (waypoints.cols() != n + 1) {
    fail(std::to_string(waypoints.cols()) + " waypoints for " + std::to_string(n) +
         " segment durations (need one more waypoint than durations)");
  }
  if (!waypoints.allFinite()) fail("waypoint coordinates must be finite");
  for (int i = 0; i < n; ++i) {
    if (!(std::isfinite(durations_s[i]) && durations_s[i] > 0.0)) {
      fail("segment " + std::to_string(i) + " duration must be finite and positive");
    }
  }
  for (const Points* b : {&start_derivatives, &end_derivatives}) {
    if (b->cols() > order - 1) {
      fail("boundary derivatives: " + std::to_string(b->cols()) + " orders given, at most k-1 = " +
           std::to_string(order - 1) + " allowed");
    }
    if (!b->allFinite()) fail("boundary derivatives must be finite");
  }
  for (const FixedDerivative<Dim>& c : fixed) {
    if (c.waypoint < 1 || c.waypoint > n - 1) {
      fail("fixed derivative at waypoint " + std::to_string(c.waypoint) +
           ": only interior waypoints 1.." + std::to_string(n - 1) + " can be constrained");
    }
    if (c.order < 1 || c.order > order - 1) {
      fail("fixed derivative order " + std::to_string(c.order) + " outside 1.." +
           std::to_string(order - 1));
    }
    if (!c.value.allFinite()) fail("fixed derivative values must be finite");
  }
  for (std::size_t a = 0; a < fixed.size(); ++a) {
    for (std::size_t b = a + 1; b < fixed.size(); ++b) {
      if (fixed[a].waypoint == fixed[b].waypoint && fixed[a].order == fixed[b].order) {
        fail("derivative order " + std::to_string(fixed[a].order) + " fixed twice at waypoint " +
             std::to_string(fixed[a].waypoint));
      }
    }
  }
}

template <int Dim, int K>
struct MinDerivativeKernel {
  static constexpr int F = K - 1;  // free derivative orders per waypoint
  using MatF = Eigen::Matrix<double, F, F>;
  using RhsF = Eigen::Matrix<double, F, Dim>;
  using MatK = Eigen::Matrix<double, K, K>;
  using Mat2K = Eigen::Matrix<double, 2 * K, 2 * K>;
  using DimK = Eigen::Matrix<double, Dim, K>;
  using Row = Eigen::Matrix<double, 1, Dim>;

  /// Q(T) = Qt(a, b) T^(1 - 2K + m_a + m_b) from inverse powers ip[e] = T^-e.
  static void segmentQuadratic(const Eigen::Matrix<double, 2 * K, 1>& ip, MatK& Q00, MatK& Q01,
                               MatK& Q11) {
    const Mat2K& Qt = HermiteConstants<K>::get().Qt;
    for (int b = 0; b < K; ++b) {
      for (int a = 0; a < K; ++a) {
        const double s = ip[2 * K - 1 - a - b];
        Q00(a, b) = Qt(a, b) * s;
        Q01(a, b) = Qt(a, K + b) * s;
        Q11(a, b) = Qt(K + a, K + b) * s;
      }
    }
  }

  static Eigen::Matrix<double, 2 * K, 1> inversePowers(double T) {
    Eigen::Matrix<double, 2 * K, 1> ip;
    const double inv = 1.0 / T;
    ip[0] = 1.0;
    for (int e = 1; e < 2 * K; ++e) ip[e] = ip[e - 1] * inv;
    return ip;
  }

  static void solve(const MinDerivativeProblem<Dim>& problem, MinDerivativeWorkspace& ws,
                    MinDerivativeSolution<Dim>& sol) {
    const int n = problem.numSegments();
    ws.reserve(n, K, Dim);
    ws.num_segments_ = n;
    ws.order_ = K;
    const double time_scale = problem.durations_s.mean();
    ws.time_scale_s_ = time_scale;
    Eigen::Matrix<double, K, 1> scale_pow;  // time_scale^m
    scale_pow[0] = 1.0;
    for (int m = 1; m < K; ++m) scale_pow[m] = scale_pow[m - 1] * time_scale;

    // Fixed derivatives (normalised time): boundaries fully, interior as listed.
    std::uint8_t* mask = ws.fixed_mask_.data();
    std::fill(mask, mask + n + 1, std::uint8_t{0});
    const auto fixedValues = [&](int i) {
      return Eigen::Map<RhsF>(ws.fixed_values_.data() + static_cast<std::size_t>(i) * F * Dim);
    };
    constexpr std::uint8_t kAllFixed = static_cast<std::uint8_t>((1u << F) - 1u);
    const typename MinDerivativeProblem<Dim>::Points* boundary[2] = {&problem.start_derivatives,
                                                                     &problem.end_derivatives};
    for (int side = 0; side < 2; ++side) {
      const int i = side == 0 ? 0 : n;
      mask[i] = kAllFixed;
      Eigen::Map<RhsF> v = fixedValues(i);
      v.setZero();
      for (int m = 1; m <= boundary[side]->cols(); ++m) {
        v.row(m - 1) = boundary[side]->col(m - 1).transpose() * scale_pow[m];
      }
    }
    for (const FixedDerivative<Dim>& c : problem.fixed) {
      mask[c.waypoint] |= static_cast<std::uint8_t>(1u << (c.order - 1));
      fixedValues(c.waypoint).row(c.order - 1) = c.value.transpose() * scale_pow[c.order];
    }

    // Forward elimination (block Cholesky of the block-tridiagonal system).
    const auto& w = problem.waypoints;
    MatK Q00 = MatK::Zero(), Q01 = MatK::Zero(), Q11 = MatK::Zero();
    MatK Q01_prev = MatK::Zero(), Q11_prev = MatK::Zero();
    MatF B_prev = MatF::Zero();
    RhsF pending = RhsF::Zero();
    sol.status = MinDerivativeStatus::kSuccess;
    for (int i = 0; i <= n; ++i) {
      MatF A = MatF::Zero();
      RhsF r = pending;
      pending.setZero();
      const Row w_i = w.col(i).transpose();
      if (i > 0) {
        A += Q11_prev.template bottomRightCorner<F, F>();
        r.noalias() -= Q01_prev.row(0).template tail<F>().transpose() * w.col(i - 1).transpose();
        r.noalias() -= Q11_prev.col(0).template tail<F>() * w_i;
      }
      MatF B = MatF::Zero();
      if (i < n) {
        segmentQuadratic(inversePowers(problem.durations_s[i] / time_scale), Q00, Q01, Q11);
        A += Q00.template bottomRightCorner<F, F>();
        r.noalias() -= Q00.col(0).template tail<F>() * w_i;
        r.noalias() -= Q01.col(0).template tail<F>() * w.col(i + 1).transpose();
        B = Q01.template bottomRightCorner<F, F>();
      }
      if (mask[i] != 0) {
        const Eigen::Map<RhsF> v = fixedValues(i);
        for (int m = 0; m < F; ++m) {
          if ((mask[i] >> m & 1u) == 0) continue;
          r.noalias() -= A.col(m) * v.row(m);
          pending.noalias() -= B.row(m).transpose() * v.row(m);
          A.row(m).setZero();
          A.col(m).setZero();
          A(m, m) = 1.0;
          B.row(m).setZero();
        }
        for (int m = 0; m < F; ++m) {
          if ((mask[i] >> m & 1u) != 0) r.row(m) = v.row(m);
        }
      }
      if (i < n && mask[i + 1] != 0) {
        const Eigen::Map<RhsF> v = fixedValues(i + 1);
        for (int m = 0; m < F; ++m) {
          if ((mask[i + 1] >> m & 1u) == 0) continue;
          r.noalias() -= B.col(m) * v.row(m);
          B.col(m).setZero();
        }
      }
      Eigen::Map<MatF> G_prev(ws.gain_.data() + static_cast<std::size_t>(i > 0 ? i - 1 : 0) * F * F);
      Eigen::Map<RhsF> z_prev(ws.rhs_.data() + static_cast<std::size_t>(i > 0 ? i - 1 : 0) * F * Dim);
      if (i > 0) {
        A.noalias() -= B_prev.transpose() * G_prev;
        r.noalias() -= B_prev.transpose() * z_prev;
      }
      const Eigen::LLT<MatF> llt(A);
      if (llt.info() != Eigen::Success) {
        sol.status = MinDerivativeStatus::kNotPositiveDefinite;
        return;
      }
      Eigen::Map<MatF>(ws.factor_.data() + static_cast<std::size_t>(i) * F * F) = llt.matrixLLT();
      Eigen::Map<MatF>(ws.gain_.data() + static_cast<std::size_t>(i) * F * F) = llt.solve(B);
      Eigen::Map<RhsF>(ws.rhs_.data() + static_cast<std::size_t>(i) * F * Dim) = llt.solve(r);
      B_prev = B;
      Q01_prev = Q01;
      Q11_prev = Q11;
    }

    // Back substitution, then the physical derivative table.
    sol.order = K;
    sol.waypoint_derivatives.resize(Dim, static_cast<Eigen::Index>(K) * (n + 1));
    Eigen::Matrix<double, K, 1> inv_scale_pow = scale_pow.cwiseInverse();
    for (int i = n; i >= 0; --i) {
      Eigen::Map<RhsF> x(ws.rhs_.data() + static_cast<std::size_t>(i) * F * Dim);
      if (i < n) {
        const Eigen::Map<const MatF> G(ws.gain_.data() + static_cast<std::size_t>(i) * F * F);
        const Eigen::Map<const RhsF> x_next(ws.rhs_.data() + static_cast<std::size_t>(i + 1) * F * Dim);
        x.noalias() -= G * x_next;
      }
      auto D = sol.waypoint_derivatives.template middleCols<K>(static_cast<Eigen::Index>(i) * K);
      D.col(0) = w.col(i);
      for (int m = 1; m < K; ++m) D.col(m) = x.row(m - 1).transpose() * inv_scale_pow[m];
    }

    // Hermite coefficients per segment and the exact cost.
    const HermiteConstants<K>& H = HermiteConstants<K>::get();
    sol.polynomial.reset(2 * K - 1, std::span<const double>(problem.durations_s.data(), n));
    double cost = 0.0;
    for (int j = 0; j < n; ++j) {
      const double T = problem.durations_s[j];
      Eigen::Matrix<double, K, 1> t_pow;  // T^m
      t_pow[0] = 1.0;
      for (int m = 1; m < K; ++m) t_pow[m] = t_pow[m - 1] * T;
      const DimK a = sol.waypoint_derivatives.template middleCols<K>(static_cast<Eigen::Index>(j) * K) *
                     t_pow.asDiagonal();
      const DimK b =
          sol.waypoint_derivatives.template middleCols<K>(static_cast<Eigen::Index>(j + 1) * K) *
          t_pow.asDiagonal();
      DimK c_hi;
      c_hi.noalias() = a * H.Ha.transpose();
      c_hi.noalias() += b * H.Hb.transpose();
      const double inv_T = 1.0 / T;
      double inv_T_pow_K = 1.0;
      for (int m = 0; m < K; ++m) inv_T_pow_K *= inv_T;
      auto c = sol.polynomial.coefficients(j);
      for (int m = 0; m < K; ++m) {
        // a_m = p^(m)(0) T^m, so c_m = a_m / (m! T^m) = p^(m)(0) / m!.
        c.col(m) = sol.waypoint_derivatives.col(static_cast<Eigen::Index>(j) * K + m) * H.inv_factorial[m];
      }
      double inv_T_pow = inv_T_pow_K;  // T^-(K+m)
      for (int m = 0; m < K; ++m) {
        c.col(K + m) = c_hi.col(m) * inv_T_pow;
        inv_T_pow *= inv_T;
      }
      // int_0^T (p^(K))^2 dt = T^(1-2K) int_0^1 (d^K/ds^K)^2 ds.
      cost += (c_hi * H.P).cwiseProduct(c_hi).sum() * inv_T_pow_K * inv_T_pow_K * T;
    }
    sol.cost = cost;
  }

  /// Physical Q(T) (2K x 2K) and dQ/dT for one segment.
  static void physicalQuadratic(double T, Mat2K& Q, Mat2K* dQ_dT) {
    const Mat2K& Qt = HermiteConstants<K>::get().Qt;
    // Exponents e = 1 - 2K + (a mod K) + (b mod K) run over 1 - 2K .. -1: a table of 1/T powers
    // instead of a pow per entry (the allocation solvers call this per segment per iteration).
    std::array<double, 2 * K> inv_T_pow;  // inv_T_pow[p] = T^-p
    inv_T_pow[0] = 1.0;
    for (int p = 1; p < 2 * K; ++p) inv_T_pow[p] = inv_T_pow[p - 1] / T;
    for (int b = 0; b < 2 * K; ++b) {
      for (int a = 0; a < 2 * K; ++a) {
        const int e = 1 - 2 * K + a % K + b % K;
        Q(a, b) = Qt(a, b) * inv_T_pow[-e];
        if (dQ_dT != nullptr) (*dQ_dT)(a, b) = Q(a, b) * e / T;
      }
    }
  }

  static Eigen::Matrix<double, Dim, 2 * K> segmentData(const MinDerivativeSolution<Dim>& sol, int j) {
    Eigen::Matrix<double, Dim, 2 * K> X;
    X << sol.waypoint_derivatives.template middleCols<K>(static_cast<Eigen::Index>(j) * K),
        sol.waypoint_derivatives.template middleCols<K>(static_cast<Eigen::Index>(j + 1) * K);
    return X;
  }

  static void gradient(const MinDerivativeProblem<Dim>& problem, const MinDerivativeSolution<Dim>& sol,
                       Eigen::VectorXd& dJ_dT, Eigen::Matrix<double, Dim, Eigen::Dynamic>& dJ_dw) {
    const int n = problem.numSegments();
    dJ_dT.resize(n);
    dJ_dw.setZero(Dim, n + 1);
    Mat2K Q, dQ;
    for (int j = 0; j < n; ++j) {
      physicalQuadratic(problem.durations_s[j], Q, &dQ);
      const Eigen::Matrix<double, Dim, 2 * K> X = segmentData(sol, j);
      dJ_dT[j] = (X * dQ).cwiseProduct(X).sum();
      const Eigen::Matrix<double, Dim, 2 * K> QX = X * Q;  // Q symmetric
      dJ_dw.col(j) += 2.0 * QX.col(0);
      dJ_dw.col(j + 1) += 2.0 * QX.col(K);
    }
  }

  /// Sensitivity to T_j at waypoints [first, last] = [j - half_width, j + 1 + half_width] (clamped
  /// to [0, n]); out is Dim x k(last - first + 1). The right-hand side is non-zero only at
  /// waypoints j and j+1 and the banded system's inverse decays geometrically away from them, so
  /// the substitution runs over the window only (exact when it covers every waypoint).
  static void sensitivity(const MinDerivativeProblem<Dim>& problem, const MinDerivativeSolution<Dim>& sol,
                          MinDerivativeWorkspace& ws, int j, int half_width,
                          Eigen::Matrix<double, Dim, Eigen::Dynamic>& out, int& first) {
    const int n = problem.numSegments();
    assert(ws.num_segments_ == n && ws.order_ == K && j >= 0 && j < n && half_width >= 0);
    first = std::max(0, j - half_width);
    const int last = std::min(n, j + 1 + half_width);
    out.setZero(Dim, static_cast<Eigen::Index>(K) * (last - first + 1));
    const double time_scale = ws.time_scale_s_;
    Mat2K Q, dQ;
    physicalQuadratic(problem.durations_s[j], Q, &dQ);
    const Eigen::Matrix<double, Dim, 2 * K> g = segmentData(sol, j) * dQ;  // (dQ X^T)^T
    // Normalised right-hand sides at waypoints j (start side) and j+1 (end side).
    std::vector<double>& y = ws.rhs_;
    std::fill(y.begin() + static_cast<std::ptrdiff_t>(first) * F * Dim,
              y.begin() + static_cast<std::ptrdiff_t>(last + 1) * F * Dim, 0.0);
    for (int side = 0; side < 2; ++side) {
      const int i = j + side;
      Eigen::Map<RhsF> r(y.data() + static_cast<std::size_t>(i) * F * Dim);
      for (int m = 1; m < K; ++m) {
        if ((ws.fixed_mask_[i] >> (m - 1) & 1u) != 0) continue;
        r.row(m - 1) = -std::pow(time_scale, 2 * K - 1 - m) * g.col(side * K + m).transpose();
      }
    }
    substitute(ws, j, last, first);
    for (int i = last; i >= first; --i) {
      const Eigen::Map<const RhsF> x(y.data() + static_cast<std::size_t>(i) * F * Dim);
      for (int m = 1; m < K; ++m) {
        out.col(static_cast<Eigen::Index>(i - first) * K + m) = x.row(m - 1).transpose() / std::pow(time_scale, m);
      }
    }
  }

  /// Solves H x = y in place in ws.rhs_ with the factorisation of the last solve, where y is
  /// zero at the waypoints before `first` (so the forward sweep starts there), over the waypoints
  /// up to `last` (the whole system when last = n) and back down to `lowest`.
  /// Forward: y_i -= G_{i-1}^T y_{i-1}; z_i = S_i^-1 y_i. Backward: x_i = z_i - G_i x_{i+1}.
  static void substitute(MinDerivativeWorkspace& ws, int first, int last, int lowest) {
    std::vector<double>& y = ws.rhs_;
    RhsF y_prev = RhsF::Zero();
    for (int i = first; i <= last; ++i) {
      Eigen::Map<RhsF> r(y.data() + static_cast<std::size_t>(i) * F * Dim);
      if (i > first) {
        const Eigen::Map<const MatF> G_prev(ws.gain_.data() + static_cast<std::size_t>(i - 1) * F * F);
        r.noalias() -= G_prev.transpose() * y_prev;
      }
      y_prev = r;
      const Eigen::Map<const MatF> L(ws.factor_.data() + static_cast<std::size_t>(i) * F * F);
      L.template triangularView<Eigen::Lower>().solveInPlace(r);
      L.template triangularView<Eigen::Lower>().transpose().solveInPlace(r);
    }
    for (int i = last - 1; i >= lowest; --i) {
      Eigen::Map<RhsF> x(y.data() + static_cast<std::size_t>(i) * F * Dim);
      const Eigen::Map<const MatF> G(ws.gain_.data() + static_cast<std::size_t>(i) * F * F);
      const Eigen::Map<const RhsF> x_next(y.data() + static_cast<std::size_t>(i + 1) * F * Dim);
      x.noalias() -= G * x_next;
    }
  }

  /// out_l = <weights, d(waypoint derivatives)/dT_l> for every l by one adjoint solve: with
  /// H x_l = y_l the sensitivity system above (H symmetric), <nu, x_l> = <H^-1 nu, y_l>, and y_l
  /// is non-zero only at waypoints l and l+1. O(N) for all N durations together.
  static void durationGradient(const MinDerivativeProblem<Dim>& problem,
                               const MinDerivativeSolution<Dim>& sol, MinDerivativeWorkspace& ws,
                               const Eigen::Matrix<double, Dim, Eigen::Dynamic>& weights,
                               Eigen::VectorXd& out) {
    const int n = problem.numSegments();
    assert(ws.num_segments_ == n && ws.order_ == K && weights.cols() == K * (n + 1));
    const double time_scale = ws.time_scale_s_;
    std::vector<double>& y = ws.rhs_;
    // The sensitivity is x / time_scale^m in order m: the weights carry that factor into nu.
    for (int i = 0; i <= n; ++i) {
      Eigen::Map<RhsF> r(y.data() + static_cast<std::size_t>(i) * F * Dim);
      for (int m = 1; m < K; ++m) {
        const bool fixed = (ws.fixed_mask_[i] >> (m - 1) & 1u) != 0;
        r.row(m - 1) = fixed ? Eigen::Matrix<double, 1, Dim>::Zero().eval()
                             : (weights.col(static_cast<Eigen::Index>(i) * K + m).transpose() /
                                std::pow(time_scale, m)).eval();
      }
    }
    substitute(ws, 0, n, 0);
    out.resize(n);
    Mat2K Q, dQ;
    for (int l = 0; l < n; ++l) {
      physicalQuadratic(problem.durations_s[l], Q, &dQ);
      const Eigen::Matrix<double, Dim, 2 * K> g = segmentData(sol, l) * dQ;
      double sum = 0.0;
      for (int side = 0; side < 2; ++side) {
        const int i = l + side;
        const Eigen::Map<const RhsF> lambda(y.data() + static_cast<std::size_t>(i) * F * Dim);
        for (int m = 1; m < K; ++m) {
          if ((ws.fixed_mask_[i] >> (m - 1) & 1u) != 0) continue;
          sum -= std::pow(time_scale, 2 * K - 1 - m) * lambda.row(m - 1).dot(g.col(side * K + m).transpose());
        }
      }
      out[l] = sum;
    }
  }
};

namespace {

template <int Dim, template <int, int> class Kernel, typename Fn>
void dispatchOrder(int order, Fn&& fn) {
  switch (order) {
    case 2: fn(Kernel<Dim, 2>{}); break;
    case 3: fn(Kernel<Dim, 3>{}); break;
    case 4: fn(Kernel<Dim, 4>{}); break;
    case 5: fn(Kernel<Dim, 5>{}); break;
    default: throw std::invalid_argument("minimum-derivative order " + std::to_string(order) + " unsupported");
  }
}

}  // namespace

template <int Dim>
void solveMinDerivative(const MinDerivativeProblem<Dim>& problem, MinDerivativeWorkspace& workspace,
                        MinDerivativeSolution<Dim>& solution) {
  assert(problem.numSegments() >= 1 && problem.waypoints.cols() == problem.numSegments() + 1);
  dispatchOrder<Dim, MinDerivativeKernel>(problem.order, [&](auto kernel) {
    decltype(kernel)::solve(problem, workspace, solution);
  });
}

template <int Dim>
void minDerivativeCostGradient(const MinDerivativeProblem<Dim>& problem,
                               const MinDerivativeSolution<Dim>& solution, Eigen::VectorXd& dJ_dT,
                               Eigen::Matrix<double, Dim, Eigen::Dynamic>& dJ_dw) {
  dispatchOrder<Dim, MinDerivativeKernel>(problem.order, [&](auto kernel) {
    decltype(kernel)::gradient(problem, solution, dJ_dT, dJ_dw);
  });
}

template <int Dim>
void minDerivativeDurationSensitivity(const MinDerivativeProblem<Dim>& problem,
                                      const MinDerivativeSolution<Dim>& solution,
                                      MinDerivativeWorkspace& workspace, int segment,
                                      Eigen::Matrix<double, Dim, Eigen::Dynamic>& d_derivatives_dT) {
  int first = 0;
  minDerivativeDurationSensitivityWindow(problem, solution, workspace, segment, problem.numSegments(),
                                         d_derivatives_dT, first);
}

template <int Dim>
void minDerivativeDurationSensitivityWindow(const MinDerivativeProblem<Dim>& problem,
                                            const MinDerivativeSolution<Dim>& solution,
                                            MinDerivativeWorkspace& workspace, int segment, int half_width,
                                            Eigen::Matrix<double, Dim, Eigen::Dynamic>& d_derivatives_dT,
                                            int& first_waypoint) {
  dispatchOrder<Dim, MinDerivativeKernel>(problem.order, [&](auto kernel) {
    decltype(kernel)::sensitivity(problem, solution, workspace, segment, half_width, d_derivatives_dT,
                                  first_waypoint);
  });
}

template <int Dim>
void minDerivativeDurationGradient(const MinDerivativeProblem<Dim>& problem,
                                   const MinDerivativeSolution<Dim>& solution,
                                   MinDerivativeWorkspace& workspace,
                                   const Eigen::Matrix<double, Dim, Eigen::Dynamic>& weights,
                                   Eigen::VectorXd& gradient_T) {
  dispatchOrder<Dim, MinDerivativeKernel>(problem.order, [&](auto kernel) {
    decltype(kernel)::durationGradient(problem, solution, workspace, weights, gradient_T);
  });
}

template <int Dim>
void hermiteCoefficients(int order, double duration_s,
                         const Eigen::Ref<const Eigen::Matrix<double, Dim, Eigen::Dynamic>>& start,
                         const Eigen::Ref<const Eigen::Matrix<double, Dim, Eigen::Dynamic>>& end,
                         Eigen::Ref<Eigen::Matrix<double, Dim, Eigen::Dynamic>> coefficients) {
  dispatchOrder<Dim, MinDerivativeKernel>(order, [&](auto kernel) {
    constexpr int K = decltype(kernel)::F + 1;
    assert(start.cols() == K && end.cols() == K && coefficients.cols() == 2 * K);
    const HermiteConstants<K>& H = HermiteConstants<K>::get();
    Eigen::Matrix<double, K, 1> t_pow;
    t_pow[0] = 1.0;
    for (int m = 1; m < K; ++m) t_pow[m] = t_pow[m - 1] * duration_s;
    const Eigen::Matrix<double, Dim, K> a = start * t_pow.asDiagonal();
    const Eigen::Matrix<double, Dim, K> b = end * t_pow.asDiagonal();
    const Eigen::Matrix<double, Dim, K> c_hi = a * H.Ha.transpose() + b * H.Hb.transpose();
    for (int m = 0; m < K; ++m) coefficients.col(m) = start.col(m) * H.inv_factorial[m];
    for (int m = 0; m < K; ++m) coefficients.col(K + m) = c_hi.col(m) / std::pow(duration_s, K + m);
  });
}

#define FLEMC_INSTANTIATE_MIN_DERIVATIVE(Dim)                                                       \
  template struct MinDerivativeProblem<Dim>;                                                        \
  template void solveMinDerivative<Dim>(const MinDerivativeProblem<Dim>&, MinDerivativeWorkspace&, \
                                        MinDerivativeSolution<Dim>&);                              \
  template void minDerivativeCostGradient<Dim>(const MinDerivativeProblem<Dim>&,                   \
                                               const MinDerivativeSolution<Dim>&, Eigen::VectorXd&, \
                                               Eigen::Matrix<double, Dim, Eigen::Dynamic>&);        \
  template void minDerivativeDurationSensitivity<Dim>(                                              \
      const MinDerivativeProblem<Dim>&, const MinDerivativeSolution<Dim>&, MinDerivativeWorkspace&, \
      int, Eigen::Matrix<double, Dim, Eigen::Dynamic>&);                                            \
  template void minDerivativeDurationSensitivityWindow<Dim>(                                        \
      const MinDerivativeProblem<Dim>&, const MinDerivativeSolution<Dim>&, MinDerivativeWorkspace&, \
      int, int, Eigen::Matrix<double, Dim, Eigen::Dynamic>&, int&);                                 \
  template void minDerivativeDurationGradient<Dim>(                                                 \
      const MinDerivativeProblem<Dim>&, const MinDerivativeSolution<Dim>&, MinDerivativeWorkspace&, \
      const Eigen::Matrix<double, Dim, Eigen::Dynamic>&, Eigen::VectorXd&);                         \
  template void hermiteCoefficients<Dim>(                                                           \
      int, double, const Eigen::Ref<const Eigen::Matrix<double, Dim, Eigen::Dynamic>>&,             \
      const Eigen::Ref<const Eigen::Matrix<double, Dim, Eigen::Dynamic>>&,                          \
      Eigen::Ref<Eigen::Matrix<double, Dim, Eigen::Dynamic>>);

FLEMC_INSTANTIATE_MIN_DERIVATIVE(1)
FLEMC_INSTANTIATE_MIN_DERIVATIVE(3)

}  // namespace flemc
