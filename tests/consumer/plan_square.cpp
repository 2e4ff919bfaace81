// Plans a minimum-snap trajectory around a square for the Hummingbird preset with flemc's
// installed libraries and prints its duration and the feed-forward at mid-flight.
#include <cstdio>

#include "flemc/config/config.hpp"
#include "flemc/model/flat_map.hpp"
#include "flemc/planners/plan_request.hpp"

int main() {
  const flemc::Config config = flemc::loadConfigString(R"(
vehicle: hummingbird
plan:
  waypoints: [[0, 0, 1], [2, 0, 1], [2, 2, 1.5], [0, 2, 1], [0, 0, 1]]
  time_allocation: {method: nlopt}
  limits: {max_velocity: 2.0, max_acceleration: 4.0}
)", "plan_square.yaml");
  const flemc::PlanRequest request = flemc::planRequestFromConfig(config.plan, config.vehicle);
  const flemc::PlanResult plan = flemc::planTrajectory(request, config.vehicle);
  const double t_mid = 0.5 * plan.trajectory.duration_s();
  const flemc::FlatOutputs mid = plan.trajectory.sample(t_mid);
  // The flat map turns the flat outputs into the full feed-forward: attitude, rates, thrust.
  const flemc::FlatMap flat_map(config.vehicle.mass_kg, config.vehicle.inertia_kgm2);
  const flemc::FlatMapResult ff = flat_map.evaluate(mid);
  std::printf("%zu segments, %.3f s, feasible: %s\n", plan.allocation.durations_s.size(),
              plan.allocation.total_time_s, plan.allocation.feasibility.feasible ? "yes" : "no");
  std::printf("at t = %.3f s: position [%.3f, %.3f, %.3f] m, thrust %.3f N\n", t_mid,
              mid.r_W.x(), mid.r_W.y(), mid.r_W.z(), ff.thrust_N);
  return plan.allocation.feasibility.feasible ? 0 : 1;
}
