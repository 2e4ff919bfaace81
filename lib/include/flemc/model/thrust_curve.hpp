#pragma once
// Rotor thrust as a polynomial of the normalised motor command u (PWM duty, throttle): what a
// log without rotor-speed sensing identifies. flemc's models work in rotor speed (thrust
// k_f Omega^2, speeds in [Omega_min, Omega_max]); a curve enters them through the equivalent
// rotor speed
//   Omega(u) = Omega_ref sqrt(T(u) / T(1)),   k_f = T(1) / Omega_ref^2,
// so k_f Omega(u)^2 = T(u) at every command, the speed box is [Omega(u_min), Omega_ref] and the
// thrust and torque limits are the curve's. Omega_ref is a free scale (the vehicle's
// rotor_speed_max): speeds in outputs are equivalent speeds, not shaft speeds. The rotor lag acts
// on the equivalent speed; for a pure quadratic curve (Omega proportional to u) that is exactly a
// lag on the command.

#include <array>

namespace flemc {

inline constexpr int kThrustCurveTerms = 4;

struct ThrustCurve {
  /// T(u) = c0 + c1 u + c2 u^2 + c3 u^3: thrust of one rotor [N] at normalised command u.
  std::array<double, kThrustCurveTerms> coefficients_N{};
  /// Lowest command in flight [-], in [0, 1); the full command is 1.
  double command_min = 0.0;

  /// Thrust of one rotor at command u [N].
  double thrustN(double u) const;
  /// dT/du at command u [N].
  double slopeN(double u) const;
  /// The least dT/du over [command_min, 1] [N]: the curve is usable only where it is not
  /// negative (a thrust that falls as the command rises has no equivalent rotor speed).
  double leastSlopeN() const;

  bool operator==(const ThrustCurve&) const = default;
};

/// The rotor-speed model a curve stands for (see the header comment).
struct EquivalentRotorModel {
  double thrust_coefficient = 0.0;     ///< k_f = T(1) / Omega_ref^2 [N/(rad/s)^2]
  double rotor_speed_min_rad_s = 0.0;  ///< Omega(command_min) [rad/s]
  double rotor_speed_max_rad_s = 0.0;  ///< Omega_ref [rad/s]
};

/// The equivalent model of `curve` with full command at `reference_speed_rad_s`. Call only on a
/// curve with T(command_min) >= 0 and T(1) > 0.
EquivalentRotorModel equivalentRotorModel(const ThrustCurve& curve, double reference_speed_rad_s);

/// The equivalent rotor speed of command u [rad/s].
double equivalentRotorSpeed(const ThrustCurve& curve, double reference_speed_rad_s, double u);

}  // namespace flemc
