// The INDI building blocks against independent solutions: the second-order filter's step
// response against the continuous closed form, and the rotor speed model against the
// simulator's truth stepper.
#include "flemc/control/low_pass_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "flemc/control/rotor_speed_model.hpp"
#include "flemc/sim/truth_model.hpp"

namespace flemc {
namespace {

/// Round-off of a few hundred filter steps on O(1) values.
constexpr double kStepTolerance = 1e-12;

TEST(LowPassFilter, StepResponseIsTheContinuousOne) {
  // y(t) = 1 - exp(-s t) (cos(w_d t) + s / w_d sin(w_d t)), y'(t) = w_n^2 / w_d exp(-s t)
  // sin(w_d t) for a unit step from rest: the ZOH discretisation is exact for a held input.
  const double cutoff_hz = 30.0;
  const double step_s = 0.002;
  const LowPassCoefficients c =
      LowPassCoefficients::design(cutoff_hz, kButterworthDamping, step_s);
  const double w_n = 2.0 * std::numbers::pi * cutoff_hz;
  const double s = kButterworthDamping * w_n;
  const double w_d = w_n * std::sqrt(1.0 - kButterworthDamping * kButterworthDamping);
  LowPassFilter<2> f;
  f.reset(Eigen::Vector2d::Zero());
  const Eigen::Vector2d u(1.0, -2.0);  // channels are independent and linear
  for (int k = 1; k <= 200; ++k) {
    f.update(c, u);
    const double t = k * step_s;
    const double y = 1.0 - std::exp(-s * t) * (std::cos(w_d * t) + s / w_d * std::sin(w_d * t));
    const double y_dot = w_n * w_n / w_d * std::exp(-s * t) * std::sin(w_d * t);
    ASSERT_NEAR(f.value()[0], y, kStepTolerance) << "step " << k;
    ASSERT_NEAR(f.value()[1], -2.0 * y, 2.0 * kStepTolerance) << "step " << k;
    ASSERT_NEAR(f.derivative()[0], y_dot, kStepTolerance * w_n) << "step " << k;
  }
}

TEST(LowPassFilter, ARampIsTrackedWithTheFilterLagAndItsSlope) {
  // u = r t: in steady state y lags by 2 zeta / w_n and y' = r, up to the ripple the held
  // input's staircase leaves at the sample instants (a fraction of a percent at w_n T = 0.13).
  const double cutoff_hz = 20.0;
  const double step_s = 0.001;
  const LowPassCoefficients c =
      LowPassCoefficients::design(cutoff_hz, kButterworthDamping, step_s);
  const double w_n = 2.0 * std::numbers::pi * cutoff_hz;
  const double rate = 3.0;
  LowPassFilter<1> f;
  for (int k = 0; k < 2000; ++k) f.update(c, Eigen::Matrix<double, 1, 1>(rate * k * step_s));
  const double t_last_input = 1999 * step_s;
  const double lag_s = 2.0 * kButterworthDamping / w_n;
  // The held input lags the ramp by half a step on average.
  EXPECT_NEAR(f.value()[0], rate * (t_last_input + 0.5 * step_s - lag_s), rate * step_s);
  constexpr double kStaircaseRipple = 5e-3;  // relative
  EXPECT_NEAR(f.derivative()[0], rate, kStaircaseRipple * rate);
}

TEST(LowPassFilter, BadDesignsAreRefused) {
  EXPECT_THROW(LowPassCoefficients::design(0.0, kButterworthDamping, 0.002),
               std::invalid_argument);
  EXPECT_THROW(LowPassCoefficients::design(30.0, 1.0, 0.002), std::invalid_argument);
  EXPECT_THROW(LowPassCoefficients::design(30.0, kButterworthDamping, 0.0),
               std::invalid_argument);
}

TEST(RotorSpeedModel, FollowsTheTruthsRotorLag) {
  // Speeding up and slowing down, with a command beyond the speed limit: the model's speeds
  // equal the truth stepper's after every step (both solve the same lag exactly).
  Vehicle v;
  v.rotor_speed_min_rad_s = 50.0;
  const double step_s = 0.002;
  const TruthStepper truth(v, step_s);
  RotorSpeedModel model(v, step_s, RotorLagModel::kAsymmetric);
  TruthState x;
  x.rotor_speed_rad_s = Vec4::Constant(v.hoverRotorSpeed());
  model.reset(x.rotor_speed_rad_s);
  const Vec4 commands[] = {Vec4(500.0, 300.0, 900.0, 0.0), Vec4(100.0, 700.0, 400.0, 450.0)};
  for (const Vec4& command : commands) {
    for (int k = 0; k < 20; ++k) {
      truth.step(x, command, TruthEnvironment{});
      model.advance(command);
      ASSERT_LT((model.speeds() - x.rotor_speed_rad_s).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
  Vehicle instant = v;
  instant.motor_time_constant_up_s = instant.motor_time_constant_down_s = 0.0;
  RotorSpeedModel jump(instant, step_s, RotorLagModel::kLinear);
  jump.advance(Vec4(500.0, 300.0, 900.0, 0.0));
  EXPECT_EQ(jump.speeds(), Vec4(500.0, 300.0, v.rotor_speed_max_rad_s, 50.0));
}

TEST(RotorSpeedModel, TheLinearModelIsOneLagWithTheMeanTimeConstant) {
  // Equal time constants: the linear model is the truth's; unequal: one exponential with the
  // mean time constant in both directions.
  Vehicle v;
  v.motor_time_constant_up_s = v.motor_time_constant_down_s = 0.02;
  const double step_s = 0.002;
  const TruthStepper truth(v, step_s);
  RotorSpeedModel linear(v, step_s, RotorLagModel::kLinear);
  TruthState x;
  x.rotor_speed_rad_s = Vec4::Constant(v.hoverRotorSpeed());
  linear.reset(x.rotor_speed_rad_s);
  for (int k = 0; k < 20; ++k) {
    const Vec4 command = k < 10 ? Vec4(500.0, 300.0, 600.0, 200.0) : Vec4::Constant(400.0);
    truth.step(x, command, TruthEnvironment{});
    linear.advance(command);
    ASSERT_LT((linear.speeds() - x.rotor_speed_rad_s).cwiseAbs().maxCoeff(), 1e-9);
  }
  Vehicle asymmetric;  // 12.5 ms up, 25 ms down
  RotorSpeedModel mean_lag(asymmetric, step_s, RotorLagModel::kLinear);
  mean_lag.reset(Vec4::Constant(400.0));
  mean_lag.advance(Vec4(500.0, 300.0, 400.0, 400.0));
  const double decay = std::exp(-step_s / (0.5 * (0.0125 + 0.025)));
  EXPECT_NEAR(mean_lag.speeds()[0], 500.0 - 100.0 * decay, 1e-12);
  EXPECT_NEAR(mean_lag.speeds()[1], 300.0 + 100.0 * decay, 1e-12);
}

}  // namespace
}  // namespace flemc
