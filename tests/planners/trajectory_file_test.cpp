#include "flemc/planners/trajectory_file.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "flemc/config/config.hpp"
#include "flemc/model/flat_map.hpp"
#include "flemc/planners/plan_request.hpp"
#include "flemc/planners/trajectory_export.hpp"

namespace flemc {
namespace {

// The file carries every coefficient with 17 significant digits (a double's round trip), so the
// trajectory read back evaluates to the planned one up to round-off in the comparison itself;
// 1e-12 relative to max(1, |value|) is the bar the brief sets and leaves no room for a lost
// digit (15 digits would already give ~1e-15 relative errors per coefficient times the powers
// of tau, still far below, so this also checks that nothing is truncated to float).
constexpr double kRoundTripTol = 1e-12;
// Samples per trajectory compared (covering every segment and both ends).
constexpr int kComparedSamples = 997;

std::string planConfig(const std::string& yaw) {
  return "vehicle: hummingbird\n"
         "plan:\n"
         "  waypoints: [[0, 0, 1], [2, 1, 1.5], [4, 0, 1.2], [4, 3, 2], [2, 2, 1]]\n"
         "  yaw: " + yaw + "\n"
         "  time_allocation: {method: heuristic}\n";
}

struct Planned {
  Config config;
  PlanRequest request;
  PlanResult result;
  std::string trajectory_yaml;

  explicit Planned(const std::string& yaw)
      : config(loadConfigString(planConfig(yaw), "round_trip.yaml")),
        request(planRequestFromConfig(config.plan, config.vehicle)),
        result(planTrajectory(request, config.vehicle)) {
    for (const auto& [name, text] : renderPlanFiles(result, request, config.vehicle).files) {
      if (name == "trajectory.yaml") trajectory_yaml = text;
    }
  }
};

Planned planAndExport(const std::string& yaw) { return Planned(yaw); }

double scaled(double value) { return kRoundTripTol * std::max(1.0, std::abs(value)); }

void expectNear(const Vec3& a, const Vec3& b, const char* what, double t) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], scaled(b[i])) << what << " at t = " << t;
}

TEST(TrajectoryFile, ReadBackEqualsThePlanThroughTheFlatMap) {
  for (const std::string yaw : {"{mode: constant, value: 0.7}",
                                "{mode: waypoints, values: [0, 1, 2, 3, 3.5]}"}) {
    const Planned p = planAndExport(yaw);
    ASSERT_FALSE(p.trajectory_yaml.empty());
    const PlannedTrajectory& planned = p.result.trajectory;
    const PlannedTrajectory read = parseTrajectoryYaml(p.trajectory_yaml, "trajectory.yaml");
    ASSERT_EQ(read.position().numSegments(), planned.position().numSegments());
    EXPECT_NEAR(read.duration_s(), planned.duration_s(), scaled(planned.duration_s()));
    const FlatMap flat_map(p.config.vehicle.mass_kg, p.config.vehicle.inertia_kgm2);
    for (int k = 0; k <= kComparedSamples; ++k) {
      const double t = planned.duration_s() * k / kComparedSamples;
      const FlatOutputs a = read.sample(t), b = planned.sample(t);
      expectNear(a.r_W, b.r_W, "r", t);
      expectNear(a.v_W, b.v_W, "v", t);
      expectNear(a.a_W, b.a_W, "a", t);
      expectNear(a.jerk_W, b.jerk_W, "jerk", t);
      expectNear(a.snap_W, b.snap_W, "snap", t);
      EXPECT_NEAR(a.psi, b.psi, scaled(b.psi)) << yaw << " t = " << t;
      EXPECT_NEAR(a.psi_rate, b.psi_rate, scaled(b.psi_rate)) << yaw << " t = " << t;
      EXPECT_NEAR(a.psi_acc, b.psi_acc, scaled(b.psi_acc)) << yaw << " t = " << t;
      // What the simulator and the controllers see: the flat map of both.
      const FlatMapResult fa = flat_map.evaluate(a), fb = flat_map.evaluate(b);
      ASSERT_EQ(fb.status, DomainStatus::kInside);
      expectNear(fa.x.euler_xyz, fb.x.euler_xyz, "euler", t);
      expectNear(fa.x.w_B, fb.x.w_B, "w_B", t);
      expectNear(fa.torque_B_Nm, fb.torque_B_Nm, "torque", t);
      EXPECT_NEAR(fa.thrust_N, fb.thrust_N, scaled(fb.thrust_N)) << t;
    }
  }
}

TEST(TrajectoryFile, FollowVelocityFliesTheFitWithinItsStatedError) {
  const Planned p = planAndExport("{mode: follow_velocity}");
  const double fit_error = YAML::Load(p.trajectory_yaml)["yaw_fit_max_error_rad"].as<double>();
  const PlannedTrajectory& planned = p.result.trajectory;
  const PlannedTrajectory read = parseTrajectoryYaml(p.trajectory_yaml, "trajectory.yaml");
  // The file's check points are 200 per segment; a denser grid may find a slightly larger
  // deviation between them, bounded by the curvature over one check interval: allow 10 %.
  constexpr double kBetweenCheckPoints = 1.1;
  for (int k = 0; k <= kComparedSamples; ++k) {
    const double t = planned.duration_s() * k / kComparedSamples;
    const FlatOutputs a = read.sample(t), b = planned.sample(t);
    expectNear(a.r_W, b.r_W, "r", t);
    expectNear(a.snap_W, b.snap_W, "snap", t);
    EXPECT_LE(std::abs(a.psi - b.psi), kBetweenCheckPoints * fit_error + kRoundTripTol) << t;
  }
}

TEST(TrajectoryFile, BadFilesNameFileLineAndKey) {
  const Planned p = planAndExport("{mode: constant, value: 0}");
  const auto expectError = [](const std::string& text, const std::string& fragment) {
    try {
      parseTrajectoryYaml(text, "bad.yaml");
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const TrajectoryFileError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  std::string text = p.trajectory_yaml;
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  expectError("[1, 2]", "bad.yaml:1: expected a map");
  expectError("segments: [", "bad.yaml:");
  expectError(replaced("yaw_mode:", "yaw_mood:"), "unknown key yaw_mood");
  expectError(replaced("duration: ", "duration: -"), "segments[0].duration: must be positive");
  expectError(replaced("x: [", "x: [1, "), "segments[0].x: expected");
  expectError(replaced("y: [0,", "y: [nope,"), "segments[0].y[0]: expected a number");
  expectError(replaced("total_time_s: ", "total_time_s: 1"), "total_time_s:");
  expectError(replaced("position_degree: ", "position_degree: 1"), "outside [0, 9]");
  expectError("position_degree: 9\nyaw_degree: 0\nyaw_mode: constant\n",
              "missing key segments");
  EXPECT_THROW(readTrajectoryYaml("/nonexistent/trajectory.yaml"), TrajectoryFileError);
}

}  // namespace
}  // namespace flemc
