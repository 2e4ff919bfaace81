// laggedRotorSpeed, the first-order rotor response inside a sample step that the rotational
// fit, the output-error integration and simulateRotorSpeeds share, against an independent
// fine RK4 integration of dx/dt = (c(t) - x) / tau.
#include "flemc/identify/motor_lag_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flemc {
namespace {

/// x after s seconds of dx/dt = (c0 + slope t - x) / tau from x0, 10 000 RK4 steps.
double integrateLag(double x0, double c0, double slope, double s, double tau) {
  constexpr int kSteps = 10000;
  const double dt = s / kSteps;
  auto f = [&](double t, double x) { return (c0 + slope * t - x) / tau; };
  double x = x0;
  for (int i = 0; i < kSteps; ++i) {
    const double t = i * dt;
    const double k1 = f(t, x);
    const double k2 = f(t + 0.5 * dt, x + 0.5 * dt * k1);
    const double k3 = f(t + 0.5 * dt, x + 0.5 * dt * k2);
    const double k4 = f(t + dt, x + dt * k3);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

TEST(LaggedRotorSpeed, MatchesAFineIntegrationHeldAndRamped) {
  MotorLagFitResult lag;
  lag.tau_up_s = 0.015;
  lag.tau_down_s = 0.03;
  constexpr double kH = 0.005;          // a 200 Hz step
  constexpr double kTolerance = 1e-9;   // rad/s: RK4 with 10 000 steps is exact to ~1e-12
  struct Case {
    double x0, c0, c1;
  };
  for (const Case& c : {Case{400.0, 450.0, 470.0}, Case{450.0, 400.0, 380.0},
                        Case{420.0, 420.0, 420.0}}) {
    for (const double s : {0.5 * kH, kH}) {
      const double tau = c.c0 > c.x0 ? lag.tau_up_s : lag.tau_down_s;
      lag.command_holds_per_step = 1;
      EXPECT_NEAR(laggedRotorSpeed(c.x0, c.c0, c.c1, kH, s, lag),
                  integrateLag(c.x0, c.c0, 0.0, s, tau), kTolerance)
          << c.x0 << " " << c.c0 << " " << s;
      lag.command_holds_per_step = 0;  // the command ramps from c0 to c1 over the step
      EXPECT_NEAR(laggedRotorSpeed(c.x0, c.c0, c.c1, kH, s, lag),
                  integrateLag(c.x0, c.c0, (c.c1 - c.c0) / kH, s, tau), kTolerance)
          << c.x0 << " " << c.c0 << " " << s;
    }
  }
}

TEST(LaggedRotorSpeed, MatchesAFineIntegrationOfACommandHeldInPieces) {
  MotorLagFitResult lag;
  lag.tau_up_s = 0.015;
  lag.tau_down_s = 0.03;
  constexpr double kH = 0.005;
  constexpr double kTolerance = 1e-9;  // rad/s, as above
  // Speed below the first piece's command, above the second's: the lag switches inside the step.
  const double x0 = 440.0, c0 = 450.0, c1 = 350.0;
  for (const int pieces : {2, 3}) {
    lag.command_holds_per_step = pieces;
    for (const double s : {0.3 * kH, 0.7 * kH, kH}) {
      // Independent: integrate piece by piece, each piece's lag by the direction at its start.
      double x = x0, start = 0.0;
      for (int j = 0; j < pieces && start < s; ++j) {
        const double c = c0 + (c1 - c0) * j / pieces;
        const double dt = std::min(kH / pieces, s - start);
        x = integrateLag(x, c, 0.0, dt, c > x ? lag.tau_up_s : lag.tau_down_s);
        start += kH / pieces;
      }
      EXPECT_NEAR(laggedRotorSpeed(x0, c0, c1, kH, s, lag), x, kTolerance) << pieces << " " << s;
    }
  }
}

TEST(MotorLagFit, PicksTheCommandShapeOfTheLog) {
  // A 600 Hz staircase command logged at 200 Hz: three held pieces per step.
  MotorLagFitResult truth;
  truth.tau_up_s = 0.02;
  truth.tau_down_s = 0.04;
  truth.command_holds_per_step = 3;
  constexpr double kH = 0.005;
  constexpr int kSamples = 2000;
  IdentificationData d;
  d.rotor_input_kind = RotorInputKind::kRotorSpeed;
  d.has.rotor_input = d.has.rotor_command = true;
  d.resize(kSamples);
  // Commands on the log rows follow a multisine; between rows the staircase takes the values
  // linear between them, as the shape assumes.
  Vec4 x = Vec4::Constant(500.0);
  for (int k = 0; k < kSamples; ++k) {
    const double t = k * kH;
    d.t_s[static_cast<std::size_t>(k)] = t;
    for (int i = 0; i < 4; ++i) {
      d.rotor_command[static_cast<std::size_t>(k)][i] = 500.0 + 60.0 * std::sin(2.0 * M_PI * (1.0 + i) * t) +
                                                        30.0 * std::sin(2.0 * M_PI * 7.0 * t + i);
    }
  }
  for (int k = 0; k < kSamples; ++k) {
    d.rotor_input[static_cast<std::size_t>(k)] = x;
    if (k + 1 == kSamples) break;
    for (int i = 0; i < 4; ++i) {
      x[i] = laggedRotorSpeed(x[i], d.rotor_command[static_cast<std::size_t>(k)][i],
                              d.rotor_command[static_cast<std::size_t>(k) + 1][i], kH, kH, truth);
    }
  }
  const MotorLagFitResult fit = fitMotorLag(d, MotorLagFitOptions{});
  EXPECT_EQ(fit.command_holds_per_step, 3);
  EXPECT_NEAR(fit.tau_up_s, truth.tau_up_s, 1e-6 * truth.tau_up_s);
  EXPECT_NEAR(fit.tau_down_s, truth.tau_down_s, 1e-6 * truth.tau_down_s);
}

TEST(MotorLagFit, CommandShapesMustBeGiven) {
  MotorLagFitOptions o;
  o.command_shapes.clear();
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.command_shapes = {1, -1};
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.command_shapes = {1, 2, 0};
  EXPECT_NO_THROW(o.validate());
}

}  // namespace
}  // namespace flemc
