#pragma once
// The FL normal form (report eqs. fl_heading, fl_com, fl_final):
//   [r^(4); psi''] = E(theta, zeta) u_bar + [h_r; h_psi] + [d_r; d_psi],
// and the state transform z = T(x) = [r, v, a, s, psi, eta] with its inverse.
// The arithmetic lives in normal_form_math.hpp (scalar-generic, shared with the flat map); the
// functions here are the double entry points: they check the domain first and never return NaN.

#include "flemc/model/extended_model.hpp"
#include "flemc/model/fl_domain.hpp"
#include "flemc/model/normal_form_math.hpp"
#include "flemc/model/rotations.hpp"
#include "flemc/model/types.hpp"

namespace flemc {

/// z = T(x): the flat state (integrator chains of the FL model).
struct FlatState {
  Vec3 r_W = Vec3::Zero();     ///< [m]
  Vec3 v_W = Vec3::Zero();     ///< [m/s]
  Vec3 a_W = Vec3::Zero();     ///< [m/s^2]
  Vec3 jerk_W = Vec3::Zero();  ///< s [m/s^3]
  double psi = 0.0;            ///< [rad]
  double eta = 0.0;            ///< psi rate [rad/s]

  Vec14 pack() const;
  static FlatState unpack(const Vec14& z);
};

/// Terms of the normal form at one state: B_r, h_r, b_psi, h_psi, h_g (normal_form_math.hpp).
struct NormalFormTerms : NormalFormTermsT<double> {
  /// The decoupling matrix E = [[B_r, 0], [0, b_psi]] (det E = zeta^2), assembled on demand:
  /// the controller works with its blocks and never needs the 4x4 matrix.
  Mat4 E() const;
  /// E u_bar + [h_r; h_psi] = [r^(4); psi''] without disturbances.
  Vec4 flatAccelerations(const ExtendedInput& u) const;
};

/// Where x stands with respect to D. Precedence: kNonFinite (any entry of x), kThrustTooSmall
/// (zeta <= kMinZeta), kPitchSingular (|theta| >= pi/2 or cos theta < kMinDomainCos),
/// kRollSingular (same for phi). Angles are not wrapped: D is |phi|, |theta| < pi/2 literally.
DomainStatus checkDomain(const ExtendedState& x);

struct NormalFormResult {
  DomainStatus status = DomainStatus::kInside;  ///< terms valid only when kInside (else zero)
  NormalFormTerms terms;
};
/// Status as checkDomain, plus kNonFinite if a term overflowed.
NormalFormResult normalForm(const ExtendedModel& model, const ExtendedState& x);
/// The same with trig = eulerXyzTrig(x.euler_xyz) from a caller that needs them too (the sines
/// and cosines are most of the cost).
NormalFormResult normalForm(const ExtendedModel& model, const ExtendedState& x,
                            const EulerXyzTrigT<double>& trig);

/// The attitude part of the state without the angles phi, theta (the normal form needs only
/// their sines and cosines, and psi not at all).
struct AttitudeRateState {
  EulerXyzTrigT<double> trig;  ///< of [phi, theta, psi]
  Vec3 w_B = Vec3::Zero();     ///< [rad/s]
  double zeta = 0.0;           ///< [m/s^2]
  double chi = 0.0;            ///< [m/s^3]
};
/// The normal form of a state given by its attitude's sines and cosines (a controller that holds
/// R): the domain is decided by the cosines, c_theta and c_phi >= kMinDomainCos, which for angles
/// in their principal ranges ([-pi/2, pi/2] and (-pi, pi]) is checkDomain's test. Status in
/// checkDomain's order: kNonFinite, kThrustTooSmall, kPitchSingular, kRollSingular; the terms are
/// normalForm's.
NormalFormResult normalForm(const ExtendedModel& model, const AttitudeRateState& x);

struct FlatStateResult {
  DomainStatus status = DomainStatus::kInside;  ///< z valid only when kInside (else zero)
  FlatState z;
};
/// z = T(x) (disturbance-free: a = R zeta e3 + g_W, s = R [zeta w_y, -zeta w_x, chi],
/// eta = b_psi w). Status as checkDomain (T is a diffeomorphism only on D).
FlatStateResult toFlatState(const ExtendedState& x);

struct ExtendedStateResult {
  DomainStatus status = DomainStatus::kInside;  ///< x valid only when kInside (else default)
  ExtendedState x;
};
/// x = T^-1(z); zeta > 0 is the branch taken (thrust along +z_B), so |phi|, |theta| < pi/2.
/// Status: kNonFinite, then checkThrustVector on a - g_W.
ExtendedStateResult fromFlatState(const FlatState& z);

}  // namespace flemc
