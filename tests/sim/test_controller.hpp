#pragma once
// A small geometric hover/tracking controller for testing the closed-loop runner before the
// real controllers exist (test code, not part of the library). Position PD on a
// finite-difference velocity estimate, attitude PD on the SO(3) error, inverse allocation.

#include <Eigen/LU>
#include <string_view>

#include "flemc/control/controller.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc::testing {

struct TestControllerGains {
  double kp_per_s2 = 16.0;     ///< position stiffness [1/s^2] (4 rad/s, critically damped)
  double kd_per_s = 8.0;       ///< velocity damping [1/s]
  double kr_per_s2 = 400.0;    ///< attitude stiffness [1/s^2] (20 rad/s)
  double kw_per_s = 40.0;      ///< rate damping [1/s]
  double velocity_filter = 0.5;  ///< weight of a new finite-difference velocity sample
};

class TestController final : public Controller {
 public:
  explicit TestController(const Vehicle& vehicle, TestControllerGains gains = {})
      : vehicle_(vehicle), gains_(gains), allocation_inverse_(vehicle.allocationMatrix().inverse()) {}

  std::string_view name() const override { return "test_pd"; }

  void reset(const FlatReference& reference) override {
    const FlatOutputs y = reference.sample(0.0);
    p_W_ = y.r_W;
    v_W_ = y.v_W;
    have_position_ = false;
    R_WB_.setIdentity();
    w_B_.setZero();
  }

  RotorSpeeds update(const Measurements& m, const FlatReference& reference) override {
    if (m.has_position) {
      if (have_position_ && m.t_s > last_position_t_s_) {
        const Vec3 v_sample = (m.p_W - p_W_) / (m.t_s - last_position_t_s_);
        v_W_ += gains_.velocity_filter * (v_sample - v_W_);
      }
      p_W_ = m.p_W;
      last_position_t_s_ = m.t_s;
      have_position_ = true;
    }
    if (m.has_attitude) R_WB_ = m.q_WB.toRotationMatrix();
    if (m.has_gyro) w_B_ = m.gyro_B;

    const FlatOutputs y = reference.sample(m.t_s);
    const Vec3 thrust_acc_W = y.a_W + gains_.kp_per_s2 * (y.r_W - p_W_) +
                              gains_.kd_per_s * (y.v_W - v_W_) - gravityW();
    const Vec3 z_d = thrust_acc_W.normalized();
    const Vec3 heading(std::cos(y.psi), std::sin(y.psi), 0.0);
    const Vec3 y_d = z_d.cross(heading).normalized();
    Mat3 R_d;
    R_d << y_d.cross(z_d), y_d, z_d;
    const Mat3 E = R_d.transpose() * R_WB_ - R_WB_.transpose() * R_d;
    const Vec3 e_R = 0.5 * Vec3(E(2, 1), E(0, 2), E(1, 0));
    const Mat3& J = vehicle_.inertia_kgm2;
    const Vec3 torque = J * (-gains_.kr_per_s2 * e_R - gains_.kw_per_s * w_B_) +
                        w_B_.cross(J * w_B_);
    Vec4 wrench;
    wrench << vehicle_.mass_kg * thrust_acc_W.dot(R_WB_.col(2)), torque;
    return (allocation_inverse_ * wrench).cwiseMax(0.0).cwiseSqrt();
  }

 private:
  Vehicle vehicle_;
  TestControllerGains gains_;
  Mat4 allocation_inverse_;
  Vec3 p_W_ = Vec3::Zero();
  Vec3 v_W_ = Vec3::Zero();
  double last_position_t_s_ = 0.0;
  bool have_position_ = false;
  Mat3 R_WB_ = Mat3::Identity();
  Vec3 w_B_ = Vec3::Zero();
};

/// Returns a fixed command every step (for saturation and divergence tests).
class ConstantController final : public Controller {
 public:
  explicit ConstantController(const RotorSpeeds& command) : command_(command) {}
  std::string_view name() const override { return "constant"; }
  void reset(const FlatReference&) override {}
  RotorSpeeds update(const Measurements&, const FlatReference&) override { return command_; }

 private:
  RotorSpeeds command_;
};

}  // namespace flemc::testing
