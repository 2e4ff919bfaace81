#include "flemc/config/plan.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace flemc {

void PlanYawConfig::check(const CheckContext& c) const {
  c.require(full_follow_speed_m_s > blend_start_speed_m_s, {"full_follow_speed", "blend_start_speed"},
            "full_follow_speed must be above blend_start_speed (" +
                formatConfigNumber(full_follow_speed_m_s) + " <= " +
                formatConfigNumber(blend_start_speed_m_s) + ")");
}

void PlanExcitationConfig::check(const CheckContext& c) const {
  c.require(max_frequency_hz > min_frequency_hz, {"max_frequency", "min_frequency"},
            "max_frequency must be above min_frequency (" + formatConfigNumber(max_frequency_hz) +
                " <= " + formatConfigNumber(min_frequency_hz) + ")");
  // The multisines are harmonics of 1 / duration; each of the four channels (x, y, z, yaw)
  // needs at least one inside [min_frequency, max_frequency].
  const double harmonics = std::floor(max_frequency_hz * duration_s + kExcitationHarmonicSlack) -
                           std::ceil(min_frequency_hz * duration_s - kExcitationHarmonicSlack) + 1.0;
  c.require(harmonics >= kExcitationChannels, {"duration", "min_frequency", "max_frequency"},
            "the band [" + formatConfigNumber(min_frequency_hz) + ", " +
                formatConfigNumber(max_frequency_hz) + "] Hz holds " +
                formatConfigNumber(std::max(harmonics, 0.0)) + " harmonics of 1 / duration (" +
                formatConfigNumber(duration_s) + " s); the four channels x, y, z, yaw need at least " +
                std::to_string(kExcitationChannels) + ": lengthen duration or widen the band");
  const double needed_s = 2.0 * ramp_s + 1.0 / min_frequency_hz;
  c.require(duration_s >= needed_s, {"duration", "ramp", "min_frequency"},
            "duration " + formatConfigNumber(duration_s) + " s is too short: the two ramps (" +
                formatConfigNumber(ramp_s) + " s each) and one period of min_frequency (" +
                formatConfigNumber(1.0 / min_frequency_hz) + " s) need " +
                formatConfigNumber(needed_s) + " s");
  const double knots_per_period = 1.0 / (max_frequency_hz * knot_interval_s);
  c.require(knots_per_period >= kExcitationMinKnotsPerPeriod, {"knot_interval", "max_frequency"},
            "knot_interval " + formatConfigNumber(knot_interval_s) + " s gives " +
                formatConfigNumber(knots_per_period) + " knots per period of max_frequency; at least " +
                formatConfigNumber(kExcitationMinKnotsPerPeriod) + " are needed");
  c.require(amplitude_m.maxCoeff() > 0.0 || yaw_amplitude_rad > 0.0, {"amplitude", "yaw_amplitude"},
            "every amplitude is zero: nothing would be excited");
}

void PlanConfig::check(const CheckContext& c) const {
  const std::size_t n = waypoints_m.size();
  if (mode == PlanMode::kExcitation) {
    c.require(n == 0, "waypoints",
              "mode excitation plans around plan.excitation.center: remove plan.waypoints");
    return;
  }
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
