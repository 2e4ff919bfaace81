// The linear stability check: separation principle on the nominal loop, powered eigenvalues with
// slow sensors, and agreement with a simulation of the run-time channel on a perturbed plant.
#include "flemc/control/emc_stability.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <vector>

namespace flemc {
namespace {

/// Separation on the nominal loop: its eigenvalues are the placed ones; computed in normalised
/// coordinates where the solver is accurate to ~1e-13 for these distinct eigenvalues.
constexpr double kEigenvalueTolerance = 1e-9;

/// Well separated (see emc_channel_test.cpp), with the control and predictor sets interleaved.
const std::array<double, 4> kControl{0.6, 0.95, 0.72, 0.85};
const std::array<double, 6> kPredictor{0.3, 0.8, 0.5, 0.97, 0.65, 0.9};

EmcChannelDesign positionDesign(std::vector<int> measured, DisturbanceOrder order) {
  EmbeddedModelSpec spec;
  spec.disturbance_order = order;
  spec.measured = MeasuredDerivatives::of(measured);
  return EmcChannelDesign(spec, kControl, std::span(kPredictor.data(), 4 + stateCount(order)));
}

void expectEigenvalueSet(const Eigen::VectorXcd& actual, std::vector<double> expected) {
  ASSERT_EQ(actual.size(), static_cast<Eigen::Index>(expected.size()));
  std::vector<double> re;
  for (const auto& z : actual) {
    EXPECT_NEAR(z.imag(), 0.0, kEigenvalueTolerance);
    re.push_back(z.real());
  }
  std::sort(re.begin(), re.end());
  std::sort(expected.begin(), expected.end());
  for (size_t k = 0; k < re.size(); ++k) EXPECT_NEAR(re[k], expected[k], kEigenvalueTolerance);
}

TEST(ChannelStability, NominalLoopHasThePlacedEigenvalues) {
  const EmcChannelDesign design = positionDesign({0, 2}, DisturbanceOrder::kRandomDrift);
  const ChannelStability s = checkChannelStability(design, {});
  std::vector<double> expected(kControl.begin(), kControl.end());
  expected.insert(expected.end(), kPredictor.begin(), kPredictor.end());
  expectEigenvalueSet(s.monodromy_eigenvalues, expected);
  EXPECT_NEAR(s.spectral_radius, 0.97, kEigenvalueTolerance);
}

TEST(ChannelStability, SlowPositionSensorGivesPoweredEigenvaluesOverTheCommonPeriod) {
  const EmcChannelDesign design = positionDesign({0, 2, 3}, DisturbanceOrder::kRandomWalk);
  ChannelLoopConditions conditions;
  conditions.sample_rate_hz[0] = 100.0;  // every 5 steps at 500 Hz
  const ChannelStability s = checkChannelStability(design, conditions);
  EXPECT_EQ(s.period_steps, 5);
  std::vector<double> expected;
  for (double l : kControl) expected.push_back(std::pow(l, 5));
  for (int k = 0; k < 5; ++k) expected.push_back(std::pow(kPredictor[k], 5));
  expectEigenvalueSet(s.monodromy_eigenvalues, expected);
}

/// Simulates the run-time EmcChannel on the perturbed plant the check models (gain, lag,
/// delay) and returns the per-step growth rate of the state over a late window.
double simulatedGrowthRate(const EmcChannelDesign& design, const ChannelLoopConditions& c,
                           int window_start, int steps) {
  const EmbeddedModel& m = design.model();
  const int n = m.chain_order;
  const double T = m.spec.step_s;
  const bool lag = c.actuator_time_constant_s > 0.0;
  // The plant integrated in continuous time with RK4 sub-steps (independent of the check's
  // exact ZOH): chain x^(n) = gain u_a, tau du_a/dt = w - u_a (u_a = w without lag).
  constexpr int kSubsteps = 20;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n + 1);  // [chain; u_a]
  x(0) = 1e-3;
  const auto rate = [&](const Eigen::VectorXd& s, double w) {
    Eigen::VectorXd ds = Eigen::VectorXd::Zero(n + 1);
    for (int k = 0; k + 1 < n; ++k) ds(k) = s(k + 1);
    ds(n - 1) = c.plant_gain * (lag ? s(n) : w);
    if (lag) ds(n) = (w - s(n)) / c.actuator_time_constant_s;
    return ds;
  };
  std::array<std::deque<double>, kMaxEmcOutputs> delayed;
  EmcChannel channel;
  channel.reset(design, EmcVector::Zero(m.num_states));
  const EmcVector zero_ref = EmcVector::Zero(m.controlledStates());
  double norm_start = 0.0;
  for (int i = 0; i < steps; ++i) {
    if (i == window_start) norm_start = x.norm() + channel.state().norm();
    EmcOutputVector y_measured(m.num_outputs);
    FreshSamples fresh{};
    for (int j = 0; j < m.num_outputs; ++j) {
      delayed[j].push_back(x(m.spec.measured.index[j]));
      y_measured(j) = delayed[j].front();
      if (static_cast<int>(delayed[j].size()) > c.delay_steps[j]) delayed[j].pop_front();
      // A sample instant k / rate in (t_(i-1), t_i] (the check's rule, written out here).
      const double ratio = std::min(1.0, c.sample_rate_hz[j] * T);
      fresh[j] = i == 0 || std::floor(i * ratio + 1e-9) > std::floor((i - 1) * ratio + 1e-9);
    }
    const double w = channel.control(design, zero_ref, 0.0);
    channel.predict(design, w, y_measured, fresh);
    const double h = T / kSubsteps;
    for (int k = 0; k < kSubsteps; ++k) {
      const Eigen::VectorXd k1 = rate(x, w), k2 = rate(x + 0.5 * h * k1, w),
                            k3 = rate(x + 0.5 * h * k2, w), k4 = rate(x + h * k3, w);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  const double norm_end = x.norm() + channel.state().norm();
  return std::pow(norm_end / norm_start, 1.0 / (steps - window_start));
}

TEST(ChannelStability, SpectralRadiusMatchesTheSimulatedRunTimeChannel) {
  // An unstable perturbation (large gain, lag, delay, slow position) and a stable one: the growth
  // rate of a simulation converges to the spectral radius like (|lambda_2|/|lambda_1|)^k times a
  // polynomial in k; over the windows below the estimate is within ~1e-3 (the unstable run is
  // kept short enough not to overflow).
  constexpr double kRateTolerance = 2e-3;
  const EmcChannelDesign design = positionDesign({0, 2}, DisturbanceOrder::kRandomWalk);
  std::vector<ChannelLoopConditions> cases(2);
  cases[0].plant_gain = 2.5;
  cases[0].actuator_time_constant_s = 0.02;
  cases[0].delay_steps = {3, 1, 0, 0};
  cases[0].sample_rate_hz[0] = 200.0;  // gaps 3, 2, 3, 2, ... at 500 Hz
  cases[1].plant_gain = 0.7;
  cases[1].delay_steps = {1, 1, 0, 0};
  cases[1].sample_rate_hz[1] = 125.0;  // every 4 steps
  const std::array<std::array<int, 2>, 2> windows{{{1000, 1500}, {2000, 3000}}};
  for (size_t k = 0; k < cases.size(); ++k) {
    const double rho = checkChannelStability(design, cases[k]).spectral_radius;
    EXPECT_NEAR(simulatedGrowthRate(design, cases[k], windows[k][0], windows[k][1]), rho,
                kRateTolerance)
        << "gain " << cases[k].plant_gain;
  }
  EXPECT_GT(checkChannelStability(design, cases[0]).spectral_radius, 1.0);
  EXPECT_LT(checkChannelStability(design, cases[1]).spectral_radius, 1.0);
}

TEST(ChannelStability, LagInTheModelAndThePlantGivesThePlacedEigenvalues) {
  // Separation with the lag state: the plant's lag equals the model's, so the loop's eigenvalues
  // are the control law's (the chain's and the lag's) and the predictor's.
  constexpr double kTau = 0.03;
  const double T = 0.002;
  const double lag_pole = std::exp(-T / kTau);
  EmbeddedModelSpec spec;
  spec.measured = MeasuredDerivatives::of(std::vector<int>{0, 2});
  spec.actuator_time_constant_s = kTau;
  const std::array<double, 5> control{0.6, 0.95, 0.72, 0.85, lag_pole};
  const std::array<double, 6> predictor{0.3, 0.8, 0.5, 0.97, lag_pole, 0.9};
  const EmcChannelDesign design(spec, control, predictor);
  ChannelLoopConditions conditions;
  conditions.actuator_time_constant_s = kTau;
  std::vector<double> expected(control.begin(), control.end());
  expected.insert(expected.end(), predictor.begin(), predictor.end());
  // The lag pole appears twice in each set: a double eigenvalue, resolved to ~sqrt(eps).
  const ChannelStability s = checkChannelStability(design, conditions);
  ASSERT_EQ(s.monodromy_eigenvalues.size(), static_cast<Eigen::Index>(expected.size()));
  std::vector<double> re;
  for (const auto& z : s.monodromy_eigenvalues) re.push_back(std::abs(z));
  std::sort(re.begin(), re.end());
  std::sort(expected.begin(), expected.end());
  // A double eigenvalue moves by ~sqrt(eps x its conditioning) under round-off (measured
  // 1.6e-6), not by eps.
  constexpr double kRepeatedEigenvalueTolerance = 1e-5;
  for (size_t k = 0; k < re.size(); ++k) EXPECT_NEAR(re[k], expected[k], kRepeatedEigenvalueTolerance);
  // And the run-time channel on a simulated plant with twice the lag grows as the check says.
  ChannelLoopConditions slower = conditions;
  slower.actuator_time_constant_s = 2.0 * kTau;
  EXPECT_NEAR(simulatedGrowthRate(design, slower, 2000, 3000),
              checkChannelStability(design, slower).spectral_radius, 2e-3);
}

TEST(ChannelStability, ActuatorLagErodesTheMargin) {
  const EmcChannelDesign design = positionDesign({0}, DisturbanceOrder::kRandomWalk);
  ChannelLoopConditions lagged;
  lagged.actuator_time_constant_s = 0.05;
  EXPECT_GT(checkChannelStability(design, lagged).spectral_radius,
            checkChannelStability(design, {}).spectral_radius);
}

TEST(ChannelStability, BadConditionsNameTheRule) {
  const EmcChannelDesign design = positionDesign({0}, DisturbanceOrder::kRandomWalk);
  ChannelLoopConditions c;
  c.plant_gain = 0.0;
  EXPECT_THROW(
      {
        try {
          checkChannelStability(design, c);
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "channel loop conditions: plant gain must be positive");
          throw;
        }
      },
      std::invalid_argument);
}

}  // namespace
}  // namespace flemc
