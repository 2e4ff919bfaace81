// The rotor-speed smoother against a rotor whose true speeds are known: the noise it reads off
// the log, and its speeds against the truth, beside the measured speeds and the speeds the lag
// alone simulates from the commands.
#include "flemc/identify/rotor_speed_smoother.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "flemc/model/vehicle.hpp"

namespace flemc {
namespace {

constexpr double kLogRateHz = 200.0;
constexpr std::size_t kSamples = 4000;  // 20 s

struct RotorLog {
  IdentificationData data;
  std::vector<Vec4> truth;
};

/// Commands from a controller `updates` times faster than the log (multisines, evaluated at
/// each update, so between the rows they are not the straight line the shapes assume), an
/// exact lag of tau up/down, speeds measured with white noise of `noise_rad_s`.
RotorLog rotorLog(const MotorLagFitResult& lag, int updates, double noise_rad_s) {
  auto command = [](double t, int i) {
    return 500.0 + 80.0 * std::sin(2.0 * M_PI * (1.5 + i) * t) + 40.0 * std::sin(2.0 * M_PI * 9.0 * t + i);
  };
  RotorLog log;
  IdentificationData& d = log.data;
  d.rotor_input_kind = RotorInputKind::kRotorSpeed;
  d.has.rotor_input = d.has.rotor_command = true;
  d.resize(kSamples);
  log.truth.resize(kSamples);
  std::mt19937 rng(3);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double h = 1.0 / kLogRateHz, piece = h / updates;
  Vec4 x = Vec4::Constant(500.0);
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double t = static_cast<double>(k) * h;
    d.t_s[k] = t;
    d.airborne[k] = 1;
    log.truth[k] = x;
    for (int i = 0; i < kNumRotors; ++i) {
      d.rotor_command[k][i] = command(t, i);
      d.rotor_input[k][i] = x[i] + noise_rad_s * unit(rng);
      for (int j = 0; j < updates; ++j) {
        const double c = command(t + j * piece, i);
        x[i] = c + (x[i] - c) * std::exp(-piece / (c > x[i] ? lag.tau_up_s : lag.tau_down_s));
      }
    }
  }
  return log;
}

double rmsError(const std::vector<Vec4>& speeds, const std::vector<Vec4>& truth) {
  double sum = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) sum += (speeds[k] - truth[k]).squaredNorm();
  return std::sqrt(sum / (kNumRotors * static_cast<double>(truth.size())));
}

MotorLagFitResult lagOf(int holds) {
  MotorLagFitResult lag;
  lag.tau_up_s = 0.03;
  lag.tau_down_s = 0.045;
  lag.command_holds_per_step = holds;
  return lag;
}

TEST(RotorSpeedSmoother, ReadsTheSensorNoiseWhereTheModelIsExact) {
  constexpr double kNoise = 2.0;
  const MotorLagFitResult lag = lagOf(1);
  const RotorLog log = rotorLog(lag, 1, kNoise);
  const RotorSpeedNoise n = estimateRotorSpeedNoise(log.data, lag);
  // 16 000 one-step errors: the variance to about 2 %, the lag-one covariance to ~1 %.
  EXPECT_NEAR(n.measurement_var, kNoise * kNoise, 0.1 * kNoise * kNoise);
  EXPECT_LT(n.process_var, 0.05 * kNoise * kNoise);
  const std::vector<Vec4> smoothed = smoothRotorSpeeds(log.data, lag, n);
  // With no process noise the smoother is the simulation from a well-averaged start.
  EXPECT_LT(rmsError(smoothed, log.truth), 0.3 * kNoise);
}

TEST(RotorSpeedSmoother, BeatsBothSourcesWhenTheCommandShapeIsWrong) {
  // A controller four times faster than the log, modelled as held over each step.
  constexpr double kNoise = 1.0;
  const MotorLagFitResult lag = lagOf(1);
  const RotorLog log = rotorLog(lag, 4, kNoise);
  const RotorSpeedNoise n = estimateRotorSpeedNoise(log.data, lag);
  // The shape's error is coloured (it follows the commands), which the white-noise reading of
  // the lag-one covariance takes partly for sensor noise: R comes out ~20 % low here.
  EXPECT_NEAR(n.measurement_var, kNoise * kNoise, 0.3 * kNoise * kNoise);
  EXPECT_GT(n.process_var, 0.1 * kNoise * kNoise);  // the shape's error shows as process noise
  const double smoothed = rmsError(smoothRotorSpeeds(log.data, lag, n), log.truth);
  const double measured = rmsError(log.data.rotor_input, log.truth);
  const double simulated = rmsError(simulateRotorSpeeds(log.data, lag), log.truth);
  std::printf("  R %.3g Q %.3g (rad/s)^2; RMS error smoothed %.3g, measured %.3g, simulated %.3g rad/s\n",
              n.measurement_var, n.process_var, smoothed, measured, simulated);
  EXPECT_LT(smoothed, 0.8 * measured);
  EXPECT_LT(smoothed, 0.8 * simulated);
}

TEST(RotorSpeedSmoother, LeavesSpeedsAloneWithoutCommandsOrOffTheAirborneSegments) {
  const MotorLagFitResult lag = lagOf(1);
  RotorLog log = rotorLog(lag, 1, 1.0);
  for (std::size_t k = 0; k < 100; ++k) log.data.airborne[k] = 0;
  const RotorSpeedNoise n = estimateRotorSpeedNoise(log.data, lag);
  const std::vector<Vec4> smoothed = smoothRotorSpeeds(log.data, lag, n);
  for (std::size_t k = 0; k < 100; ++k) EXPECT_EQ(smoothed[k], log.data.rotor_input[k]);
  EXPECT_NE(smoothed[200], log.data.rotor_input[200]);
  log.data.has.rotor_command = false;
  EXPECT_EQ(estimateRotorSpeedNoise(log.data, lag).steps, 0u);
  EXPECT_EQ(smoothRotorSpeeds(log.data, lag, n), log.data.rotor_input);
}

TEST(LaggedRotorStep, SlopeIsTheDerivativeOfTheStepInTheStartSpeed) {
  constexpr double kH = 0.005, kDelta = 1e-4;
  for (int holds : {0, 1, 3}) {
    const MotorLagFitResult lag = lagOf(holds);
    for (double x0 : {420.0, 515.0, 600.0}) {
      const LaggedStep step = laggedRotorStep(x0, 500.0, 530.0, kH, lag);
      EXPECT_DOUBLE_EQ(step.speed, laggedRotorSpeed(x0, 500.0, 530.0, kH, kH, lag));
      const double fd = (laggedRotorSpeed(x0 + kDelta, 500.0, 530.0, kH, kH, lag) -
                         laggedRotorSpeed(x0 - kDelta, 500.0, 530.0, kH, kH, lag)) /
                        (2.0 * kDelta);
      // Affine in x0 between the up/down switches, so the difference is exact to round-off.
      EXPECT_NEAR(step.slope, fd, 1e-8) << holds << " " << x0;
      EXPECT_GT(step.slope, 0.0);
      EXPECT_LT(step.slope, 1.0);
    }
  }
}

}  // namespace
}  // namespace flemc
