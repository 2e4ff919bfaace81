#pragma once
// The limit constraints of time allocation as functions of the segment durations T, with their
// exact Jacobian: at each sample point (segment j, fraction sigma of T_j) the flat outputs depend
// on T through the optimal end-point derivatives (sensitivity of the block-tridiagonal solve,
// one O(N) solve per duration) and through the sample time sigma T_j; the flat map and the
// follow_velocity yaw are differentiated with ForwardDual. No finite differences anywhere.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "flemc/core/vehicle.hpp"
#include "flemc/planners/feasibility.hpp"
#include "flemc/planners/trajectory_builder.hpp"

namespace flemc {

/// Inputs of the limit functions at a sample: v, a, jerk, snap (world frame), then the yaw
/// polynomial's value, rate and acceleration (psi itself, or the follow_velocity fallback).
inline constexpr int kLimitInputs = 15;
using LimitInputs = Eigen::Matrix<double, kLimitInputs, 1>;

struct SamplePoint {
  int segment = 0;
  double fraction = 0.0;  ///< local time = fraction * T_segment, in [0, 1]
};

/// `per_segment` equally spaced points in every segment (fractions i / per_segment) plus the
/// end point of the last segment.
std::vector<SamplePoint> uniformSamplePoints(int num_segments, int per_segment);

/// Limit functions (scaled by LimitBounds::scale) at a sample from its inputs, and optionally their
/// gradient. Returns the FL-domain status of the sample (values are only set when kInside).
class LimitFunctions {
 public:
  LimitFunctions(const Vehicle& vehicle, const DynamicLimits& limits, YawMode yaw_mode,
                 const FollowVelocityOptions& follow);
  DomainStatus evaluate(const LimitInputs& x, std::array<double, kNumLimits>& g,
                        Eigen::Matrix<double, kNumLimits, kLimitInputs>* dg_dx) const;
  const LimitBounds& bounds() const { return bounds_; }

 private:
  double mass_kg_;
  Mat3 J_;
  Mat3 J_inv_;
  LimitBounds bounds_;
  YawMode yaw_mode_;
  FollowVelocityOptions follow_;
};

class AllocationConstraints {
 public:
  AllocationConstraints(const Vehicle& vehicle, const DynamicLimits& limits,
                        const PlanProblem& problem, std::vector<SamplePoint> points);

  int numConstraints() const { return static_cast<int>(points_.size()) * kNumLimits; }
  const std::vector<SamplePoint>& points() const { return points_; }
  const LimitBounds& bounds() const { return functions_.bounds(); }
  void setPoints(std::vector<SamplePoint> points) { points_ = std::move(points); }

  /// Constraint values (point-major, LimitId order, scaled) for the builder's last solve, and
  /// optionally the dense Jacobian w.r.t. the durations (numConstraints x N). Returns false when
  /// a sample leaves the FL domain (the values are then not usable).
  bool evaluate(TrajectoryBuilder& builder, Eigen::VectorXd& g, Eigen::MatrixXd* dg_dT);

  /// The inputs at one point and their derivatives w.r.t. all N durations (after prepare()).
  void sampleInputs(const TrajectoryBuilder& builder, const SamplePoint& p, LimitInputs& x,
                    Eigen::Matrix<double, kLimitInputs, Eigen::Dynamic>* dx_dT) const;
  /// Computes the coefficient sensitivities dc/dT of every segment (O(N^2)).
  void prepare(TrajectoryBuilder& builder);

 private:
  LimitFunctions functions_;
  std::vector<SamplePoint> points_;
  int num_segments_ = 0;
  // dc/dT: for segment j and duration l, Dim x 2k coefficients (position, then yaw).
  std::vector<double> position_dc_;
  std::vector<double> yaw_dc_;
  Eigen::Matrix3Xd sens3_;
  Eigen::Matrix<double, 1, Eigen::Dynamic> sens1_;
};

}  // namespace flemc
