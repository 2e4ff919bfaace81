// The `plan:` section: defaults, a full section read back, and each cross-field rule naming the
// key and line.
#include <gtest/gtest.h>

#include <string>

#include "support/config_test_util.hpp"
#include "flemc/config/config.hpp"

namespace flemc {
namespace {

Config load(const std::string& plan) {
  return loadConfigString("vehicle: hummingbird\nplan:\n" + plan, "plan.yaml");
}

TEST(PlanConfig, ReadsEveryKey) {
  const Config c = load(
      "  waypoints: [[0, 0, 1], [1, 0, 1], [1, 1, 2]]\n"
      "  segment_times: [1.5, 2.0]\n"
      "  yaw: {mode: waypoints, values: [0, 1, 2]}\n"
      "  start: {velocity: [0.5, 0, 0]}\n"
      "  end: {acceleration: [0, 0, 1]}\n"
      "  waypoint_derivatives: [{waypoint: 1, velocity: [1, 0, 0]}]\n"
      "  time_allocation: {method: ipopt, objective: cost_and_time, rho: 10, max_iterations: 50}\n"
      "  limits: {max_velocity: 2, max_acceleration: 4, max_tilt: 0.4, max_body_rate_xy: 3, "
      "max_body_rate_z: 1}\n"
      "  order: {position: 5, yaw: 4}\n"
      "  sample_rate_hz: 50\n");
  const PlanConfig& p = c.plan;
  ASSERT_EQ(p.waypoints_m.size(), 3u);
  EXPECT_EQ(p.waypoints_m[2], Vec3(1, 1, 2));
  EXPECT_EQ(*p.segment_times_s, (std::vector<double>{1.5, 2.0}));
  EXPECT_EQ(p.yaw.mode, PlanYawMode::kWaypoints);
  EXPECT_EQ(p.start.velocity_m_s, Vec3(0.5, 0, 0));
  EXPECT_EQ(p.end.acceleration_m_s2, Vec3(0, 0, 1));
  EXPECT_EQ(*p.waypoint_derivatives[0].velocity_m_s, Vec3(1, 0, 0));
  EXPECT_EQ(p.time_allocation.method, PlanAllocationMethod::kIpopt);
  EXPECT_EQ(p.time_allocation.objective, PlanObjective::kCostAndTime);
  EXPECT_EQ(p.limits.max_tilt_rad, 0.4);
  EXPECT_EQ(p.order.position, 5);
  EXPECT_EQ(p.sample_rate_hz, 50.0);
  // What `flemc config --defaults` prints for the section loads back.
  const Config d = loadConfigString(defaultConfigYaml(), "defaults.yaml");
  EXPECT_TRUE(d.plan.waypoints_m.empty());
  EXPECT_EQ(d.plan.time_allocation.method, PlanAllocationMethod::kHeuristic);
}

TEST(PlanConfig, CrossFieldRulesNameKeyAndLine) {
  using testing::expectConfigError;
  expectConfigError([] { load("  waypoints: [[0, 0, 1]]\n"); }, "plan.waypoints", 3, "plan.yaml",
                    "at least two");
  expectConfigError([] { load("  waypoints:\n    - [0, 0, 1]\n    - [0, 0, 1]\n"); }, "plan.waypoints[1]",
                    5, "plan.yaml", "repeats");
  expectConfigError([] { load("  waypoints: [[0, 0, 1], [1, 0, 1]]\n  segment_times: [1, 2]\n"); },
                    "plan.segment_times", 4, "plan.yaml", "one duration per segment");
  expectConfigError([] { load("  waypoints: [[0, 0, 1], [1, 0, 1]]\n  segment_times: [-1]\n"); },
                    "plan.segment_times[0]", 4, "plan.yaml", "> 0");
  expectConfigError(
      [] { load("  waypoints: [[0, 0, 1], [1, 0, 1]]\n  time_allocation: {method: fixed}\n"); },
      "plan.time_allocation", 4, "plan.yaml", "segment_times");
  expectConfigError(
      [] { load("  waypoints: [[0, 0, 1], [1, 0, 1]]\n  yaw: {mode: waypoints, values: [1]}\n"); },
      "plan.yaw", 4, "plan.yaml", "one value per waypoint");
  expectConfigError(
      [] { load("  waypoints: [[0, 0, 1], [1, 0, 1]]\n  waypoint_derivatives: [{waypoint: 1, velocity: [1, 0, 0]}]\n"); },
      "plan.waypoint_derivatives[0]", 4, "plan.yaml", "interior");
  expectConfigError([] { load("  waypoints: [[0, 0, 1], [1, 0, 1]]\n  limits: {max_tilt: 2}\n"); },
                    "plan.limits.max_tilt", 4, "plan.yaml", "< 1.57");
  expectConfigError([] { load("  waypoints: [[0, 0, 1], [1, 0, 1]]\n  order: {position: 2}\n"); },
                    "plan.order.position", 4, "plan.yaml", "in [3");
  expectConfigError([] { load("  waypoints: [[0, 0, 1], [1, 0, 1]]\n  yaw: {mode: sideways}\n"); },
                    "plan.yaw.mode", 4, "plan.yaml", "follow_velocity");
  expectConfigError(
      [] { load("  waypoints: [[0, 0, 1], [1, 0, 1]]\n  order: {position: 3}\n  start: {jerk: [1, 0, 0]}\n"); },
      "plan.start.jerk", 5, "plan.yaml", "order.position >= 4");
}

}  // namespace
}  // namespace flemc
