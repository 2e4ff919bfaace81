#pragma once
// Mixer: collective thrust and body torques -> rotor speeds through the vehicle's allocation
// matrix M ([thrust, tau_B] = M [Omega_1^2 .. Omega_4^2]), exact while every Omega_i^2 stays in
// [Omega_min^2, Omega_max^2], with one of two saturation priorities (yaw always gives way first):
//
// kThrustFirst (thrust, roll/pitch, yaw). Thrust is clamped to what the rotor box can carry;
//   then the largest scale in [0, 1] of the roll/pitch part M^-1 [0, tau_x, tau_y, 0] that
//   keeps every rotor in the box is taken (its direction kept), then the largest yaw scale.
// kAttitudeFirst (roll/pitch, thrust, yaw). With c = M^-1 e_1 and r the roll/pitch part, every
//   Omega_i^2 = c_i T + s r_i must stay in the box; for a roll/pitch scale s the thrusts that
//   allow it form an interval. The mixer takes the largest s in [0, 1] for which that interval
//   is not empty, then the thrust in it nearest the request, then the largest yaw scale. A
//   saturated vehicle keeps its attitude authority; the thrust error is what the position loop
//   sees (and the controller must be told: the result's thrust_N).
// Allocation-free.

#include <array>
#include <string_view>
#include <utility>

#include "flemc/control/controller.hpp"
#include "flemc/model/types.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/schema/fields.hpp"

namespace flemc {

enum class MixerPriority { kThrustFirst, kAttitudeFirst };

template <>
struct EnumNames<MixerPriority> {
  static constexpr std::array<std::pair<MixerPriority, std::string_view>, 2> kNames{
      {{MixerPriority::kThrustFirst, "thrust"}, {MixerPriority::kAttitudeFirst, "attitude"}}};
};

struct MixerResult {
  RotorSpeeds rotor_speeds_rad_s = RotorSpeeds::Zero();
  double thrust_N = 0.0;            ///< achieved collective thrust [N]
  Vec3 torque_B_Nm = Vec3::Zero();  ///< achieved body torque [N m]
  bool thrust_clamped = false;      ///< thrust moved off the request (range or roll/pitch room)
  double roll_pitch_scale = 1.0;    ///< fraction of the requested roll/pitch torque achieved
  double yaw_scale = 1.0;           ///< fraction of the requested yaw torque achieved
  bool saturated() const { return thrust_clamped || roll_pitch_scale < 1.0 || yaw_scale < 1.0; }
};

class Mixer {
 public:
  /// The vehicle's allocation matrix must be invertible (std::invalid_argument otherwise).
  Mixer(const Vehicle& vehicle, MixerPriority priority);
  MixerResult mix(double thrust_N, const Vec3& torque_B_Nm) const;

  double thrustMin_N() const { return thrust_min_N_; }
  double thrustMax_N() const { return thrust_max_N_; }

 private:
  MixerResult mixThrustFirst(double thrust_N, const Vec4& roll_pitch) const;
  MixerResult mixAttitudeFirst(double thrust_N, const Vec4& roll_pitch) const;

  MixerPriority priority_;
  Mat4 allocation_;
  Mat4 allocation_inverse_;
  double w2_min_;  ///< Omega_min^2 [(rad/s)^2]
  double w2_max_;  ///< Omega_max^2
  double thrust_min_N_;
  double thrust_max_N_;
};

}  // namespace flemc
