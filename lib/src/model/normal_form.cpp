#include "flemc/model/normal_form.hpp"

#include <cmath>
#include <numbers>

#include "flemc/model/normal_form_math.hpp"
#include "flemc/model/rotations.hpp"

namespace flemc {

namespace {

/// |angle| < pi/2 taken literally, and far enough from it that tan(angle) stays representable
/// (cos_angle = cos(angle)).
bool angleInside(double angle, double cos_angle) {
  return std::abs(angle) < std::numbers::pi / 2 && cos_angle >= kMinDomainCos;
}

/// checkDomain with the cosines already at hand (trig = eulerXyzTrig(x.euler_xyz)).
DomainStatus checkDomain(const ExtendedState& x, const EulerXyzTrigT<double>& trig) {
  if (!x.pack().allFinite()) {
    return DomainStatus::kNonFinite;
  }
  if (x.zeta <= kMinZeta) {
    return DomainStatus::kThrustTooSmall;
  }
  if (!angleInside(x.euler_xyz[1], trig.c_theta)) {
    return DomainStatus::kPitchSingular;
  }
  if (!angleInside(x.euler_xyz[0], trig.c_phi)) {
    return DomainStatus::kRollSingular;
  }
  return DomainStatus::kInside;
}

}  // namespace

Vec14 FlatState::pack() const {
  Vec14 z;
  z << r_W, v_W, a_W, jerk_W, psi, eta;
  return z;
}

FlatState FlatState::unpack(const Vec14& z) {
  FlatState s;
  s.r_W = z.segment<3>(0);
  s.v_W = z.segment<3>(3);
  s.a_W = z.segment<3>(6);
  s.jerk_W = z.segment<3>(9);
  s.psi = z[12];
  s.eta = z[13];
  return s;
}

Mat4 NormalFormTerms::E() const {
  Mat4 e = Mat4::Zero();
  e.topLeftCorner<3, 3>() = B_r;
  e.bottomRightCorner<1, 3>() = b_psi;
  return e;
}

Vec4 NormalFormTerms::flatAccelerations(const ExtendedInput& u) const {
  const Vec4 u_bar(u.u1_ddot, u.u_B[0], u.u_B[1], u.u_B[2]);
  Vec4 h;
  h << h_r, h_psi;
  return E() * u_bar + h;
}

DomainStatus checkDomain(const ExtendedState& x) {
  if (!x.pack().allFinite()) {
    return DomainStatus::kNonFinite;  // before any trig of a non-finite angle
  }
  return checkDomain(x, eulerXyzTrig(x.euler_xyz));
}

DomainStatus checkThrustVector(const ThrustVectorT<double>& thrust) {
  if (!thrust.t_W.allFinite() || !std::isfinite(thrust.zeta) ||
      !std::isfinite(thrust.zeta_c_theta)) {
    return DomainStatus::kNonFinite;
  }
  if (thrust.zeta <= kMinZeta) {
    return DomainStatus::kThrustTooSmall;
  }
  // cos(theta) = zeta_c_theta / zeta and cos(phi) = t_z / zeta_c_theta, without dividing.
  if (thrust.zeta_c_theta < kMinDomainCos * thrust.zeta) {
    return DomainStatus::kPitchSingular;
  }
  if (thrust.t_W[2] < kMinDomainCos * thrust.zeta_c_theta) {
    return DomainStatus::kRollSingular;
  }
  return DomainStatus::kInside;
}

NormalFormResult normalForm(const ExtendedModel& model, const ExtendedState& x) {
  return normalForm(model, x, eulerXyzTrig(x.euler_xyz));
}

namespace {

/// The terms at a state inside D (checked by the caller); kNonFinite if one overflowed.
NormalFormResult termsInside(const ExtendedModel& model, const EulerXyzTrigT<double>& trig,
                             const Vec3& w_B, double zeta, double chi) {
  NormalFormResult out;
  static_cast<NormalFormTermsT<double>&>(out.terms) = normalFormMath<double>(
      trig, rotationFromEulerXyzTrig(trig), w_B, zeta, chi, model.inertiaOperator(),
      model.inertiaInverseOperator());
  const NormalFormTerms& t = out.terms;
  // E's entries are B_r's and b_psi's (and zeros).
  if (!t.B_r.allFinite() || !t.b_psi.allFinite() || !t.h_r.allFinite() ||
      !std::isfinite(t.h_psi)) {
    return {DomainStatus::kNonFinite, {}};
  }
  return out;
}

bool finite(const EulerXyzTrigT<double>& t) {
  return std::isfinite(t.s_phi) && std::isfinite(t.c_phi) && std::isfinite(t.s_theta) &&
         std::isfinite(t.c_theta) && std::isfinite(t.s_psi) && std::isfinite(t.c_psi);
}

}  // namespace

NormalFormResult normalForm(const ExtendedModel& model, const ExtendedState& x,
                            const EulerXyzTrigT<double>& trig) {
  const DomainStatus status = checkDomain(x, trig);
  if (status != DomainStatus::kInside) return {status, {}};
  return termsInside(model, trig, x.w_B, x.zeta, x.chi);
}

NormalFormResult normalForm(const ExtendedModel& model, const AttitudeRateState& x) {
  if (!(finite(x.trig) && x.w_B.allFinite() && std::isfinite(x.zeta) && std::isfinite(x.chi))) {
    return {DomainStatus::kNonFinite, {}};
  }
  if (x.zeta <= kMinZeta) return {DomainStatus::kThrustTooSmall, {}};
  if (!(x.trig.c_theta >= kMinDomainCos)) return {DomainStatus::kPitchSingular, {}};
  if (!(x.trig.c_phi >= kMinDomainCos)) return {DomainStatus::kRollSingular, {}};
  return termsInside(model, x.trig, x.w_B, x.zeta, x.chi);
}

FlatStateResult toFlatState(const ExtendedState& x) {
  FlatStateResult out;
  const EulerXyzTrigT<double> trig = eulerXyzTrig(x.euler_xyz);
  out.status = checkDomain(x, trig);
  if (out.status != DomainStatus::kInside) {
    return out;
  }
  const Mat3 R = rotationFromEulerXyzTrig(trig);
  FlatState z;
  z.r_W = x.r_W;
  z.v_W = x.v_W;
  z.a_W = R.col(2) * x.zeta + gravityW();
  // s = R ([0 0 chi]^T + S(w) [0 0 zeta]^T) = R [zeta w_y, -zeta w_x, chi]^T (report eq. jerk).
  z.jerk_W = R * Vec3(x.zeta * x.w_B[1], -x.zeta * x.w_B[0], x.chi);
  z.psi = x.euler_xyz[2];
  z.eta = (headingRateRow(trig) * x.w_B)(0, 0);
  if (!z.pack().allFinite()) {
    out.status = DomainStatus::kNonFinite;
    return out;
  }
  out.z = z;
  return out;
}

ExtendedStateResult fromFlatState(const FlatState& z) {
  ExtendedStateResult out;
  if (!z.pack().allFinite()) {
    out.status = DomainStatus::kNonFinite;
    return out;
  }
  const ThrustVectorT<double> thrust = thrustVectorMath<double>(z.a_W);
  out.status = checkThrustVector(thrust);
  if (out.status != DomainStatus::kInside) {
    return out;
  }
  const FlatAttitudeT<double> att = flatAttitudeMath<double>(thrust, z.jerk_W, z.psi, z.eta);
  ExtendedState x;
  x.r_W = z.r_W;
  x.v_W = z.v_W;
  x.euler_xyz = Vec3(att.phi, att.theta, att.psi);
  x.w_B = att.w_B;
  x.zeta = thrust.zeta;
  x.chi = att.chi;
  if (!x.pack().allFinite()) {
    out.status = DomainStatus::kNonFinite;
    return out;
  }
  out.x = x;
  return out;
}

}  // namespace flemc
