// Speed of one closed-loop run: 10 s simulated, 500 Hz controller, 1 kHz physics (issue 4
// target: <= 5 ms wall on one core, i.e. >= 2000x real time).
//   flemc_bench_simulation --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "flemc/core/closed_loop.hpp"
#include "flemc/core/hover_reference.hpp"

namespace flemc {
namespace {

constexpr double kDuration_s = 10.0;

Vehicle benchVehicle() {
  Vehicle v;
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.1).asDiagonal();
  return v;
}

/// Realistic sensors, wind with turbulence: everything the simulator can do costs its time.
Scenario benchScenario() {
  Scenario s;
  s.duration_s = kDuration_s;
  s.sensors.position.noise_sigma_m = 0.002;
  s.sensors.attitude.noise_sigma_rad = 0.002;
  s.sensors.gyro.noise_sigma_rad_s = 0.005;
  s.sensors.accelerometer.noise_sigma_m_s2 = 0.05;
  s.wind.mean_W_m_s = Vec3(3.0, 0.0, 0.0);
  s.wind.turbulence.intensity_m_s = Vec3::Constant(0.5);
  return s;
}

/// Holds the hover rotor speeds: the simulator's own cost without a controller's.
class HoldController final : public Controller {
 public:
  explicit HoldController(double speed_rad_s) : command_(Vec4::Constant(speed_rad_s)) {}
  std::string_view name() const override { return "hold"; }
  void reset(const FlatReference&) override {}
  RotorSpeeds update(const Measurements&, const FlatReference&) override { return command_; }

 private:
  RotorSpeeds command_;
};

void runBenchmark(benchmark::State& state, Controller& controller, bool with_log) {
  const Vehicle v = benchVehicle();
  ClosedLoopSimulator sim(v, benchScenario());
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, kDuration_s);
  FlightLog log;
  log.reserve(sim.logRowCount(reference));
  for (auto _ : state) {
    SimulationResult r = sim.run(controller, reference, with_log ? &log : nullptr);
    benchmark::DoNotOptimize(r);
  }
  state.counters["realtime_factor"] = benchmark::Counter(
      kDuration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_SimulatorOnly(benchmark::State& state) {
  HoldController hold(benchVehicle().hoverRotorSpeed());
  runBenchmark(state, hold, state.range(0) != 0);
}
BENCHMARK(BM_SimulatorOnly)->Arg(0)->Arg(1)->ArgName("log")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace flemc

BENCHMARK_MAIN();
