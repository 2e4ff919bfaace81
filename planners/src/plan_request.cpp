#include "flemc/planners/plan_request.hpp"

#include <stdexcept>
#include <string>

namespace flemc {

namespace {

YawMode yawMode(PlanYawMode mode) {
  switch (mode) {
    case PlanYawMode::kConstant: return YawMode::kConstant;
    case PlanYawMode::kWaypoints: return YawMode::kWaypoints;
    case PlanYawMode::kFollowVelocity: return YawMode::kFollowVelocity;
  }
  return YawMode::kConstant;
}

AllocationMethod method(PlanAllocationMethod m) {
  switch (m) {
    case PlanAllocationMethod::kFixed: return AllocationMethod::kFixed;
    case PlanAllocationMethod::kHeuristic: return AllocationMethod::kHeuristic;
    case PlanAllocationMethod::kNlopt: return AllocationMethod::kNlopt;
    case PlanAllocationMethod::kIpopt: return AllocationMethod::kIpopt;
  }
  return AllocationMethod::kHeuristic;
}

}  // namespace

PlanRequest planRequestFromConfig(const PlanConfig& config, const Vehicle& vehicle) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("plan: " + what); };
  if (config.waypoints_m.size() < 2) {
    fail("plan.waypoints needs at least two waypoints, got " + std::to_string(config.waypoints_m.size()));
  }
  PlanRequest r;
  PlanProblem& p = r.problem;
  const int n = static_cast<int>(config.waypoints_m.size());
  p.waypoints_W.resize(3, n);
  for (int i = 0; i < n; ++i) p.waypoints_W.col(i) = config.waypoints_m[static_cast<std::size_t>(i)];
  p.position_order = config.order.position;
  p.yaw_order = config.order.yaw;
  const int boundary_orders = std::min(3, p.position_order - 1);  // velocity, acceleration, jerk
  const auto boundary = [&](const PlanBoundaryConfig& b) {
    Eigen::Matrix3Xd d(3, boundary_orders);
    const Vec3 values[3] = {b.velocity_m_s, b.acceleration_m_s2, b.jerk_m_s3};
    for (int m = 0; m < boundary_orders; ++m) d.col(m) = values[m];
    return d;
  };
  p.start_derivatives_W = boundary(config.start);
  p.end_derivatives_W = boundary(config.end);
  for (const PlanWaypointDerivativeConfig& d : config.waypoint_derivatives) {
    if (d.velocity_m_s) p.fixed.push_back({d.waypoint, 1, *d.velocity_m_s});
    if (d.acceleration_m_s2) p.fixed.push_back({d.waypoint, 2, *d.acceleration_m_s2});
  }
  p.yaw_mode = yawMode(config.yaw.mode);
  p.yaw_rad = config.yaw.value_rad;
  p.yaw_waypoints_rad = config.yaw.values_rad;
  p.follow.blend_start_speed_m_s = config.yaw.blend_start_speed_m_s;
  p.follow.full_follow_speed_m_s = config.yaw.full_follow_speed_m_s;
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }

  const PlanLimitsConfig& l = config.limits;
  r.limits = DynamicLimits::forVehicle(vehicle, l.max_velocity_m_s, l.max_acceleration_m_s2, l.max_tilt_rad,
                                       l.max_body_rate_xy_rad_s, l.max_body_rate_z_rad_s);
  try {
    r.limits.validate();
  } catch (const std::invalid_argument& e) {
    fail(std::string("limits: ") + e.what());
  }
  r.allocation.method = method(config.time_allocation.method);
  r.allocation.objective = config.time_allocation.objective == PlanObjective::kTime
                               ? AllocationObjective::kTime
                               : AllocationObjective::kCostAndTime;
  r.allocation.rho = config.time_allocation.rho;
  r.allocation.max_iterations = config.time_allocation.max_iterations;
  r.allocation.samples_per_segment = config.time_allocation.samples_per_segment;
  try {
    r.allocation.validate();
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  if (config.segment_times_s) r.segment_times_s = *config.segment_times_s;
  if (r.allocation.method == AllocationMethod::kFixed &&
      static_cast<int>(r.segment_times_s.size()) != n - 1) {
    fail("time_allocation.method fixed needs plan.segment_times with " + std::to_string(n - 1) + " entries");
  }
  r.sample_rate_hz = config.sample_rate_hz;
  return r;
}

PlanResult planTrajectory(const PlanRequest& request, const Vehicle& vehicle) {
  TrajectoryBuilder builder(request.problem);
  AllocationSummary summary =
      allocateTimes(builder, vehicle, request.limits, request.allocation, request.segment_times_s);
  return PlanResult{builder.trajectory(), std::move(summary)};
}

}  // namespace flemc
