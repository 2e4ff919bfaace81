#include "flemc/planners/excitation_design.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "support/test_vehicles.hpp"

namespace flemc {
namespace {

/// A short manoeuvre (12 s, 10 harmonics over the four channels) so the search runs in a second.
PlanExcitationConfig shortConfig() {
  PlanExcitationConfig c;
  c.center_m = Vec3(1.0, -0.5, 1.5);
  c.yaw_rad = 0.3;
  c.duration_s = 12.0;
  c.ramp_s = 1.5;
  c.min_frequency_hz = 0.2;
  c.max_frequency_hz = 1.0;
  c.amplitude_m = Vec3(1.0, 1.0, 0.5);
  c.yaw_amplitude_rad = 1.0;
  c.information_rate_hz = 50.0;
  c.max_iterations = 3;
  return c;
}

DynamicLimits planLimits(const Vehicle& v, double max_tilt_rad = PlanLimitsConfig{}.max_tilt_rad) {
  const PlanLimitsConfig l;
  return DynamicLimits::forVehicle(v, l.max_velocity_m_s, l.max_acceleration_m_s2, max_tilt_rad,
                                   l.max_body_rate_xy_rad_s, l.max_body_rate_z_rad_s);
}

class ExcitationDesignTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    vehicle_ = new Vehicle(testing::hummingbird());
    design_ = new ExcitationDesign(designExcitation(shortConfig(), PlanOrderConfig{}, planLimits(*vehicle_), *vehicle_));
  }
  static void TearDownTestSuite() {
    delete design_;
    delete vehicle_;
  }
  static Vehicle* vehicle_;
  static ExcitationDesign* design_;
};
Vehicle* ExcitationDesignTest::vehicle_ = nullptr;
ExcitationDesign* ExcitationDesignTest::design_ = nullptr;

TEST_F(ExcitationDesignTest, RespectsEveryLimitOnADenserCheck) {
  // 53 samples per knot interval (not a multiple of the design's 20, so other points): every
  // limit within 1e-4 relative. Between two of the design's samples (spacing 2.5 ms) a peak can
  // rise by about (w dt)^2 / 8 of the value, 2e-5 for the 5 Hz content of the body rates and
  // torques (the fifth harmonic of the 1 Hz top frequency through the flat map's products).
  constexpr int kDenserSamplesPerKnot = 53;
  constexpr double kBetweenSamplesRelTol = 1e-4;
  const FeasibilityReport r =
      checkFeasibility(design_->trajectory, *vehicle_, planLimits(*vehicle_), kDenserSamplesPerKnot, kBetweenSamplesRelTol);
  EXPECT_TRUE(r.feasible) << r.violations();
  EXPECT_GE(design_->rotor_speed_margin, -kFeasibilityRelTol);
  EXPECT_TRUE(design_->feasibility.feasible);
  EXPECT_GT(design_->scale, 0.0);
  EXPECT_LE(design_->scale, 1.0);
}

TEST_F(ExcitationDesignTest, TheLimitingLimitIsReachedNotJustRespected) {
  // Scaled down only as far as needed: the named limit is within 3 % of its bound (the final
  // shrink steps by 1 %, the bisection resolves 0.06 %, the search check samples 8x coarser).
  ASSERT_LT(design_->scale, 1.0) << "the default limits should bind this request";
  double margin = design_->rotor_speed_margin;
  if (design_->limiting != "rotor_speed") {
    const LimitCheck* limiting = nullptr;
    for (const LimitCheck& c : design_->feasibility.checks) {
      if (c.name == design_->limiting) limiting = &c;
    }
    ASSERT_NE(limiting, nullptr) << design_->limiting;
    margin = limiting->margin;
  }
  EXPECT_GE(margin, -kFeasibilityRelTol) << design_->limiting;
  EXPECT_LT(margin, 0.03) << design_->limiting;
}

TEST_F(ExcitationDesignTest, StartsAndEndsAtRestAtTheHoverPoint) {
  const PlanExcitationConfig c = shortConfig();
  for (double t : {0.0, c.duration_s}) {
    const FlatOutputs y = design_->trajectory.sample(t);
    EXPECT_LT((y.r_W - c.center_m).norm(), 1e-12) << t;
    // The polynomial's boundary derivatives are imposed as zero: round-off only.
    EXPECT_LT(y.v_W.norm() + y.a_W.norm() + y.jerk_W.norm(), 1e-9) << t;
    EXPECT_NEAR(y.psi, c.yaw_rad, 1e-12) << t;
    EXPECT_LT(std::abs(y.psi_rate) + std::abs(y.psi_acc), 1e-9) << t;
  }
  EXPECT_NEAR(design_->trajectory.duration_s(), c.duration_s, 1e-9);
}

TEST_F(ExcitationDesignTest, TheSearchImprovesTheInformationOverTheFlatSpectrum) {
  EXPECT_GT(design_->gain, design_->initial_gain);
  // The reported gain is that of the trajectory returned (recomputed here).
  const PlanExcitationConfig c = shortConfig();
  InformationOptions o;
  o.rate_hz = c.information_rate_hz;
  o.specific_force_noise_m_s2 = c.specific_force_noise_m_s2;
  o.angular_acceleration_noise_rad_s2 = c.angular_acceleration_noise_rad_s2;
  EXPECT_NEAR(informationGain(fisherInformation(design_->trajectory, *vehicle_, o), design_->prior_sigma),
              design_->gain, 1e-9 * std::abs(design_->gain));
}

TEST_F(ExcitationDesignTest, ChannelsUseDisjointHarmonicsInsideTheBand) {
  const PlanExcitationConfig c = shortConfig();
  std::vector<double> all;
  for (const Multisine& m : design_->channels) {
    EXPECT_FALSE(m.frequencies_hz.empty());
    for (double f : m.frequencies_hz) {
      EXPECT_GE(f, c.min_frequency_hz - 1e-12);
      EXPECT_LE(f, c.max_frequency_hz + 1e-12);
      const double k = f * c.duration_s;
      EXPECT_NEAR(k, std::round(k), 1e-9) << "not a harmonic of 1 / duration: " << f;
      for (double g : all) EXPECT_GT(std::abs(f - g), 1e-9) << "shared frequency " << f;
    }
    all.insert(all.end(), m.frequencies_hz.begin(), m.frequencies_hz.end());
  }
}

TEST(ExcitationDesign, ATiltLimitOfHalfADegreeIsRefusedNamingIt) {
  const Vehicle v = testing::hummingbird();
  const double half_degree = 0.5 * std::numbers::pi / 180.0;
  try {
    designExcitation(shortConfig(), PlanOrderConfig{}, planLimits(v, half_degree), v);
    FAIL() << "expected ExcitationInfeasible";
  } catch (const ExcitationInfeasible& e) {
    EXPECT_NE(std::string(e.what()).find("max_tilt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("min_amplitude_fraction"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flemc
