#pragma once
// The seam between the closed-loop simulator and the controllers: what a controller sees
// (sensor samples, the flat reference) and what it returns (rotor speed commands).

#include <string_view>

#include "flemc/model/flat_map.hpp"
#include "flemc/model/types.hpp"

namespace flemc {

/// Sensor samples available to the controller at one control step. A flag is false when the
/// sensor produced no new sample since the previous step (sensors run at their own rates).
struct Measurements {
  double t_s = 0.0;               ///< controller time [s]
  bool has_position = false;
  Vec3 p_W = Vec3::Zero();        ///< measured position [m]
  bool has_attitude = false;
  Quat q_WB = Quat::Identity();   ///< measured attitude
  bool has_gyro = false;
  Vec3 gyro_B = Vec3::Zero();     ///< measured body rate [rad/s]
  bool has_accel = false;
  Vec3 accel_B = Vec3::Zero();    ///< measured specific force in B [m/s^2]
  bool has_rotor_speed = false;
  Vec4 rotor_speed_rad_s = Vec4::Zero();  ///< measured rotor speeds, rotor order [rad/s]
};

/// A reference given by its flat outputs as a function of time (a planned trajectory, a hover
/// point). Implementations must be cheap to sample and must not allocate in sample().
class FlatReference {
 public:
  virtual ~FlatReference() = default;
  virtual FlatOutputs sample(double t_s) const = 0;
  virtual double duration_s() const = 0;
};

/// Rotor speed commands [rad/s], in the vehicle's rotor order.
using RotorSpeeds = Vec4;

/// Diagnostics a controller may expose for logging (NaN-free by contract).
struct ControllerTelemetry {
  Vec3 disturbance_W = Vec3::Zero();  ///< estimated position-channel disturbance [m/s^4]
  double disturbance_psi = 0.0;       ///< estimated yaw-channel disturbance [rad/s^2]
  bool saturated = false;             ///< mixer or thrust clamp active this step
  /// The controller's own state left the FL domain D (or its inputs were not finite) this step:
  /// it holds its last valid command instead of computing one.
  bool outside_domain = false;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string_view name() const = 0;
  /// Prepare for a run starting at the reference's t = 0 (clears all internal state).
  virtual void reset(const FlatReference& reference) = 0;
  /// One control step: called every control period with the newest sensor samples.
  virtual RotorSpeeds update(const Measurements& measurements, const FlatReference& reference) = 0;
  virtual ControllerTelemetry telemetry() const { return {}; }
};

}  // namespace flemc
