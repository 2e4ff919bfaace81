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

/// Quaternion (w, x, y, z) of a RigidBodyState.
Vec4 wxyz(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }

RigidBodyState advance(const RigidBodyState& x, const RigidBodyDerivative& k, double dt) {
  RigidBodyState out;
  out.p_W = x.p_W + dt * k.p_dot_W;
  out.v_W = x.v_W + dt * k.v_dot_W;
  const Vec4 q = wxyz(x.q_WB) + dt * k.q_dot_wxyz;
  out.q_WB = Quat(q[0], q[1], q[2], q[3]);
  out.w_B = x.w_B + dt * k.w_dot_B;
  return out;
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
}

RotorWrench TruthModel::rotorWrench(const Vec4& rotor_speed_rad_s) const {
  const Vec4 wrench = allocation_ * rotor_speed_rad_s.cwiseAbs2();
  return {wrench[0], wrench.tail<3>()};
}

RigidBodyDerivative TruthModel::derivative(const RigidBodyState& x, const RotorWrench& wrench,
                                           const TruthEnvironment& environment) const {
  // Intermediate RK4 stages carry a quaternion slightly off the unit sphere; R uses its direction.
  const Mat3 R = x.q_WB.normalized().toRotationMatrix();
  const Vec3 v_rel_W = x.v_W - environment.wind_W_m_s;
  RigidBodyDerivative d;
  d.p_dot_W = x.v_W;
  d.v_dot_W = R.col(2) * (wrench.thrust_N * mass_inverse_) + gravityW() -
              R * (vehicle_.rotor_drag_per_s * (R.transpose() * v_rel_W));
  const Vec3 torque = wrench.torque_B_Nm + environment.torque_disturbance_B_Nm -
                      x.w_B.cross(vehicle_.inertia_kgm2 * x.w_B);
  d.w_dot_B = inertia_inverse_ * torque;
  // q_dot = 1/2 q (x) (0, w).
  const Vec3 qv = x.q_WB.vec();
  const double qw = x.q_WB.w();
  d.q_dot_wxyz[0] = -0.5 * qv.dot(x.w_B);
  d.q_dot_wxyz.tail<3>() = 0.5 * (qw * x.w_B + qv.cross(x.w_B));
  return d;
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
  const RigidBodyState& x0 = x.body;
  const RigidBodyDerivative k1 = model_.derivative(x0, w_start, environment);
  const RigidBodyDerivative k2 = model_.derivative(advance(x0, k1, 0.5 * h), w_middle, environment);
  const RigidBodyDerivative k3 = model_.derivative(advance(x0, k2, 0.5 * h), w_middle, environment);
  const RigidBodyDerivative k4 = model_.derivative(advance(x0, k3, h), w_end, environment);

  RigidBodyDerivative sum;
  sum.p_dot_W = k1.p_dot_W + 2.0 * (k2.p_dot_W + k3.p_dot_W) + k4.p_dot_W;
  sum.v_dot_W = k1.v_dot_W + 2.0 * (k2.v_dot_W + k3.v_dot_W) + k4.v_dot_W;
  sum.q_dot_wxyz = k1.q_dot_wxyz + 2.0 * (k2.q_dot_wxyz + k3.q_dot_wxyz) + k4.q_dot_wxyz;
  sum.w_dot_B = k1.w_dot_B + 2.0 * (k2.w_dot_B + k3.w_dot_B) + k4.w_dot_B;
  x.body = advance(x0, sum, h / 6.0);
  x.body.q_WB.normalize();
  x.rotor_speed_rad_s = rotors.end;
}

}  // namespace flemc
