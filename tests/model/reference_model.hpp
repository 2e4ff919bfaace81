#pragma once
// Test-only, scalar-generic transcription of the report's extended model (eq. extended_quad),
// written from the ODE and from first principles, NOT from the library's normal-form code:
//  - R_WB = Rx(phi) Ry(theta) Rz(psi) from elementary rotations written out here;
//  - Euler rates from the kinematic identity R^T R' = S(w): w = (Ry Rz)^T e1 phi' + Rz^T e2 theta'
//    + e3 psi', solved numerically (not the report's closed-form A(theta));
//  - v' = R [0 0 zeta]^T - g + a_d with the report's g = [0 0 9.81]^T, w' = u - J^-1 (w x Jw) + d.
// Lie derivatives of r and psi along this vector field (with constant input) give r^(k), psi^(k)
// independently of the normal form.

#include <Eigen/Dense>
#include <cmath>

#include "model/dual.hpp"

namespace flemc::test {

template <typename T>
using Vec14T = Eigen::Matrix<T, 14, 1>;
template <typename T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using M3 = Eigen::Matrix<T, 3, 3>;

/// Constant inputs of the reference model (double; cast to the scalar inside).
struct ReferenceInputs {
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();  ///< inertia [kg m^2]
  double u1_ddot = 0.0;                             ///< [m/s^4]
  Eigen::Vector3d u_B = Eigen::Vector3d::Zero();    ///< [rad/s^2]
  Eigen::Vector3d d_B = Eigen::Vector3d::Zero();    ///< [rad/s^2]
  Eigen::Vector3d a_d_W = Eigen::Vector3d::Zero();  ///< [m/s^2]
};

/// Gravity magnitude of the report [m/s^2] (g = [0 0 9.81]^T, subtracted in v').
inline constexpr double kReportGravity = 9.81;

template <typename T>
M3<T> refRotation(int axis, const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle);
  const T s = sin(angle);
  const int i = (axis + 1) % 3;
  const int j = (axis + 2) % 3;
  M3<T> R = M3<T>::Identity();
  R(i, i) = c;
  R(i, j) = -s;
  R(j, i) = s;
  R(j, j) = c;
  return R;
}

template <typename T>
M3<T> refRotationXyz(const V3<T>& xyz) {
  return refRotation<T>(0, xyz[0]) * refRotation<T>(1, xyz[1]) * refRotation<T>(2, xyz[2]);
}

/// x' for x = [r, v, euler_xyz, w_B, zeta, chi].
template <typename T>
Vec14T<T> referenceVectorField(const Vec14T<T>& x, const ReferenceInputs& in) {
  const V3<T> v = x.template segment<3>(3);
  const V3<T> euler = x.template segment<3>(6);
  const V3<T> w = x.template segment<3>(9);
  const T zeta = x[12];
  const T chi = x[13];

  const M3<T> Rx = refRotation<T>(0, euler[0]);
  const M3<T> Ry = refRotation<T>(1, euler[1]);
  const M3<T> Rz = refRotation<T>(2, euler[2]);
  const M3<T> R = Rx * Ry * Rz;

  M3<T> M;  // w = M [phi', theta', psi']
  M.col(0) = (Ry * Rz).transpose().col(0);
  M.col(1) = Rz.transpose().col(1);
  M.col(2) = V3<T>::UnitZ();
  const V3<T> euler_dot = M.inverse() * w;

  const M3<T> J = in.J.template cast<T>();
  const M3<T> J_inv = in.J.inverse().template cast<T>();
  const V3<T> Jw = J * w;
  const V3<T> w_dot = in.u_B.template cast<T>() - J_inv * w.cross(Jw) + in.d_B.template cast<T>();

  const V3<T> g(T(0.0), T(0.0), T(kReportGravity));
  const V3<T> v_dot = R * V3<T>(T(0.0), T(0.0), zeta) - g + in.a_d_W.template cast<T>();

  Vec14T<T> f;
  f.template segment<3>(0) = v;
  f.template segment<3>(3) = v_dot;
  f.template segment<3>(6) = euler_dot;
  f.template segment<3>(9) = w_dot;
  f[12] = chi;
  f[13] = T(in.u1_ddot);
  return f;
}

/// K-th Lie derivative of the output h along the reference vector field: d^K/dt^K h(x(t)) at
/// t = 0 with the inputs held constant. h maps Vec14T<S> to an Eigen column vector of S for any S.
/// Implemented by nesting K dual numbers: the inner derivative is taken in the direction F(x).
template <int K, typename T, typename Output>
auto lieDerivative(const Vec14T<T>& x, const ReferenceInputs& in, const Output& h) {
  if constexpr (K == 0) {
    return h(x);
  } else {
    const Vec14T<T> F = referenceVectorField<T>(x, in);
    Vec14T<Dual<T>> xd;
    for (int i = 0; i < 14; ++i) {
      xd[i] = Dual<T>(x[i], F[i]);
    }
    const auto hd = lieDerivative<K - 1, Dual<T>>(xd, in, h);
    using Result = Eigen::Matrix<T, std::decay_t<decltype(hd)>::RowsAtCompileTime, 1>;
    Result out;
    for (int i = 0; i < out.size(); ++i) {
      out[i] = hd[i].d;
    }
    return out;
  }
}

/// The outputs r and psi as functions of the state, for lieDerivative.
struct PositionOutput {
  template <typename S>
  V3<S> operator()(const Vec14T<S>& x) const {
    return x.template segment<3>(0);
  }
};
struct HeadingOutput {
  template <typename S>
  Eigen::Matrix<S, 1, 1> operator()(const Vec14T<S>& x) const {
    return Eigen::Matrix<S, 1, 1>(x[8]);
  }
};

}  // namespace flemc::test
