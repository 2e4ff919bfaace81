#pragma once
// Random-walk plans for the time-allocation tests and benchmarks: the inspection-route-like
// input (many waypoints, random turns, yaw values that wrap around +-pi).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "flemc/planners/trajectory_builder.hpp"

namespace flemc::testing {

/// `segments` steps of 1-4 m in random horizontal directions (height kept in 0.5-3 m, climbs of
/// up to 0.3 m per step), a random yaw in (-pi, pi) at every waypoint, at rest at both ends.
inline PlanProblem randomWalk(int segments, unsigned seed, YawMode mode) {
  constexpr double kMinStepM = 1.0, kMaxStepM = 4.0, kMaxClimbM = 0.3;
  constexpr double kMinHeightM = 0.5, kMaxHeightM = 3.0, kStartHeightM = 1.0;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> step_m(kMinStepM, kMaxStepM);
  std::uniform_real_distribution<double> angle_rad(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> climb_m(-kMaxClimbM, kMaxClimbM);
  PlanProblem p;
  p.waypoints_W.resize(3, segments + 1);
  Vec3 x(0.0, 0.0, kStartHeightM);
  for (int i = 0; i <= segments; ++i) {
    p.waypoints_W.col(i) = x;
    p.yaw_waypoints_rad.push_back(angle_rad(rng));
    const double heading = angle_rad(rng), step = step_m(rng);
    x += Vec3(step * std::cos(heading), step * std::sin(heading), climb_m(rng));
    x.z() = std::clamp(x.z(), kMinHeightM, kMaxHeightM);
  }
  p.yaw_mode = mode;
  return p;
}

}  // namespace flemc::testing
