#include "flemc/planners/piecewise_polynomial.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace flemc {
namespace {

// Horner evaluation in double of O(1) coefficients on O(1) times: a few ulps per operation.
constexpr double kEvalTol = 1e-12;
// Composite Simpson with 2000 panels on a degree <= 14 integrand of O(1) scale: the h^4 error term
// is below 1e-11 relative; the exact formula must agree to that.
constexpr double kQuadratureTol = 1e-10;

PiecewisePolynomial<3> randomPolynomial(int degree, int segments, std::mt19937& rng) {
  std::uniform_real_distribution<double> dur(0.3, 2.0), coef(-1.0, 1.0);
  std::vector<double> T(segments);
  for (double& t : T) t = dur(rng);
  PiecewisePolynomial<3> p(degree, T);
  for (int s = 0; s < segments; ++s) {
    auto c = p.coefficients(s);
    for (int m = 0; m <= degree; ++m) {
      for (int d = 0; d < 3; ++d) c(d, m) = coef(rng);
    }
  }
  return p;
}

// Independent derivative: differentiate the coefficient list q times, then sum c_m tau^m.
Eigen::Vector3d naiveDerivative(const PiecewisePolynomial<3>& p, int seg, double tau, int q) {
  Eigen::MatrixXd c = p.coefficients(seg);
  for (int r = 0; r < q; ++r) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(3, c.cols());
    for (int m = 1; m < c.cols(); ++m) d.col(m - 1) = m * c.col(m);
    c = d;
  }
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int m = 0; m < c.cols(); ++m) v += c.col(m) * std::pow(tau, m);
  return v;
}

TEST(PiecewisePolynomial, DerivativesMatchDifferentiatedCoefficients) {
  std::mt19937 rng(1);
  const PiecewisePolynomial<3> p = randomPolynomial(7, 5, rng);
  std::uniform_real_distribution<double> t(0.0, p.totalDuration());
  for (int trial = 0; trial < 200; ++trial) {
    const double ts = t(rng);
    const int seg = p.segmentAt(ts);
    ASSERT_GE(ts, p.startTime(seg));
    ASSERT_LE(ts, p.startTime(seg) + p.duration(seg));
    for (int q = 0; q <= 8; ++q) {
      const Eigen::Vector3d expected = naiveDerivative(p, seg, ts - p.startTime(seg), q);
      EXPECT_LT((p.evaluate(ts, q) - expected).norm(), kEvalTol * (1.0 + expected.norm()))
          << "derivative " << q;
    }
  }
}

TEST(PiecewisePolynomial, BatchSamplingEqualsPointwise) {
  std::mt19937 rng(2);
  const PiecewisePolynomial<3> p = randomPolynomial(5, 4, rng);
  std::vector<double> times;
  for (int i = -3; i <= 403; ++i) times.push_back(p.totalDuration() * i / 400.0);  // includes outside
  Eigen::Matrix3Xd out(3, times.size());
  for (int q = 0; q <= 3; ++q) {
    p.sample(times, q, out);
    for (std::size_t i = 0; i < times.size(); ++i) {
      EXPECT_EQ(out.col(static_cast<Eigen::Index>(i)), p.evaluate(times[i], q));
    }
  }
  Eigen::Matrix3Xd all(3, 4);
  p.evaluateDerivatives(0.37 * p.totalDuration(), all);
  for (int q = 0; q < 4; ++q) EXPECT_EQ(all.col(q), p.evaluate(0.37 * p.totalDuration(), q));
}

TEST(PiecewisePolynomial, SegmentLookupAtBreakpointsAndOutside) {
  const std::vector<double> T{1.0, 2.0, 0.5};
  const PiecewisePolynomial<1> p(3, T);
  EXPECT_EQ(p.segmentAt(-1.0), 0);
  EXPECT_EQ(p.segmentAt(0.0), 0);
  EXPECT_EQ(p.segmentAt(1.0), 1);
  EXPECT_EQ(p.segmentAt(2.999), 1);
  EXPECT_EQ(p.segmentAt(3.0), 2);
  EXPECT_EQ(p.segmentAt(10.0), 2);
  EXPECT_DOUBLE_EQ(p.totalDuration(), 3.5);
}

TEST(PiecewisePolynomial, CostIntegralMatchesQuadrature) {
  std::mt19937 rng(3);
  for (int degree : {3, 5, 7, 9}) {
    const PiecewisePolynomial<3> p = randomPolynomial(degree, 3, rng);
    for (int k = 0; k <= degree; ++k) {
      double quad = 0.0;
      constexpr int kPanels = 2000;
      for (int s = 0; s < p.numSegments(); ++s) {
        const double h = p.duration(s) / kPanels;
        for (int i = 0; i <= kPanels; ++i) {
          const double w = (i == 0 || i == kPanels) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
          quad += w * h / 3.0 * p.evaluateLocal(s, i * h, k).squaredNorm();
        }
      }
      EXPECT_NEAR(p.cost(k), quad, kQuadratureTol * quad) << "degree " << degree << " k " << k;
    }
  }
}

TEST(PiecewisePolynomial, RejectsBadShapes) {
  const std::vector<double> ok{1.0};
  EXPECT_THROW(PiecewisePolynomial<1>(kMaxPolynomialDegree + 1, ok), std::invalid_argument);
  const std::vector<double> zero{1.0, 0.0};
  EXPECT_THROW(PiecewisePolynomial<1>(3, zero), std::invalid_argument);
  const std::vector<double> nan{std::nan("")};
  EXPECT_THROW(PiecewisePolynomial<1>(3, nan), std::invalid_argument);
  EXPECT_THROW(PiecewisePolynomial<1>(3, std::vector<double>{}), std::invalid_argument);
}

TEST(PiecewisePolynomial, SeveralOrdersInOnePassEqualEvaluateLocalBitForBit) {
  std::mt19937 rng(7);
  for (int degree : {3, 5, 7, 9}) {
    const PiecewisePolynomial<3> p = randomPolynomial(degree, 3, rng);
    for (int seg = 0; seg < 3; ++seg) {
      for (double tau : {0.0, 0.37, 1.1}) {
        Eigen::Vector3d orders[4];
        p.evaluateLocalOrders(seg, tau, 1, orders);  // v, a, jerk, snap: what the limit search reads
        for (int q = 0; q < 4; ++q) EXPECT_EQ(orders[q], p.evaluateLocal(seg, tau, q + 1)) << q;
        Eigen::Vector3d beyond[2];
        p.evaluateLocalOrders(seg, tau, degree, beyond);  // the last order and one past the degree
        EXPECT_EQ(beyond[0], p.evaluateLocal(seg, tau, degree));
        EXPECT_EQ(beyond[1], Eigen::Vector3d::Zero());
      }
    }
  }
}

}  // namespace
}  // namespace flemc
