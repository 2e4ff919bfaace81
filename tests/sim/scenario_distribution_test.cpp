// A campaign's draw of a scenario: the drawn quantities land where the simulator reads them, on
// top of the base scenario; one (seed, run) one scenario; each quantity from its own stream.
#include "flemc/sim/scenario_distribution.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flemc {
namespace {

constexpr double kExact = 1e-15;

Scenario base() {
  Scenario s;
  s.name = "base";
  s.mismatch.mass_scale = 1.1;
  s.sensors.position.latency_s = 0.002;
  s.sensors.position.noise_sigma_m = 0.002;
  s.sensors.gyro.noise_sigma_rad_s = 0.005;
  s.wind.mean_W_m_s = Vec3(1.0, 0.0, 0.0);
  return s;
}

ScenarioDistribution varied() {
  ScenarioDistribution d;
  d.mass_scale = ScalarDistribution::uniform(0.8, 1.2);
  d.unstated_latency_s = ScalarDistribution::uniform(0.0, 0.01);
  d.sensor_noise_scale = ScalarDistribution::uniform(0.5, 2.0);
  d.wind_speed_m_s = ScalarDistribution::uniform(0.0, 6.0);
  d.turbulence_intensity = ScalarDistribution::fixed(0.1);
  d.initial_position_error_m = ScalarDistribution::uniform(0.0, 0.2);
  d.com_offset_m = ScalarDistribution::uniform(0.0, 0.01);
  return d;
}

TEST(ScenarioDistribution, DrawsLandOnTopOfTheBaseScenario) {
  const Scenario b = base();
  DrawnParameters p{};
  const Scenario s = varied().draw(b, 5, 17, &p);
  EXPECT_EQ(s.name, "run_17");
  EXPECT_EQ(s.seed, campaignRunSeed(5, 17));
  EXPECT_NEAR(s.mismatch.mass_scale, 1.1 * p[0], kExact);
  EXPECT_EQ(s.mismatch.inertia_scale, 1.0);  // fixed at 1
  EXPECT_NEAR(s.sensors.position.latency_s, 0.002 + p[8], kExact);
  EXPECT_NEAR(s.sensors.attitude.latency_s, p[8], kExact);
  EXPECT_NEAR(s.sensors.position.noise_sigma_m, 0.002 * p[9], kExact);
  EXPECT_NEAR(s.sensors.gyro.noise_sigma_rad_s, 0.005 * p[9], kExact);
  const Vec3 added = s.wind.mean_W_m_s - b.wind.mean_W_m_s;
  EXPECT_NEAR(added.norm(), p[10], 1e-12);
  EXPECT_NEAR(std::atan2(added.y(), added.x()), std::remainder(p[11], 2.0 * M_PI), 1e-12);
  EXPECT_NEAR(s.wind.turbulence.intensity_m_s.x(), 0.1 * p[10], kExact);
  EXPECT_NEAR(s.wind.turbulence.intensity_m_s.z(), 0.05 * p[10], kExact);
  EXPECT_NEAR(s.initial_error.position_W_m.norm(), p[13], 1e-12);
  EXPECT_NEAR(s.mismatch.com_offset_B_m.norm(), p[6], 1e-12);
  EXPECT_EQ(s.mismatch.com_offset_B_m.z(), 0.0);
}

TEST(ScenarioDistribution, OneSeedAndRunOneScenario) {
  DrawnParameters a{}, b{}, c{};
  varied().draw(base(), 5, 3, &a);
  varied().draw(base(), 5, 3, &b);
  varied().draw(base(), 5, 4, &c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(ScenarioDistribution, WideningOneRangeLeavesTheOtherDrawsAlone) {
  ScenarioDistribution wider = varied();
  wider.wind_speed_m_s = ScalarDistribution::uniform(0.0, 12.0);
  DrawnParameters a{}, b{};
  varied().draw(base(), 9, 1, &a);
  wider.draw(base(), 9, 1, &b);
  for (int k = 0; k < kNumDrawnParameters; ++k) {
    if (ScenarioDistribution::kParameterNames[k] == "wind_speed_m_s") {
      EXPECT_NE(a[k], b[k]);
    } else {
      EXPECT_EQ(a[k], b[k]) << ScenarioDistribution::kParameterNames[k];
    }
  }
}

TEST(ScenarioDistribution, NothingVariesByDefault) {
  DrawnParameters p{};
  const Scenario s = ScenarioDistribution{}.draw(base(), 1, 0, &p);
  EXPECT_EQ(s.mismatch.mass_scale, 1.1);
  EXPECT_EQ(s.wind.mean_W_m_s, base().wind.mean_W_m_s);
  EXPECT_EQ(s.initial_error.position_W_m, Vec3::Zero());
  EXPECT_EQ(p[7], 0.0);   // no centre-of-mass direction without an offset
  EXPECT_EQ(p[11], 0.0);  // no wind direction without a wind speed
}

}  // namespace
}  // namespace flemc
