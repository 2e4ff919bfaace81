// Planner benchmarks: the O(N) fixed-time minimum-snap solve against the dense KKT baseline, and
// the time-allocation methods. Run a Release build:
//   build/bench/flemc_bench_planner --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <algorithm>
#include <random>

#include <benchmark/benchmark.h>

#include "flemc/planners/allocation_constraints.hpp"
#include "flemc/planners/dense_min_derivative.hpp"
#include "flemc/planners/min_derivative.hpp"
#include "flemc/planners/time_allocation.hpp"
#include "../tests/support/random_walk.hpp"
#include "peak_memory.hpp"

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

/// A 10-segment 3-D flight for the hummingbird with yaw through every waypoint.
flemc::PlanProblem allocationProblem() {
  flemc::PlanProblem p;
  p.waypoints_W.resize(3, 11);
  p.waypoints_W << 0.0, 2.0, 4.0, 4.0, 2.0, 0.0, -1.0, 0.0, 1.5, 3.0, 2.0,
                   0.0, 1.0, 0.0, 3.0, 2.0, 3.0, 1.5, 0.0, -1.0, 0.5, 1.0,
                   1.0, 1.5, 1.2, 2.0, 1.0, 1.5, 1.2, 1.0, 1.6, 1.3, 1.0;
  p.yaw_mode = flemc::YawMode::kWaypoints;
  p.yaw_waypoints_rad = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 3.0, 2.0, 1.0};
  return p;
}

flemc::Vehicle benchVehicle() {
  flemc::Vehicle v;  // defaults: the AscTec Hummingbird
  v.rotors = flemc::makeRotorLayout(flemc::RotorLayout::kX, 0.17);
  return v;
}

void BM_Allocation(benchmark::State& state, flemc::AllocationMethod method) {
  const flemc::Vehicle vehicle = benchVehicle();
  const flemc::DynamicLimits limits = flemc::DynamicLimits::forVehicle(vehicle, 3.0, 5.0, 0.5, 4.0, 1.5);
  flemc::TrajectoryBuilder builder(allocationProblem());
  flemc::AllocationOptions options;
  options.method = method;
  int iterations = 0;
  bool feasible = true;
  for (auto _ : state) {
    const flemc::AllocationSummary s = flemc::allocateTimes(builder, vehicle, limits, options);
    iterations = s.iterations;
    feasible = feasible && s.feasibility.feasible;
    benchmark::DoNotOptimize(s.total_time_s);
  }
  state.counters["solver_iterations"] = iterations;
  state.counters["feasible"] = feasible ? 1 : 0;
}
/// One evaluation of every peak constraint row (values, optionally the duration Jacobian) at
/// N = 10: the cost of one time-allocation iteration outside the optimiser.
void BM_PeakConstraints(benchmark::State& state) {
  const flemc::Vehicle vehicle = benchVehicle();
  const flemc::DynamicLimits limits = flemc::DynamicLimits::forVehicle(vehicle, 3.0, 5.0, 0.5, 4.0, 1.5);
  flemc::TrajectoryBuilder builder(allocationProblem());
  builder.solve(flemc::trapezoidalDurations(builder.problem().waypoints_W, limits));
  flemc::AllocationConstraints constraints(vehicle, limits, builder.problem(), 16);
  Eigen::VectorXd g;
  Eigen::MatrixXd J;
  const bool jacobian = state.range(0) != 0;
  for (auto _ : state) {
    constraints.evaluate(builder, g, jacobian ? &J : nullptr);
    benchmark::DoNotOptimize(g.data());
  }
  state.counters["rows"] = constraints.numConstraints();
}
BENCHMARK(BM_PeakConstraints)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// Allocation with every limit on a random walk of range(0) segments (seed 1), yaw mode range(1)
/// (0 constant, 1 waypoints, 2 follow_velocity): time, solver iterations, time per iteration,
/// total plan time, whether the dense check holds, and the peak resident memory the solve added
/// (peak_rss_growth_MiB; Linux and glibc only: see peak_memory.hpp).
void BM_AllocationRandomWalk(benchmark::State& state, flemc::AllocationMethod method) {
  constexpr flemc::YawMode kModes[] = {flemc::YawMode::kConstant, flemc::YawMode::kWaypoints,
                                       flemc::YawMode::kFollowVelocity};
  const flemc::Vehicle vehicle = benchVehicle();
  const flemc::DynamicLimits limits = flemc::DynamicLimits::forVehicle(vehicle, 3.0, 5.0, 0.5, 4.0, 1.5);
  flemc::TrajectoryBuilder builder(flemc::testing::randomWalk(
      static_cast<int>(state.range(0)), 1u, kModes[state.range(1)]));
  flemc::AllocationOptions options;
  options.method = method;
  flemc::AllocationSummary s;
  flemc::bench::PeakResidentMemory memory;
  const bool measure_memory = memory.start();
  for (auto _ : state) {
    s = flemc::allocateTimes(builder, vehicle, limits, options);
    // Through a const copy: the read-write form of DoNotOptimize may move a double through an
    // integer register with this compiler and corrupted total_time_s.
    const double total_time_s = s.total_time_s;
    benchmark::DoNotOptimize(total_time_s);
  }
  state.counters["solver_iterations"] = s.iterations;
  state.counters["ms_per_iteration"] = s.solve_time_ms / std::max(1, s.iterations);
  state.counters["plan_time_s"] = s.total_time_s;
  state.counters["feasible"] = s.feasibility.feasible ? 1 : 0;
  state.counters["success"] = s.status == flemc::AllocationStatus::kSuccess ? 1 : 0;
  state.counters["converged"] = s.converged ? 1 : 0;
  if (measure_memory) {
    if (const auto growth = memory.growthMiB()) state.counters["peak_rss_growth_MiB"] = *growth;
  }
}
// Iterations(1) for the long ones: each is seconds; the counters, not the spread, are the point.
BENCHMARK_CAPTURE(BM_AllocationRandomWalk, nlopt, flemc::AllocationMethod::kNlopt)
    ->ArgsProduct({{10, 100, 500, 1000}, {0, 1, 2}})->Iterations(1)->Unit(benchmark::kMillisecond);
// 100 and more segments: the banded Jacobian with ipopt's limited-memory Hessian (N > 65).
// 1000: minutes each.
BENCHMARK_CAPTURE(BM_AllocationRandomWalk, ipopt, flemc::AllocationMethod::kIpopt)
    ->ArgsProduct({{10, 30, 100, 300, 1000}, {0, 1, 2}})
    ->Iterations(1)->Unit(benchmark::kMillisecond);

/// ipopt on eight random walks of range(0) segments (seeds 1-8), yaw mode range(1): how many
/// succeed (feasible on the dense check), how many of those converged, and the iterations in
/// all; one pass over the seeds.
void BM_AllocationRandomWalkSeeds(benchmark::State& state) {
  constexpr flemc::YawMode kModes[] = {flemc::YawMode::kConstant, flemc::YawMode::kWaypoints,
                                       flemc::YawMode::kFollowVelocity};
  constexpr unsigned kSeeds = 8;
  const flemc::Vehicle vehicle = benchVehicle();
  const flemc::DynamicLimits limits = flemc::DynamicLimits::forVehicle(vehicle, 3.0, 5.0, 0.5, 4.0, 1.5);
  flemc::AllocationOptions options;
  options.method = flemc::AllocationMethod::kIpopt;
  int succeeded = 0, converged = 0, iterations = 0;
  for (auto _ : state) {
    for (unsigned seed = 1; seed <= kSeeds; ++seed) {
      flemc::TrajectoryBuilder builder(flemc::testing::randomWalk(
          static_cast<int>(state.range(0)), seed, kModes[state.range(1)]));
      const flemc::AllocationSummary s = flemc::allocateTimes(builder, vehicle, limits, options);
      const bool success = s.status == flemc::AllocationStatus::kSuccess && s.feasibility.feasible;
      succeeded += success ? 1 : 0;
      converged += success && s.converged ? 1 : 0;
      iterations += s.iterations;
    }
  }
  state.counters["seeds"] = kSeeds;
  state.counters["succeeded"] = succeeded;
  state.counters["converged"] = converged;  // of the succeeded: the rest are ipopt's best feasible point
  state.counters["solver_iterations"] = iterations;
}
BENCHMARK(BM_AllocationRandomWalkSeeds)->ArgsProduct({{100}, {0, 1, 2}})->Iterations(1)->Unit(benchmark::kSecond);

BENCHMARK_CAPTURE(BM_Allocation, ipopt_N10, flemc::AllocationMethod::kIpopt)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Allocation, nlopt_N10, flemc::AllocationMethod::kNlopt)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Allocation, heuristic_N10, flemc::AllocationMethod::kHeuristic)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
