#pragma once
// The Python Trajectory object: the plan (request and result) and the vehicle it was planned
// for; flemc.simulate flies it.

#include "bindings.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/planners/plan_request.hpp"

namespace flemc::python {

struct PyTrajectory {
  PlanRequest request;
  PlanResult result;
  Vehicle vehicle;
};

/// flemc.plan(config).
PyTrajectory planFromConfig(const PyConfig& config);

}  // namespace flemc::python
