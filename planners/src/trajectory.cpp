#include "flemc/planners/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace flemc {

namespace {
// Sample times closer than this to the end point are merged into it [s].
constexpr double kEndMergeS = 1e-9;
}  // namespace

PlannedTrajectory::PlannedTrajectory(PiecewisePolynomial<3> position, YawMode yaw_mode,
                                     PiecewisePolynomial<1> yaw_polynomial,
                                     FollowVelocityOptions follow)
    : position_(std::move(position)),
      yaw_mode_(yaw_mode),
      yaw_(std::move(yaw_polynomial)),
      follow_(follow) {
  if (yaw_.numSegments() != position_.numSegments()) {
    throw std::invalid_argument("yaw and position polynomials must have the same segments");
  }
  for (int i = 0; i < position_.numSegments(); ++i) {
    if (yaw_.duration(i) != position_.duration(i)) {
      throw std::invalid_argument("yaw and position segment durations differ at segment " +
                                  std::to_string(i));
    }
  }
  follow_.validate();
}

FlatOutputs PlannedTrajectory::sample(double t_s) const {
  const double t = std::clamp(t_s, 0.0, position_.totalDuration());
  const int seg = position_.segmentAt(t);
  const double tau = t - position_.startTime(seg);
  FlatOutputs y;
  y.r_W = position_.evaluateLocal(seg, tau, 0);
  y.v_W = position_.evaluateLocal(seg, tau, 1);
  y.a_W = position_.evaluateLocal(seg, tau, 2);
  y.jerk_W = position_.evaluateLocal(seg, tau, 3);
  y.snap_W = position_.evaluateLocal(seg, tau, 4);
  const TimeJet<double> yaw{yaw_.evaluateLocal(seg, tau, 0)[0], yaw_.evaluateLocal(seg, tau, 1)[0],
                            yaw_.evaluateLocal(seg, tau, 2)[0]};
  const TimeJet<double> psi =
      yaw_mode_ == YawMode::kFollowVelocity ? followVelocityPsi(y, yaw, follow_) : yaw;
  y.psi = psi.v;
  y.psi_rate = psi.d1;
  y.psi_acc = psi.d2;
  return y;
}

std::vector<double> sampleTimes(double duration_s, double rate_hz) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) {
    throw std::invalid_argument("sample rate must be finite and positive");
  }
  // The sample count must fit the index type; callers bound it far lower (plan.max_samples).
  constexpr double kMaxSamples = 1e12;
  if (!(duration_s * rate_hz < kMaxSamples)) {
    throw std::invalid_argument("sampling " + std::to_string(duration_s) + " s at " +
                                std::to_string(rate_hz) + " Hz gives too many samples");
  }
  std::vector<double> times;
  const double dt = 1.0 / rate_hz;
  const auto steps = static_cast<long>(std::floor(duration_s * rate_hz + kEndMergeS * rate_hz));
  times.reserve(static_cast<std::size_t>(steps) + 2);
  for (long i = 0; i <= steps; ++i) times.push_back(std::min(static_cast<double>(i) * dt, duration_s));
  if (duration_s - times.back() > kEndMergeS) {
    times.push_back(duration_s);
  } else {
    times.back() = duration_s;
  }
  return times;
}

std::vector<TrajectorySample> sampleWithFeedForward(const PlannedTrajectory& trajectory,
                                                    const FlatMap& flat_map, double rate_hz) {
  const std::vector<double> times = sampleTimes(trajectory.duration_s(), rate_hz);
  std::vector<FlatOutputs> flat(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) flat[i] = trajectory.sample(times[i]);
  std::vector<FlatMapResult> state(times.size());
  flat_map.evaluateBatch(flat, state);
  std::vector<TrajectorySample> out(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) out[i] = {times[i], flat[i], state[i]};
  return out;
}

}  // namespace flemc
