#pragma once
// The flat map: flat outputs (r, psi and their derivatives) -> extended state, extended input,
// thrust and body torques (DESIGN.md, "The flat map"). Allocation-free, fixed-size.
//
// The arithmetic is a template on the scalar type so that planners can differentiate it with a
// forward-mode dual number; FlatMap::evaluate is the double-precision entry point.

#include <span>

#include "flemc/core/extended_model.hpp"
#include "flemc/core/fl_domain.hpp"
#include "flemc/core/types.hpp"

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

struct FlatMapResult {
  DomainStatus status = DomainStatus::kInside;  ///< fields below are valid only when kInside
  ExtendedState x;        ///< r, v, euler_xyz, w_B, zeta, chi
  ExtendedInput u_bar;    ///< [u1_ddot, u_B]
  double thrust_N = 0.0;  ///< m * zeta
  Vec3 torque_B_Nm = Vec3::Zero();  ///< J * u_B
};

class FlatMap {
 public:
  FlatMap(double mass_kg, const Mat3& inertia_kgm2);
  FlatMapResult evaluate(const FlatOutputs& y) const;
  /// out.size() must equal in.size().
  void evaluateBatch(std::span<const FlatOutputs> in, std::span<FlatMapResult> out) const;

 private:
  double mass_kg_;
  ExtendedModel model_;
};

}  // namespace flemc
