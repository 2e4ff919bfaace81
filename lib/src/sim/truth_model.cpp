#include "flemc/sim/truth_model.hpp"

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
  for (const Rotor& r : v.rotors) {
    require(r.position_B.allFinite(), "rotor positions must be finite");
  }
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
  inertia_ = DiagonalAwareMat3(vehicle_.inertia_kgm2);
  inertia_inverse_ = DiagonalAwareMat3(vehicle_.inertia_kgm2.inverse());
  rotor_drag_ = DiagonalAwareMat3(vehicle_.rotor_drag_per_s);
  mass_inverse_ = 1.0 / vehicle_.mass_kg;
  has_rotor_drag_ = !vehicle_.rotor_drag_per_s.isZero(0.0);
}

RotorWrench TruthModel::rotorWrench(const Vec4& rotor_speed_rad_s) const {
  const Vec4 wrench = allocation_ * rotor_speed_rad_s.cwiseAbs2();
  return {wrench[0], wrench.tail<3>()};
}

/// One fixed-size vector per quantity, q as (w, x, y, z): what the integrator works on. (The
/// packed 13-vector's odd-sized blocks were written piecewise and read back in pairs; with the
/// branch-free rotor profile the blocks measured 2-3 % faster per closed-loop run.) Every
/// operation is elementwise, so the arithmetic is exactly the packed one.
struct TruthModel::Blocks {
  Vec3 p;
  Vec3 v;
  Vec4 q;
  Vec3 w;

  static Blocks of(const RigidBodyVector& s) {
    return {s.segment<3>(kP), s.segment<3>(kV), s.segment<4>(kQ), s.segment<3>(kW)};
  }
  static Blocks of(const RigidBodyState& x) {
    return {x.p_W, x.v_W, Vec4(x.q_WB.w(), x.q_WB.x(), x.q_WB.y(), x.q_WB.z()), x.w_B};
  }
  RigidBodyVector packed() const {
    RigidBodyVector s;
    s << p, v, q, w;
    return s;
  }
  /// *this + a k
  Blocks plus(double a, const Blocks& k) const {
    return {p + a * k.p, v + a * k.v, q + a * k.q, w + a * k.w};
  }
};

RigidBodyVector TruthModel::derivative(const RigidBodyVector& x, const RotorWrench& wrench,
                                       const TruthEnvironment& environment) const {
  return derivative(Blocks::of(x), wrench, environment).packed();
}

TruthModel::Blocks TruthModel::derivative(const Blocks& x, const RotorWrench& wrench,
                                          const TruthEnvironment& environment) const {
  const Vec3& v_W = x.v;
  const Vec4& q = x.q;
  const Vec3& w_B = x.w;
  const Mat3 R = rotationOfDirection(q);
  Blocks d;
  d.p = v_W;
  Vec3 v_dot = R.col(2) * (wrench.thrust_N * mass_inverse_) + gravityW();
  if (has_rotor_drag_)
    v_dot -= R * (rotor_drag_ * Vec3(R.transpose() * (v_W - environment.wind_W_m_s)));
  d.v = v_dot;
  // q_dot = 1/2 q (x) (0, w). qv entry by entry: a pair load of (x, y) would straddle the two
  // pair stores that wrote q (a store-forwarding stall).
  const Vec3 qv(q[1], q[2], q[3]);
  d.q[0] = -0.5 * qv.dot(w_B);
  d.q.tail<3>() = 0.5 * (q[0] * w_B + qv.cross(w_B));
  const Vec3 torque = wrench.torque_B_Nm + environment.torque_disturbance_B_Nm -
                      w_B.cross(inertia_ * w_B);
  d.w = inertia_inverse_ * torque;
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
         rotor_drag_ * Vec3(R.transpose() * (x.v_W - wind_W_m_s));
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
  if (!up_instant && !down_instant) {
    // The same arithmetic without branches: near hover the direction flips with the noise, and a
    // branch on it would mispredict half the time.
    const Eigen::Array4d cmd = command_rad_s.array();
    const Eigen::Array4d gap = speed_rad_s.array() - cmd;
    const auto up = gap < 0.0;
    const Eigen::Array4d half = up.select(Eigen::Array4d::Constant(decay_half_up_),
                                          Eigen::Array4d::Constant(decay_half_down_));
    const Eigen::Array4d full = up.select(Eigen::Array4d::Constant(decay_full_up_),
                                          Eigen::Array4d::Constant(decay_full_down_));
    p.start = speed_rad_s;
    p.middle = (cmd + gap * half).matrix();
    p.end = (cmd + gap * full).matrix();
    return p;
  }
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

// Flattened: with the four RK4 stages inlined, the stage states stay in registers. As calls,
// each stage state went through memory, written in pairs and read back in other pairs (store-
// forwarding stalls); the arithmetic is the same.
RotorWrench TruthStepper::step(TruthState& x, const Vec4& rotor_command_rad_s,
                               const TruthEnvironment& environment) const {
  return step(x, rotor_command_rad_s, environment, model_.rotorWrench(x.rotor_speed_rad_s));
}

[[gnu::flatten]] RotorWrench TruthStepper::step(TruthState& x, const Vec4& rotor_command_rad_s,
                                                const TruthEnvironment& environment,
                                                const RotorWrench& wrench_at_x) const {
  const RotorProfile rotors = rotorProfile(x.rotor_speed_rad_s,
                                           model_.clampRotorCommand(rotor_command_rad_s));
  // With lagging rotors the step starts at x's rotor speeds, whose wrench the caller has.
  const RotorWrench w_start = rotors.start == x.rotor_speed_rad_s
                                  ? wrench_at_x
                                  : model_.rotorWrench(rotors.start);
  const RotorWrench w_middle = model_.rotorWrench(rotors.middle);
  const RotorWrench w_end = model_.rotorWrench(rotors.end);

  using Blocks = TruthModel::Blocks;
  const double h = step_s_;
  const Blocks x0 = Blocks::of(x.body);
  const Blocks k1 = model_.derivative(x0, w_start, environment);
  const Blocks k2 = model_.derivative(x0.plus(0.5 * h, k1), w_middle, environment);
  const Blocks k3 = model_.derivative(x0.plus(0.5 * h, k2), w_middle, environment);
  const Blocks k4 = model_.derivative(x0.plus(h, k3), w_end, environment);
  // x0 + h/6 (k1 + 2 (k2 + k3) + k4), block by block.
  const double sixth = h / 6.0;
  const auto combine = [&](const auto& a, const auto& b, const auto& c, const auto& d,
                           const auto& x_0) {
    return (x_0 + sixth * (a + 2.0 * (b + c) + d)).eval();
  };
  x.body.p_W = combine(k1.p, k2.p, k3.p, k4.p, x0.p);
  x.body.v_W = combine(k1.v, k2.v, k3.v, k4.v, x0.v);
  const Vec4 q = combine(k1.q, k2.q, k3.q, k4.q, x0.q);
  x.body.q_WB = Quat(q[0], q[1], q[2], q[3]);
  x.body.w_B = combine(k1.w, k2.w, k3.w, k4.w, x0.w);
  x.body.q_WB.normalize();
  x.rotor_speed_rad_s = rotors.end;
  return w_end;
}

}  // namespace flemc
