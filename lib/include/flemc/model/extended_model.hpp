#pragma once
// The report's extended model (eq. extended_quad): 14 states x = [r_W, v_W, euler_xyz, w_B, zeta,
// chi], input u_bar = [u1_ddot, u_B] with u_B = J^-1 tau the body angular-acceleration command,
// and explicit disturbance inputs d_B (angular acceleration) and a_d_W (linear acceleration):
//   x_dot = f(x) + G(x) u_bar + G_d(x) d_B + G_a a_d_W.

#include "flemc/model/diagonal_aware_mat3.hpp"
#include "flemc/model/types.hpp"

namespace flemc {

using Vec14 = Eigen::Matrix<double, 14, 1>;

struct ExtendedState {
  Vec3 r_W = Vec3::Zero();        ///< CoM position [m]
  Vec3 v_W = Vec3::Zero();        ///< CoM velocity [m/s]
  Vec3 euler_xyz = Vec3::Zero();  ///< [phi, theta, psi], R_WB = Rx Ry Rz [rad]
  Vec3 w_B = Vec3::Zero();        ///< body angular rate [rad/s]
  double zeta = kGravity;         ///< collective thrust / mass [m/s^2]
  double chi = 0.0;               ///< d zeta / dt [m/s^3]

  Vec14 pack() const;
  static ExtendedState unpack(const Vec14& x);
};

struct ExtendedInput {
  double u1_ddot = 0.0;     ///< second derivative of zeta [m/s^4]
  Vec3 u_B = Vec3::Zero();  ///< angular-acceleration command J^-1 tau [rad/s^2]
};

struct ExtendedDisturbance {
  Vec3 d_B = Vec3::Zero();    ///< angular-acceleration disturbance [rad/s^2]
  Vec3 a_d_W = Vec3::Zero();  ///< linear-acceleration disturbance [m/s^2]
};

/// h_g = J^-1 (w x J w) [rad/s^2], the gyroscopic angular acceleration (any scalar type; J and
/// J_inv as Mat3T<Scalar>, or as DiagonalAwareMat3 for double).
template <typename Scalar, typename InertiaMatrix = Mat3T<Scalar>>
Vec3T<Scalar> gyroscopicAcceleration(const InertiaMatrix& J, const InertiaMatrix& J_inv,
                                     const Vec3T<Scalar>& w_B) {
  const Vec3T<Scalar> Jw = J * w_B;
  return J_inv * w_B.cross(Jw);
}

/// Indices of the blocks of the packed 14-vector x = [r_W, v_W, euler_xyz, w_B, zeta, chi].
struct ExtendedIndex {
  static constexpr int kR = 0;
  static constexpr int kV = 3;
  static constexpr int kEuler = 6;
  static constexpr int kW = 9;
  static constexpr int kZeta = 12;
  static constexpr int kChi = 13;
};

class ExtendedModel {
 public:
  /// Throws std::invalid_argument unless the inertia is finite, symmetric and positive definite.
  explicit ExtendedModel(const Mat3& inertia_kgm2);

  /// f(x): the drift. Uses A(theta), so it needs cos(theta) != 0 (check the state with
  /// checkDomain first; at |theta| = pi/2 the Euler-rate rows are not finite).
  Vec14 drift(const ExtendedState& x) const;
  /// G(x): 14 x 4 input matrix for u_bar = [u1_ddot, u_x, u_y, u_z].
  Eigen::Matrix<double, 14, 4> inputMatrix(const ExtendedState& x) const;
  /// f(x) + G(x) u_bar + disturbances.
  Vec14 derivative(const ExtendedState& x, const ExtendedInput& u,
                   const ExtendedDisturbance& d = {}) const;
  /// h_g = J^-1 (w x J w) [rad/s^2].
  Vec3 gyroscopicTerm(const Vec3& w_B) const;

  const Mat3& inertia() const { return J_.matrix(); }
  const Mat3& inertiaInverse() const { return J_inv_.matrix(); }
  /// The same for products J v, J^-1 v in the hot loops (diagonal inertia: 3 multiplications).
  const DiagonalAwareMat3& inertiaOperator() const { return J_; }
  const DiagonalAwareMat3& inertiaInverseOperator() const { return J_inv_; }

 private:
  DiagonalAwareMat3 J_;
  DiagonalAwareMat3 J_inv_;
};

}  // namespace flemc
