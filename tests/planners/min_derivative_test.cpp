#include "flemc/planners/min_derivative.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "flemc/planners/dense_min_derivative.hpp"

namespace flemc {
namespace {

// The bar for "global optimum of the QP": banded and dense solves agree to 1e-9 relative.
constexpr double kDenseAgreementTol = 1e-9;
// Continuity at interior waypoints: both sides are O(1..1e3) values from the same coefficients;
// rounding in Horner and in the solve stays far below 1e-9 relative to the derivative scale.
constexpr double kContinuityTol = 1e-9;
// Richardson-extrapolated central differences (steps h and h/2): O(h^4) truncation and
// O(eps |f| / h) rounding; h = 1e-3 on O(1) durations gives ~1e-9 relative for the degree-9
// (k = 5) solutions too, so 1e-6 relative leaves a margin yet catches any wrong term.
constexpr double kFdStep = 1e-3;
constexpr double kFdTol = 1e-6;

/// Richardson central difference of f at 0: (4 D(h/2) - D(h)) / 3 with D(h) = (f(h)-f(-h))/2h.
template <typename F>
auto richardson(F&& f) {
  const auto central = [&](double h) { return ((f(h) - f(-h)) / (2.0 * h)).eval(); };
  return ((4.0 * central(kFdStep / 2) - central(kFdStep)) / 3.0).eval();
}

template <int Dim>
MinDerivativeProblem<Dim> randomProblem(int n, int k, std::mt19937& rng, bool boundary, bool fixed) {
  std::uniform_real_distribution<double> dur(0.4, 3.0), pos(-5.0, 5.0), der(-1.0, 1.0);
  MinDerivativeProblem<Dim> p;
  p.order = k;
  p.waypoints.resize(Dim, n + 1);
  for (int i = 0; i <= n; ++i) {
    for (int d = 0; d < Dim; ++d) p.waypoints(d, i) = pos(rng);
  }
  p.durations_s.resize(n);
  for (int i = 0; i < n; ++i) p.durations_s[i] = dur(rng);
  if (boundary) {
    p.start_derivatives = Eigen::Matrix<double, Dim, Eigen::Dynamic>::NullaryExpr(
        Dim, k - 1, [&] { return der(rng); });
    p.end_derivatives = Eigen::Matrix<double, Dim, Eigen::Dynamic>::NullaryExpr(
        Dim, k - 2, [&] { return der(rng); });  // one order short: the rest defaults to zero
  }
  if (fixed && n >= 3) {
    FixedDerivative<Dim> c;
    c.waypoint = 1;
    c.order = 1;
    c.value.setConstant(0.7);
    p.fixed.push_back(c);
    c.waypoint = n - 1;
    c.order = k - 1;
    c.value.setConstant(-0.3);
    p.fixed.push_back(c);
    if (k > 2) {
      c.order = 1;
      p.fixed.push_back(c);
    }
  }
  p.validate();
  return p;
}

template <int Dim>
MinDerivativeSolution<Dim> solve(const MinDerivativeProblem<Dim>& p) {
  MinDerivativeWorkspace ws;
  MinDerivativeSolution<Dim> s;
  solveMinDerivative(p, ws, s);
  EXPECT_EQ(s.status, MinDerivativeStatus::kSuccess);
  return s;
}

template <int Dim>
void expectMatchesDense(const MinDerivativeProblem<Dim>& p) {
  const MinDerivativeSolution<Dim> banded = solve(p);
  const DenseMinDerivativeResult<Dim> dense = solveMinDerivativeDense(p);
  EXPECT_NEAR(banded.cost, dense.cost, kDenseAgreementTol * std::abs(dense.cost))
      << "N " << p.numSegments() << " k " << p.order;
  // The exact cost of the returned coefficients equals the cost the solver reports.
  EXPECT_NEAR(banded.polynomial.cost(p.order), banded.cost, kDenseAgreementTol * banded.cost);
  for (int s = 0; s < p.numSegments(); ++s) {
    // Compare coefficients in the unit-interval scale c_m T^m, where all are comparable.
    Eigen::MatrixXd a = banded.polynomial.coefficients(s), b = dense.polynomial.coefficients(s);
    for (int m = 0; m < a.cols(); ++m) {
      a.col(m) *= std::pow(p.durations_s[s], m);
      b.col(m) *= std::pow(p.durations_s[s], m);
    }
    EXPECT_LT((a - b).norm(), kDenseAgreementTol * b.norm())
        << "segment " << s << " of " << p.numSegments() << " k " << p.order;
  }
}

TEST(MinDerivative, MatchesDenseKktForRandomProblems) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> num(1, 20);
  for (int trial = 0; trial < 40; ++trial) {
    const int k = kMinDerivativeOrderMin + trial % (kMinDerivativeOrderMax - kMinDerivativeOrderMin + 1);
    expectMatchesDense(randomProblem<3>(num(rng), k, rng, trial % 2 == 0, trial % 3 == 0));
    expectMatchesDense(randomProblem<1>(num(rng), k, rng, trial % 2 == 1, trial % 3 == 1));
  }
}

TEST(MinDerivative, InterpolatesWaypointsAndMeetsBoundaryAndFixedValues) {
  std::mt19937 rng(12);
  const MinDerivativeProblem<3> p = randomProblem<3>(8, 4, rng, true, true);
  const MinDerivativeSolution<3> s = solve(p);
  const auto& poly = s.polynomial;
  for (int i = 0; i <= 8; ++i) {
    const double t = i < 8 ? poly.startTime(i) : poly.totalDuration();
    EXPECT_LT((poly.evaluate(t) - p.waypoints.col(i)).norm(), kContinuityTol * 10.0);
  }
  for (int m = 1; m < 4; ++m) {
    const Eigen::Vector3d start = p.start_derivatives.col(m - 1);
    const Eigen::Vector3d end =
        m - 1 < p.end_derivatives.cols() ? Eigen::Vector3d(p.end_derivatives.col(m - 1)) : Eigen::Vector3d::Zero();
    EXPECT_LT((poly.evaluateLocal(0, 0.0, m) - start).norm(), kContinuityTol);
    EXPECT_LT((poly.evaluateLocal(7, p.durations_s[7], m) - end).norm(), kContinuityTol * 100.0);
  }
  for (const auto& c : p.fixed) {
    EXPECT_LT((poly.evaluateLocal(c.waypoint, 0.0, c.order) - c.value).norm(), kContinuityTol);
    EXPECT_LT((s.derivative(c.waypoint, c.order) - c.value).norm(), kContinuityTol);
  }
}

TEST(MinDerivative, OptimumIsC2kMinus2AtFreeInteriorWaypoints) {
  // Stationarity makes the jumps of derivatives k..2k-2 vanish too (degree 7 snap: C^6).
  std::mt19937 rng(13);
  for (int k = kMinDerivativeOrderMin; k <= kMinDerivativeOrderMax; ++k) {
    const MinDerivativeProblem<3> p = randomProblem<3>(12, k, rng, true, false);
    const MinDerivativeSolution<3> s = solve(p);
    for (int i = 1; i < 12; ++i) {
      for (int q = 0; q <= 2 * k - 2; ++q) {
        const Eigen::Vector3d left = s.polynomial.evaluateLocal(i - 1, p.durations_s[i - 1], q);
        const Eigen::Vector3d right = s.polynomial.evaluateLocal(i, 0.0, q);
        const double scale = 1.0 + left.norm();
        EXPECT_LT((left - right).norm(), kContinuityTol * scale) << "k " << k << " wp " << i << " q " << q;
      }
    }
  }
}

TEST(MinDerivative, SnapAndJerkContinuousWithDefaultOrders) {
  std::mt19937 rng(14);
  const MinDerivativeProblem<3> p = randomProblem<3>(6, 4, rng, false, false);
  const MinDerivativeSolution<3> s = solve(p);
  EXPECT_EQ(s.polynomial.degree(), 7);
  for (int i = 1; i < 6; ++i) {
    for (int q = 0; q <= 4; ++q) {
      const Eigen::Vector3d l = s.polynomial.evaluateLocal(i - 1, p.durations_s[i - 1], q);
      EXPECT_LT((l - s.polynomial.evaluateLocal(i, 0.0, q)).norm(), kContinuityTol * (1.0 + l.norm()));
    }
  }
}

TEST(MinDerivative, WorkspaceReuseAcrossSizesGivesSameAnswers) {
  std::mt19937 rng(15);
  MinDerivativeWorkspace ws;
  MinDerivativeSolution<3> s;
  for (int n : {5, 17, 3, 17, 1}) {
    const MinDerivativeProblem<3> p = randomProblem<3>(n, 4, rng, true, true);
    solveMinDerivative(p, ws, s);
    const MinDerivativeSolution<3> fresh = solve(p);
    EXPECT_EQ(s.cost, fresh.cost);
    EXPECT_EQ(s.waypoint_derivatives, fresh.waypoint_derivatives);
  }
}

TEST(MinDerivative, CostGradientMatchesCentralDifferences) {
  std::mt19937 rng(16);
  for (int k : {3, 4}) {
    MinDerivativeProblem<3> p = randomProblem<3>(7, k, rng, true, true);
    const MinDerivativeSolution<3> s = solve(p);
    Eigen::VectorXd dJ_dT;
    Eigen::Matrix3Xd dJ_dw;
    minDerivativeCostGradient(p, s, dJ_dT, dJ_dw);
    for (int j = 0; j < p.numSegments(); ++j) {
      const double fd = richardson([&](double h) {
        MinDerivativeProblem<3> q = p;
        q.durations_s[j] += h;
        return Eigen::Matrix<double, 1, 1>(solve(q).cost);
      })(0);
      EXPECT_NEAR(dJ_dT[j], fd, kFdTol * (std::abs(fd) + dJ_dT.norm() * 1e-3)) << "T" << j;
    }
    for (int i = 0; i <= p.numSegments(); ++i) {
      for (int d = 0; d < 3; ++d) {
        const double fd = richardson([&](double h) {
          MinDerivativeProblem<3> q = p;
          q.waypoints(d, i) += h;
          return Eigen::Matrix<double, 1, 1>(solve(q).cost);
        })(0);
        EXPECT_NEAR(dJ_dw(d, i), fd, kFdTol * (std::abs(fd) + dJ_dw.norm() * 1e-3)) << "w" << i;
      }
    }
  }
}

TEST(MinDerivative, DurationSensitivityMatchesCentralDifferences) {
  std::mt19937 rng(17);
  for (int k : {2, 3, 4, 5}) {
    const MinDerivativeProblem<3> p = randomProblem<3>(6, k, rng, true, true);
    MinDerivativeWorkspace ws;
    MinDerivativeSolution<3> s;
    solveMinDerivative(p, ws, s);
    Eigen::Matrix3Xd sens;
    for (int j = 0; j < p.numSegments(); ++j) {
      minDerivativeDurationSensitivity(p, s, ws, j, sens);
      const Eigen::Matrix3Xd fd = richardson([&](double h) {
        MinDerivativeProblem<3> q = p;
        q.durations_s[j] += h;
        return solve(q).waypoint_derivatives;
      });
      EXPECT_LT((sens - fd).norm(), kFdTol * (1.0 + fd.norm())) << "k " << k << " T" << j;
    }
  }
}

TEST(MinDerivative, DurationGradientIsTheSensitivitiesWeighted) {
  // The adjoint solve against the per-duration sensitivities (themselves checked against finite
  // differences above), with boundary and interior fixed derivatives, for every order and both
  // dimensions the planner uses. Same arithmetic in another order: agreement to round-off.
  constexpr double kRoundOffTol = 1e-10;
  std::mt19937 rng(23);
  std::normal_distribution<double> weight(0.0, 1.0);
  for (int k : {2, 3, 4, 5}) {
    for (bool fixed : {false, true}) {
      const MinDerivativeProblem<3> p = randomProblem<3>(7, k, rng, true, fixed);
      MinDerivativeWorkspace ws;
      MinDerivativeSolution<3> s;
      solveMinDerivative(p, ws, s);
      const Eigen::Matrix3Xd w = Eigen::Matrix3Xd::NullaryExpr(3, k * (p.numSegments() + 1),
                                                               [&] { return weight(rng); });
      Eigen::VectorXd gradient;
      minDerivativeDurationGradient(p, s, ws, w, gradient);
      ASSERT_EQ(gradient.size(), p.numSegments());
      Eigen::Matrix3Xd sens;
      for (int l = 0; l < p.numSegments(); ++l) {
        minDerivativeDurationSensitivity(p, s, ws, l, sens);
        const double expected = w.cwiseProduct(sens).sum();
        EXPECT_NEAR(gradient[l], expected, kRoundOffTol * (1.0 + w.norm() * sens.norm()))
            << "k " << k << " fixed " << fixed << " T" << l;
      }
    }
  }
}

TEST(MinDerivative, ValidateNamesTheBrokenRule) {
  std::mt19937 rng(18);
  const MinDerivativeProblem<3> good = randomProblem<3>(4, 4, rng, false, false);
  const auto expectError = [](const MinDerivativeProblem<3>& p, const std::string& fragment) {
    try {
      p.validate();
      ADD_FAILURE() << "expected an error containing '" << fragment << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  MinDerivativeProblem<3> p = good;
  p.order = 6;
  expectError(p, "order");
  p = good;
  p.durations_s[2] = 0.0;
  expectError(p, "segment 2 duration");
  p = good;
  p.durations_s[1] = std::nan("");
  expectError(p, "segment 1 duration");
  p = good;
  p.waypoints(1, 3) = std::nan("");
  expectError(p, "finite");
  p = good;
  p.waypoints.conservativeResize(3, 3);
  expectError(p, "waypoints");
  p = good;
  p.fixed.push_back({0, 1, Eigen::Vector3d::Zero()});
  expectError(p, "interior");
  p = good;
  p.fixed.push_back({2, 4, Eigen::Vector3d::Zero()});
  expectError(p, "order 4");
}

}  // namespace
}  // namespace flemc
