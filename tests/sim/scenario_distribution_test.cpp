// A campaign's draw of a scenario: the drawn quantities land where the simulator reads them, on
// top of the base scenario; one (seed, run) one scenario; each quantity from its own stream.
#include "flemc/sim/scenario_distribution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include "flemc/schema/error.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "flemc/sim/scenario_reference.hpp"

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

TEST(ScenarioDistribution, ReferenceSharesDrawTheReferenceAndLeaveTheOtherDrawsAlone) {
  // 4000 runs: a share's binomial sigma is <= 0.8 %; 4 sigma is a 1-in-30000 false alarm.
  constexpr int kRuns = 4000;
  constexpr double kShareTol = 0.032;
  ScenarioDistribution mixed = varied();
  mixed.figure_eight_share = 0.3;
  mixed.hover_share = 0.2;
  mixed.figure_eight_amplitude_m = ScalarDistribution::uniform(0.5, 2.0);
  mixed.figure_eight_period_s = ScalarDistribution::uniform(6.0, 12.0);
  const auto column = [](std::string_view name) {
    for (int k = 0; k < kNumDrawnParameters; ++k) {
      if (ScenarioDistribution::kParameterNames[k] == name) return k;
    }
    return -1;
  };
  const int kind = column("reference_kind"), amplitude = column("figure_eight_amplitude_m"),
            period = column("figure_eight_period_s");
  ASSERT_GE(std::min({kind, amplitude, period}), 0);
  int eights = 0, hovers = 0;
  for (int run = 0; run < kRuns; ++run) {
    DrawnParameters with{}, without{};
    const Scenario s = mixed.draw(base(), 11, static_cast<std::uint64_t>(run), &with);
    varied().draw(base(), 11, static_cast<std::uint64_t>(run), &without);
    for (int k = 0; k < kind; ++k) ASSERT_EQ(with[k], without[k]) << ScenarioDistribution::kParameterNames[k];
    EXPECT_EQ(static_cast<int>(with[kind]), static_cast<int>(s.reference_override.kind));
    if (s.reference_override.kind == ReferenceKind::kFigureEight) {
      ++eights;
      EXPECT_EQ(s.reference_override.figure_eight_amplitude_m, with[amplitude]);
      EXPECT_GE(with[amplitude], 0.5);
      EXPECT_LE(with[amplitude], 2.0);
      EXPECT_GE(with[period], 6.0);
      EXPECT_LE(with[period], 12.0);
    } else {
      hovers += s.reference_override.kind == ReferenceKind::kHover ? 1 : 0;
      EXPECT_EQ(with[amplitude], 0.0);  // no size where no figure-eight is flown
      EXPECT_EQ(with[period], 0.0);
    }
  }
  EXPECT_NEAR(eights / static_cast<double>(kRuns), 0.3, kShareTol);
  EXPECT_NEAR(hovers / static_cast<double>(kRuns), 0.2, kShareTol);
}

TEST(ScenarioDistribution, ReferenceSharesAboveOneAreRejectedByName) {
  ScenarioDistribution d;
  d.figure_eight_share = 0.7;
  d.hover_share = 0.4;
  try {
    d.check(CheckContext("campaign.uncertainty", nullptr));
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("hover_share"), std::string::npos) << e.what();
  }
}

TEST(ScenarioReference, ReplacementsStartWhereTheReferenceStartsAndLastAsLong) {
  const HoverReference configured(Vec3(1.0, 2.0, 1.5), 0.4, 12.0);
  Scenario s;
  EXPECT_EQ(&ScenarioReference(s, configured).get(), &configured);
  s.reference_override.kind = ReferenceKind::kFigureEight;
  s.reference_override.figure_eight_amplitude_m = 1.5;
  s.reference_override.figure_eight_period_s = 8.0;
  const ScenarioReference eight(s, configured);
  const FlatOutputs start = eight.get().sample(0.0);
  EXPECT_EQ(start.r_W, configured.sample(0.0).r_W);
  EXPECT_EQ(start.psi, 0.4);
  EXPECT_EQ(eight.get().duration_s(), 12.0);
  // Half a lap later: back through the centre; a quarter lap: at the end of the long axis.
  EXPECT_NEAR((eight.get().sample(4.0).r_W - start.r_W).norm(), 0.0, 1e-12);
  EXPECT_NEAR(eight.get().sample(2.0).r_W.x() - start.r_W.x(), 1.5, 1e-12);
  s.reference_override.kind = ReferenceKind::kHover;
  const ScenarioReference hover(s, configured);
  EXPECT_EQ(hover.get().sample(7.0).r_W, configured.sample(0.0).r_W);
  EXPECT_EQ(hover.get().sample(7.0).v_W, Vec3::Zero());
}

}  // namespace
}  // namespace flemc
