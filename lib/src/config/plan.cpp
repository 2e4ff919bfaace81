#include "flemc/config/plan.hpp"

#include <string>

namespace flemc {

void PlanYawConfig::check(const CheckContext& c) const {
  c.require(full_follow_speed_m_s > blend_start_speed_m_s, {"full_follow_speed", "blend_start_speed"},
            "full_follow_speed must be above blend_start_speed (" +
                formatConfigNumber(full_follow_speed_m_s) + " <= " +
                formatConfigNumber(blend_start_speed_m_s) + ")");
}

void PlanConfig::check(const CheckContext& c) const {
  const std::size_t n = waypoints_m.size();
  c.require(n != 1, "waypoints", "a plan needs at least two waypoints, got 1");
  for (std::size_t i = 0; i + 1 < n; ++i) {
    c.require((waypoints_m[i + 1] - waypoints_m[i]).norm() >= kMinWaypointSpacingM,
              elementKeyPath("waypoints", i + 1),
              "repeats waypoint " + std::to_string(i) + " (consecutive waypoints must differ)");
  }
  if (segment_times_s) {
    c.require(n >= 2 && segment_times_s->size() == n - 1, "segment_times",
              "needs one duration per segment: " + std::to_string(n >= 1 ? n - 1 : 0) +
                  " for " + std::to_string(n) + " waypoints, got " +
                  std::to_string(segment_times_s->size()));
  }
  c.require(time_allocation.method != PlanAllocationMethod::kFixed || segment_times_s.has_value(),
            {"time_allocation", "segment_times"},
            "time_allocation.method fixed needs plan.segment_times");
  if (yaw.mode == PlanYawMode::kWaypoints && n > 0) {
    c.require(yaw.values_rad.size() == n, "yaw",
              "yaw mode waypoints needs one value per waypoint: " +
                  std::to_string(yaw.values_rad.size()) + " values for " + std::to_string(n) +
                  " waypoints");
  }
  for (std::size_t i = 0; i < waypoint_derivatives.size(); ++i) {
    const PlanWaypointDerivativeConfig& d = waypoint_derivatives[i];
    const std::string key = elementKeyPath("waypoint_derivatives", i);
    c.require(n >= 3 && d.waypoint >= 1 && static_cast<std::size_t>(d.waypoint) + 1 < n, key,
              "waypoint " + std::to_string(d.waypoint) + " is not an interior waypoint (1 .. " +
                  std::to_string(n >= 2 ? n - 2 : 0) + ")");
    c.require(d.velocity_m_s || d.acceleration_m_s2, key, "give a velocity and/or an acceleration");
    for (std::size_t j = 0; j < i; ++j) {
      c.require(waypoint_derivatives[j].waypoint != d.waypoint, key,
                "waypoint " + std::to_string(d.waypoint) + " is listed twice");
    }
  }
  if (order.position < 4) {
    c.require(start.jerk_m_s3.isZero(0.0), "start.jerk", "needs order.position >= 4");
    c.require(end.jerk_m_s3.isZero(0.0), "end.jerk", "needs order.position >= 4");
  }
}

}  // namespace flemc
