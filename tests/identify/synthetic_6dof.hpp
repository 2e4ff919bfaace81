#pragma once
// A synthetic 6-DOF flight with rotor speeds, for identification tests and the benchmark:
// explicit Euler on a 1 kHz sub-step (the identifier integrates with RK4 on the sample grid),
// rotor speeds with first-order up/down lag, k_f Omega^2 thrust, k_m Omega^2 yaw torque, linear
// rotor drag, and a simple attitude/position controller with excitation so the log is
// informative. Sensors: position, velocity, gyro, accelerometer, rotor speeds with white noise.

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "flemc/identify/identification_data.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc::test {

struct Synthetic6Dof {
  Vehicle vehicle = [] {
    Vehicle v;
    v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
    v.rotor_drag_per_s = Vec3(0.30, 0.35, 0.10).asDiagonal();
    v.motor_time_constant_up_s = 0.03;
    v.motor_time_constant_down_s = 0.05;
    return v;
  }();
  double duration_s = 20.0;
  double sample_rate_hz = 200.0;
  int substeps = 5;
  double position_noise_m = 0.002;   ///< the identify issue's noise levels
  double velocity_noise_mps = 0.01;
  double gyro_noise_radps = 0.005;
  double accel_noise_mps2 = 0.05;
  double rotor_speed_noise_rad_s = 1.0;
  unsigned seed = 1;
};

inline IdentificationData generate6Dof(const Synthetic6Dof& s) {
  const Vehicle& veh = s.vehicle;
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  auto noise3 = [&](double sigma) { return Vec3(sigma * unit(rng), sigma * unit(rng), sigma * unit(rng)); };
  const int n = static_cast<int>(s.duration_s * s.sample_rate_hz);
  const double dt = 1.0 / (s.sample_rate_hz * s.substeps);
  const Mat4 M = veh.allocationMatrix();
  const Mat4 M_inv = M.inverse();
  const Mat3 J = veh.inertia_kgm2;
  const Mat3 J_inv = J.inverse();
  const Mat3 D = veh.rotor_drag_per_s;
  IdentificationData d;
  d.rotor_input_kind = RotorInputKind::kRotorSpeed;
  d.has.position = d.has.velocity = d.has.attitude = d.has.body_rate = d.has.specific_force_B = true;
  d.has.rotor_input = d.has.rotor_command = true;
  d.resize(static_cast<std::size_t>(n));
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), w = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec4 speed = Vec4::Constant(veh.hoverRotorSpeed());
  double t = 0.0;
  Vec4 cmd = speed;  // held over each sample step: a digital controller at the log rate
  for (int k = 0; k < n; ++k) {
    for (int sub = 0; sub < s.substeps; ++sub) {
      const Mat3 R = q.toRotationMatrix();
      if (sub == 0) {
        // Position loop with excitation -> desired thrust direction; yaw excitation.
        const Vec3 a_exc(3.0 * std::sin(0.7 * t) + 1.5 * std::sin(2.3 * t), 3.0 * std::sin(0.5 * t + 1.0) + 1.5 * std::sin(1.9 * t),
                         2.0 * std::sin(0.9 * t + 0.3) + 1.0 * std::sin(3.1 * t));
        const Vec3 a_des = a_exc - 1.5 * v - 0.5 * p;
        const Vec3 thrust_dir = (a_des - gravityW()).normalized();
        const double thrust = veh.mass_kg * (a_des - gravityW()).dot(R.col(2));
        const double yaw = 0.8 * std::sin(0.4 * t);
        const Vec3 x_c(std::cos(yaw), std::sin(yaw), 0.0);
        const Vec3 y_d = thrust_dir.cross(x_c).normalized();
        Mat3 R_d;
        R_d << y_d.cross(thrust_dir), y_d, thrust_dir;
        const Mat3 E = R_d.transpose() * R - R.transpose() * R_d;
        const Vec3 e_R(0.5 * E(2, 1), 0.5 * E(0, 2), 0.5 * E(1, 0));
        const Vec3 dw_exc(8.0 * std::sin(5.0 * t), 8.0 * std::sin(4.3 * t + 1.0), 4.0 * std::sin(3.7 * t + 2.0));
        const Vec3 tau_cmd = J * (-60.0 * e_R - 12.0 * w + dw_exc) + w.cross(J * w);
        Vec4 wrench;
        wrench << thrust, tau_cmd;
        cmd = (M_inv * wrench).cwiseMax(0.0).cwiseSqrt().cwiseMin(veh.rotor_speed_max_rad_s);
        const std::size_t i = static_cast<std::size_t>(k);
        const Vec4 tw = M * speed.cwiseAbs2();
        const Vec3 f_B = Vec3(0, 0, tw[0] / veh.mass_kg) - D * R.transpose() * v;
        d.t_s[i] = t;
        d.p_W[i] = p + noise3(s.position_noise_m);
        d.v_W[i] = v + noise3(s.velocity_noise_mps);
        d.q_WB[i] = q;
        d.w_B[i] = w + noise3(s.gyro_noise_radps);
        d.f_B[i] = f_B + noise3(s.accel_noise_mps2);
        for (int r = 0; r < 4; ++r) d.rotor_input[i][r] = speed[r] + s.rotor_speed_noise_rad_s * unit(rng);
        d.rotor_command[i] = cmd;
      }
      // Euler step of the truth.
      const Vec4 tw = M * speed.cwiseAbs2();
      const Vec3 acc = R * Vec3(0, 0, tw[0] / veh.mass_kg) - R * D * R.transpose() * v + gravityW();
      const Vec3 dw = J_inv * (tw.tail<3>() - w.cross(J * w));
      for (int r = 0; r < 4; ++r) {
        const double tau = cmd[r] > speed[r] ? veh.motor_time_constant_up_s : veh.motor_time_constant_down_s;
        speed[r] += (cmd[r] - speed[r]) * (1.0 - std::exp(-dt / tau));  // exact (Euler would shift tau)
      }
      p += dt * v;
      v += dt * acc;
      const Quat dq(1.0, 0.5 * dt * w.x(), 0.5 * dt * w.y(), 0.5 * dt * w.z());
      q = (q * dq).normalized();
      w += dt * dw;
      t += dt;
    }
  }
  return d;
}

}  // namespace flemc::test
