// The latency compensation of the controllers that fly on raw samples (SE(3), INDI): the
// attitude carried forward by the body rate, the velocity estimator run in the past, the rule on
// the largest latency, and the closed loop with late sensors.
#include "flemc/control/stated_latency.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "control/controller_test_references.hpp"
#include "control/controller_test_scenarios.hpp"
#include "flemc/control/emc_model.hpp"
#include "flemc/control/indi_controller.hpp"
#include "flemc/control/se3_controller.hpp"
#include "flemc/control/velocity_estimator.hpp"
#include "flemc/model/rotations.hpp"
#include "flemc/schema/error.hpp"
#include "flemc/sim/closed_loop.hpp"

namespace flemc {
namespace {

/// R' = R [w]x integrated by classical RK4 in small steps, re-orthonormalised at the end: an
/// independent computation of the rotation at a constant body rate.
Mat3 integrateRotation(Mat3 R, const Vec3& w_B, double duration_s) {
  constexpr int kSteps = 1000;
  const double h = duration_s / kSteps;
  const auto skew = [](const Vec3& w) {
    Mat3 S;
    S << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
    return S;
  };
  const Mat3 W = skew(w_B);
  for (int i = 0; i < kSteps; ++i) {
    const Mat3 k1 = R * W;
    const Mat3 k2 = (R + 0.5 * h * k1) * W;
    const Mat3 k3 = (R + 0.5 * h * k2) * W;
    const Mat3 k4 = (R + h * k3) * W;
    R += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

TEST(AttitudeAfter, TurnsTheSampleOnByAConstantBodyRate) {
  const Mat3 R0 = rotationFromEulerXyz(Vec3(0.3, -0.2, 1.1));
  const Vec3 w_B(1.5, -0.7, 2.0);  // rad/s
  for (const double age_s : {0.002, 0.01, 0.05}) {
    const Mat3 expected = integrateRotation(R0, w_B, age_s);
    // RK4 with h = age / 1000 and |w| h <= 1.3e-4: its error is far below 1e-12.
    constexpr double kRotationTolerance = 1e-12;
    EXPECT_LT((attitudeAfter(R0, w_B, age_s) - expected).norm(), kRotationTolerance) << age_s;
  }
  // No age or no rate: the sample itself, bit for bit (the defaults change nothing).
  EXPECT_EQ(attitudeAfter(R0, w_B, 0.0), R0);
  EXPECT_EQ(attitudeAfter(R0, Vec3::Zero(), 0.01), R0);
}

TEST(StatedLatency, ALatencyBeyondWhatTheEstimatorCompensatesNamesTheKey) {
  constexpr double kRateHz = 500.0;
  StatedLatency fine{0.01, 0.004};
  EXPECT_NO_THROW(fine.validate(kRateHz, "controller.se3.measurement_latency"));
  StatedLatency too_late = fine;
  too_late.attitude_s = (kMaxCompensatedDelay + 1) / kRateHz;
  try {
    too_late.validate(kRateHz, "controller.se3.measurement_latency");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "controller.se3.measurement_latency.attitude");
    EXPECT_NE(e.reason().find("33 control steps"), std::string::npos) << e.reason();
  }
  StatedLatency not_a_number = fine;
  not_a_number.position_s = std::nan("");
  EXPECT_THROW(not_a_number.validate(kRateHz, "p"), ConfigError);
  // The controllers apply the rule at their rate, under their own key.
  IndiOptions indi;
  indi.measurement_latency = too_late;
  try {
    IndiController controller(indi, Vehicle{}, kRateHz);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "controller.indi.measurement_latency.attitude");
  }
  Se3Options se3;
  se3.measurement_latency = too_late;
  EXPECT_THROW(Se3Controller(se3, Vehicle{}, kRateHz), ConfigError);
  EXPECT_NO_THROW(Se3Controller(se3, Vehicle{}, kRateHz / 2.0));  // 16.5 steps at 250 Hz
}

TEST(VelocityEstimator, ACompensatedPositionLatencyEstimatesThePresent) {
  // Constant known acceleration, exact position samples D steps late. Compensated, the
  // estimate of the present converges to the truth (the model is exact); uncompensated it
  // lags by about v D T.
  constexpr double kStepS = 0.002;
  constexpr int kDelaySteps = 5;
  constexpr double kBandwidthHz = 5.0;
  constexpr int kSteps = 2000;  // 4 s: 20 time constants of the 5 Hz poles
  const Vec3 p0(1.0, -2.0, 0.5), v0(1.5, 0.5, -0.2), a(0.3, -0.4, 0.1);
  const auto truthAt = [&](int k) {
    const double t = k * kStepS;
    return std::pair<Vec3, Vec3>(p0 + v0 * t + 0.5 * a * t * t, v0 + a * t);
  };
  VelocityEstimator compensated(kBandwidthHz, kStepS, kDelaySteps);
  VelocityEstimator uncompensated(kBandwidthHz, kStepS, 0);
  compensated.reset(p0, v0);
  uncompensated.reset(p0, v0);
  for (int k = 0; k < kSteps; ++k) {
    // The sample taken now describes the state kDelaySteps ago.
    const Vec3 late_sample_W = truthAt(std::max(k - kDelaySteps, 0)).first;
    compensated.predict(a, late_sample_W, k >= kDelaySteps);
    uncompensated.predict(a, late_sample_W, k >= kDelaySteps);
  }
  const auto [p_now, v_now] = truthAt(kSteps);
  // Exact model: what is left is round-off over the steps (positions of a few metres).
  constexpr double kExactPositionToleranceM = 1e-9;
  constexpr double kExactVelocityToleranceMps = 1e-8;
  EXPECT_LT((compensated.position() - p_now).norm(), kExactPositionToleranceM);
  EXPECT_LT((compensated.velocity() - v_now).norm(), kExactVelocityToleranceMps);
  // Uncompensated: behind by about |v| D T = 1.7 m/s x 10 ms (half of it as a lower bound).
  const double lag_m = v_now.norm() * kDelaySteps * kStepS;
  EXPECT_GT((uncompensated.position() - p_now).norm(), 0.5 * lag_m);
}

template <class Options, class ControllerType>
SimulationResult fly(const Options& options, const Scenario& scenario,
                     const FlatReference& reference) {
  const Vehicle v;
  ControllerType controller(options, v, scenario.controller_rate_hz);
  ClosedLoopSimulator sim(v, scenario);
  return sim.run(controller, reference);
}

/// Late position (10 ms) and attitude (6 ms) samples on the ideal truth, a figure-eight.
struct LateSensorsRun {
  double no_latency_m;
  double unstated_m;
  double stated_m;
};

/// position_rate_hz: 0 keeps the ideal scenario's (every control step), else slower samples.
template <class Options, class ControllerType>
LateSensorsRun flyLate(Options options, double position_rate_hz = 0.0) {
  constexpr double kDurationS = 8.0;
  constexpr double kPositionLatencyS = 0.010;
  constexpr double kAttitudeLatencyS = 0.006;
  const testing::SineReference reference = testing::gentleFigureEight(kDurationS);
  Scenario ideal = testing::idealScenario(kDurationS);
  ideal.metrics_start_s = 4.0;  // after the start transient
  if (position_rate_hz > 0.0) ideal.sensors.position.rate_hz = position_rate_hz;
  Scenario late = ideal;
  late.sensors.position.latency_s = kPositionLatencyS;
  late.sensors.attitude.latency_s = kAttitudeLatencyS;
  LateSensorsRun out{};
  const SimulationResult none = fly<Options, ControllerType>(options, ideal, reference);
  const SimulationResult unstated = fly<Options, ControllerType>(options, late, reference);
  options.measurement_latency = {kPositionLatencyS, kAttitudeLatencyS};
  const SimulationResult stated = fly<Options, ControllerType>(options, late, reference);
  EXPECT_FALSE(none.metrics.diverged);
  EXPECT_FALSE(unstated.metrics.diverged);
  EXPECT_FALSE(stated.metrics.diverged);
  out.no_latency_m = none.metrics.rms_position_error_m;
  out.unstated_m = unstated.metrics.rms_position_error_m;
  out.stated_m = stated.metrics.rms_position_error_m;
  std::printf("  RMS position error: no latency %.3g m, unstated %.3g m, stated %.3g m\n",
              out.no_latency_m, out.unstated_m, out.stated_m);
  return out;
}

// The stated latency takes away the latency's error: the stated run comes back to within a
// small share of the latency's cost of the run without latency. Measured (RMS from 4 s on):
// SE(3) 1.26e-5 m without latency, 1.03e-2 m unstated, 3.05e-5 m stated (0.2 % of the cost
// left: the attitude carried on by the latest rate, not the rates of the steps in between);
// INDI 2.35e-4 / 1.08e-2 / 2.38e-4 m (0.03 %). Bound: 1 % of the cost.
constexpr double kLeftOfTheLatencyError = 0.01;

TEST(StatedLatencyClosedLoop, Se3StatingItsLatenciesRemovesMostOfTheirError) {
  const LateSensorsRun r = flyLate<Se3Options, Se3Controller>(Se3Options{});
  EXPECT_GT(r.unstated_m, 2.0 * r.no_latency_m);  // the latency does cost something here
  EXPECT_LT(r.stated_m - r.no_latency_m, kLeftOfTheLatencyError * (r.unstated_m - r.no_latency_m));
}

TEST(StatedLatencyClosedLoop, IndiStatingItsLatenciesRemovesMostOfTheirError) {
  const LateSensorsRun r = flyLate<IndiOptions, IndiController>(IndiOptions{});
  EXPECT_GT(r.unstated_m, 2.0 * r.no_latency_m);
  EXPECT_LT(r.stated_m - r.no_latency_m, kLeftOfTheLatencyError * (r.unstated_m - r.no_latency_m));
}

// A position sensor five times slower than the controller (100 Hz against 500 Hz), late by 10 ms:
// the estimator corrects with each sample's gap gain on the delayed state (emc_channel.hpp), so
// stating the latency still takes its error away.
TEST(StatedLatencyClosedLoop, AStatedLatencyOfASlowPositionSensorIsCompensatedToo) {
  constexpr double kSlowPositionRateHz = 100.0;
  const LateSensorsRun se3 = flyLate<Se3Options, Se3Controller>(Se3Options{}, kSlowPositionRateHz);
  EXPECT_LT(se3.stated_m - se3.no_latency_m,
            kLeftOfTheLatencyError * (se3.unstated_m - se3.no_latency_m));
  const LateSensorsRun indi =
      flyLate<IndiOptions, IndiController>(IndiOptions{}, kSlowPositionRateHz);
  EXPECT_LT(indi.stated_m - indi.no_latency_m,
            kLeftOfTheLatencyError * (indi.unstated_m - indi.no_latency_m));
}

}  // namespace
}  // namespace flemc
