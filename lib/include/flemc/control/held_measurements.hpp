#pragma once
// The latest valid sample of each onboard sensor, held between samples: the sensors run slower
// than the controller or drop out, and a controller flies on what it last knew. A sample with a
// NaN, or a quaternion too short to be an attitude (a sensor glitch), is skipped and the
// previous one kept. Shared by the controllers that fly on the raw samples (SE(3), INDI).

#include "flemc/control/controller.hpp"
#include "flemc/model/flat_map.hpp"
#include "flemc/model/types.hpp"

namespace flemc {

struct HeldMeasurements {
  Mat3 R_WB = Mat3::Identity();  ///< attitude, body to world
  Vec3 gyro_B = Vec3::Zero();    ///< body rate [rad/s]
  Vec3 accel_B = Vec3::Zero();   ///< specific force in B [m/s^2]
  bool have_accel = false;       ///< an accelerometer sample has arrived since reset()

  /// Starts from the state of reference sample `y` (`start` = its flat map): attitude, body
  /// rate and the specific force of its acceleration; level and at rest when `start` is
  /// outside the FL domain. No accelerometer sample yet.
  void reset(const FlatOutputs& y, const FlatMapResult& start);
  /// Takes this step's valid samples; returns whether a valid position sample arrived.
  bool hold(const Measurements& m);
};

/// Whether the flat outputs the controllers sample (position, velocity, acceleration, yaw) are
/// finite: a reference that is not leaves the last command in place.
bool finiteReferenceSample(const FlatOutputs& y);

}  // namespace flemc
