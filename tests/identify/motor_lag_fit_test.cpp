// laggedRotorSpeed, the first-order rotor response inside a sample step that the rotational
// fit, the output-error integration and simulateRotorSpeeds share, against an independent
// fine RK4 integration of dx/dt = (c(t) - x) / tau.
#include "flemc/identify/motor_lag_fit.hpp"

#include <gtest/gtest.h>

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
      lag.command_zero_order_hold = true;
      EXPECT_NEAR(laggedRotorSpeed(c.x0, c.c0, c.c1, kH, s, lag),
                  integrateLag(c.x0, c.c0, 0.0, s, tau), kTolerance)
          << c.x0 << " " << c.c0 << " " << s;
      lag.command_zero_order_hold = false;  // the command ramps from c0 to c1 over the step
      EXPECT_NEAR(laggedRotorSpeed(c.x0, c.c0, c.c1, kH, s, lag),
                  integrateLag(c.x0, c.c0, (c.c1 - c.c0) / kH, s, tau), kTolerance)
          << c.x0 << " " << c.c0 << " " << s;
    }
  }
}

}  // namespace
}  // namespace flemc
