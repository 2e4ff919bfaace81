// The thrust curve of the normalised command and its equivalent rotor-speed model, against
// independent computations: a bisection for the hover command, a dense finite-difference scan
// for the least slope.
#include "flemc/model/thrust_curve.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace flemc {
namespace {

// A Crazyflie-like curve: about 0.15 N per rotor at full command, mostly quadratic.
ThrustCurve crazyflieLikeCurve() {
  ThrustCurve c;
  c.coefficients_N = {0.0, 0.02, 0.13, 0.0};
  c.command_min = 0.05;
  return c;
}

// Bisection to 1e-15 of the command: well below the 1e-12 the test asks of the speeds.
double commandForThrust(const ThrustCurve& curve, double thrust_N) {
  double lo = curve.command_min;
  double hi = 1.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (curve.thrustN(mid) < thrust_N ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(ThrustCurve, EquivalentSpeedsCarryTheCurvesThrustAtEveryCommand) {
  const ThrustCurve curve = crazyflieLikeCurve();
  constexpr double kReferenceSpeed = 2500.0;
  const EquivalentRotorModel m = equivalentRotorModel(curve, kReferenceSpeed);
  EXPECT_EQ(m.rotor_speed_max_rad_s, kReferenceSpeed);
  // Rounding only: a square and a square root of the same double.
  constexpr double kRoundingRel = 1e-14;
  for (double u = curve.command_min; u <= 1.0; u += 0.01) {
    const double speed = equivalentRotorSpeed(curve, kReferenceSpeed, u);
    EXPECT_NEAR(m.thrust_coefficient * speed * speed, curve.thrustN(u),
                kRoundingRel * curve.thrustN(1.0))
        << "u " << u;
  }
  EXPECT_NEAR(m.thrust_coefficient * m.rotor_speed_min_rad_s * m.rotor_speed_min_rad_s,
              curve.thrustN(curve.command_min), kRoundingRel * curve.thrustN(1.0));
}

TEST(ThrustCurve, TheHoverSpeedIsTheEquivalentSpeedOfTheHoverCommand) {
  const ThrustCurve curve = crazyflieLikeCurve();
  constexpr double kReferenceSpeed = 2500.0;
  const EquivalentRotorModel m = equivalentRotorModel(curve, kReferenceSpeed);
  const double weight_per_rotor_N = 0.027 * 9.80665 / 4.0;
  const double hover_speed = std::sqrt(weight_per_rotor_N / m.thrust_coefficient);
  const double hover_command = commandForThrust(curve, weight_per_rotor_N);
  // The bisection's 1e-15 in u moves the speed by at most dOmega/du x 1e-15 (~1e-11 rad/s).
  constexpr double kBisectionSpeedTolerance = 1e-9;
  EXPECT_NEAR(equivalentRotorSpeed(curve, kReferenceSpeed, hover_command), hover_speed,
              kBisectionSpeedTolerance);
}

TEST(ThrustCurve, APureQuadraticMakesTheSpeedProportionalToTheCommand) {
  // Then a first-order lag on the equivalent speed is exactly a lag on the command.
  ThrustCurve curve;
  curve.coefficients_N = {0.0, 0.0, 7.0, 0.0};
  constexpr double kReferenceSpeed = 1000.0;
  for (double u = 0.0; u <= 1.0; u += 0.125)
    EXPECT_NEAR(equivalentRotorSpeed(curve, kReferenceSpeed, u), kReferenceSpeed * u, 1e-12);
}

TEST(ThrustCurve, LeastSlopeMatchesADenseFiniteDifferenceScan) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coefficient(-2.0, 2.0);
  std::uniform_real_distribution<double> low(0.0, 0.5);
  constexpr int kCurves = 200;
  constexpr int kScanSteps = 20000;
  const double h = 1.0 / kScanSteps;
  for (int k = 0; k < kCurves; ++k) {
    ThrustCurve curve;
    for (double& c : curve.coefficients_N) c = coefficient(rng);
    curve.command_min = low(rng);
    double scanned = INFINITY;
    for (double u = curve.command_min; u + h <= 1.0; u += h) {
      scanned = std::min(scanned, (curve.thrustN(u + h) - curve.thrustN(u)) / h);
    }
    // Each difference is T'(xi) somewhere in its interval (mean value theorem), so the scan
    // never goes below the least slope, and the interval nearest the minimiser (at most 2 h
    // away, the scan's end included) is within max |T''| x 2 h of it, |T''| <= 2 |c2| + 6 |c3|;
    // 1e-10 covers the differences' rounding.
    const double curvature = 2.0 * std::abs(curve.coefficients_N[2]) + 6.0 * std::abs(curve.coefficients_N[3]);
    const double tolerance = curvature * 2.0 * h + 1e-10;
    EXPECT_NEAR(curve.leastSlopeN(), scanned, tolerance) << "curve " << k;
    EXPECT_LE(curve.leastSlopeN(), scanned + 1e-10) << "curve " << k;
  }
}

}  // namespace
}  // namespace flemc
