#pragma once
// Time allocation: the segment durations of a plan.
//   fixed      the user's durations;
//   heuristic  per segment a trapezoidal-velocity time from max_velocity / max_acceleration,
//              then one uniform time scale (repeated until it settles) so that the solved
//              polynomial meets |v| and |a|, then the segments that break any limit on the
//              dense check are stretched until it passes (locally or uniformly, the shorter);
//   nlopt      minimise J + rho sum T (J the position cost) with analytic gradients (envelope
//              theorem) by L-BFGS over log T, the dynamic limits as smooth quadratic penalties,
//              by default until its progress stalls (max_iterations = 0; see allocateNlopt);
//   ipopt      hard constraints on every limit through the flat map: per segment the peak of
//              each limit (grid of samples_per_segment intervals, refined to the exact peak for
//              rows near their bound; see AllocationConstraints), objective sum T (fastest within
//              the polynomial class) or J + rho sum T, exact Jacobian (duration sensitivities of
//              the banded solve + dual numbers through the flat map), a limited-memory BFGS
//              Hessian (see IpoptHessian).
// An optimiser's result that breaks a limit between its grid points is stretched the same way
// (when that adds at most a few percent), so success always means the dense check holds.
// Every method ends with the dense feasibility check; the result is a summary, never a throw,
// except for input that no method can use (std::invalid_argument, message names the rule).

#include <span>
#include <string>
#include <vector>

#include "flemc/model/vehicle.hpp"
#include "flemc/planners/allocation_constraints.hpp"
#include "flemc/planners/feasibility.hpp"
#include "flemc/planners/trajectory_builder.hpp"

namespace flemc {

enum class AllocationMethod { kFixed, kHeuristic, kNlopt, kIpopt };
enum class AllocationObjective {
  kTime,         ///< sum T (ipopt only)
  kCostAndTime,  ///< J + rho sum T
};

struct AllocationOptions {
  AllocationMethod method = AllocationMethod::kHeuristic;
  AllocationObjective objective = AllocationObjective::kTime;  ///< ipopt; nlopt always J + rho sum T
  double rho = 100.0;             ///< weight of the total time in J + rho sum T [J per s]
  /// Solver iterations (ipopt) / evaluations (nlopt); 0: automatic (ipopt
  /// kIpoptAutomaticIterations; nlopt until its progress stalls, see allocateNlopt).
  int max_iterations = 0;
  int samples_per_segment = 16;   ///< peak-search grid intervals per segment (ipopt, nlopt)
  int check_factor = 10;          ///< the final check samples this many times more densely
  double penalty_weight = 1e3;    ///< nlopt: penalty weight relative to the initial objective
  double min_duration_s = 1e-2;   ///< lower bound of every duration during optimisation [s]
  /// ipopt: durations on each side of a segment whose Jacobian columns its limit rows keep
  /// (kJacobianBandSegments; see there). Plans longer than 2 band + 1 segments get the banded
  /// Jacobian and ipopt's limited-memory Hessian; shorter ones the whole Jacobian and flemc's
  /// dense BFGS. Not a config key: tests and benchmarks compare the two forms with it.
  int jacobian_band_segments = kJacobianBandSegments;
  void validate() const;          ///< throws std::invalid_argument naming the broken rule
};

/// ipopt's iteration limit per solve when AllocationOptions::max_iterations is 0 (automatic):
/// 200 with the whole Jacobian and flemc's dense BFGS (plans of up to 2 band + 1 segments: 17-180
/// iterations on the tests' and benchmarks' plans), 1000 with the banded Jacobian and ipopt's
/// limited-memory Hessian, which needs more (48-520 on the benchmark's 100-1000 segment walks).
inline constexpr int kIpoptAutomaticIterations = 200;
inline constexpr int kIpoptAutomaticIterationsBanded = 1000;

enum class AllocationStatus {
  kSuccess,          ///< solved and the dense check holds every limit
  kLimitsViolated,   ///< a trajectory was produced but the check found violated limits
  kSolverFailure,    ///< the optimiser failed (message says how); durations are its last iterate
};

struct AllocationSummary {
  AllocationStatus status = AllocationStatus::kSuccess;
  std::string message;          ///< solver status / violated limits, human readable
  std::vector<double> durations_s;
  double total_time_s = 0.0;
  double cost = 0.0;            ///< position J of the final trajectory
  int iterations = 0;
  /// False where the optimiser stopped before its convergence test held (nlopt at its
  /// evaluation limit; ipopt at its limit or failing, returning the fastest point it evaluated
  /// that meets every peak constraint): the plan may be feasible but is not a proven optimum.
  bool converged = true;
  double solve_time_ms = 0.0;   ///< wall time of the allocation (all solves, the check included)
  FeasibilityReport feasibility;
};

/// Throws std::invalid_argument when the boundary or interior derivative constraints already
/// break a limit (no trajectory can then meet the limits), naming the constraint and the limit.
void checkBoundaryLimits(const PlanProblem& problem, const Vehicle& vehicle, const DynamicLimits& limits);

/// Trapezoidal-velocity duration of each segment from its straight-line length.
std::vector<double> trapezoidalDurations(const Eigen::Matrix3Xd& waypoints_W, const DynamicLimits& limits);

/// The heuristic's estimate before its dense-check stretch: trapezoidal durations uniformly
/// scaled until the solved polynomial meets |v| and |a| (the optimisers' usual start).
std::vector<double> heuristicEstimate(TrajectoryBuilder& builder, const DynamicLimits& limits);

/// Runs the chosen method. `fixed_durations_s` is used by kFixed (and must then have N entries)
/// and ignored otherwise. Leaves `builder` solved at the returned durations.
AllocationSummary allocateTimes(TrajectoryBuilder& builder, const Vehicle& vehicle,
                                const DynamicLimits& limits, const AllocationOptions& options,
                                std::span<const double> fixed_durations_s = {});

// The optimisers, each starting from `initial_s` (used by allocateTimes; exposed for tests and
// benchmarks). They return the durations, iterations and status/message, without the check.
AllocationSummary allocateNlopt(TrajectoryBuilder& builder, const Vehicle& vehicle,
                                const DynamicLimits& limits, const AllocationOptions& options,
                                std::span<const double> initial_s);
/// How allocateIpopt approximates the Lagrangian's Hessian: kDense hands ipopt a dense N x N
/// limited-memory BFGS matrix (the same kind of approximation as ipopt's, but without its
/// low-rank KKT updates: much faster for few durations) and, when a solve fails with it, solves
/// the allocation again with kLimitedMemory, ipopt's own. Plans longer than
/// 2 AllocationOptions::jacobian_band_segments + 1 always use kLimitedMemory (with the banded
/// Jacobian a dense N x N Hessian block would make each KKT solve O(N^3)).
enum class IpoptHessian { kDense, kLimitedMemory };

AllocationSummary allocateIpopt(TrajectoryBuilder& builder, const Vehicle& vehicle,
                                const DynamicLimits& limits, const AllocationOptions& options,
                                std::span<const double> initial_s,
                                IpoptHessian hessian = IpoptHessian::kDense);

const char* methodName(AllocationMethod method);

}  // namespace flemc
