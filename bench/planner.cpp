// Planner benchmarks: the O(N) fixed-time minimum-snap solve against the dense KKT baseline, and
// the time-allocation methods. Run a Release build:
//   build/bench/flemc_bench_planner --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <random>

#include <benchmark/benchmark.h>

#include "flemc/planners/dense_min_derivative.hpp"
#include "flemc/planners/min_derivative.hpp"

namespace {

using flemc::MinDerivativeProblem;

/// A random 3-D waypoint chain (steps of ~1-3 m) with durations 0.8-2 s, at rest at both ends.
MinDerivativeProblem<3> randomChain(int segments, int order) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> step(-2.0, 2.0), dur(0.8, 2.0);
  MinDerivativeProblem<3> p;
  p.order = order;
  p.waypoints.resize(3, segments + 1);
  p.waypoints.col(0).setZero();
  for (int i = 1; i <= segments; ++i) {
    p.waypoints.col(i) = p.waypoints.col(i - 1) + Eigen::Vector3d(step(rng), step(rng), 0.5 * step(rng));
  }
  p.durations_s.resize(segments);
  for (int i = 0; i < segments; ++i) p.durations_s[i] = dur(rng);
  p.validate();
  return p;
}

void setSegmentCounters(benchmark::State& state, int segments) {
  state.SetItemsProcessed(state.iterations() * segments);
  state.counters["us_per_segment"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * segments * 1e-6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_MinSnap3D_Banded(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const MinDerivativeProblem<3> p = randomChain(n, 4);
  flemc::MinDerivativeWorkspace ws;
  flemc::MinDerivativeSolution<3> sol;
  flemc::solveMinDerivative(p, ws, sol);  // sizes the workspace and the solution
  for (auto _ : state) {
    flemc::solveMinDerivative(p, ws, sol);
    benchmark::DoNotOptimize(sol.cost);
    benchmark::ClobberMemory();
  }
  setSegmentCounters(state, n);
}
BENCHMARK(BM_MinSnap3D_Banded)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000);

void BM_MinSnap3D_DenseKkt(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const MinDerivativeProblem<3> p = randomChain(n, 4);
  for (auto _ : state) {
    const auto result = flemc::solveMinDerivativeDense(p);
    benchmark::DoNotOptimize(result.cost);
  }
  setSegmentCounters(state, n);
}
BENCHMARK(BM_MinSnap3D_DenseKkt)->Arg(10)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
