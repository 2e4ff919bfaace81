#include "flemc/planners/trajectory_builder.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace flemc {

namespace {
// A stream, not operator+ chains: those trip GCC 12's false -Wrestrict positive at -O2.
std::string point(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return out.str();
}
}  // namespace

void PlanProblem::validate() const {
  const auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (waypoints_W.cols() < 2) {
    fail("a plan needs at least two waypoints, got " + std::to_string(waypoints_W.cols()));
  }
  for (Eigen::Index i = 0; i < waypoints_W.cols(); ++i) {
    if (!waypoints_W.col(i).allFinite()) fail("waypoint " + std::to_string(i) + " is not finite");
  }
  for (Eigen::Index i = 0; i + 1 < waypoints_W.cols(); ++i) {
    if ((waypoints_W.col(i + 1) - waypoints_W.col(i)).norm() < kMinWaypointSpacingM) {
      fail("waypoints " + std::to_string(i) + " and " + std::to_string(i + 1) + " repeat " +
           point(waypoints_W.col(i)) + " (consecutive waypoints must differ)");
    }
  }
  for (int k : {position_order, yaw_order}) {
    if (k < kMinDerivativeOrderMin || k > kMinDerivativeOrderMax) {
      fail("order " + std::to_string(k) + " outside [" + std::to_string(kMinDerivativeOrderMin) +
           ", " + std::to_string(kMinDerivativeOrderMax) + "]");
    }
  }
  if (position_order < 3) {
    // Degree 2k-1 >= 5 keeps the jerk continuous, which the flat map's body rates need.
    fail("position order must be at least 3 (minimum jerk) for continuous body rates");
  }
  if (!std::isfinite(yaw_rad)) fail("yaw value must be finite");
  if (yaw_mode == YawMode::kWaypoints &&
      static_cast<Eigen::Index>(yaw_waypoints_rad.size()) != waypoints_W.cols()) {
    fail("yaw mode waypoints needs one value per waypoint: " + std::to_string(yaw_waypoints_rad.size()) +
         " values for " + std::to_string(waypoints_W.cols()) + " waypoints");
  }
  for (double v : yaw_waypoints_rad) {
    if (!std::isfinite(v)) fail("yaw values must be finite");
  }
  follow.validate();
  // Boundary and interior derivative constraints: the solver's own rules.
  MinDerivativeProblem<3> p;
  p.order = position_order;
  p.waypoints = waypoints_W;
  p.durations_s = Eigen::VectorXd::Ones(numSegments());
  p.start_derivatives = start_derivatives_W;
  p.end_derivatives = end_derivatives_W;
  p.fixed = fixed;
  p.validate();
}

TrajectoryBuilder::TrajectoryBuilder(PlanProblem problem) : problem_(std::move(problem)) {
  problem_.validate();
  const int n = problem_.numSegments();
  position_problem_.order = problem_.position_order;
  position_problem_.waypoints = problem_.waypoints_W;
  position_problem_.durations_s = Eigen::VectorXd::Ones(n);
  position_problem_.start_derivatives = problem_.start_derivatives_W;
  position_problem_.end_derivatives = problem_.end_derivatives_W;
  position_problem_.fixed = problem_.fixed;
  yaw_problem_.order = problem_.yaw_order;
  yaw_problem_.durations_s = Eigen::VectorXd::Ones(n);
  std::vector<double> yaw_values;
  switch (problem_.yaw_mode) {
    case YawMode::kConstant: yaw_values.assign(static_cast<std::size_t>(n + 1), problem_.yaw_rad); break;
    case YawMode::kWaypoints: yaw_values = unwrapShortWay(problem_.yaw_waypoints_rad); break;
    case YawMode::kFollowVelocity: yaw_values = chordHeadings(problem_.waypoints_W, problem_.yaw_rad); break;
  }
  yaw_problem_.waypoints = Eigen::Map<const Eigen::RowVectorXd>(yaw_values.data(), n + 1);
}

MinDerivativeStatus TrajectoryBuilder::solve(std::span<const double> durations_s) {
  const int n = numSegments();
  if (static_cast<int>(durations_s.size()) != n) {
    throw std::invalid_argument(std::to_string(durations_s.size()) + " segment times for " +
                                std::to_string(n) + " segments (one per pair of waypoints)");
  }
  for (int i = 0; i < n; ++i) {
    if (!(std::isfinite(durations_s[i]) && durations_s[i] > 0.0)) {
      throw std::invalid_argument("segment time " + std::to_string(i) + " is " +
                                  std::to_string(durations_s[i]) + " s: must be finite and positive");
    }
    position_problem_.durations_s[i] = durations_s[i];
    yaw_problem_.durations_s[i] = durations_s[i];
  }
  solveMinDerivative(position_problem_, position_workspace_, position_solution_);
  if (position_solution_.status != MinDerivativeStatus::kSuccess) return position_solution_.status;
  if (yawIsSolved()) {
    solveMinDerivative(yaw_problem_, yaw_workspace_, yaw_solution_);
    return yaw_solution_.status;
  }
  return MinDerivativeStatus::kSuccess;
}

PlannedTrajectory TrajectoryBuilder::trajectory() const {
  if (yawIsSolved()) {
    return PlannedTrajectory(position_solution_.polynomial, problem_.yaw_mode, yaw_solution_.polynomial,
                             problem_.follow);
  }
  PiecewisePolynomial<1> yaw(0, position_solution_.polynomial.durations());
  for (int i = 0; i < numSegments(); ++i) yaw.coefficients(i)(0, 0) = problem_.yaw_rad;
  return PlannedTrajectory(position_solution_.polynomial, problem_.yaw_mode, std::move(yaw), problem_.follow);
}

}  // namespace flemc
