#pragma once
// Scalar-generic arithmetic of the FL normal form and of the inverse transform x = T^-1(z).
// One implementation serves normalForm / fromFlatState (double) and the flat map (any scalar:
// double or a forward-mode dual number such as ceres::Jet, which the planners differentiate).
//
// Requirements on Scalar: Eigen::NumTraits specialised; +, -, *, / among Scalars; construction
// from double (Scalar(2)); sin, cos, sqrt, atan2 found by ADL or in std. The functions here do
// not branch on values: they are valid only inside D, which the double entry points check first
// (checkThrustVector, checkDomain) so that no NaN is ever produced.

#include "flemc/model/extended_model.hpp"
#include "flemc/model/fl_domain.hpp"
#include "flemc/model/rotations.hpp"
#include "flemc/model/types.hpp"

namespace flemc {

/// Terms of the normal form [r^(4); psi''] = E u_bar + [h_r; h_psi] at one state.
template <typename Scalar>
struct NormalFormTermsT {
  Mat3T<Scalar> B_r = Mat3T<Scalar>::Zero();         ///< R [[0,0,zeta],[0,-zeta,0],[1,0,0]]
  Vec3T<Scalar> h_r = Vec3T<Scalar>::Zero();         ///< known position nonlinearity [m/s^4]
  RowVec3T<Scalar> b_psi = RowVec3T<Scalar>::Zero(); ///< [-t_theta c_psi, t_theta s_psi, 1]
  Scalar h_psi = Scalar(0);                          ///< known heading nonlinearity [rad/s^2]
  Vec3T<Scalar> h_g = Vec3T<Scalar>::Zero();         ///< J^-1 (w x J w) [rad/s^2]
};

/// b_psi = [-t_theta c_psi, t_theta s_psi, 1]: psi' = eta = b_psi w_B (last row of A(theta)).
template <typename Scalar>
RowVec3T<Scalar> headingRateRow(const EulerXyzTrigT<Scalar>& trig) {
  const Scalar t_theta = trig.s_theta / trig.c_theta;
  RowVec3T<Scalar> b;
  b << -t_theta * trig.c_psi, t_theta * trig.s_psi, Scalar(1);
  return b;
}

/// B_r, h_r, b_psi, h_psi, h_g at the state (angles via trig, R_WB = R(trig), w_B, zeta, chi).
/// Report eqs. (fl_heading2), (fl_com2), (fl_final2). Needs c_theta != 0. J and J_inv as in
/// gyroscopicAcceleration.
template <typename Scalar, typename InertiaMatrix = Mat3T<Scalar>>
NormalFormTermsT<Scalar> normalFormMath(const EulerXyzTrigT<Scalar>& trig,
                                        const Mat3T<Scalar>& R_WB, const Vec3T<Scalar>& w_B,
                                        const Scalar& zeta, const Scalar& chi,
                                        const InertiaMatrix& J, const InertiaMatrix& J_inv) {
  NormalFormTermsT<Scalar> out;
  out.h_g = gyroscopicAcceleration<Scalar>(J, J_inv, w_B);
  const Scalar& wx = w_B[0];
  const Scalar& wy = w_B[1];
  const Scalar& wz = w_B[2];

  // B_r [u1_ddot, u_x, u_y]^T = R [zeta u_y, -zeta u_x, u1_ddot]^T, column by column.
  out.B_r.col(0) = R_WB.col(2);
  out.B_r.col(1) = -zeta * R_WB.col(1);
  out.B_r.col(2) = zeta * R_WB.col(0);

  // h_r = zeta R [wx wz - h_gy, wy wz + h_gx, -(wx^2 + wy^2)] + 2 chi R [wy, -wx, 0].
  const Vec3T<Scalar> rate_terms(wx * wz - out.h_g[1], wy * wz + out.h_g[0], -(wx * wx + wy * wy));
  const Vec3T<Scalar> chi_terms(wy, -wx, Scalar(0));
  out.h_r = R_WB * (zeta * rate_terms + (Scalar(2) * chi) * chi_terms);

  // h_psi = b_psi_dot w - b_psi h_g, with b_psi_dot from theta' = s_psi wx + c_psi wy (row 2 of
  // A) and psi' = b_psi w: d(t_theta)/dt = theta' / c_theta^2.
  out.b_psi = headingRateRow(trig);
  const Scalar t_theta = trig.s_theta / trig.c_theta;
  const Scalar theta_dot = trig.s_psi * wx + trig.c_psi * wy;
  const Scalar psi_dot = (out.b_psi * w_B)(0, 0);
  const Scalar tan_theta_dot = theta_dot / (trig.c_theta * trig.c_theta);
  const RowVec3T<Scalar> b_psi_dot(-tan_theta_dot * trig.c_psi + t_theta * trig.s_psi * psi_dot,
                                   tan_theta_dot * trig.s_psi + t_theta * trig.c_psi * psi_dot,
                                   Scalar(0));
  out.h_psi = (b_psi_dot * w_B)(0, 0) - (out.b_psi * out.h_g)(0, 0);
  return out;
}

/// The thrust acceleration t_W = a_W - g_W = zeta R e3 and the two norms the domain check needs.
template <typename Scalar>
struct ThrustVectorT {
  Vec3T<Scalar> t_W = Vec3T<Scalar>::Zero();  ///< a_W - g_W [m/s^2]
  Scalar zeta = Scalar(0);                    ///< |t_W| [m/s^2]
  Scalar zeta_c_theta = Scalar(0);            ///< sqrt(t_y^2 + t_z^2) = zeta cos(theta) [m/s^2]
};

template <typename Scalar>
ThrustVectorT<Scalar> thrustVectorMath(const Vec3T<Scalar>& a_W) {
  using std::sqrt;
  ThrustVectorT<Scalar> out;
  out.t_W = a_W - gravityW().template cast<Scalar>();
  out.zeta_c_theta = sqrt(out.t_W[1] * out.t_W[1] + out.t_W[2] * out.t_W[2]);
  out.zeta = sqrt(out.t_W[0] * out.t_W[0] + out.zeta_c_theta * out.zeta_c_theta);
  return out;
}

/// Where a thrust vector stands w.r.t. D on the zeta > 0 branch: kNonFinite, kThrustTooSmall
/// (zeta <= kMinZeta), kPitchSingular (cos theta < kMinDomainCos), kRollSingular
/// (cos phi = n_z / cos theta < kMinDomainCos, i.e. n_z <= 0 included), else kInside.
DomainStatus checkThrustVector(const ThrustVectorT<double>& thrust);

/// Attitude, body rate and chi recovered from (a, jerk, psi, psi_rate): the non-trivial part of
/// T^-1 (r and v pass through unchanged).
template <typename Scalar>
struct FlatAttitudeT {
  Vec3T<Scalar> n_W = Vec3T<Scalar>::UnitZ();     ///< thrust direction R e3 (n_z = cos tilt)
  EulerXyzTrigT<Scalar> trig;                     ///< sines/cosines of phi, theta, psi
  Scalar phi = Scalar(0), theta = Scalar(0), psi = Scalar(0);  ///< XYZ angles [rad]
  Mat3T<Scalar> R_WB = Mat3T<Scalar>::Identity();
  Vec3T<Scalar> w_B = Vec3T<Scalar>::Zero();      ///< body rate [rad/s]
  Scalar chi = Scalar(0);                         ///< zeta' [m/s^3]
};

/// n = t/zeta = R e3 = [s_theta, -s_phi c_theta, c_phi c_theta] -> theta = asin(n_x),
/// phi = atan2(-n_y, n_z); R^T jerk = [zeta w_y, -zeta w_x, chi];
/// w_z = psi_rate + t_theta c_psi w_x - t_theta s_psi w_y. Valid when checkThrustVector == kInside.
/// kWithAngles = false leaves phi and theta at 0 (everything else reads their sines and cosines,
/// so it is the same bit for bit): the planners' limit searches skip two atan2 per sample.
template <typename Scalar, bool kWithAngles = true>
FlatAttitudeT<Scalar> flatAttitudeMath(const ThrustVectorT<Scalar>& thrust,
                                       const Vec3T<Scalar>& jerk_W, const Scalar& psi,
                                       const Scalar& psi_rate) {
  using std::atan2;
  using std::cos;
  using std::sin;
  FlatAttitudeT<Scalar> out;
  const Vec3T<Scalar>& t = thrust.t_W;
  out.n_W = t / thrust.zeta;
  out.trig.s_theta = out.n_W[0];
  out.trig.c_theta = thrust.zeta_c_theta / thrust.zeta;
  out.trig.s_phi = -t[1] / thrust.zeta_c_theta;
  out.trig.c_phi = t[2] / thrust.zeta_c_theta;
  out.trig.s_psi = sin(psi);
  out.trig.c_psi = cos(psi);
  if constexpr (kWithAngles) {
    // atan2 forms of asin(n_x) and atan2(-n_y, n_z): same values, well conditioned near the lock.
    out.theta = atan2(t[0], thrust.zeta_c_theta);
    out.phi = atan2(-t[1], t[2]);
  }
  out.psi = psi;
  out.R_WB = rotationFromEulerXyzTrig(out.trig);

  const Vec3T<Scalar> jerk_B = out.R_WB.transpose() * jerk_W;
  out.w_B[0] = -jerk_B[1] / thrust.zeta;
  out.w_B[1] = jerk_B[0] / thrust.zeta;
  out.chi = jerk_B[2];
  const Scalar t_theta = out.trig.s_theta / out.trig.c_theta;
  out.w_B[2] = psi_rate + t_theta * (out.trig.c_psi * out.w_B[0] - out.trig.s_psi * out.w_B[1]);
  return out;
}

}  // namespace flemc
