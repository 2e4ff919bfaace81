// Joint translational fit of several flights of one vehicle: shared thrust map, drag and lag,
// per-flight wind, accelerometer bias, battery gain and thrust scale (flight 3: 5 % less).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "flemc/identify/translational_fit.hpp"
#include "identify/synthetic_flight.hpp"

namespace flemc {
namespace {

/// A true value must lie within this many reported standard deviations (the single-log
/// translational tests' bound: the 3, widened for the generator's Euler error).
constexpr double kSigmaBound = 4.0;
/// Single-log targets (translational_fit_test.cpp): drag within 5 %, thrust at a typical
/// command within 1 %.
constexpr double kRelTolDrag = 0.05;
constexpr double kRelTolThrust = 0.01;
constexpr double kTypicalCommand = 0.6;
/// Mean of the generator's linear battery sag (16.4 V to 14.8 V): the reference voltage the
/// per-flight battery gains are referred to, as the joint fit pools it.
constexpr double kBatteryRefV = 15.6;
/// Over the default command range the vertical bias and the thrust map's linear term are not
/// separable (correlation -0.99, named by the fit) and the error of one leaks into the battery
/// gain; a wider command range separates them.
constexpr double kWideCommandAmplitude = 0.2;

struct FlightTerms {
  double wind_x, wind_y;              // [m/s]
  double bias_x, bias_y, bias_z;      // [m/s^2]
  double battery_gain;                // [1/V]
  double thrust_scale = 1.0;          // thrust map relative to flight 1's
};

test::SyntheticTruth flightTruth(const FlightTerms& f, unsigned seed) {
  test::SyntheticTruth t = test::defaultTruth();
  t.theta[kWindX] = f.wind_x;
  t.theta[kWindY] = f.wind_y;
  t.theta[kAccelBiasX] = f.bias_x;
  t.theta[kAccelBiasY] = f.bias_y;
  t.theta[kAccelBiasZ] = f.bias_z;
  t.theta[kBatteryGain] = f.battery_gain;
  for (int k = kThrustC0; k <= kThrustC3; ++k) t.theta[static_cast<std::size_t>(k)] *= f.thrust_scale;
  t.constants.battery_ref_V = kBatteryRefV;
  t.seed = seed;
  t.command_amplitude = kWideCommandAmplitude;
  t.theta[kDragZ] = 0.0;  // vertical drag is not fitted (options): none in the truth either
  return t;
}

TranslationalFitOptions options(const test::SyntheticTruth& truth) {
  TranslationalFitOptions o;
  o.thrust_terms = {false, true, true, false};
  o.wind = true;
  o.battery_scaling = true;
  o.drag = {true, true, false};  // vertical wind needs vertical drag; keep the horizontal case
  o.specific_force_noise_mps2 = truth.accel_noise_mps2;
  o.velocity_noise_mps = truth.velocity_noise_mps;
  o.output_error = false;
  o.motor_lag = false;
  o.motor_tau_initial_s = truth.theta[kMotorTau];
  return o;
}

double thrustAt(const std::array<double, kNumTranslationParams>& th, double u) {
  return th[kThrustC1] * u + th[kThrustC2] * u * u;
}

/// RMS over the samples of the difference between a fit's specific force and the truth's
/// (noise-free: how far the fitted model is from the true one on this flight).
double modelError(const IdentificationData& d, const TranslationalFitResult& fit, const TranslationalFitResult& truth) {
  const auto a = predictSpecificForce(d, fit);
  const auto b = predictSpecificForce(d, truth);
  double ss = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) ss += (a[i] - b[i]).squaredNorm();
  return std::sqrt(ss / static_cast<double>(a.size()));
}

TEST(JointTranslationalFit, SharedVehicleAndEachFlightsOwnWindBiasAndBattery) {
  const std::array<FlightTerms, 3> terms{{
      {2.0, -1.0, 0.05, -0.03, 0.08, 0.05},
      {-1.5, 0.5, -0.10, 0.06, 0.20, 0.12},
      {0.5, 2.5, 0.15, 0.00, -0.05, 0.02, 0.95},
  }};
  std::vector<test::SyntheticTruth> truths;
  std::vector<IdentificationData> data;
  for (std::size_t f = 0; f < terms.size(); ++f) {
    truths.push_back(flightTruth(terms[f], static_cast<unsigned>(f + 1)));
    data.push_back(test::generateFlight(truths.back()));
  }
  std::vector<const IdentificationData*> logs;
  for (const auto& d : data) logs.push_back(&d);
  const JointTranslationalFitResult r = fitTranslationalJoint(logs, options(truths.front()));
  ASSERT_EQ(r.flights.size(), 3u);
  ASSERT_EQ(r.single.size(), 3u);
  const auto& truth = truths.front().theta;

  // Shared: within the single-log targets and the joint sigma.
  for (int i : {kDragX, kDragY}) {
    const auto& p = r.shared.uncertainty.parameters[static_cast<std::size_t>(i)];
    ASSERT_TRUE(p.identifiable) << p.name;
    EXPECT_NEAR(p.value, truth[static_cast<std::size_t>(i)], kRelTolDrag * truth[static_cast<std::size_t>(i)]) << p.name;
    EXPECT_NEAR(p.value, truth[static_cast<std::size_t>(i)], kSigmaBound * p.honestStdDev()) << p.name;
  }
  EXPECT_NEAR(thrustAt(r.shared.theta, kTypicalCommand), thrustAt(truth, kTypicalCommand),
              kRelTolThrust * thrustAt(truth, kTypicalCommand));
  for (int i : kPerFlightTranslationParams) {
    EXPECT_TRUE(r.shared.uncertainty.parameters[static_cast<std::size_t>(i)].fixed);
  }

  // Per flight: its own terms within their sigma.
  for (std::size_t f = 0; f < terms.size(); ++f) {
    for (const auto& p : r.flights[f].uncertainty.parameters) {
      if (p.fixed) continue;  // wind_z: not fitted without vertical drag
      ASSERT_TRUE(p.identifiable) << p.name << " flight " << f << " " << p.note;
      if (p.name == kThrustScaleName) {
        EXPECT_NEAR(p.value, terms[f].thrust_scale, kSigmaBound * p.honestStdDev()) << "flight " << f;
        std::printf("flight %zu %-22s true %8.4f joint %8.4f +- %.4f\n", f + 1, p.name.c_str(),
                    terms[f].thrust_scale, p.value, p.honestStdDev());
        continue;
      }
      int index = -1;
      for (int k = 0; k < kNumTranslationParams; ++k) {
        if (translationParamName(k) == p.name) index = k;
      }
      ASSERT_GE(index, 0) << p.name;
      EXPECT_NEAR(p.value, truths[f].theta[static_cast<std::size_t>(index)], kSigmaBound * p.honestStdDev())
          << p.name << " flight " << f;
      std::printf("flight %zu %-22s true %8.4f joint %8.4f +- %.4f single %8.4f\n", f + 1, p.name.c_str(),
                  truths[f].theta[static_cast<std::size_t>(index)], p.value, p.honestStdDev(),
                  r.single[f].theta[static_cast<std::size_t>(index)]);
    }
  }

  // A held-out flight (its own terms, here the true ones): the joint vehicle is closer to the
  // true model than the single-flight vehicles are on average.
  const test::SyntheticTruth held = flightTruth({-0.5, -2.0, -0.05, 0.1, 0.1, 0.08}, 7);
  const IdentificationData held_data = test::generateFlight(held);
  TranslationalFitResult true_model;
  true_model.theta = held.theta;
  true_model.constants = held.constants;
  true_model.source = SpecificForceSource::kBody;
  auto withHeldTerms = [&](TranslationalFitResult fit) {
    for (int k : kPerFlightTranslationParams) fit.theta[static_cast<std::size_t>(k)] = held.theta[static_cast<std::size_t>(k)];
    fit.constants.battery_ref_V = kBatteryRefV;
    return fit;
  };
  const double joint_error = modelError(held_data, withHeldTerms(r.shared), true_model);
  // Against the single fits of the flights with the held-out flight's thrust map (flight 3's
  // own fit describes a 5 % weaker vehicle).
  double single_error = 0.0;
  int same_map = 0;
  for (std::size_t f = 0; f < terms.size(); ++f) {
    if (terms[f].thrust_scale != 1.0) continue;
    single_error += modelError(held_data, withHeldTerms(r.single[f]), true_model);
    ++same_map;
  }
  single_error /= same_map;
  std::printf("held-out flight model error: joint %.5f, single-flight mean %.5f m/s^2\n", joint_error, single_error);
  EXPECT_LT(joint_error, single_error);
  for (int i : {kDragX, kDragY}) {
    double single_sigma = 0.0;
    for (const auto& s : r.single) single_sigma += s.uncertainty.parameters[static_cast<std::size_t>(i)].std_dev / 3.0;
    EXPECT_LT(r.shared.uncertainty.parameters[static_cast<std::size_t>(i)].std_dev, single_sigma);
  }
}

// The multiple-shooting output error with the motor lag fitted: each flight's windows carry
// the shared block and the flight's own.
TEST(JointTranslationalFit, OutputErrorSharesTheLagAndDrag) {
  const std::array<FlightTerms, 2> terms{{
      {2.0, -1.0, 0.05, -0.03, 0.08, 0.05},
      {-1.5, 0.5, -0.10, 0.06, 0.20, 0.12},
  }};
  std::vector<IdentificationData> data;
  std::vector<test::SyntheticTruth> truths;
  for (std::size_t f = 0; f < terms.size(); ++f) {
    truths.push_back(flightTruth(terms[f], static_cast<unsigned>(f + 11)));
    data.push_back(test::generateFlight(truths.back()));
  }
  TranslationalFitOptions o = options(truths.front());
  o.output_error = true;
  o.motor_lag = true;
  const JointTranslationalFitResult r = fitTranslationalJoint({&data[0], &data[1]}, o);
  EXPECT_TRUE(r.shared.output_error_used);
  const auto& truth = truths.front().theta;
  for (int i : {kDragX, kDragY, kMotorTau}) {
    const auto& p = r.shared.uncertainty.parameters[static_cast<std::size_t>(i)];
    ASSERT_TRUE(p.identifiable) << p.name;
    EXPECT_NEAR(p.value, truth[static_cast<std::size_t>(i)], kSigmaBound * p.honestStdDev()) << p.name;
  }
  EXPECT_NEAR(r.shared.theta[kDragX], truth[kDragX], kRelTolDrag * truth[kDragX]);
  for (std::size_t f = 0; f < terms.size(); ++f) {
    for (int i : {kWindX, kWindY, kBatteryGain}) {
      const ParameterEstimate* p = r.flights[f].uncertainty.find(std::string(translationParamName(i)));
      ASSERT_NE(p, nullptr);
      EXPECT_NEAR(p->value, truths[f].theta[static_cast<std::size_t>(i)], kSigmaBound * p->honestStdDev())
          << p->name << " flight " << f;
    }
  }
}

TEST(JointTranslationalFit, NoLogIsRefused) {
  EXPECT_THROW(fitTranslationalJoint({}, TranslationalFitOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
