#include "flemc/identify/translational_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "identify/synthetic_6dof.hpp"
#include "identify/synthetic_flight.hpp"

namespace flemc {
namespace {

/// A true value must lie within this many reported standard deviations (the issue's +-3,
/// widened slightly for the generator's Euler discretisation error).
constexpr double kSigmaBound = 4.0;

TEST(TranslationalFit, RecoversKnownParametersFromSyntheticFlight) {
  const test::SyntheticTruth truth = test::defaultTruth();
  const IdentificationData data = test::generateFlight(truth);
  TranslationalFitOptions o;
  o.thrust_terms = {false, true, true, false};
  o.specific_force_noise_mps2 = truth.accel_noise_mps2;
  o.velocity_noise_mps = truth.velocity_noise_mps;
  const TranslationalFitResult r = fitTranslational(data, o);
  EXPECT_TRUE(r.output_error_used);
  // c1 and c2 are strongly correlated over a narrow command range: their combination (the
  // thrust at hover) is what the log determines; check it and every other parameter.
  for (int i : {kDragX, kDragY, kDragZ, kAccelBiasX, kAccelBiasY, kAccelBiasZ, kMotorTau}) {
    const auto& p = r.uncertainty.parameters[static_cast<std::size_t>(i)];
    ASSERT_TRUE(std::isfinite(p.std_dev)) << p.name;
    EXPECT_NEAR(p.value, truth.theta[static_cast<std::size_t>(i)], kSigmaBound * p.std_dev) << p.name;
  }
  constexpr double kRelTolDrag = 0.05;  // 5 % on drag, 10 % on the lag (issue: 10 %)
  EXPECT_NEAR(r.theta[kDragX], truth.theta[kDragX], kRelTolDrag * truth.theta[kDragX]);
  EXPECT_NEAR(r.theta[kMotorTau], truth.theta[kMotorTau], 0.1 * truth.theta[kMotorTau]);
  const double u = 0.6;  // per-rotor thrust at a typical command, fitted vs true [m/s^2]
  const double fit_thrust = r.theta[kThrustC1] * u + r.theta[kThrustC2] * u * u;
  const double true_thrust = truth.theta[kThrustC1] * u + truth.theta[kThrustC2] * u * u;
  constexpr double kRelTolThrust = 0.01;  // issue: k_f/m within 1 %
  EXPECT_NEAR(fit_thrust, true_thrust, kRelTolThrust * true_thrust);
}

TEST(TranslationalFit, RankDeficientDesignIsNamed) {
  // A per-rotor constant c0 and the accelerometer z bias both add a constant to f_Bz: the log
  // cannot separate them, whatever the excitation.
  const test::SyntheticTruth truth = test::defaultTruth();
  const IdentificationData data = test::generateFlight(truth);
  TranslationalFitOptions o;
  o.thrust_terms = {true, true, true, false};
  o.output_error = false;
  o.motor_lag = false;
  o.motor_tau_initial_s = truth.theta[kMotorTau];
  const TranslationalFitResult r = fitTranslational(data, o);
  const auto* c0 = r.uncertainty.find("thrust_c0_mps2");
  const auto* bz = r.uncertainty.find("accel_bias_z_mps2");
  const auto* dx = r.uncertainty.find("drag_x_per_s");
  ASSERT_TRUE(c0 && bz && dx);
  EXPECT_FALSE(c0->identifiable);
  EXPECT_FALSE(bz->identifiable);
  EXPECT_TRUE(std::isnan(c0->std_dev));
  EXPECT_TRUE(dx->identifiable);
  EXPECT_TRUE(std::isfinite(dx->std_dev));
  bool named = false;
  for (const auto& w : r.uncertainty.warnings) {
    named = named || (w.find("thrust_c0_mps2") != std::string::npos &&
                      w.find("accel_bias_z_mps2") != std::string::npos);
  }
  EXPECT_TRUE(named);
}

TEST(TranslationalFit, CovarianceMatchesMonteCarloSpread) {
  // Small case: equation error only, known lag, known noise; the reported standard deviation
  // of drag_x and accel_bias_x must match the spread of estimates over independent noise.
  constexpr int kRuns = 16;
  // With 16 runs the sample standard deviation is within ~+-35 % of the truth at 95 %.
  constexpr double kRatioTol = 0.45;
  test::SyntheticTruth truth = test::defaultTruth();
  truth.duration_s = 4.0;
  truth.sample_rate_hz = 50.0;
  truth.substeps = 4;
  truth.velocity_noise_mps = 0.0;  // equation error treats velocity as exact
  TranslationalFitOptions o;
  o.thrust_terms = {false, true, true, false};
  o.output_error = false;
  o.motor_lag = false;
  o.motor_tau_initial_s = truth.theta[kMotorTau];
  o.loss = RobustLoss::kNone;
  o.specific_force_noise_mps2 = truth.accel_noise_mps2;
  o.uncertainty.scale_by_residual_variance = false;
  for (int index : {kDragX, kAccelBiasX}) {
    double sum = 0.0, sum2 = 0.0, reported = 0.0;
    for (int run = 0; run < kRuns; ++run) {
      truth.seed = 100u + static_cast<unsigned>(run);
      const TranslationalFitResult r = fitTranslational(test::generateFlight(truth), o);
      const double v = r.theta[static_cast<std::size_t>(index)];
      sum += v;
      sum2 += v * v;
      reported += r.uncertainty.parameters[static_cast<std::size_t>(index)].std_dev / kRuns;
    }
    const double mean = sum / kRuns;
    const double spread = std::sqrt((sum2 - kRuns * mean * mean) / (kRuns - 1));
    EXPECT_NEAR(spread / reported, 1.0, kRatioTol) << translationParamName(index);
  }
}

}  // namespace
}  // namespace flemc

namespace flemc {
namespace {

TEST(TranslationalFit, ConstantWindSeparatedFromBiasByHeadingChanges) {
  test::SyntheticTruth truth = test::defaultTruth();
  truth.theta[kWindX] = 2.0;
  truth.theta[kWindY] = -1.0;
  const IdentificationData data = test::generateFlight(truth);
  const TranslationalFitOptions o = test::windFitOptions(truth);
  const TranslationalFitResult r = fitTranslational(data, o);
  for (int i : {kWindX, kWindY}) {
    const auto& p = r.uncertainty.parameters[static_cast<std::size_t>(i)];
    ASSERT_TRUE(p.identifiable) << p.name << " " << p.note;
    EXPECT_NEAR(p.value, truth.theta[static_cast<std::size_t>(i)], kSigmaBound * p.std_dev) << p.name;
    EXPECT_NEAR(p.value, truth.theta[static_cast<std::size_t>(i)], 0.1 * std::abs(truth.theta[static_cast<std::size_t>(i)])) << p.name;
  }
}

}  // namespace
}  // namespace flemc

namespace flemc {
namespace {

// Output error on a flight with rotor lag (30 / 50 ms against 5 ms steps): with the fitted lag
// the rotor speeds between samples follow the command, and k_f/m lands inside the issue's
// +-3 sigma (the two-sample mean put it at +0.03 %, 16 sigma, on a simulate log).
TEST(TranslationalFit, OutputErrorFollowsTheRotorLagBetweenSamples) {
  test::Synthetic6Dof truth;
  const IdentificationData data = test::generate6Dof(truth);
  TranslationalFitOptions o;
  o.specific_force_noise_mps2 = truth.accel_noise_mps2;
  o.velocity_noise_mps = truth.velocity_noise_mps;
  o.rotor_lag = fitMotorLag(data, MotorLagFitOptions{});
  const TranslationalFitResult r = fitTranslational(data, o);
  ASSERT_TRUE(r.output_error_used);
  const double kf_over_m = truth.vehicle.thrust_coefficient / truth.vehicle.mass_kg;
  const double sigma = r.uncertainty.parameters[kThrustC2].std_dev /
                       (r.constants.input_scale * r.constants.input_scale);
  constexpr double kIssueSigmaBound = 3.0;
  EXPECT_NEAR(r.thrustCoefficientPerMass(), kf_over_m, kIssueSigmaBound * sigma);
  EXPECT_NEAR(r.thrustCoefficientPerMass(), kf_over_m, 0.001 * kf_over_m);
}

}  // namespace
}  // namespace flemc
