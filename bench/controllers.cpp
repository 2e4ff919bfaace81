// Cost of the controllers: one update() of FL-EMC, SE(3) and INDI, and the configure-time work a
// tuner pays per candidate (placing every gain, the linear stability pre-check). The 10 s closed
// loop with each is in bench/simulation.cpp.
//   flemc_bench_controllers --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "flemc/control/fl_emc_controller.hpp"
#include "flemc/control/indi_controller.hpp"
#include "flemc/control/se3_controller.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "flemc/sim/loop_conditions.hpp"
#include "bench_scenario.hpp"

namespace flemc {
namespace {

using bench::benchScenario;
using bench::benchVehicle;
using bench::kDuration_s;
const double kControlRate_hz = benchScenario().controller_rate_hz;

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

void BM_IndiUpdate(benchmark::State& state) {
  IndiController controller(IndiOptions{}, benchVehicle(), kControlRate_hz);
  benchUpdate(state, controller);
}
BENCHMARK(BM_IndiUpdate);

/// What a tuner pays per candidate before simulating: place every gain, then the pre-check.
void BM_FlEmcDesignAndStabilityCheck(benchmark::State& state) {
  const FlEmcLoopConditions conditions =
      loopConditionsFromScenario(benchScenario(), benchVehicle());
  for (auto _ : state) {
    const FlEmcDesign design(FlEmcOptions{}, kControlRate_hz,
                             vehicleRotorTimeConstant(benchVehicle()));
    benchmark::DoNotOptimize(checkFlEmcStability(design, conditions));
  }
}
BENCHMARK(BM_FlEmcDesignAndStabilityCheck)->Unit(benchmark::kMicrosecond);

void BM_FlEmcDesign(benchmark::State& state) {
  for (auto _ : state) {
    const FlEmcDesign design(FlEmcOptions{}, kControlRate_hz,
                             vehicleRotorTimeConstant(benchVehicle()));
    benchmark::DoNotOptimize(&design);
  }
}
BENCHMARK(BM_FlEmcDesign)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace flemc

BENCHMARK_MAIN();
