#include "flemc/control/held_measurements.hpp"

#include <cmath>

#include "flemc/model/rotations.hpp"

namespace flemc {
namespace {

/// Quaternions shorter than this are not attitudes (a sensor glitch), not normalised.
constexpr double kMinQuaternionNorm = 1e-6;

}  // namespace

void HeldMeasurements::reset(const FlatOutputs& y, const FlatMapResult& start) {
  const bool inside = start.status == DomainStatus::kInside;
  R_WB = inside ? rotationFromEulerXyzTrig(start.trig) : Mat3::Identity();
  gyro_B = inside ? start.x.w_B : Vec3::Zero();
  accel_B = R_WB.transpose() * (y.a_W - gravityW());
  have_accel = false;
}

bool HeldMeasurements::hold(const Measurements& m) {
  if (m.has_attitude && m.q_WB.coeffs().allFinite() && m.q_WB.norm() > kMinQuaternionNorm) {
    R_WB = m.q_WB.normalized().toRotationMatrix();
  }
  if (m.has_gyro && m.gyro_B.allFinite()) gyro_B = m.gyro_B;
  if (m.has_accel && m.accel_B.allFinite()) {
    accel_B = m.accel_B;
    have_accel = true;
  }
  return m.has_position && m.p_W.allFinite();
}

bool finiteReferenceSample(const FlatOutputs& y) {
  return y.r_W.allFinite() && y.v_W.allFinite() && y.a_W.allFinite() && std::isfinite(y.psi);
}

}  // namespace flemc
