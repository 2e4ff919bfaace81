#include "flemc/identify/flight_spread.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "flemc/identify/translational_fit.hpp"
#include "identify/synthetic_flight.hpp"

namespace flemc {
namespace {

/// Round-off of a mean and standard deviation of three O(1) numbers.
constexpr double kArithmeticTol = 1e-12;

ParameterEstimate estimate(const std::string& name, double value, double sigma, double sigma_hac) {
  ParameterEstimate p;
  p.name = name;
  p.value = value;
  p.std_dev = sigma;
  p.std_dev_hac = sigma_hac;
  return p;
}

TEST(FlightSpread, SampleStandardDeviationAndMedianSigmaOverTheFlights) {
  // Flights 1, 2, 4: mean 7/3, sample variance ((4/3)^2 + (1/3)^2 + (5/3)^2) / 2 = 7/3.
  UncertaintySummary a, b, c;
  a.parameters = {estimate("k", 1.0, 0.1, 0.3), estimate("only_b", 0.0, 0.0, 0.0)};
  a.parameters[1].fixed = true;
  b.parameters = {estimate("k", 2.0, 0.2, 0.1), estimate("only_b", 5.0, 0.5, 0.5)};
  c.parameters = {estimate("k", 4.0, 0.4, 0.2)};
  const auto s = flightToFlightSpread({&a, &b, &c, nullptr});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].name, "k");
  EXPECT_EQ(s[0].flights, 3u);
  ASSERT_EQ(s[0].values.size(), 4u);
  EXPECT_TRUE(std::isnan(s[0].values[3]));  // the flight without a fit
  EXPECT_NEAR(s[0].mean, 7.0 / 3.0, kArithmeticTol);
  EXPECT_NEAR(s[0].spread, std::sqrt(7.0 / 3.0), kArithmeticTol);
  EXPECT_NEAR(s[0].median_std_dev, 0.2, kArithmeticTol);         // of 0.1, 0.2, 0.4
  EXPECT_NEAR(s[0].median_honest_std_dev, 0.3, kArithmeticTol);  // of max(): 0.3, 0.2, 0.4
  EXPECT_NEAR(s[0].spreadOverStdDev(), std::sqrt(7.0 / 3.0) / 0.3, kArithmeticTol);
  // Fitted in one flight only: a value, no spread.
  EXPECT_EQ(s[1].name, "only_b");
  EXPECT_EQ(s[1].flights, 1u);
  EXPECT_DOUBLE_EQ(s[1].mean, 5.0);
  EXPECT_TRUE(std::isnan(s[1].spread));
}

TEST(FlightSpread, UnidentifiableValuesDoNotCountAndTheYamlSaysNan) {
  UncertaintySummary a, b;
  a.parameters = {estimate("k", 1.0, 0.1, 0.1)};
  b.parameters = {estimate("k", 9.0, 0.1, 0.1)};
  b.parameters[0].identifiable = false;
  const auto s = flightToFlightSpread({&a, &b});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].flights, 1u);
  EXPECT_DOUBLE_EQ(s[0].mean, 1.0);
  const std::string y = flightSpreadYaml(s, "  ");
  EXPECT_NE(y.find("k: {values: [1.0, .nan], flights: 1"), std::string::npos) << y;
  EXPECT_NE(y.find("spread: .nan"), std::string::npos) << y;
}

// Three flights of one vehicle with their own wind and accelerometer bias: each flight's fit
// finds its own values (within the single-fit bound), the spread of those per-flight terms is
// many single-fit sigmas, and the shared drag spreads only as far as its sigma allows.
TEST(FlightSpread, PerFlightTermsSpreadBeyondTheirSigmaSharedOnesDoNot) {
  /// Truth within this many reported sigmas (as the single-log translational tests: the
  /// issue's 3, widened for the generator's Euler discretisation).
  constexpr double kSigmaBound = 4.0;
  /// Over the default command range the vertical bias and the thrust map's linear term are
  /// not separable (correlation -0.99, named by the fit); a wider range separates them.
  constexpr double kWideCommandAmplitude = 0.2;
  const std::array<std::array<double, 4>, 3> flight{{
      // wind_x, wind_y [m/s], bias_x, bias_z [m/s^2]
      {2.0, -1.0, 0.05, 0.08},
      {-1.5, 0.5, -0.10, 0.40},
      {0.5, 2.5, 0.15, -0.25},
  }};
  std::vector<TranslationalFitResult> fits;
  std::vector<std::array<double, kNumTranslationParams>> truths;
  for (std::size_t f = 0; f < flight.size(); ++f) {
    test::SyntheticTruth truth = test::defaultTruth();
    truth.theta[kWindX] = flight[f][0];
    truth.theta[kWindY] = flight[f][1];
    truth.theta[kAccelBiasX] = flight[f][2];
    truth.theta[kAccelBiasZ] = flight[f][3];
    truth.seed = static_cast<unsigned>(f + 1);
    truth.command_amplitude = kWideCommandAmplitude;
    truth.theta[kDragZ] = 0.0;  // not fitted (windFitOptions): no unmodelled vertical drag
    const TranslationalFitOptions o = test::windFitOptions(truth);
    fits.push_back(fitTranslational(test::generateFlight(truth), o));
    truths.push_back(truth.theta);
  }
  std::vector<const UncertaintySummary*> summaries;
  for (const auto& r : fits) summaries.push_back(&r.uncertainty);
  const auto spread = flightToFlightSpread(summaries);
  auto find = [&](const char* name) -> const ParameterSpread& {
    for (const auto& s : spread) {
      if (s.name == name) return s;
    }
    ADD_FAILURE() << name << " missing";
    return spread.front();
  };
  for (int i : {kWindX, kWindY, kAccelBiasX, kAccelBiasZ}) {
    const auto ii = static_cast<std::size_t>(i);
    for (std::size_t f = 0; f < fits.size(); ++f) {
      const auto& p = fits[f].uncertainty.parameters[ii];
      ASSERT_TRUE(p.identifiable) << p.name << " " << p.note;
      EXPECT_NEAR(p.value, truths[f][ii], kSigmaBound * p.honestStdDev()) << p.name << " flight " << f;
    }
    const ParameterSpread& s = find(fits[0].uncertainty.parameters[ii].name.c_str());
    EXPECT_EQ(s.flights, 3u);
    // The truths' own sample standard deviation, which the reported spread estimates; the
    // flights differ by more than a shared value's spread may (below).
    double mean = 0.0, ss = 0.0;
    for (const auto& t : truths) mean += t[ii] / 3.0;
    for (const auto& t : truths) ss += (t[ii] - mean) * (t[ii] - mean);
    const double true_spread = std::sqrt(ss / 2.0);
    EXPECT_NEAR(s.spread, true_spread, kSigmaBound * s.median_honest_std_dev) << s.name;
    EXPECT_GT(s.spreadOverStdDev(), kSigmaBound) << s.name;
  }
  for (const char* shared : {"drag_x_per_s", "drag_y_per_s"}) {
    const ParameterSpread& s = find(shared);
    EXPECT_LT(s.spreadOverStdDev(), kSigmaBound) << s.name << " spread " << s.spread;
  }
}

}  // namespace
}  // namespace flemc
