// Speed of one tuning cost evaluation: one FL-EMC (or SE(3)) candidate flown through every
// training scenario (8 scenarios x 10 s, 500 Hz controller, 1 kHz physics, wind, turbulence,
// sensor noise), serially and on the thread pool. The speed-up is the ratio of the two
// real times; the results are bit-identical (tests/tune/thread_pool_test.cpp).
//   flemc_bench_tuning --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <thread>

#include "flemc/config/config.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "flemc/tune/closed_loop_cost.hpp"
#include "flemc/tune/controller_designs.hpp"
#include "flemc/tune/thread_pool.hpp"

namespace flemc {
namespace {

constexpr double kDuration_s = 10.0;
constexpr int kScenarios = 8;

std::vector<Scenario> benchScenarios() {
  std::vector<Scenario> list;
  for (int i = 0; i < kScenarios; ++i) {
    Scenario s;
    // Appended, not "s" + std::to_string(i): GCC 12's -Wrestrict false positive on that
    // operator+ at -O2 breaks the -Werror build.
    s.name = "s";
    s.name += std::to_string(i);
    s.duration_s = kDuration_s;
    s.seed = 100 + static_cast<std::uint64_t>(i);
    s.initial_error.position_W_m = Vec3(0.2, -0.1, 0.05 * i);
    s.sensors.position.noise_sigma_m = 0.002;
    s.sensors.attitude.noise_sigma_rad = 0.002;
    s.sensors.gyro.noise_sigma_rad_s = 0.005;
    s.sensors.accelerometer.noise_sigma_m_s2 = 0.05;
    s.wind.mean_W_m_s = Vec3(0.5 * i, 1.0, 0.0);
    s.wind.turbulence.intensity_m_s = Vec3::Constant(0.5);
    s.mismatch.mass_scale = 1.0 + 0.02 * i;
    list.push_back(s);
  }
  return list;
}

/// range(0): 0 = FL-EMC, 1 = SE(3); range(1): threads (1 = serial, 0 = one per core).
void BM_CostEvaluation(benchmark::State& state) {
  const Config config = loadConfigString("vehicle: hummingbird\n", "bench.yaml");
  const ControllerKind kind = state.range(0) == 0 ? ControllerKind::kFlEmc : ControllerKind::kSe3;
  const auto design = makeTunableController(kind, config);
  const TunedParameters tuned(*design, {});
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, kDuration_s);
  const ClosedLoopCostEvaluator evaluator(*design, tuned, config.vehicle, reference,
                                          benchScenarios(), {});
  ThreadPool pool(static_cast<std::size_t>(state.range(1)));
  for (auto _ : state) {
    const CandidateCost c =
        evaluateCandidate(evaluator, tuned.initial(), CostAggregation{}, &pool);
    benchmark::DoNotOptimize(c.cost);
  }
  state.counters["threads"] = static_cast<double>(pool.threadCount());
  state.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(kScenarios) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CostEvaluation)
    ->ArgsProduct({{0, 1}, {1, 0}})
    ->ArgNames({"se3", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// The pre-check alone (FL-EMC design + linear stability over all scenarios).
void BM_PreCheck(benchmark::State& state) {
  const Config config = loadConfigString("vehicle: hummingbird\n", "bench.yaml");
  const auto design = makeTunableController(ControllerKind::kFlEmc, config);
  const TunedParameters tuned(*design, {});
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, kDuration_s);
  const ClosedLoopCostEvaluator evaluator(*design, tuned, config.vehicle, reference,
                                          benchScenarios(), {});
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.rejectionCost(tuned.initial()));
}
BENCHMARK(BM_PreCheck)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace flemc

BENCHMARK_MAIN();
