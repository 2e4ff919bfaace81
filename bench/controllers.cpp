// Cost of the controllers: one update() of FL-EMC and of SE(3), a 10 s closed-loop run with each
// (500 Hz controller, 1 kHz physics, realistic sensors and wind), and the configure-time work a
// tuner pays per candidate (placing every gain, the linear stability pre-check).
//   flemc_bench_controllers --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "flemc/core/closed_loop.hpp"
#include "flemc/core/fl_emc_controller.hpp"
#include "flemc/core/hover_reference.hpp"
#include "flemc/core/se3_controller.hpp"

namespace flemc {
namespace {

constexpr double kDuration_s = 10.0;
constexpr double kControlRate_hz = 500.0;

Scenario benchScenario() {
  Scenario s;
  s.duration_s = kDuration_s;
  s.sensors.position.noise_sigma_m = 0.002;
  s.sensors.attitude.noise_sigma_rad = 0.002;
  s.sensors.gyro.noise_sigma_rad_s = 0.005;
  s.sensors.accelerometer.noise_sigma_m_s2 = 0.05;
  s.wind.mean_W_m_s = Vec3(3.0, 0.0, 0.0);
  s.wind.turbulence.intensity_m_s = Vec3::Constant(0.5);
  s.mismatch.mass_scale = 1.1;
  return s;
}

Vehicle benchVehicle() {
  Vehicle v;
  v.rotor_drag_per_s = Vec3(0.2, 0.2, 0.0).asDiagonal();
  return v;
}

/// update() alone, on measurements that change every step (a slow circle at hover).
void benchUpdate(benchmark::State& state, Controller& controller) {
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.1, kDuration_s);
  controller.reset(reference);
  Measurements m;
  m.has_position = m.has_attitude = m.has_gyro = m.has_accel = true;
  m.accel_B = Vec3(0.0, 0.0, kGravity);
  long i = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(i++ % 5000) / kControlRate_hz;
    m.t_s = t;
    m.p_W = Vec3(0.01 * std::cos(t), 0.01 * std::sin(t), 1.0);
    m.q_WB = Quat(Eigen::AngleAxisd(0.01 * std::sin(t), Vec3::UnitX()));
    m.gyro_B = Vec3(0.01 * std::cos(t), 0.0, 0.0);
    benchmark::DoNotOptimize(controller.update(m, reference));
  }
}

void BM_FlEmcUpdate(benchmark::State& state) {
  FlEmcController controller(FlEmcOptions{}, benchVehicle(), kControlRate_hz);
  benchUpdate(state, controller);
}
BENCHMARK(BM_FlEmcUpdate);

void BM_Se3Update(benchmark::State& state) {
  Se3Controller controller(Se3Options{}, benchVehicle(), kControlRate_hz);
  benchUpdate(state, controller);
}
BENCHMARK(BM_Se3Update);

void benchRun(benchmark::State& state, Controller& controller) {
  const Vehicle v = benchVehicle();
  ClosedLoopSimulator sim(v, benchScenario());
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, kDuration_s);
  for (auto _ : state) {
    SimulationResult r = sim.run(controller, reference);
    benchmark::DoNotOptimize(r);
  }
  state.counters["realtime_factor"] = benchmark::Counter(
      kDuration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_FlEmcRun10s(benchmark::State& state) {
  FlEmcController controller(FlEmcOptions{}, benchVehicle(), kControlRate_hz);
  benchRun(state, controller);
}
BENCHMARK(BM_FlEmcRun10s)->Unit(benchmark::kMillisecond);

void BM_Se3Run10s(benchmark::State& state) {
  Se3Controller controller(Se3Options{}, benchVehicle(), kControlRate_hz);
  benchRun(state, controller);
}
BENCHMARK(BM_Se3Run10s)->Unit(benchmark::kMillisecond);

/// What a tuner pays per candidate before simulating: place every gain, then the pre-check.
void BM_FlEmcDesignAndStabilityCheck(benchmark::State& state) {
  const FlEmcLoopConditions conditions =
      FlEmcLoopConditions::fromScenario(benchScenario(), benchVehicle());
  for (auto _ : state) {
    const FlEmcDesign design(FlEmcOptions{}, kControlRate_hz);
    benchmark::DoNotOptimize(checkFlEmcStability(design, conditions));
  }
}
BENCHMARK(BM_FlEmcDesignAndStabilityCheck)->Unit(benchmark::kMicrosecond);

void BM_FlEmcDesign(benchmark::State& state) {
  for (auto _ : state) {
    const FlEmcDesign design(FlEmcOptions{}, kControlRate_hz);
    benchmark::DoNotOptimize(&design);
  }
}
BENCHMARK(BM_FlEmcDesign)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace flemc

BENCHMARK_MAIN();
