#pragma once
// A planned trajectory: the position polynomial r(t) and the yaw track, sampled as flat outputs
// (FlatReference, so the simulator and controllers can fly it) and, through the flat map, as the
// full state and feed-forward.

#include <vector>

#include "flemc/control/controller.hpp"
#include "flemc/model/flat_map.hpp"
#include "flemc/planners/piecewise_polynomial.hpp"
#include "flemc/planners/yaw.hpp"

namespace flemc {

class PlannedTrajectory : public FlatReference {
 public:
  /// `yaw_polynomial` (same segment durations as `position`) is psi itself in the constant and
  /// waypoints modes, and the fallback nose heading in follow_velocity mode.
  PlannedTrajectory(PiecewisePolynomial<3> position, YawMode yaw_mode,
                    PiecewisePolynomial<1> yaw_polynomial, FollowVelocityOptions follow = {});

  /// Flat outputs at t; t is clamped to [0, duration_s()] (before the start and after the end the
  /// reference holds the end point values). Allocation-free.
  FlatOutputs sample(double t_s) const override;
  double duration_s() const override { return position_.totalDuration(); }

  const PiecewisePolynomial<3>& position() const { return position_; }
  const PiecewisePolynomial<1>& yawPolynomial() const { return yaw_; }
  YawMode yawMode() const { return yaw_mode_; }
  const FollowVelocityOptions& followVelocityOptions() const { return follow_; }

 private:
  PiecewisePolynomial<3> position_;
  YawMode yaw_mode_;
  PiecewisePolynomial<1> yaw_;
  FollowVelocityOptions follow_;
};

/// psi, psi_rate, psi_acc of follow_velocity from the flat position outputs and the fallback
/// heading jet (what PlannedTrajectory::sample uses; exposed for the allocation solvers).
template <typename S>
TimeJet<S> followVelocityPsi(const FlatOutputsT<S>& y, const TimeJet<S>& fallback_heading,
                             const FollowVelocityOptions& options) {
  const TimeJet<S> heading = followVelocityHeading(y.v_W, y.a_W, y.jerk_W, fallback_heading, options);
  return psiFromNoseHeading(heading, y.a_W, y.jerk_W, y.snap_W);
}

struct TrajectorySample {
  double t_s = 0.0;
  FlatOutputs flat;       ///< r and psi with their derivatives
  FlatMapResult state;    ///< attitude, body rates, zeta, chi, u_bar, thrust, torques
};

/// Sample times at rate_hz from 0 including the end point (the last step may be shorter).
std::vector<double> sampleTimes(double duration_s, double rate_hz);

/// Flat outputs and full feed-forward at sampleTimes(duration, rate_hz).
std::vector<TrajectorySample> sampleWithFeedForward(const PlannedTrajectory& trajectory,
                                                    const FlatMap& flat_map, double rate_hz);

}  // namespace flemc
