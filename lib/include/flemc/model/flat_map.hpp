#pragma once
// The flat map: flat outputs (r, psi and their derivatives) -> extended state, extended input,
// thrust and body torques (DESIGN.md, "The flat map"). Allocation-free, fixed-size.
//
// The arithmetic is a template on the scalar type (flat_map_math.hpp: flatMapMath) so that
// planners can differentiate it with a forward-mode dual number; FlatMap::evaluate is the
// double-precision entry point, which checks the domain first and never returns NaN.

#include <span>

#include "flemc/model/extended_model.hpp"
#include "flemc/model/fl_domain.hpp"
#include "flemc/model/flat_map_math.hpp"
#include "flemc/model/types.hpp"

namespace flemc {

struct FlatMapResult {
  /// Fields below are valid only when kInside; otherwise they keep their (finite) defaults.
  DomainStatus status = DomainStatus::kInside;
  ExtendedState x;        ///< r, v, euler_xyz, w_B, zeta, chi
  /// Sines and cosines of x.euler_xyz (from the thrust direction and psi: no inverse trig).
  EulerXyzTrigT<double> trig;
  ExtendedInput u_bar;    ///< [u1_ddot, u_B]
  double thrust_N = 0.0;  ///< m * zeta
  Vec3 torque_B_Nm = Vec3::Zero();  ///< J * u_B
  double cos_tilt = 1.0;  ///< n_z = cos(angle between z_B and z_W) = c_phi c_theta
};

class FlatMap {
 public:
  /// Throws std::invalid_argument for a non-positive or non-finite mass or an inertia that is
  /// not symmetric positive definite.
  FlatMap(double mass_kg, const Mat3& inertia_kgm2);
  /// Status kNonFinite for any NaN/inf input (or overflow), then the checkThrustVector order:
  /// kThrustTooSmall (zeta <= kMinZeta), kPitchSingular, kRollSingular (n_z <= 0 included).
  FlatMapResult evaluate(const FlatOutputs& y) const;
  /// Sample-by-sample evaluate(); throws std::invalid_argument unless out.size() == in.size().
  void evaluateBatch(std::span<const FlatOutputs> in, std::span<FlatMapResult> out) const;

  double mass() const { return mass_kg_; }
  const ExtendedModel& model() const { return model_; }

 private:
  double mass_kg_;
  ExtendedModel model_;
};

}  // namespace flemc
