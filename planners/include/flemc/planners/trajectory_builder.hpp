#pragma once
// The flat-output boundary value problem of a plan (waypoints, boundary and interior derivative
// constraints, yaw mode) and the builder that solves it for given segment durations: position by
// the minimum-derivative solver (default minimum snap), yaw by the same solver in one dimension
// (default minimum jerk) through per-waypoint values or the follow_velocity fallback headings.
// The builder keeps its workspaces, so repeated solves (time allocation) do not allocate.

#include <span>
#include <vector>

#include <Eigen/Core>

#include "flemc/config/plan.hpp"
#include "flemc/planners/min_derivative.hpp"
#include "flemc/planners/trajectory.hpp"
#include "flemc/planners/yaw.hpp"

namespace flemc {

struct PlanProblem {
  Eigen::Matrix3Xd waypoints_W;  ///< 3 x (N+1), N >= 1 segments [m]
  int position_order = 4;        ///< k of int ||r^(k)||^2 (4: minimum snap, degree 7)
  int yaw_order = 3;             ///< k of int (psi^(k))^2 (3: minimum jerk, degree 5)
  /// Velocity, acceleration, jerk, ... at the first/last waypoint as columns (at most k-1);
  /// missing columns are zero (default: at rest).
  Eigen::Matrix3Xd start_derivatives_W;
  Eigen::Matrix3Xd end_derivatives_W;
  std::vector<FixedDerivative<3>> fixed;  ///< velocity / acceleration at interior waypoints
  YawMode yaw_mode = YawMode::kConstant;
  double yaw_rad = 0.0;  ///< constant mode: psi; follow_velocity: heading if no chord has one
  std::vector<double> yaw_waypoints_rad;  ///< waypoints mode: psi at every waypoint
  FollowVelocityOptions follow;

  int numSegments() const { return static_cast<int>(waypoints_W.cols()) - 1; }
  /// Throws std::invalid_argument naming the broken rule (fewer than two waypoints, repeated
  /// consecutive waypoints, non-finite values, a yaw list of the wrong length, ...).
  void validate() const;
};

class TrajectoryBuilder {
 public:
  explicit TrajectoryBuilder(PlanProblem problem);

  /// Solves position and yaw for these durations (throws std::invalid_argument for a wrong count
  /// or a non-positive / non-finite duration). Allocation-free after the first call.
  MinDerivativeStatus solve(std::span<const double> durations_s);

  const PlanProblem& problem() const { return problem_; }
  int numSegments() const { return problem_.numSegments(); }
  /// Position cost J = int ||r^(k)||^2 of the last solve.
  double cost() const { return position_solution_.cost; }

  const MinDerivativeProblem<3>& positionProblem() const { return position_problem_; }
  const MinDerivativeSolution<3>& positionSolution() const { return position_solution_; }
  MinDerivativeWorkspace& positionWorkspace() { return position_workspace_; }
  /// True when yaw is a solved polynomial (waypoints, follow_velocity fallback).
  bool yawIsSolved() const { return problem_.yaw_mode != YawMode::kConstant; }
  const MinDerivativeProblem<1>& yawProblem() const { return yaw_problem_; }
  const MinDerivativeSolution<1>& yawSolution() const { return yaw_solution_; }
  MinDerivativeWorkspace& yawWorkspace() { return yaw_workspace_; }

  /// The trajectory of the last solve.
  PlannedTrajectory trajectory() const;

 private:
  PlanProblem problem_;
  MinDerivativeProblem<3> position_problem_;
  MinDerivativeSolution<3> position_solution_;
  MinDerivativeWorkspace position_workspace_;
  MinDerivativeProblem<1> yaw_problem_;
  MinDerivativeSolution<1> yaw_solution_;
  MinDerivativeWorkspace yaw_workspace_;
};

}  // namespace flemc
