#pragma once
// Position and velocity from a position sensor and a known acceleration (accelerometer-derived
// or commanded): per world axis the chain p, v driven by the acceleration plus a random-walk
// acceleration bias, corrected by position samples (an EMC state predictor, emc_channel.hpp),
// its three poles at one bandwidth. For controllers that need a velocity and have no velocity
// sensor. A position latency of D control steps is compensated: the predictor runs D steps in
// the past and predicts forward over the accelerations since (emc_channel.hpp), so position()
// and velocity() estimate the present. Allocation-free after construction.

#include <array>

#include "flemc/control/emc_channel.hpp"
#include "flemc/model/types.hpp"

namespace flemc {

class VelocityEstimator {
 public:
  /// bandwidth_hz: of the predictor's poles [Hz]; step_s: the control period [s];
  /// position_delay_steps: the position samples' latency in control steps, in
  /// [0, kMaxCompensatedDelay].
  VelocityEstimator(double bandwidth_hz, double step_s, int position_delay_steps = 0);

  /// x^ = (p, v), zero bias.
  void reset(const Vec3& p_W, const Vec3& v_W);
  /// One step: a_W the acceleration applied over the step [m/s^2]; p_W (as sampled, i.e.
  /// position_delay_steps old) read only if fresh.
  void predict(const Vec3& a_W, const Vec3& p_W, bool fresh_position);

  Vec3 position() const;
  Vec3 velocity() const;

 private:
  EmcChannelDesign design_;
  std::array<EmcChannel, 3> axes_;
};

}  // namespace flemc
