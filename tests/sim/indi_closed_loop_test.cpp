// INDI in the closed-loop simulator on every vehicle preset: the defaults fly each of them along
// a figure-eight in wind with sensor noise and a heavier truth, and a run is bit-identical for
// one seed.
#include <gtest/gtest.h>

#include <string>

#include "flemc/config/vehicle.hpp"
#include "flemc/control/indi_controller.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/figure_eight_reference.hpp"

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
