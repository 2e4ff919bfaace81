// Speed of one closed-loop run: 10 s simulated, 500 Hz controller, 1 kHz physics (issue 4
// target: <= 5 ms wall on one core, i.e. >= 2000x real time).
//   flemc_bench_simulation --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include "flemc/control/fl_emc_controller.hpp"
#include "flemc/control/indi_controller.hpp"
#include "flemc/control/se3_controller.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "flemc/sim/mt19937_64.hpp"
#include "bench_scenario.hpp"

namespace flemc {
namespace {

using bench::benchScenario;
using bench::benchVehicle;
using bench::kDuration_s;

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

void runBenchmark(benchmark::State& state, Controller& controller, bool with_log,
                  const Scenario& scenario = benchScenario()) {
  const Vehicle v = benchVehicle();
  ClosedLoopSimulator sim(v, scenario);
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, kDuration_s);
  SimulationLog log;
  log.reserve(sim.logRowCount(reference));
  double simulated_s = 0.0;  // what was flown: a run that diverges stops early
  for (auto _ : state) {
    SimulationResult r = sim.run(controller, reference, with_log ? &log : nullptr);
    simulated_s += r.simulated_s;
    benchmark::DoNotOptimize(r);
  }
  state.counters["realtime_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["simulated_s"] =
      simulated_s / static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
}

void BM_SimulatorOnly(benchmark::State& state) {
  HoldController hold(benchVehicle().hoverRotorSpeed());
  // Held rotor speeds drift off in the wind: a wide divergence bound lets the run fly 10 s.
  constexpr double kDriftAllowance_m = 1e3;
  Scenario scenario = benchScenario();
  scenario.divergence_position_error_m = kDriftAllowance_m;
  runBenchmark(state, hold, state.range(0) != 0, scenario);
}
BENCHMARK(BM_SimulatorOnly)->Arg(0)->Arg(1)->ArgName("log")->Unit(benchmark::kMillisecond);

/// The closed loop of the target: the FL-EMC controller (default options) in the loop.
void BM_FlEmcClosedLoop(benchmark::State& state) {
  FlEmcController controller(FlEmcOptions{}, benchVehicle(), benchScenario().controller_rate_hz);
  runBenchmark(state, controller, state.range(0) != 0);
}
BENCHMARK(BM_FlEmcClosedLoop)->Arg(0)->Arg(1)->ArgName("log")->Unit(benchmark::kMillisecond);

void BM_Se3ClosedLoop(benchmark::State& state) {
  Se3Controller controller(Se3Options{}, benchVehicle(), benchScenario().controller_rate_hz);
  runBenchmark(state, controller, state.range(0) != 0);
}
BENCHMARK(BM_Se3ClosedLoop)->Arg(0)->Arg(1)->ArgName("log")->Unit(benchmark::kMillisecond);

void BM_IndiClosedLoop(benchmark::State& state) {
  IndiController controller(IndiOptions{}, benchVehicle(), benchScenario().controller_rate_hz);
  runBenchmark(state, controller, state.range(0) != 0);
}
BENCHMARK(BM_IndiClosedLoop)->Arg(0)->Arg(1)->ArgName("log")->Unit(benchmark::kMillisecond);

// One raw 64-bit draw: flemc's engine beside the standard library's (the same sequence).
template <class Engine>
void BM_EngineDraw(benchmark::State& state) {
  Engine engine(42);
  for (auto _ : state) benchmark::DoNotOptimize(engine());
}
BENCHMARK(BM_EngineDraw<Mt19937_64>)->Name("BM_EngineDraw/flemc");
BENCHMARK(BM_EngineDraw<std::mt19937_64>)->Name("BM_EngineDraw/std");

}  // namespace
}  // namespace flemc

BENCHMARK_MAIN();
