#include "flemc/model/extended_model.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>

#include "flemc/model/rotations.hpp"

namespace flemc {

namespace {
using Index = ExtendedIndex;

/// Relative asymmetry tolerated in a user inertia matrix: values typed or parsed with ~1e-12
/// relative precision pass, a transposition error does not.
constexpr double kInertiaSymmetryTol = 1e-9;
}  // namespace

Vec14 ExtendedState::pack() const {
  Vec14 x;
  x.segment<3>(Index::kR) = r_W;
  x.segment<3>(Index::kV) = v_W;
  x.segment<3>(Index::kEuler) = euler_xyz;
  x.segment<3>(Index::kW) = w_B;
  x[Index::kZeta] = zeta;
  x[Index::kChi] = chi;
  return x;
}

ExtendedState ExtendedState::unpack(const Vec14& x) {
  ExtendedState s;
  s.r_W = x.segment<3>(Index::kR);
  s.v_W = x.segment<3>(Index::kV);
  s.euler_xyz = x.segment<3>(Index::kEuler);
  s.w_B = x.segment<3>(Index::kW);
  s.zeta = x[Index::kZeta];
  s.chi = x[Index::kChi];
  return s;
}

ExtendedModel::ExtendedModel(const Mat3& inertia_kgm2) : J_(inertia_kgm2) {
  const Mat3& J = inertia_kgm2;
  if (!J.allFinite()) {
    throw std::invalid_argument("ExtendedModel: inertia matrix has NaN or infinite entries");
  }
  if ((J - J.transpose()).norm() > kInertiaSymmetryTol * J.norm()) {
    throw std::invalid_argument("ExtendedModel: inertia matrix must be symmetric");
  }
  const Eigen::LLT<Mat3> llt(J);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("ExtendedModel: inertia matrix must be positive definite");
  }
  J_inv_ = DiagonalAwareMat3(llt.solve(Mat3::Identity()));
}

Vec3 ExtendedModel::gyroscopicTerm(const Vec3& w_B) const {
  return gyroscopicAcceleration<double>(J_, J_inv_, w_B);
}

Vec14 ExtendedModel::drift(const ExtendedState& x) const {
  // Report eq. (extended_quad) with u_bar = 0 and no disturbances:
  //   r' = v, v' = R [0 0 zeta]^T + g_W, theta' = A(theta) w, w' = -h_g, zeta' = chi, chi' = 0.
  const Mat3 R = rotationFromEulerXyz(x.euler_xyz);
  Vec14 f;
  f.segment<3>(Index::kR) = x.v_W;
  f.segment<3>(Index::kV) = R.col(2) * x.zeta + gravityW();
  f.segment<3>(Index::kEuler) = eulerXyzRateMatrix(x.euler_xyz) * x.w_B;
  f.segment<3>(Index::kW) = -gyroscopicTerm(x.w_B);
  f[Index::kZeta] = x.chi;
  f[Index::kChi] = 0.0;
  return f;
}

Eigen::Matrix<double, 14, 4> ExtendedModel::inputMatrix(const ExtendedState& /*x*/) const {
  // u1_ddot drives chi, u_B drives w_B directly: G is constant for this model.
  Eigen::Matrix<double, 14, 4> G = Eigen::Matrix<double, 14, 4>::Zero();
  G(Index::kChi, 0) = 1.0;
  G.block<3, 3>(Index::kW, 1) = Mat3::Identity();
  return G;
}

Vec14 ExtendedModel::derivative(const ExtendedState& x, const ExtendedInput& u,
                                const ExtendedDisturbance& d) const {
  Vec14 x_dot = drift(x);
  x_dot[Index::kChi] += u.u1_ddot;
  x_dot.segment<3>(Index::kW) += u.u_B + d.d_B;
  x_dot.segment<3>(Index::kV) += d.a_d_W;
  return x_dot;
}

}  // namespace flemc
