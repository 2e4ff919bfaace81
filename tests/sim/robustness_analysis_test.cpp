// The robustness analysis against independent computations: the margins are where the linear
// check crosses radius 1 (bisection checked from both sides), the delay margin is where the
// closed-loop simulation of the real controller on the nonlinear truth goes unstable (within
// 20 %), the gain margin agrees with a simulated thrust-coefficient error, and the uncertainty
// grid and the map visit what they say.
#include "flemc/sim/robustness_analysis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "flemc/control/fl_emc_controller.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "flemc/sim/robustness_report.hpp"
#include "flemc/sim/simulation_log.hpp"

namespace flemc {
namespace {

/// The simulated loop must agree with the reported margin within this fraction of it (the
/// issue's target; the check linearises the FL loop and the rotors' speed-squared lag).
constexpr double kSimulationAgreement = 0.2;

Scenario quietScenario(double duration_s) {
  Scenario s;
  s.name = "quiet";
  s.duration_s = duration_s;
  s.initial_error.position_W_m = Vec3(0.02, -0.02, 0.02);
  return s;
}

/// Simulates FL-EMC (default gains) on the hummingbird with every sensor `extra_latency_s`
/// later than the defaults, and returns the ratio of the tracking error's envelope (position
/// and heading) over the last two seconds to the one over the two before (growing: > 1).
double errorGrowth(double extra_latency_s, double thrust_coefficient_scale = 1.0) {
  const Vehicle v;
  Scenario s = quietScenario(14.0);
  s.sensors.position.latency_s += extra_latency_s;
  s.sensors.attitude.latency_s += extra_latency_s;
  s.sensors.gyro.latency_s += extra_latency_s;
  s.sensors.accelerometer.latency_s += extra_latency_s;
  s.mismatch.thrust_coefficient_scale = thrust_coefficient_scale;
  s.divergence_position_error_m = 50.0;  // let the oscillation grow instead of stopping
  FlEmcController controller(FlEmcOptions{}, v, s.controller_rate_hz);
  ClosedLoopSimulator sim(v, s);
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, s.duration_s);
  SimulationLog log;
  const SimulationResult r = sim.run(controller, reference, &log);
  if (r.metrics.diverged) return std::numeric_limits<double>::infinity();
  const auto envelope = [&](double from_s, double to_s) {
    double peak = 0.0;
    for (const SimulationLogRow& row : log.rows) {
      const double t = row[kLogT];
      const Vec3 error(row[kLogPx] - row[kLogPxRef], row[kLogPy] - row[kLogPyRef],
                       row[kLogPz] - row[kLogPzRef]);
      // Heading error (small angles: the z-y-x yaw of q_WB is the report's psi to first order),
      // in metres at a 1 m lever so that either loop's growth shows.
      const double yaw = std::atan2(
          2.0 * (row[kLogQw] * row[kLogQz] + row[kLogQx] * row[kLogQy]),
          1.0 - 2.0 * (row[kLogQy] * row[kLogQy] + row[kLogQz] * row[kLogQz]));
      const double yaw_error = std::remainder(yaw - row[kLogYawRef], 2.0 * std::numbers::pi);
      if (t >= from_s && t < to_s) peak = std::max(peak, error.norm() + std::abs(yaw_error));
    }
    return peak;
  };
  return envelope(12.0, 14.0) / envelope(10.0, 12.0);
}

TEST(RobustnessAnalysis, DelayMarginIsWhereTheSimulatedLoopGoesUnstable) {
  const Vehicle v;
  const Scenario s = quietScenario(1.0);
  const FlEmcDesign design(FlEmcOptions{}, s.controller_rate_hz, vehicleRotorTimeConstant(v));
  const FlEmcMargins margins = flEmcMargins(design, nominalAnalysisConditions(s, v));
  ASSERT_TRUE(margins.stable());
  const double margin = margins.delay_margin_s;
  ASSERT_TRUE(std::isfinite(margin));
  EXPECT_GT(margin, 0.005);
  EXPECT_LT(errorGrowth((1.0 - kSimulationAgreement) * margin), 1.0);
  EXPECT_GT(errorGrowth((1.0 + kSimulationAgreement) * margin), 1.0);
}

TEST(RobustnessAnalysis, MarginsAreTheCrossingsOfTheLinearCheck) {
  const Vehicle v;
  const Scenario s = quietScenario(1.0);
  const FlEmcDesign design(FlEmcOptions{}, s.controller_rate_hz, vehicleRotorTimeConstant(v));
  const FlEmcLoopConditions nominal = nominalAnalysisConditions(s, v);
  const FlEmcMargins margins = flEmcMargins(design, nominal);
  constexpr double kSide = 1e-3;  // relative step to either side of a crossing
  for (int g = 0; g < kNumChannelGroups; ++g) {
    const auto group = static_cast<ChannelGroup>(g);
    const ChannelMargins& m = margins.group[g];
    SCOPED_TRACE(describe(group));
    ASSERT_TRUE(std::isfinite(m.gain_margin_upper));
    FlEmcLoopConditions c = nominal;
    c.plant_gain[g] = nominal.plant_gain[g] * m.gain_margin_upper * (1.0 - kSide);
    EXPECT_LT(checkFlEmcGroupStability(design, c, group), 1.0);
    c.plant_gain[g] = nominal.plant_gain[g] * m.gain_margin_upper * (1.0 + kSide);
    EXPECT_GE(checkFlEmcGroupStability(design, c, group), 1.0);
    c = nominal;
    c.plant_phase_rad = m.phase_margin_rad * (1.0 - kSide);
    EXPECT_LT(checkFlEmcGroupStability(design, c, group), 1.0);
    c.plant_phase_rad = m.phase_margin_rad * (1.0 + kSide);
    EXPECT_GE(checkFlEmcGroupStability(design, c, group), 1.0);
    // A real loop: the phase margin is the same for -phi (complex-conjugate loop).
    c.plant_phase_rad = -m.phase_margin_rad * (1.0 + kSide);
    EXPECT_GE(checkFlEmcGroupStability(design, c, group), 1.0);
    c = nominal;
    c.extra_latency_s = m.delay_margin_s * (1.0 + kSide);
    EXPECT_GE(checkFlEmcGroupStability(design, c, group), 1.0);
  }
}

TEST(RobustnessAnalysis, GainMarginAgreesWithASimulatedThrustCoefficientError) {
  // k_f scales every group's gain; the vertical group's upper gain margin in k_f: the simulated
  // hover holds below it and grows above it.
  const Vehicle v;
  const Scenario s = quietScenario(1.0);
  const FlEmcDesign design(FlEmcOptions{}, s.controller_rate_hz, vehicleRotorTimeConstant(v));
  const FlEmcLoopConditions nominal = nominalAnalysisConditions(s, v);
  // Smallest k_f scale > 1 at which some group goes unstable, found on the uncertainty map.
  UncertaintySet set;
  set.thrust_coefficient_scale = {1.0, 4.0};
  set.mass_scale = set.inertia_scale = {0.99, 1.01};
  StabilityMapOptions map{UncertaintyAxis::kThrustCoefficientScale, UncertaintyAxis::kMassScale,
                          121};
  double crossing = 0.0;
  for (const StabilityMapCell& cell : stabilityMap(design, nominal, set, map)) {
    if (std::abs(cell.y - 1.0) < 1e-12 && cell.worst_spectral_radius >= 1.0 && crossing == 0.0) {
      crossing = cell.x;
    }
  }
  ASSERT_GT(crossing, 1.0) << "no k_f crossing below 4";
  EXPECT_LT(errorGrowth(0.0, 1.0 + (1.0 - kSimulationAgreement) * (crossing - 1.0)), 1.0);
  EXPECT_GT(errorGrowth(0.0, crossing * (1.0 + kSimulationAgreement)), 1.0);
}

TEST(RobustnessAnalysis, UncertaintyGridCountsEveryPointPerGroupAndFindsTheWorst) {
  const Vehicle v;
  const Scenario s = quietScenario(1.0);
  const FlEmcDesign design(FlEmcOptions{}, s.controller_rate_hz, vehicleRotorTimeConstant(v));
  const FlEmcLoopConditions nominal = nominalAnalysisConditions(s, v);
  UncertaintySet set;
  set.points = 3;
  const UncertaintyResult r = checkUncertaintySet(design, nominal, set);
  EXPECT_EQ(r.points, 243);  // 3^5
  // The unstable points per group, independently: each point of the same grid (ends and
  // middle of every axis), each group alone.
  std::array<int, kNumChannelGroups> expected{};
  int expected_any = 0;
  const auto axisValues = [&](UncertaintyAxis axis) {
    const UncertainRange& range = set.range(axis);
    return std::array<double, 3>{range.lower, 0.5 * (range.lower + range.upper), range.upper};
  };
  for (double m : axisValues(UncertaintyAxis::kMassScale))
    for (double j : axisValues(UncertaintyAxis::kInertiaScale))
      for (double lag : axisValues(UncertaintyAxis::kRotorLagScale))
        for (double late : axisValues(UncertaintyAxis::kUnstatedLatency))
          for (double kf : axisValues(UncertaintyAxis::kThrustCoefficientScale)) {
            const FlEmcLoopConditions c = conditionsAt(nominal, {m, j, lag, late, kf});
            bool any = false;
            for (int g = 0; g < kNumChannelGroups; ++g) {
              if (checkFlEmcGroupStability(design, c, static_cast<ChannelGroup>(g)) >= 1.0) {
                ++expected[g];
                any = true;
              }
            }
            expected_any += any ? 1 : 0;
          }
  EXPECT_EQ(r.unstable_points, expected_any);
  for (int g = 0; g < kNumChannelGroups; ++g) {
    EXPECT_EQ(r.unstable_points_per_group[g], expected[g]) << "group " << g;
  }
  // The default design breaks on this set (long lag and 20 ms of latency with a light or
  // low-inertia truth) in the position groups and in yaw, so the counts are not all zero.
  EXPECT_GT(r.unstable_points_per_group[static_cast<int>(ChannelGroup::kHorizontal)], 0);
  EXPECT_GT(r.unstable_points_per_group[static_cast<int>(ChannelGroup::kYaw)], 0);
  // The worst point's own check gives the reported radius.
  EXPECT_DOUBLE_EQ(checkFlEmcStability(design, conditionsAt(nominal, r.worst_point))
                       .worst_spectral_radius,
                   r.worst_spectral_radius);
  // A set of one point is the nominal loop.
  UncertaintySet one;
  one.mass_scale = one.inertia_scale = one.rotor_lag_scale = one.thrust_coefficient_scale = {1, 1};
  one.unstated_latency_s = {0, 0};
  const UncertaintyResult nominal_only = checkUncertaintySet(design, nominal, one);
  EXPECT_EQ(nominal_only.points, 1);
  EXPECT_DOUBLE_EQ(nominal_only.worst_spectral_radius,
                   checkFlEmcStability(design, nominal).worst_spectral_radius);
}

TEST(RobustnessReport, MarginsLineAndCsvCarryTheNumbers) {
  FlEmcMargins m;
  for (ChannelMargins& g : m.group) {
    g = ChannelMargins{0.99, 2.0, 0.5, std::numbers::pi / 4.0, 0.02};  // upper, lower
  }
  m.group[2].gain_margin_upper = std::numeric_limits<double>::infinity();
  m.delay_margin_s = 0.02;
  EXPECT_EQ(marginsLine(m, nullptr),
            "margins: delay 20.0 ms (horizontal), phase 45 deg, gain x0.50..x2.00");
  const std::string csv = marginsCsv(m);
  EXPECT_NE(csv.find("yaw,0.99,0.5,inf,45.0,20.0"), std::string::npos) << csv;
  m.group[1].spectral_radius = 1.02;
  EXPECT_EQ(marginsLine(m, nullptr), "margins: UNSTABLE nominal loop (vertical radius 1.0200)");
}

}  // namespace
}  // namespace flemc
