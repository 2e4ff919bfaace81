// EMC channel design and run-time predictor: placed eigenvalues, block structure, sample gaps,
// convergence on noise-free data and exact tracking when truth = embedded model.
#include "flemc/control/emc_channel.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "control/emc_test_support.hpp"

namespace flemc {
namespace {

/// The requirement for placed eigenvalues. Closed-loop matrices are compared in
/// normalised coordinates (D A D^-1, an exact similarity) where their entries are O(1); in
/// physical units they span T^-3..T^3 and the eigenvalue solver's backward error would be
/// relative to the largest entry (~1e8 at T = 2 ms).
constexpr double kEigenvalueTolerance = 1e-9;

struct Case {
  int chain_order;
  DisturbanceOrder disturbance;
  std::vector<int> measured;
};

std::vector<Case> allCases() {
  std::vector<Case> cases;
  for (DisturbanceOrder d : {DisturbanceOrder::kRandomWalk, DisturbanceOrder::kRandomDrift}) {
    cases.push_back({4, d, {0}});
    cases.push_back({4, d, {0, 2}});
    cases.push_back({4, d, {0, 2, 3}});
    cases.push_back({2, d, {0}});
    cases.push_back({2, d, {0, 1}});
  }
  return cases;
}

EmbeddedModelSpec specOf(const Case& c, double step_s) {
  EmbeddedModelSpec spec;
  spec.chain_order = c.chain_order;
  spec.disturbance_order = c.disturbance;
  spec.measured = MeasuredDerivatives::of(c.measured);
  spec.step_s = step_s;
  return spec;
}

/// Distinct, well separated eigenvalues: a root's sensitivity to round-off in the matrix is
/// 1 / |p'(root)|, so clustered roots (typical designs) cannot be recovered to 1e-9 from any
/// floating-point matrix; for those the characteristic polynomial is checked instead.
const std::array<double, 4> kControl{0.6, 0.95, 0.75, 0.85};
const std::array<double, 6> kPredictor{0.3, 0.8, 0.5, 0.97, 0.65, 0.9};
/// A typical clustered design (all gamma in [0.03, 0.2]).
const std::array<double, 6> kClusteredPredictor{0.8, 0.88, 0.92, 0.95, 0.83, 0.97};
/// Cayley-Hamilton residual of O(1) matrices: products of up to 6 factors with entries <= ~2,
/// after up to 64 steps of rounding in the period matrix.
constexpr double kResidualTolerance = 1e-10;

Eigen::MatrixXd normalised(const EmcMatrix& M, const EmcVector& scale) {
  return scale.asDiagonal() * M * scale.cwiseInverse().asDiagonal();
}

TEST(EmcChannelDesign, ControlAndPredictorEigenvaluesAreThePlacedOnes) {
  for (double T : {0.002, 0.01}) {
    for (const Case& c : allCases()) {
      const EmbeddedModelSpec spec = specOf(c, T);
      const int n = c.chain_order;
      const int N = n + stateCount(c.disturbance);
      const EmcChannelDesign design(spec, std::span(kControl.data(), n),
                                    std::span(kPredictor.data(), N));
      const EmbeddedModel& m = design.model();
      SCOPED_TRACE(::testing::Message() << "n " << n << " N " << N << " p " << m.num_outputs);
      const EmcMatrix A_cl = m.A.topLeftCorner(n, n) - m.B.head(n) * design.stateFeedback();
      testing::expectRealEigenvalues(normalised(A_cl, m.scale.head(n)),
                                     std::span(kControl.data(), n), kEigenvalueTolerance);
      const EmcMatrix E_cl = m.A - design.predictorGain(1) * m.C;
      testing::expectRealEigenvalues(normalised(E_cl, m.scale), std::span(kPredictor.data(), N),
                                     kEigenvalueTolerance);
      const EmcChannelDesign clustered(spec, std::span(kControl.data(), n),
                                       std::span(kClusteredPredictor.data(), N));
      const EmcMatrix C_cl = m.A - clustered.predictorGain(1) * m.C;
      EXPECT_LT(testing::characteristicResidual(normalised(C_cl, m.scale),
                                                std::span(kClusteredPredictor.data(), N)),
                kResidualTolerance);
    }
  }
}

TEST(EmcChannelDesign, GainsAreBlockTriangular) {
  const EmcChannelDesign design(specOf({4, DisturbanceOrder::kRandomDrift, {0, 2, 3}}, 0.002),
                                kControl, kPredictor);
  const EmcGainMatrix& L = design.predictorGain(1);
  // Output 0 (position) corrects r, v; output 1 (acceleration) a; output 2 (jerk) s, d, d_rate.
  const std::array<std::array<bool, 3>, 6> nonzero{{{true, false, false},
                                                    {true, false, false},
                                                    {false, true, false},
                                                    {false, false, true},
                                                    {false, false, true},
                                                    {false, false, true}}};
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(L(i, j) != 0.0, nonzero[i][j]) << "L(" << i << "," << j << ")";
    }
  }
  EXPECT_EQ(design.blockBegin(1), 2);
  EXPECT_EQ(design.blockEnd(1), 3);
  EXPECT_EQ(design.blockEnd(2), 6);
}

TEST(EmcChannelDesign, SlowSamplesGetThePoweredEigenvaluesOverOnePeriod) {
  // All outputs sampled every M steps: the error evolves as A^(M-1) (A - L_M C) per period.
  for (int M : {2, 5, 20, kMaxSampleGap}) {
    for (const Case& c : allCases()) {
      const int n = c.chain_order;
      const int N = n + stateCount(c.disturbance);
      const EmcChannelDesign design(specOf(c, 0.002), std::span(kControl.data(), n),
                                    std::span(kPredictor.data(), N));
      const EmbeddedModel& m = design.model();
      // Normalised and further scaled by diag(M^k) so that A^M has O(1) entries.
      Eigen::VectorXd scale = m.scale;
      for (int k = 0; k < N; ++k) scale(k) *= std::pow(M, k);
      Eigen::MatrixXd A_power = Eigen::MatrixXd::Identity(N, N);
      for (int k = 1; k < M; ++k) A_power = A_power * Eigen::MatrixXd(m.A);
      const Eigen::MatrixXd period =
          A_power * (Eigen::MatrixXd(m.A) - Eigen::MatrixXd(design.predictorGain(M) * m.C));
      std::vector<double> powered;
      for (int k = 0; k < N; ++k) powered.push_back(std::pow(kPredictor[k], M));
      SCOPED_TRACE(::testing::Message() << "M " << M << " n " << n << " p " << m.num_outputs);
      const Eigen::MatrixXd scaled =
          scale.asDiagonal() * period * scale.cwiseInverse().asDiagonal();
      // High powers cluster the roots near 0 (0.3^20 ~ 3e-11): eigenvalues only for short gaps.
      if (M <= 5) testing::expectRealEigenvalues(scaled, powered, kEigenvalueTolerance);
      EXPECT_LT(testing::characteristicResidual(scaled, powered), kResidualTolerance);
    }
  }
}

/// The embedded model with a known disturbance state as the plant.
struct LinearPlant {
  const EmbeddedModel& model;
  EmcVector x;
  void step(double w) { x = model.A * x + model.B * w; }
  EmcOutputVector outputs() const { return model.C * x; }
};

TEST(EmcChannel, PredictorConvergesOnNoiseFreeData) {
  // The initial errors (0.5 m, 0.8 m/s^4, 5 m/s^5) decay like 0.97^k (0.97^1500 ~ 1e-20); what
  // is left is round-off in the O(1) output differentiated k times by the predictor: about
  // kRoundOff * (gamma_max / T)^k for the k-th state, gamma_max = 0.2 the fastest predictor pole.
  constexpr double kRoundOff = 1e-13;
  constexpr double kStep = 0.002;
  const double fastest_rate = (1.0 - 0.8) / kStep;
  for (int position_period : {1, 5}) {
    for (const Case& c : allCases()) {
      const int n = c.chain_order;
      const int N = n + stateCount(c.disturbance);
      const EmcChannelDesign design(specOf(c, kStep), std::span(kControl.data(), n),
                                    std::span(kClusteredPredictor.data(), N));
      LinearPlant plant{design.model(), EmcVector::Zero(N)};
      plant.x(0) = 0.5;
      plant.x(n) = 0.8;                      // disturbance, constant or drifting:
      if (N == n + 2) plant.x(n + 1) = 5.0;  // its rate (stopped half way: bounded states)
      EmcChannel channel;
      channel.reset(design, EmcVector::Zero(N));
      for (int i = 0; i < 3000; ++i) {
        // Closed loop around the plant, a sinusoidal reference on the output.
        EmcVector x_ref = EmcVector::Zero(n);
        x_ref(0) = 0.3 * std::sin(0.01 * i);
        const double w = channel.control(design, x_ref, 0.0);
        FreshSamples fresh{};
        for (int j = 0; j < design.model().num_outputs; ++j) {
          fresh[j] = j > 0 || i % position_period == 0;
        }
        channel.predict(design, w, plant.outputs(), fresh);
        if (N == n + 2 && i == 1500) plant.x(n + 1) = 0.0;
        plant.step(w);
      }
      SCOPED_TRACE(::testing::Message()
                   << "n " << n << " N " << N << " p " << design.model().num_outputs << " period "
                   << position_period);
      for (int k = 0; k < N; ++k) {
        EXPECT_NEAR(channel.state()(k), plant.x(k), kRoundOff * std::pow(fastest_rate, k))
            << "state " << k;
      }
    }
  }
}

TEST(EmcChannel, TracksExactlyWhenTruthIsTheEmbeddedModel) {
  // Reference generated by the chain itself with its feed-forward command; plant = embedded
  // model without disturbance, predictor started on the truth: the tracking error is round-off
  // (a few ulps of the O(1) reference per step, accumulated over 2000 steps).
  constexpr double kExactTolerance = 1e-12;
  for (const Case& c : allCases()) {
    const int n = c.chain_order;
    const int N = n + stateCount(c.disturbance);
    const EmcChannelDesign design(specOf(c, 0.002), std::span(kControl.data(), n),
                                  std::span(kPredictor.data(), N));
    const EmbeddedModel& m = design.model();
    EmcVector x_ref = EmcVector::Zero(n);
    x_ref(0) = 1.0;
    LinearPlant plant{m, EmcVector::Zero(N)};
    plant.x.head(n) = x_ref;
    EmcChannel channel;
    channel.reset(design, plant.x);
    double worst = 0.0;
    FreshSamples fresh{};
    fresh.fill(true);
    for (int i = 0; i < 2000; ++i) {
      const double u_ref = std::cos(0.02 * i);
      const double w = channel.control(design, x_ref, u_ref);
      channel.predict(design, w, plant.outputs(), fresh);
      plant.step(w);
      x_ref = m.A.topLeftCorner(n, n) * x_ref + m.B.head(n) * u_ref;
      worst = std::max(worst, (plant.x.head(n) - x_ref).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, kExactTolerance) << "n " << n << " N " << N;
  }
}

TEST(EmcChannel, DelayedPredictorIsTheUndelayedOnePredictedForward) {
  // Independent computation of the documented latency compensation (emc_channel.hpp), with
  // dense matrices of the model: a delay-free predictor fed every output's sample D steps after
  // it describes (D the largest delay; the first D steps: the first command, no sample), then
  // predicted forward over the last D commands. Different delays per output, a slow position
  // sensor (gaps, so the scheduled gains are exercised) and an arbitrary command sequence.
  // Both are the same arithmetic in a different order: agreement to round-off, relative to
  // the state's size (states are O(1) up to O(T^-3) for the high derivatives).
  constexpr double kRoundOffRelative = 1e-9;
  constexpr double kStep = 0.002;
  constexpr int kSteps = 600;
  constexpr int kPositionPeriod = 3;
  for (const Case& c : allCases()) {
    for (const std::array<int, 4>& delays :
         {std::array<int, 4>{4, 0, 0, 0}, std::array<int, 4>{2, 5, 1, 0},
          std::array<int, 4>{0, 3, 3, 0}, std::array<int, 4>{7, 7, 7, 7}}) {
      const int n = c.chain_order;
      const int N = n + stateCount(c.disturbance);
      EmbeddedModelSpec spec = specOf(c, kStep);
      const int p = spec.measured.count;
      int D = 0;
      for (int j = 0; j < p; ++j) {
        spec.delay_steps[j] = delays[j];
        D = std::max(D, delays[j]);
      }
      const EmcChannelDesign design(spec, std::span(kControl.data(), n),
                                    std::span(kPredictor.data(), N));
      const EmbeddedModel& m = design.model();
      const Eigen::MatrixXd A = m.A;
      const Eigen::VectorXd B = m.B;
      // What the outputs describe at step k, and whether output j is sampled then.
      const auto y = [&](int j, int k) { return std::sin(0.013 * k + j) * (1.0 + j); };
      const auto sampled = [&](int j, int k) { return j > 0 || k % kPositionPeriod == 0; };
      const auto w = [&](int k) { return 0.5 * std::cos(0.021 * std::max(k, 0)) + 0.1; };

      EmcChannel channel;
      EmcVector x0 = EmcVector::Zero(N);
      x0(0) = 0.2;
      channel.reset(design, x0);
      Eigen::VectorXd x_ref = x0;  // the delay-free predictor, D steps behind
      std::array<int, kMaxEmcOutputs> since{};
      double worst = 0.0;
      for (int i = 0; i < kSteps; ++i) {
        // The channel receives, at step i, output j's sample taken at i - delay_j.
        EmcOutputVector y_in(p);
        FreshSamples fresh{};
        for (int j = 0; j < p; ++j) {
          const int k = i - delays[j];
          fresh[j] = k >= 0 && sampled(j, k);
          y_in(j) = fresh[j] ? y(j, k) : 0.0;
        }
        channel.predict(design, w(i), y_in, fresh);
        // The reference: step i processes what describes i - D.
        Eigen::VectorXd correction = Eigen::VectorXd::Zero(N);
        for (int j = 0; j < p; ++j) {
          ++since[j];
          const int k = i - D;
          if (k < 0 || !sampled(j, k)) continue;
          const double innovation = y(j, k) - x_ref(m.spec.measured.index[j]);
          correction += Eigen::VectorXd(design.predictorGain(since[j]).col(j)) * innovation;
          since[j] = 0;
        }
        x_ref = A * x_ref + B * w(i - D) + correction;
        Eigen::VectorXd predicted = x_ref;
        for (int k = i - D + 1; k <= i; ++k) predicted = A * predicted + B * w(k);
        for (int s = 0; s < N; ++s) {
          worst = std::max(worst, std::abs(channel.state()(s) - predicted(s)) /
                                      std::max(1.0, std::abs(predicted(s))));
        }
      }
      EXPECT_LT(worst, kRoundOffRelative)
          << "n " << n << " N " << N << " p " << p << " delays " << delays[0] << delays[1]
          << delays[2];
    }
  }
}

TEST(EmcChannel, CompensatedLatencyConvergesLikeNoLatency) {
  // Closed loop around the embedded model itself with every output D steps late: with the
  // compensation the loop is the delay-free one with the predictor D steps behind, so the
  // initial errors decay as designed and the state converges to round-off like the
  // delay-free loop (PredictorConvergesOnNoiseFreeData's bound).
  constexpr double kRoundOff = 1e-13;
  constexpr double kStep = 0.002;
  constexpr int kDelay = 6;
  const double fastest_rate = (1.0 - 0.8) / kStep;
  for (const Case& c : allCases()) {
    const int n = c.chain_order;
    const int N = n + stateCount(c.disturbance);
    EmbeddedModelSpec spec = specOf(c, kStep);
    for (int j = 0; j < spec.measured.count; ++j) spec.delay_steps[j] = kDelay;
    const EmcChannelDesign design(spec, std::span(kControl.data(), n),
                                  std::span(kClusteredPredictor.data(), N));
    LinearPlant plant{design.model(), EmcVector::Zero(N)};
    plant.x(0) = 0.5;
    plant.x(n) = 0.8;
    std::vector<EmcOutputVector> outputs;
    EmcChannel channel;
    channel.reset(design, EmcVector::Zero(N));
    for (int i = 0; i < 3000; ++i) {
      EmcVector x_ref = EmcVector::Zero(n);
      x_ref(0) = 0.3 * std::sin(0.01 * i);
      const double w = channel.control(design, x_ref, 0.0);
      outputs.push_back(plant.outputs());
      FreshSamples fresh{};
      for (int j = 0; j < design.model().num_outputs; ++j) fresh[j] = i >= kDelay;
      channel.predict(design, w, outputs[std::max(i - kDelay, 0)], fresh);
      plant.step(w);
    }
    SCOPED_TRACE(::testing::Message() << "n " << n << " N " << N);
    for (int k = 0; k < N; ++k) {
      EXPECT_NEAR(channel.state()(k), plant.x(k), kRoundOff * std::pow(fastest_rate, k))
          << "state " << k;
    }
  }
}

}  // namespace
}  // namespace flemc
