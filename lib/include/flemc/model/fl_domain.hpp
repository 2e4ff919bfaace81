#pragma once
// The FL domain D = {zeta != 0, |phi| < pi/2, |theta| < pi/2} where the decoupling matrix E is
// invertible (det E = zeta^2). Every FL computation reports where it stands with a status.

namespace flemc {

/// When several conditions fail, the first one in this precedence is reported:
/// kNonFinite, kThrustTooSmall, kPitchSingular, kRollSingular.
enum class DomainStatus {
  kInside,          ///< state is in D
  kNonFinite,       ///< an input was NaN or infinite (or a result overflowed to inf/NaN)
  kThrustTooSmall,  ///< zeta <= kMinZeta (E singular; zeta < 0 is the other thrust branch)
  kRollSingular,    ///< |phi| >= pi/2 (thrust direction at or below the horizon)
  kPitchSingular,   ///< |theta| >= pi/2 (XYZ Euler singularity, b_psi undefined)
};

/// Smallest collective thrust per unit mass treated as non-zero [m/s^2]. Far below any thrust a
/// flying quadrotor produces (~g), far above round-off on O(10) quantities.
inline constexpr double kMinZeta = 1e-6;

/// Smallest cos(phi), cos(theta) treated as non-zero: tan() of the angle stays below 1e9.
/// The angles are taken literally (no wrapping): |angle| < pi/2 and cos(angle) >= kMinDomainCos.
inline constexpr double kMinDomainCos = 1e-9;

/// Human-readable description of a status, naming the violated condition.
const char* describe(DomainStatus status);

}  // namespace flemc
