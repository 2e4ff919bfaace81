#include "flemc/core/truth_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flemc {
namespace {

/// Relative asymmetry of J tolerated as round-off of a symmetric input.
constexpr double kInertiaSymmetryTolerance = 1e-12;

void require(bool ok, const std::string& rule) {
  if (!ok) throw std::invalid_argument("truth vehicle: " + rule);
}

void validateVehicle(const Vehicle& v) {
  require(std::isfinite(v.mass_kg) && v.mass_kg > 0.0, "mass_kg must be positive and finite");
  require(v.inertia_kgm2.allFinite(), "inertia must be finite");
  require((v.inertia_kgm2 - v.inertia_kgm2.transpose()).norm() <=
              kInertiaSymmetryTolerance * v.inertia_kgm2.norm(),
          "inertia must be symmetric");
  require(Eigen::LLT<Mat3>(v.inertia_kgm2).info() == Eigen::Success,
          "inertia must be positive definite");
  require(std::isfinite(v.thrust_coefficient) && v.thrust_coefficient > 0.0,
          "thrust_coefficient must be positive");
  require(std::isfinite(v.drag_torque_coefficient) && v.drag_torque_coefficient >= 0.0,
          "drag_torque_coefficient must be non-negative");
  require(std::isfinite(v.rotor_speed_min_rad_s) && std::isfinite(v.rotor_speed_max_rad_s) &&
              v.rotor_speed_min_rad_s >= 0.0 && v.rotor_speed_min_rad_s < v.rotor_speed_max_rad_s,
          "rotor speed limits must satisfy 0 <= min < max");
  require(std::isfinite(v.motor_time_constant_up_s) && v.motor_time_constant_up_s >= 0.0 &&
              std::isfinite(v.motor_time_constant_down_s) && v.motor_time_constant_down_s >= 0.0,
          "motor time constants must be non-negative (0 = instantaneous)");
  require(v.rotor_drag_per_s.allFinite(), "rotor drag matrix must be finite");
  for (const Rotor& r : v.rotors) require(r.position_B.allFinite(), "rotor positions must be finite");
}

// Offsets of the blocks of a RigidBodyVector.
constexpr int kP = 0;
constexpr int kV = 3;
constexpr int kQ = 6;
constexpr int kW = 10;

RigidBodyVector pack(const RigidBodyState& x) {
  RigidBodyVector s;
  s.segment<3>(kP) = x.p_W;
  s.segment<3>(kV) = x.v_W;
  s.segment<4>(kQ) << x.q_WB.w(), x.q_WB.x(), x.q_WB.y(), x.q_WB.z();
  s.segment<3>(kW) = x.w_B;
  return s;
}

RigidBodyState unpack(const RigidBodyVector& s) {
  RigidBodyState x;
  x.p_W = s.segment<3>(kP);
  x.v_W = s.segment<3>(kV);
  x.q_WB = Quat(s[kQ], s[kQ + 1], s[kQ + 2], s[kQ + 3]);
  x.w_B = s.segment<3>(kW);
  return x;
}

/// R of the direction of a (not necessarily unit) quaternion (w, x, y, z): the usual formula
/// with 2 / |q|^2 in place of 2, so no square root.
Mat3 rotationOfDirection(const Eigen::Ref<const Vec4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double s = 2.0 / q.squaredNorm();
  Mat3 R;
  R << 1.0 - s * (y * y + z * z), s * (x * y - z * w), s * (x * z + y * w),  //
      s * (x * y + z * w), 1.0 - s * (x * x + z * z), s * (y * z - x * w),   //
      s * (x * z - y * w), s * (y * z + x * w), 1.0 - s * (x * x + y * y);
  return R;
}

double decay(double step_s, double time_constant_s) {
  return time_constant_s > 0.0 ? std::exp(-step_s / time_constant_s) : 0.0;
}

}  // namespace

TruthModel::TruthModel(const Vehicle& vehicle) : vehicle_(vehicle) {
  validateVehicle(vehicle_);
  allocation_ = vehicle_.allocationMatrix();
  Eigen::FullPivLU<Mat4> lu(allocation_);
  require(lu.isInvertible(), "rotor layout gives a singular allocation matrix");
  allocation_inverse_ = lu.inverse();
  inertia_inverse_ = vehicle_.inertia_kgm2.inverse();
  mass_inverse_ = 1.0 / vehicle_.mass_kg;
  has_rotor_drag_ = !vehicle_.rotor_drag_per_s.isZero(0.0);
}

RotorWrench TruthModel::rotorWrench(const Vec4& rotor_speed_rad_s) const {
  const Vec4 wrench = allocation_ * rotor_speed_rad_s.cwiseAbs2();
  return {wrench[0], wrench.tail<3>()};
}

RigidBodyVector TruthModel::derivative(const RigidBodyVector& x, const RotorWrench& wrench,
                                       const TruthEnvironment& environment) const {
  const auto v_W = x.segment<3>(kV);
  const auto q = x.segment<4>(kQ);
  const Vec3 w_B = x.segment<3>(kW);
  const Mat3 R = rotationOfDirection(q);
  RigidBodyVector d;
  d.segment<3>(kP) = v_W;
  Vec3 v_dot = R.col(2) * (wrench.thrust_N * mass_inverse_) + gravityW();
  if (has_rotor_drag_)
    v_dot -= R * (vehicle_.rotor_drag_per_s * (R.transpose() * (v_W - environment.wind_W_m_s)));
  d.segment<3>(kV) = v_dot;
  // q_dot = 1/2 q (x) (0, w).
  const Vec3 qv = q.tail<3>();
  d[kQ] = -0.5 * qv.dot(w_B);
  d.segment<3>(kQ + 1) = 0.5 * (q[0] * w_B + qv.cross(w_B));
  const Vec3 torque = wrench.torque_B_Nm + environment.torque_disturbance_B_Nm -
                      w_B.cross(vehicle_.inertia_kgm2 * w_B);
  d.segment<3>(kW) = inertia_inverse_ * torque;
  return d;
}

RigidBodyDerivative TruthModel::derivative(const RigidBodyState& x, const RotorWrench& wrench,
                                           const TruthEnvironment& environment) const {
  const RigidBodyVector d = derivative(pack(x), wrench, environment);
  RigidBodyDerivative out;
  out.p_dot_W = d.segment<3>(kP);
  out.v_dot_W = d.segment<3>(kV);
  out.q_dot_wxyz = d.segment<4>(kQ);
  out.w_dot_B = d.segment<3>(kW);
  return out;
}

Vec3 TruthModel::specificForceB(const RigidBodyState& x, double thrust_N,
                                const Vec3& wind_W_m_s) const {
  const Mat3 R = x.q_WB.toRotationMatrix();
  return Vec3(0.0, 0.0, thrust_N * mass_inverse_) -
         vehicle_.rotor_drag_per_s * (R.transpose() * (x.v_W - wind_W_m_s));
}

Vec4 TruthModel::clampRotorCommand(const Vec4& command_rad_s) const {
  return command_rad_s.cwiseMax(vehicle_.rotor_speed_min_rad_s)
      .cwiseMin(vehicle_.rotor_speed_max_rad_s);
}

Vec4 TruthModel::rotorSpeedsForWrench(const RotorWrench& wrench) const {
  Vec4 target;
  target << wrench.thrust_N, wrench.torque_B_Nm;
  const double lo = vehicle_.rotor_speed_min_rad_s;
  const double hi = vehicle_.rotor_speed_max_rad_s;
  const Vec4 squared = (allocation_inverse_ * target).cwiseMax(lo * lo).cwiseMin(hi * hi);
  return squared.cwiseSqrt();
}

TruthStepper::TruthStepper(const Vehicle& vehicle, double step_s)
    : model_(vehicle), step_s_(step_s) {
  if (!(std::isfinite(step_s) && step_s > 0.0))
    throw std::invalid_argument("truth stepper: physics step must be positive");
  decay_half_up_ = decay(0.5 * step_s, vehicle.motor_time_constant_up_s);
  decay_full_up_ = decay(step_s, vehicle.motor_time_constant_up_s);
  decay_half_down_ = decay(0.5 * step_s, vehicle.motor_time_constant_down_s);
  decay_full_down_ = decay(step_s, vehicle.motor_time_constant_down_s);
}

TruthStepper::RotorProfile TruthStepper::rotorProfile(const Vec4& speed_rad_s,
                                                      const Vec4& command_rad_s) const {
  // With the command held, Omega(s) = cmd + (Omega_0 - cmd) exp(-s / tau) moves monotonically
  // towards cmd, so one time constant (up or down) applies for the whole step.
  const bool up_instant = model_.vehicle().motor_time_constant_up_s <= 0.0;
  const bool down_instant = model_.vehicle().motor_time_constant_down_s <= 0.0;
  RotorProfile p;
  for (int i = 0; i < kNumRotors; ++i) {
    const double cmd = command_rad_s[i];
    const double gap = speed_rad_s[i] - cmd;
    const bool up = gap < 0.0;
    if (up ? up_instant : down_instant) {
      p.start[i] = p.middle[i] = p.end[i] = cmd;
      continue;
    }
    p.start[i] = speed_rad_s[i];
    p.middle[i] = cmd + gap * (up ? decay_half_up_ : decay_half_down_);
    p.end[i] = cmd + gap * (up ? decay_full_up_ : decay_full_down_);
  }
  return p;
}

void TruthStepper::step(TruthState& x, const Vec4& rotor_command_rad_s,
                        const TruthEnvironment& environment) const {
  const RotorProfile rotors = rotorProfile(x.rotor_speed_rad_s,
                                           model_.clampRotorCommand(rotor_command_rad_s));
  const RotorWrench w_start = model_.rotorWrench(rotors.start);
  const RotorWrench w_middle = model_.rotorWrench(rotors.middle);
  const RotorWrench w_end = model_.rotorWrench(rotors.end);

  const double h = step_s_;
  const RigidBodyVector x0 = pack(x.body);
  const RigidBodyVector k1 = model_.derivative(x0, w_start, environment);
  const RigidBodyVector k2 = model_.derivative(x0 + (0.5 * h) * k1, w_middle, environment);
  const RigidBodyVector k3 = model_.derivative(x0 + (0.5 * h) * k2, w_middle, environment);
  const RigidBodyVector k4 = model_.derivative(x0 + h * k3, w_end, environment);
  x.body = unpack(x0 + (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4));
  x.body.q_WB.normalize();
  x.rotor_speed_rad_s = rotors.end;
}

}  // namespace flemc
