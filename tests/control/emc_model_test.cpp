// The embedded model: ZOH of integrator chains against the matrix exponential (an independent
// computation: Eigen's unsupported MatrixFunctions, Pade approximation with scaling and squaring).
#include "flemc/control/emc_model.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <unsupported/Eigen/MatrixFunctions>

namespace flemc {
namespace {

/// expm's Pade(13) with scaling and squaring is accurate to a few ulps times the norm of the
/// matrix; entries here are <= O(1) after the step choices below.
constexpr double kExpmTolerance = 1e-12;

/// exp([[S, e_n], [0, 0]] T) = [[A, B], [0, 1]] for the chain x^(n) = u with u held over T.
void expectChainMatchesExponential(int order, double step_s) {
  Eigen::MatrixXd generator = Eigen::MatrixXd::Zero(order + 1, order + 1);
  for (int i = 0; i < order; ++i) generator(i, i + 1) = 1.0;
  const Eigen::MatrixXd expected = (generator * step_s).exp();
  const DiscreteChain chain = zohIntegratorChain(order, step_s);
  const double scale = std::max(1.0, expected.cwiseAbs().maxCoeff());
  for (int i = 0; i < order; ++i) {
    for (int j = 0; j < order; ++j) {
      EXPECT_NEAR(chain.A(i, j), expected(i, j), kExpmTolerance * scale)
          << "order " << order << " T " << step_s << " A(" << i << "," << j << ")";
    }
    EXPECT_NEAR(chain.B(i), expected(i, order), kExpmTolerance * scale)
        << "order " << order << " T " << step_s << " B(" << i << ")";
  }
}

TEST(ZohIntegratorChain, MatchesMatrixExponential) {
  for (int order = 1; order <= kMaxEmcStates; ++order) {
    for (double step_s : {0.002, 0.1, 1.3}) expectChainMatchesExponential(order, step_s);
  }
}

TEST(DisturbanceDynamics, RandomWalkAndDrift) {
  const double T = 0.01;
  const EmcMatrix walk = disturbanceDynamics(DisturbanceOrder::kRandomWalk, T);
  ASSERT_EQ(walk.rows(), 1);
  EXPECT_EQ(walk(0, 0), 1.0);
  const EmcMatrix drift = disturbanceDynamics(DisturbanceOrder::kRandomDrift, T);
  ASSERT_EQ(drift.rows(), 2);
  EXPECT_EQ(drift(0, 0), 1.0);
  EXPECT_EQ(drift(0, 1), T);
  EXPECT_EQ(drift(1, 0), 0.0);
  EXPECT_EQ(drift(1, 1), 1.0);
}

TEST(EmbeddedModel, OneStepIsTheExactSolutionWithCommandAndDisturbanceHeld) {
  // x^(n) = v + d with v and d constant over the step: the exact solution is the exponential of
  // the chain augmented with the constant input; the disturbance chain advances on its own.
  const double T = 0.02;
  for (int n : {2, 4}) {
    for (DisturbanceOrder order : {DisturbanceOrder::kRandomWalk, DisturbanceOrder::kRandomDrift}) {
      EmbeddedModelSpec spec;
      spec.chain_order = n;
      spec.disturbance_order = order;
      spec.step_s = T;
      const EmbeddedModel model = makeEmbeddedModel(spec);
      const int N = model.num_states;
      ASSERT_EQ(N, n + stateCount(order));
      EmcVector x(N);
      for (int k = 0; k < N; ++k) x(k) = 0.3 * (k + 1) - 0.7 * k * k;
      const double v = -1.7;
      const EmcVector next = model.A * x + model.B * v;

      Eigen::MatrixXd generator = Eigen::MatrixXd::Zero(n + 1, n + 1);
      for (int i = 0; i < n; ++i) generator(i, i + 1) = 1.0;
      Eigen::VectorXd start(n + 1);
      start.head(n) = x.head(n);
      start(n) = v + x(n);
      const Eigen::VectorXd expected = (generator * T).exp() * start;
      for (int i = 0; i < n; ++i) EXPECT_NEAR(next(i), expected(i), kExpmTolerance);
      if (order == DisturbanceOrder::kRandomWalk) {
        EXPECT_EQ(next(n), x(n));
      } else {
        EXPECT_NEAR(next(n), x(n) + T * x(n + 1), kExpmTolerance);
        EXPECT_EQ(next(n + 1), x(n + 1));
      }
    }
  }
}

TEST(ZohDiscretise, MatchesMatrixExponentialOfTheAugmentedGenerator) {
  // Random dense systems of every size, with norms from small to large (many squarings).
  std::srand(7);
  for (int N = 1; N <= kMaxEmcStates; ++N) {
    for (double step_s : {0.002, 0.3, 4.0}) {
      const EmcMatrix A = EmcMatrix::Random(N, N);
      const EmcVector B = EmcVector::Random(N);
      Eigen::MatrixXd generator = Eigen::MatrixXd::Zero(N + 1, N + 1);
      generator.topLeftCorner(N, N) = A;
      generator.topRightCorner(N, 1) = B;
      const Eigen::MatrixXd expected = (generator * step_s).exp();
      const DiscreteChain zoh = zohDiscretise(A, B, step_s);
      const double scale = std::max(1.0, expected.cwiseAbs().maxCoeff());
      EXPECT_LT((zoh.A - expected.topLeftCorner(N, N)).cwiseAbs().maxCoeff(),
                kExpmTolerance * scale)
          << "N " << N << " T " << step_s;
      EXPECT_LT((zoh.B - expected.topRightCorner(N, 1)).cwiseAbs().maxCoeff(),
                kExpmTolerance * scale)
          << "N " << N << " T " << step_s;
    }
  }
}

TEST(EmbeddedModel, WithLagOneStepIsTheExactSolutionOfChainLagAndDisturbance) {
  // x^(n) = q + d, tau dq/dt = v - q, d constant (random walk) or ramping (drift): integrated
  // over one step with RK4 at a fine sub-step, an independent computation.
  const double T = 0.02;
  const double tau = 0.035;
  for (int n : {2, 4}) {
    for (DisturbanceOrder order : {DisturbanceOrder::kRandomWalk, DisturbanceOrder::kRandomDrift}) {
      EmbeddedModelSpec spec;
      spec.chain_order = n;
      spec.disturbance_order = order;
      spec.step_s = T;
      spec.actuator_time_constant_s = tau;
      const EmbeddedModel model = makeEmbeddedModel(spec);
      const int N = model.num_states;
      ASSERT_EQ(N, n + 1 + stateCount(order));
      ASSERT_EQ(model.disturbanceIndex(), n + 1);
      EmcVector x(N);
      for (int k = 0; k < N; ++k) x(k) = 0.3 * (k + 1) - 0.7 * k * k;
      const double v = -1.7;
      const EmcVector next = model.A * x + model.B * v;
      const auto rate = [&](const Eigen::VectorXd& s) {
        Eigen::VectorXd ds = Eigen::VectorXd::Zero(N);
        for (int k = 0; k + 1 < n; ++k) ds(k) = s(k + 1);
        ds(n - 1) = s(n) + s(n + 1);
        ds(n) = (v - s(n)) / tau;
        if (order == DisturbanceOrder::kRandomDrift) ds(n + 1) = s(n + 2);
        return ds;
      };
      Eigen::VectorXd s = x;
      constexpr int kSubsteps = 2000;
      const double h = T / kSubsteps;
      for (int k = 0; k < kSubsteps; ++k) {
        const Eigen::VectorXd k1 = rate(s), k2 = rate(s + 0.5 * h * k1),
                              k3 = rate(s + 0.5 * h * k2), k4 = rate(s + h * k3);
        s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      }
      // RK4 with h = 1e-5 s: truncation ~ (h / tau)^4 per step, far below this.
      constexpr double kRk4Tolerance = 1e-11;
      for (int k = 0; k < N; ++k) EXPECT_NEAR(next(k), s(k), kRk4Tolerance) << "state " << k;
      // Scale: chain T^k, then q and d T^n, d's rate T^(n+1).
      EXPECT_DOUBLE_EQ(model.scale(n), std::pow(T, n));
      EXPECT_DOUBLE_EQ(model.scale(n + 1), std::pow(T, n));
    }
  }
}

TEST(EmbeddedModel, OutputsSelectTheMeasuredDerivativesAndScaleIsPowersOfT) {
  EmbeddedModelSpec spec;
  spec.measured = MeasuredDerivatives::of(std::array{0, 2, 3});
  spec.disturbance_order = DisturbanceOrder::kRandomDrift;
  spec.step_s = 0.5;
  const EmbeddedModel model = makeEmbeddedModel(spec);
  ASSERT_EQ(model.num_outputs, 3);
  EmcVector x(model.num_states);
  for (int k = 0; k < model.num_states; ++k) x(k) = 10.0 + k;
  const EmcOutputVector y = model.C * x;
  EXPECT_EQ(y(0), x(0));
  EXPECT_EQ(y(1), x(2));
  EXPECT_EQ(y(2), x(3));
  for (int k = 0; k < model.num_states; ++k) EXPECT_DOUBLE_EQ(model.scale(k), std::pow(0.5, k));
}

TEST(EmbeddedModelSpec, NamesTheBrokenRule) {
  EmbeddedModelSpec spec;
  EXPECT_EQ(spec.violatedRule(), nullptr);
  spec.measured = MeasuredDerivatives::of(std::array{2});
  EXPECT_STREQ(spec.violatedRule(), "the channel output (chain derivative 0) must be measured");
  spec.measured = MeasuredDerivatives::of(std::array{0, 3, 2});
  EXPECT_STREQ(spec.violatedRule(),
               "measured derivatives must be ascending and below the chain order");
  spec.measured = MeasuredDerivatives::of(std::array{0});
  spec.step_s = 0.0;
  EXPECT_STREQ(spec.violatedRule(), "step must be positive");
  spec.step_s = 0.002;
  spec.actuator_time_constant_s = -0.01;
  EXPECT_STREQ(spec.violatedRule(), "actuator time constant must be non-negative (0: no lag)");
  spec.actuator_time_constant_s = 0.0;
  spec.chain_order = 5;
  EXPECT_STREQ(spec.violatedRule(), "chain order must be in [1, 4]");
}

}  // namespace
}  // namespace flemc
