// EMC channel design and run-time predictor: placed eigenvalues, block structure, sample gaps,
// convergence on noise-free data and exact tracking when truth = embedded model.
#include "flemc/core/emc_channel.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "core/emc_test_support.hpp"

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
      const EmcMatrix A_cl =
          m.A.topLeftCorner(n, n) - m.B.head(n) * design.stateFeedback();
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
      const Eigen::MatrixXd scaled = scale.asDiagonal() * period * scale.cwiseInverse().asDiagonal();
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
      plant.x(n) = 0.8;                        // disturbance, constant or drifting:
      if (N == n + 2) plant.x(n + 1) = 5.0;    // its rate (stopped half way: bounded states)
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
      SCOPED_TRACE(::testing::Message() << "n " << n << " N " << N << " p "
                                        << design.model().num_outputs << " period "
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

}  // namespace
}  // namespace flemc
