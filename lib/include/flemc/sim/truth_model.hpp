#pragma once
// The simulator's truth model: a 6-DOF rigid body (attitude as a unit quaternion, never Euler
// angles) driven by four rotors with first-order speed lag, thrust k_f Omega^2 along z_B, drag
// torque -spin k_m Omega^2 about z_B (Vehicle::allocationMatrix), linear rotor drag
// -R D R^T (v - v_wind), gravity g_W and an external body torque.
//
// TruthModel is the continuous model; TruthStepper advances it by one fixed step with RK4 on
// the rigid body and the exact solution of the rotor lag (the command is held over the step, so
// each rotor speed follows one exponential and the RK4 stages see its exact value).
// Everything is fixed-size; nothing allocates after construction.

#include "flemc/model/diagonal_aware_mat3.hpp"
#include "flemc/model/types.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc {

/// Rigid-body truth state.
struct RigidBodyState {
  Vec3 p_W = Vec3::Zero();         ///< CoM position in W [m]
  Vec3 v_W = Vec3::Zero();         ///< CoM velocity in W [m/s]
  Quat q_WB = Quat::Identity();    ///< attitude, unit quaternion (R_WB = q_WB.toRotationMatrix())
  Vec3 w_B = Vec3::Zero();         ///< body angular rate in B [rad/s]
};

/// Rigid body plus the rotor speeds (the rotor-lag states).
struct TruthState {
  RigidBodyState body;
  Vec4 rotor_speed_rad_s = Vec4::Zero();  ///< actual rotor speeds, vehicle rotor order [rad/s]
};

/// Environment inputs held constant over one physics step.
struct TruthEnvironment {
  Vec3 wind_W_m_s = Vec3::Zero();               ///< air velocity in W [m/s]
  Vec3 torque_disturbance_B_Nm = Vec3::Zero();  ///< external torque on the body in B [N m]
};

/// Collective thrust (along +z_B) and body torque produced by the rotors.
struct RotorWrench {
  double thrust_N = 0.0;
  Vec3 torque_B_Nm = Vec3::Zero();
};

/// Time derivative of a RigidBodyState (quaternion derivative in (w, x, y, z) order).
struct RigidBodyDerivative {
  Vec3 p_dot_W = Vec3::Zero();   ///< [m/s]
  Vec3 v_dot_W = Vec3::Zero();   ///< [m/s^2]
  Vec4 q_dot_wxyz = Vec4::Zero();  ///< [1/s]
  Vec3 w_dot_B = Vec3::Zero();   ///< [rad/s^2]
};

/// The rigid-body state packed for the integrator: [p_W, v_W, q_WB (w, x, y, z), w_B].
using RigidBodyVector = Eigen::Matrix<double, 13, 1>;

class TruthModel {
 public:
  /// Throws std::invalid_argument naming the broken rule when the vehicle is not physical
  /// (mass or k_f not positive, inertia not symmetric positive definite, speed limits or time
  /// constants out of order, a non-finite value).
  explicit TruthModel(const Vehicle& vehicle);

  RotorWrench rotorWrench(const Vec4& rotor_speed_rad_s) const;
  RigidBodyDerivative derivative(const RigidBodyState& x, const RotorWrench& wrench,
                                 const TruthEnvironment& environment) const;
  /// The same on the packed state (what the integrator uses). The quaternion need not be unit:
  /// R is that of its direction.
  RigidBodyVector derivative(const RigidBodyVector& x, const RotorWrench& wrench,
                             const TruthEnvironment& environment) const;
  /// Specific force (non-gravitational acceleration) in B, what an ideal accelerometer at the
  /// CoM measures: thrust/m e3 - D R^T (v - v_wind) [m/s^2].
  Vec3 specificForceB(const RigidBodyState& x, double thrust_N, const Vec3& wind_W_m_s) const;
  /// The command clamped to the rotor speed limits.
  Vec4 clampRotorCommand(const Vec4& command_rad_s) const;
  /// Rotor speeds that produce a wrench (least-squares through the allocation matrix, each
  /// Omega^2 clamped to the speed box). Used to start a run in equilibrium with the reference.
  Vec4 rotorSpeedsForWrench(const RotorWrench& wrench) const;

  const Vehicle& vehicle() const { return vehicle_; }

 private:
  friend class TruthStepper;
  /// The state as the integrator holds it (truth_model.cpp).
  struct Blocks;
  Blocks derivative(const Blocks& x, const RotorWrench& wrench,
                    const TruthEnvironment& environment) const;

  Vehicle vehicle_;
  bool has_rotor_drag_ = false;
  Mat4 allocation_;
  Mat4 allocation_inverse_;
  DiagonalAwareMat3 inertia_;
  DiagonalAwareMat3 inertia_inverse_;
  DiagonalAwareMat3 rotor_drag_;
  double mass_inverse_ = 0.0;
};

/// Fixed-step integrator of the truth model.
class TruthStepper {
 public:
  /// step_s > 0 (std::invalid_argument otherwise).
  TruthStepper(const Vehicle& vehicle, double step_s);

  /// Advances x by one step with the rotor command held; the command is clamped to the speed
  /// limits. A rotor whose relevant time constant is zero jumps to the command at the start of
  /// the step (instantaneous rotors). Returns the rotors' wrench at the end of the step (that of
  /// the new x.rotor_speed_rad_s), which the sensors and metrics read next.
  RotorWrench step(TruthState& x, const Vec4& rotor_command_rad_s,
                   const TruthEnvironment& environment) const;
  /// The same when the caller has the wrench at x's rotor speeds (the previous step returned
  /// it; wrench_at_x must be rotorWrench(x.rotor_speed_rad_s)): one wrench fewer per step.
  RotorWrench step(TruthState& x, const Vec4& rotor_command_rad_s,
                   const TruthEnvironment& environment, const RotorWrench& wrench_at_x) const;

  double step_s() const { return step_s_; }
  const TruthModel& model() const { return model_; }

 private:
  /// Rotor speeds at the start, middle and end of a step.
  struct RotorProfile {
    Vec4 start = Vec4::Zero();
    Vec4 middle = Vec4::Zero();
    Vec4 end = Vec4::Zero();
  };
  RotorProfile rotorProfile(const Vec4& speed_rad_s, const Vec4& command_rad_s) const;

  TruthModel model_;
  double step_s_;
  // exp(-step/(2 tau)) and exp(-step/tau) for the up and down time constants (0 when tau = 0).
  double decay_half_up_ = 0.0;
  double decay_full_up_ = 0.0;
  double decay_half_down_ = 0.0;
  double decay_full_down_ = 0.0;
};

}  // namespace flemc
