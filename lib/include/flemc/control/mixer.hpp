#pragma once
// Mixer: collective thrust and body torques -> rotor speeds through the vehicle's allocation
// matrix M ([thrust, tau_B] = M [Omega_1^2 .. Omega_4^2]), with a saturation that keeps, in this
// order of priority, collective thrust, roll/pitch torque, yaw torque.
//
// The request is split into M^-1 [T, 0, 0, 0] + M^-1 [0, tau_x, tau_y, 0] + M^-1 [0, 0, 0, tau_z].
// Thrust is clamped to what the rotor speed box can carry; then the largest scale s_rp in [0, 1]
// of the roll/pitch part that keeps every Omega_i^2 in [Omega_min^2, Omega_max^2] is taken, then
// the largest scale s_yaw of the yaw part on top of it. So yaw gives way first, roll/pitch
// next (its direction kept), thrust last. Allocation-free.

#include "flemc/control/controller.hpp"
#include "flemc/model/types.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc {

struct MixerResult {
  RotorSpeeds rotor_speeds_rad_s = RotorSpeeds::Zero();
  double thrust_N = 0.0;            ///< achieved collective thrust [N]
  Vec3 torque_B_Nm = Vec3::Zero();  ///< achieved body torque [N m]
  bool thrust_clamped = false;      ///< requested thrust outside the achievable range
  double roll_pitch_scale = 1.0;    ///< fraction of the requested roll/pitch torque achieved
  double yaw_scale = 1.0;           ///< fraction of the requested yaw torque achieved
  bool saturated() const { return thrust_clamped || roll_pitch_scale < 1.0 || yaw_scale < 1.0; }
};

class Mixer {
 public:
  /// The vehicle's allocation matrix must be invertible (std::invalid_argument otherwise).
  explicit Mixer(const Vehicle& vehicle);
  MixerResult mix(double thrust_N, const Vec3& torque_B_Nm) const;

  double thrustMin_N() const { return thrust_min_N_; }
  double thrustMax_N() const { return thrust_max_N_; }

 private:
  Mat4 allocation_;
  Mat4 allocation_inverse_;
  double w2_min_;  ///< Omega_min^2 [(rad/s)^2]
  double w2_max_;  ///< Omega_max^2
  double thrust_min_N_;
  double thrust_max_N_;
};

}  // namespace flemc
