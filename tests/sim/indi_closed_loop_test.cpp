// INDI in the closed-loop simulator on every vehicle preset: the defaults fly each of them along
// a figure-eight in wind with sensor noise and a heavier truth, and a run is bit-identical for
// one seed.
#include <gtest/gtest.h>

#include <string>

#include "flemc/config/vehicle.hpp"
#include "flemc/control/indi_controller.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/figure_eight_reference.hpp"
#include "flemc/sim/hover_reference.hpp"

namespace flemc {
namespace {

Vehicle preset(const std::string& name) {
  return loadVehicleFile(std::string(FLEMC_SOURCE_DIR) + "/data/vehicles/" + name + ".yaml");
}

/// 10 % heavier truth, 2 m/s wind with turbulence, the preset's rotor drag and lag, noisy
/// sensors at the default rates.
Scenario windyScenario() {
  Scenario s;
  s.name = "windy";
  s.duration_s = 10.0;
  s.metrics_start_s = 2.0;
  s.mismatch.mass_scale = 1.1;
  s.wind.mean_W_m_s = Vec3(2.0, 1.0, 0.0);
  s.wind.turbulence.intensity_m_s = Vec3(0.5, 0.5, 0.25);
  s.sensors.position.noise_sigma_m = 0.002;
  s.sensors.attitude.noise_sigma_rad = 0.002;
  s.sensors.gyro.noise_sigma_rad_s = 0.005;
  s.sensors.accelerometer.noise_sigma_m_s2 = 0.05;
  return s;
}

TEST(IndiSimulation, DefaultsFlyEveryPreset) {
  // A 2 m x 1 m figure-eight in 8 s (peak speed ~1.6 m/s), below a centimetre RMS on every
  // preset (measured: 2.7, 2.3 and 2.0 mm for the hummingbird, the iris and the Crazyflie).
  constexpr double kRmsBound_m = 0.01;
  const FigureEightReference eight(Vec3(0.0, 0.0, 1.0), Eigen::Vector2d(2.0, 1.0), 8.0, 0.0,
                                   10.0);
  for (const char* name : {"hummingbird", "iris", "crazyflie"}) {
    const Vehicle v = preset(name);
    const Scenario s = windyScenario();
    IndiController indi(IndiOptions{}, v, s.controller_rate_hz);
    ClosedLoopSimulator sim(v, s);
    const SimulationResult r = sim.run(indi, eight);
    ASSERT_FALSE(r.metrics.diverged) << name << ": " << describe(r.cause);
    EXPECT_LT(r.metrics.rms_position_error_m, kRmsBound_m) << name;
  }
}

/// Campaign run 429 on the Crazyflie (experiments/campaign), rounded: a truth 29 % lighter with
/// 7.5 % more k_f (its thrust per mass 1.52x the model's) and 4 % less inertia, rotors 15 %
/// faster than the preset's 72 ms, 6 ms of position and attitude latency the controller is not
/// told about, 6.3 m/s of wind with 10 % turbulence, noisy sensors.
Scenario lightCrazyflieScenario(double duration_s) {
  Scenario s = windyScenario();
  s.name = "light_crazyflie";
  s.duration_s = duration_s;
  s.metrics_start_s = 1.0;
  s.mismatch.mass_scale = 0.706;
  s.mismatch.inertia_scale = 0.963;
  s.mismatch.thrust_coefficient_scale = 1.075;
  s.mismatch.motor_time_constant_scale = 0.846;
  s.sensors.position.latency_s = s.sensors.attitude.latency_s = 0.006;
  s.wind.mean_W_m_s = Vec3(2.5, -5.8, 0.0);
  s.wind.turbulence.intensity_m_s = Vec3(0.63, 0.63, 0.32);
  return s;
}

TEST(IndiSimulation, ALighterTruthOnTheSlowRotorsHoldsItsAttitude) {
  // The thrust-axis part of the measured residual is the truth's 1.52x thrust effectiveness;
  // left in the W-frame disturbance it followed every tilt through the filter into the thrust
  // direction and the body-rate feed-forward, stiffening the attitude loop 1.5x against the
  // 72 ms rotors: the loop limit-cycled from the start at 5 Hz (body rates +-10 rad/s, rotors
  // between 0 and their maximum; 269 mm RMS here, and diverged in the campaign). Measured as a
  // thrust effectiveness, it divides the thrust command instead (measured: 2.5 mm RMS, kappa
  // 1.48 at the end against the truth's 1.52).
  constexpr double kRmsBound_m = 0.02;
  constexpr double kTruthEffectiveness = 1.075 / 0.706;
  constexpr double kEffectivenessTolerance = 0.15;
  const Vehicle v = preset("crazyflie");
  const Scenario s = lightCrazyflieScenario(4.0);
  const HoverReference hover(Vec3(0.0, 0.0, 1.5), 0.0, s.duration_s);
  IndiController indi(IndiOptions{}, v, s.controller_rate_hz);
  ClosedLoopSimulator sim(v, s);
  const SimulationResult r = sim.run(indi, hover);
  ASSERT_FALSE(r.metrics.diverged) << describe(r.cause);
  EXPECT_LT(r.metrics.rms_position_error_m, kRmsBound_m);
  EXPECT_NEAR(indi.thrustEffectiveness(), kTruthEffectiveness, kEffectivenessTolerance);
}

TEST(IndiSimulation, OneSeedOneRun) {
  const Vehicle v = preset("hummingbird");
  const Scenario s = windyScenario();
  const FigureEightReference eight(Vec3(0.0, 0.0, 1.0), Eigen::Vector2d(2.0, 1.0), 8.0, 0.0,
                                   3.0);
  ClosedLoopSimulator sim(v, s);
  SimulationLog first, second;
  IndiController a(IndiOptions{}, v, s.controller_rate_hz);
  sim.run(a, eight, &first);
  IndiController b(IndiOptions{}, v, s.controller_rate_hz);
  sim.run(b, eight, &second);
  ASSERT_EQ(first.rows.size(), second.rows.size());
  EXPECT_TRUE(first.rows == second.rows);
}

}  // namespace
}  // namespace flemc
