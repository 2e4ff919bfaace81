#pragma once
// Scalar-generic arithmetic of the flat map (DESIGN.md, "The flat map"), for double and for
// forward-mode dual numbers (planners differentiate zeta, body rates, tilt and u_B with respect to
// the flat outputs). Scalar requirements are those of normal_form_math.hpp.
//
// The flat map is T^-1 applied to (r, v, a, jerk, psi, psi_rate) (flatAttitudeMath) followed by
// the input from (snap, psi_acc) (flatInputMath); both are the same code fromFlatState and
// normalForm use. No value checks here: FlatMap::evaluate checks the domain first.

#include "flemc/model/normal_form_math.hpp"
#include "flemc/model/types.hpp"

namespace flemc {

template <typename Scalar>
struct FlatOutputsT {
  using V3 = Eigen::Matrix<Scalar, 3, 1>;
  V3 r_W = V3::Zero();      ///< position [m]
  V3 v_W = V3::Zero();      ///< velocity [m/s]
  V3 a_W = V3::Zero();      ///< acceleration [m/s^2]
  V3 jerk_W = V3::Zero();   ///< jerk [m/s^3]
  V3 snap_W = V3::Zero();   ///< snap [m/s^4]
  Scalar psi = Scalar(0);       ///< report-XYZ heading angle psi [rad]
  Scalar psi_rate = Scalar(0);  ///< [rad/s]
  Scalar psi_acc = Scalar(0);   ///< [rad/s^2]
};
using FlatOutputs = FlatOutputsT<double>;

/// The extended input recovered from (snap, psi_acc) at a known attitude and body rate.
template <typename Scalar>
struct FlatInputT {
  Scalar u1_ddot = Scalar(0);                 ///< zeta'' [m/s^4]
  Vec3T<Scalar> u_B = Vec3T<Scalar>::Zero();  ///< J^-1 tau [rad/s^2]
  NormalFormTermsT<Scalar> terms;             ///< B_r, h_r, b_psi, h_psi, h_g used
};

/// R^T (snap - h_r) = [zeta u_y, -zeta u_x, u1_ddot]; u_z = psi_acc - h_psi - b_psi,x u_x -
/// b_psi,y u_y (= psi_acc - h_psi + t_theta c_psi u_x - t_theta s_psi u_y).
template <typename Scalar>
FlatInputT<Scalar> flatInputMath(const ThrustVectorT<Scalar>& thrust,
                                 const FlatAttitudeT<Scalar>& attitude,
                                 const Vec3T<Scalar>& snap_W, const Scalar& psi_acc,
                                 const Mat3T<Scalar>& J, const Mat3T<Scalar>& J_inv) {
  FlatInputT<Scalar> out;
  out.terms = normalFormMath<Scalar>(attitude.trig, attitude.R_WB, attitude.w_B, thrust.zeta,
                                     attitude.chi, J, J_inv);
  const Vec3T<Scalar> q_B = attitude.R_WB.transpose() * (snap_W - out.terms.h_r);
  out.u_B[0] = -q_B[1] / thrust.zeta;
  out.u_B[1] = q_B[0] / thrust.zeta;
  out.u1_ddot = q_B[2];
  out.u_B[2] = psi_acc - out.terms.h_psi - out.terms.b_psi[0] * out.u_B[0] -
               out.terms.b_psi[1] * out.u_B[1];
  return out;
}

/// Everything the flat map produces at one sample.
template <typename Scalar>
struct FlatMapPartsT {
  Vec3T<Scalar> t_W = Vec3T<Scalar>::Zero();      ///< a - g_W = zeta n_W [m/s^2]
  Scalar zeta = Scalar(0);                        ///< collective thrust / mass [m/s^2]
  Scalar chi = Scalar(0);                         ///< zeta' [m/s^3]
  Vec3T<Scalar> n_W = Vec3T<Scalar>::UnitZ();     ///< thrust direction R e3
  Scalar cos_tilt = Scalar(1);                    ///< n_z = c_phi c_theta = cos(angle z_B, z_W)
  Scalar phi = Scalar(0), theta = Scalar(0), psi = Scalar(0);  ///< XYZ angles [rad]
  EulerXyzTrigT<Scalar> trig;                     ///< their sines and cosines
  Mat3T<Scalar> R_WB = Mat3T<Scalar>::Identity();
  Vec3T<Scalar> w_B = Vec3T<Scalar>::Zero();      ///< body rate [rad/s]
  Scalar u1_ddot = Scalar(0);                     ///< zeta'' [m/s^4]
  Vec3T<Scalar> u_B = Vec3T<Scalar>::Zero();      ///< angular-acceleration command [rad/s^2]
  Scalar thrust_N = Scalar(0);                    ///< m zeta [N]
  Vec3T<Scalar> torque_B_Nm = Vec3T<Scalar>::Zero();  ///< J u_B [N m]
  NormalFormTermsT<Scalar> terms;                 ///< B_r, h_r, b_psi, h_psi, h_g at the sample
};

/// The flat map from an already computed thrust vector (lets a caller check the domain on it
/// first, as FlatMap::evaluate does). J_inv must be J^-1. kWithAngles = false: phi and theta
/// are left at 0, the rest is the same (see flatAttitudeMath).
template <typename Scalar, bool kWithAngles = true>
FlatMapPartsT<Scalar> flatMapMathFromThrust(const ThrustVectorT<Scalar>& thrust,
                                            const FlatOutputsT<Scalar>& y, const Scalar& mass_kg,
                                            const Mat3T<Scalar>& J, const Mat3T<Scalar>& J_inv) {
  const FlatAttitudeT<Scalar> att =
      flatAttitudeMath<Scalar, kWithAngles>(thrust, y.jerk_W, y.psi, y.psi_rate);
  const FlatInputT<Scalar> in = flatInputMath<Scalar>(thrust, att, y.snap_W, y.psi_acc, J, J_inv);
  FlatMapPartsT<Scalar> out;
  out.t_W = thrust.t_W;
  out.zeta = thrust.zeta;
  out.chi = att.chi;
  out.n_W = att.n_W;
  out.cos_tilt = att.n_W[2];
  out.phi = att.phi;
  out.theta = att.theta;
  out.psi = att.psi;
  out.trig = att.trig;
  out.R_WB = att.R_WB;
  out.w_B = att.w_B;
  out.u1_ddot = in.u1_ddot;
  out.u_B = in.u_B;
  out.thrust_N = mass_kg * thrust.zeta;
  out.torque_B_Nm = J * in.u_B;
  out.terms = in.terms;
  return out;
}

/// The flat map (inside D only; check with FlatMap::evaluate or checkThrustVector first).
template <typename Scalar, bool kWithAngles = true>
FlatMapPartsT<Scalar> flatMapMath(const FlatOutputsT<Scalar>& y, const Scalar& mass_kg,
                                  const Mat3T<Scalar>& J, const Mat3T<Scalar>& J_inv) {
  return flatMapMathFromThrust<Scalar, kWithAngles>(thrustVectorMath<Scalar>(y.a_W), y, mass_kg,
                                                    J, J_inv);
}

/// Same, inverting J here (3x3 cofactor inverse; pass J_inv yourself in hot loops).
template <typename Scalar>
FlatMapPartsT<Scalar> flatMapMath(const FlatOutputsT<Scalar>& y, const Scalar& mass_kg,
                                  const Mat3T<Scalar>& J) {
  const Mat3T<Scalar> J_inv = J.inverse();
  return flatMapMath<Scalar>(y, mass_kg, J, J_inv);
}

}  // namespace flemc
