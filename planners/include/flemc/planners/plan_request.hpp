#pragma once
// From the `plan:` config section to a planned trajectory: the request (problem, limits,
// allocation options) and the one call that plans it.

#include <vector>

#include "flemc/config/plan.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/planners/time_allocation.hpp"
#include "flemc/planners/trajectory.hpp"
#include "flemc/planners/trajectory_builder.hpp"

namespace flemc {

struct PlanRequest {
  PlanProblem problem;
  DynamicLimits limits;
  AllocationOptions allocation;
  std::vector<double> segment_times_s;  ///< used by the fixed method
  double sample_rate_hz = 100.0;
};

/// Throws std::invalid_argument naming the `plan.` key for input the planner cannot use.
PlanRequest planRequestFromConfig(const PlanConfig& config, const Vehicle& vehicle);

struct PlanResult {
  PlannedTrajectory trajectory;
  AllocationSummary allocation;
};

/// Plans the request: time allocation, then the final trajectory. Throws std::invalid_argument
/// for input no trajectory can satisfy (boundary conditions beyond the limits, ...); solver
/// trouble is reported in allocation.status.
PlanResult planTrajectory(const PlanRequest& request, const Vehicle& vehicle);

}  // namespace flemc
