#include "flemc/model/flat_map.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flemc {

namespace {

bool allFinite(const FlatOutputs& y) {
  return y.r_W.allFinite() && y.v_W.allFinite() && y.a_W.allFinite() && y.jerk_W.allFinite() &&
         y.snap_W.allFinite() && std::isfinite(y.psi) && std::isfinite(y.psi_rate) &&
         std::isfinite(y.psi_acc);
}

bool allFinite(const FlatMapResult& r) {
  return r.x.pack().allFinite() && std::isfinite(r.u_bar.u1_ddot) && r.u_bar.u_B.allFinite() &&
         std::isfinite(r.thrust_N) && r.torque_B_Nm.allFinite() && std::isfinite(r.cos_tilt);
}

}  // namespace

FlatMap::FlatMap(double mass_kg, const Mat3& inertia_kgm2)
    : mass_kg_(mass_kg), model_(inertia_kgm2) {
  if (!std::isfinite(mass_kg) || mass_kg <= 0.0) {
    throw std::invalid_argument("FlatMap: mass_kg must be finite and positive");
  }
}

FlatMapResult FlatMap::evaluate(const FlatOutputs& y) const {
  FlatMapResult out;
  if (!allFinite(y)) {
    out.status = DomainStatus::kNonFinite;
    return out;
  }
  const ThrustVectorT<double> thrust = thrustVectorMath<double>(y.a_W);
  out.status = checkThrustVector(thrust);
  if (out.status != DomainStatus::kInside) {
    return out;
  }
  const FlatMapPartsT<double> p = flatMapMathFromThrust<double>(
      thrust, y, mass_kg_, model_.inertia(), model_.inertiaInverse());
  FlatMapResult r;
  r.x.r_W = y.r_W;
  r.x.v_W = y.v_W;
  r.x.euler_xyz = Vec3(p.phi, p.theta, p.psi);
  r.trig = p.trig;
  r.x.w_B = p.w_B;
  r.x.zeta = p.zeta;
  r.x.chi = p.chi;
  r.u_bar.u1_ddot = p.u1_ddot;
  r.u_bar.u_B = p.u_B;
  r.thrust_N = p.thrust_N;
  r.torque_B_Nm = p.torque_B_Nm;
  r.cos_tilt = p.cos_tilt;
  if (!allFinite(r)) {  // finite but huge inputs can overflow
    out.status = DomainStatus::kNonFinite;
    return out;
  }
  return r;
}

void FlatMap::evaluateBatch(std::span<const FlatOutputs> in, std::span<FlatMapResult> out) const {
  if (in.size() != out.size()) {
    throw std::invalid_argument("FlatMap::evaluateBatch: output span size " +
                                std::to_string(out.size()) + " differs from input size " +
                                std::to_string(in.size()));
  }
  for (std::size_t i = 0; i < in.size(); ++i) {
    out[i] = evaluate(in[i]);
  }
}

}  // namespace flemc
