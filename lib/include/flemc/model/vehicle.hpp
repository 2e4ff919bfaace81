#pragma once
// Vehicle parameters: rigid body, rotor layout, rotor and motor model, rotor drag.
// Immutable data; derived quantities (hover speed, thrust range, torque limits) are computed.

#include <array>
#include <optional>
#include <string>

#include "flemc/model/thrust_curve.hpp"
#include "flemc/model/types.hpp"

namespace flemc {

/// Spin direction of a rotor seen from above (+z_B). A CCW rotor (angular velocity along +z_B)
/// puts a reaction torque -k_m * Omega^2 about z_B on the body; a CW rotor +k_m * Omega^2.
enum class SpinDirection { kCounterClockwise = +1, kClockwise = -1 };

struct Rotor {
  Vec3 position_B = Vec3::Zero();  ///< rotor hub position in B relative to the centre of mass [m]
  SpinDirection spin = SpinDirection::kCounterClockwise;

  bool operator==(const Rotor&) const = default;
};

inline constexpr int kNumRotors = 4;

/// Rotor layouts: X (rotors at +-45 deg from the x axis) and + (rotors on the axes).
enum class RotorLayout { kX, kPlus };

/// Places four rotors at distance arm_length_m from the CoM in the x-y plane of B (x forward,
/// y left), in PX4's motor order. X: front-right, rear-left, front-left, rear-right.
/// +: right, left, front, rear. In both, rotors 1 and 2 spin CCW and rotors 3 and 4 CW.
std::array<Rotor, kNumRotors> makeRotorLayout(RotorLayout layout, double arm_length_m);

struct Vehicle {
  std::string name = "hummingbird";
  double mass_kg = 0.68;                                   ///< [kg]
  Mat3 inertia_kgm2 = Vec3(0.007, 0.007, 0.012).asDiagonal();  ///< J about the CoM in B [kg m^2]
  /// Defaults to the AscTec Hummingbird of RotorS: + layout, arm 0.17 m (front/rear CW).
  std::array<Rotor, kNumRotors> rotors = makeRotorLayout(RotorLayout::kPlus, 0.17);
  double thrust_coefficient = 8.54858e-6;      ///< k_f: rotor thrust = k_f Omega^2 [N/(rad/s)^2]
  double drag_torque_coefficient = 1.367773e-7;  ///< k_m: rotor drag torque = k_m Omega^2 [N m/(rad/s)^2]
  double rotor_speed_min_rad_s = 0.0;            ///< [rad/s]
  double rotor_speed_max_rad_s = 838.0;          ///< [rad/s]
  double motor_time_constant_up_s = 0.0125;      ///< first-order lag when speeding up [s]
  double motor_time_constant_down_s = 0.025;     ///< first-order lag when slowing down [s]
  Mat3 rotor_drag_per_s = Mat3::Zero();          ///< D: drag accel = -R D R^T v_rel [1/s]
  /// The command-to-thrust curve the rotor model stands for, when the vehicle was given by one
  /// (model/thrust_curve.hpp): thrust_coefficient and the speed range are then its equivalent
  /// rotor model, and speeds are equivalent speeds. Kept so the vehicle is written back as given.
  std::optional<ThrustCurve> thrust_curve;

  /// Allocation matrix M: [thrust_N, tau_B(3)] = M * [Omega_1^2 .. Omega_4^2].
  Mat4 allocationMatrix() const;
  /// Rotor speed at which the four rotors together carry the weight [rad/s].
  double hoverRotorSpeed() const;
  /// Collective thrust per unit mass with all rotors at the minimum speed [m/s^2].
  double zetaMin() const;
  /// Collective thrust per unit mass with all rotors at the maximum speed [m/s^2].
  double zetaMax() const;
  /// Largest body torque magnitude per axis reachable inside the rotor speed box [N m].
  Vec3 torqueLimits() const;

  bool operator==(const Vehicle&) const = default;
};

}  // namespace flemc
