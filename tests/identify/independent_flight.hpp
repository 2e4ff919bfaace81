#pragma once
// A synthetic flight built independently of the identification model, to find the biases a
// log from another simulator shows: classical RK4 on the full state (position, velocity,
// attitude quaternion, body rate, rotor speeds) at a fixed internal rate of several kHz; motor
// commands computed and held at a command rate of their own (slower or faster than the log);
// rotor speeds, gyro and accelerometer logged as instantaneous samples of the state (not
// interval means); gyro and accelerometer noise coloured (AR(1)); excitation by chirps on
// roll/pitch/yaw and a multisine on the thrust, around a weak position hold. Thrust k_f Omega^2,
// yaw torque k_m Omega^2, linear rotor drag against the air (constant wind), first-order up/down
// motor lag. The wrench is computed from the rotor positions and spins here, not through
// Vehicle::allocationMatrix (a test checks the two agree).

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Dense>

#include "flemc/identify/identification_data.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc::test {

struct IndependentFlight {
  Vehicle vehicle = [] {
    Vehicle v;
    v.name = "independent";
    v.mass_kg = 1.2;
    v.inertia_kgm2 = Vec3(0.015, 0.018, 0.030).asDiagonal();
    v.rotors = makeRotorLayout(RotorLayout::kX, 0.2);
    v.thrust_coefficient = 1.2e-5;
    v.drag_torque_coefficient = 1.9e-7;
    v.rotor_speed_min_rad_s = 100.0;
    v.rotor_speed_max_rad_s = 1100.0;
    v.motor_time_constant_up_s = 0.030;
    v.motor_time_constant_down_s = 0.045;
    v.rotor_drag_per_s = Vec3(0.25, 0.30, 0.12).asDiagonal();
    return v;
  }();
  Vec3 wind_W = Vec3(2.0, -1.2, 0.3);  ///< constant wind [m/s]
  double duration_s = 60.0;
  /// Internal integration rate [Hz]; the log and command periods are whole multiples of its step.
  int integration_rate_hz = 2000;
  int log_rate_hz = 200;
  int command_rate_hz = 100;
  bool noise = true;
  double position_noise_m = 0.002;
  double velocity_noise_mps = 0.01;
  double gyro_noise_radps = 0.005;    ///< stationary standard deviation of the AR(1) gyro noise
  double gyro_noise_correlation = 0.9;  ///< AR(1) coefficient per log sample
  double accel_noise_mps2 = 0.05;     ///< stationary standard deviation of the AR(1) accel noise
  double accel_noise_correlation = 0.8;
  double rotor_speed_noise_rad_s = 1.0;  ///< white
  unsigned seed = 7;
};

namespace independent_flight_detail {

/// State: p_W (3), v_W (3), q_WB (w, x, y, z), w_B (3), rotor speeds (4).
using State = Eigen::Matrix<double, 17, 1>;

struct Plant {
  const IndependentFlight* s;
  Vec4 command;  ///< held rotor-speed command [rad/s]

  /// Body wrench [thrust N, torque N m] of rotor speeds, from the rotor positions and spins.
  static Vec4 wrench(const Vehicle& v, const Vec4& speed) {
    Vec4 out = Vec4::Zero();
    for (int i = 0; i < kNumRotors; ++i) {
      const Rotor& r = v.rotors[static_cast<std::size_t>(i)];
      const double thrust = v.thrust_coefficient * speed[i] * speed[i];
      const Vec3 torque = r.position_B.cross(Vec3(0.0, 0.0, thrust));
      const double reaction = -static_cast<double>(static_cast<int>(r.spin)) * v.drag_torque_coefficient *
                              speed[i] * speed[i];
      out[0] += thrust;
      out.segment<3>(1) += torque + Vec3(0.0, 0.0, reaction);
    }
    return out;
  }

  /// Specific force in B (what an ideal accelerometer reads) [m/s^2].
  Vec3 specificForce(const State& x) const {
    const Vehicle& v = s->vehicle;
    const Quat q(x[6], x[7], x[8], x[9]);
    const Mat3 R = q.normalized().toRotationMatrix();
    const Vec4 w = wrench(v, x.segment<4>(13));
    const Vec3 v_air_B = R.transpose() * (x.segment<3>(3) - s->wind_W);
    return Vec3(0.0, 0.0, w[0] / v.mass_kg) - v.rotor_drag_per_s * v_air_B;
  }

  State derivative(const State& x) const {
    const Vehicle& v = s->vehicle;
    State dx;
    const Quat q = Quat(x[6], x[7], x[8], x[9]).normalized();
    const Vec3 w = x.segment<3>(10);
    const Vec4 speed = x.segment<4>(13);
    const Vec4 wr = wrench(v, speed);
    dx.segment<3>(0) = x.segment<3>(3);
    dx.segment<3>(3) = q.toRotationMatrix() * specificForce(x) + Vec3(0.0, 0.0, -kGravity);
    const Quat dq = q * Quat(0.0, w.x(), w.y(), w.z());
    dx.segment<4>(6) << 0.5 * dq.w(), 0.5 * dq.x(), 0.5 * dq.y(), 0.5 * dq.z();
    const Mat3& J = v.inertia_kgm2;
    dx.segment<3>(10) = J.ldlt().solve(Vec3(wr.tail<3>() - w.cross(J * w)));
    for (int i = 0; i < kNumRotors; ++i) {
      const double tau = command[i] > speed[i] ? v.motor_time_constant_up_s : v.motor_time_constant_down_s;
      dx[13 + i] = (command[i] - speed[i]) / tau;
    }
    return dx;
  }

  void rk4(State& x, double dt) const {
    const State k1 = derivative(x);
    const State k2 = derivative(x + 0.5 * dt * k1);
    const State k3 = derivative(x + 0.5 * dt * k2);
    const State k4 = derivative(x + dt * k3);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    x.segment<4>(6).normalize();
  }
};

/// Linear chirp from f0 to f1 [Hz] over `period` seconds, repeated.
inline double chirp(double t, double f0, double f1, double period, double phase) {
  const double tau = std::fmod(t, period);
  return std::sin(2.0 * M_PI * (f0 * tau + 0.5 * (f1 - f0) * tau * tau / period) + phase);
}

/// Rotor-speed command of the excitation controller: weak position hold, chirps on the
/// attitude, multisine on the thrust, PD attitude control, allocation by the wrench map.
inline Vec4 command(const IndependentFlight& s, const State& x, double t) {
  const Vehicle& v = s.vehicle;
  const Vec3 p = x.segment<3>(0), vel = x.segment<3>(3), w = x.segment<3>(10);
  const Mat3 R = Quat(x[6], x[7], x[8], x[9]).normalized().toRotationMatrix();
  // Weak position hold (keeps the flight bounded) plus a multisine on the vertical acceleration.
  const double thrust_exc = 2.0 * std::sin(2.0 * M_PI * 0.3 * t) + 1.2 * std::sin(2.0 * M_PI * 1.1 * t + 1.0) +
                            0.8 * std::sin(2.0 * M_PI * 2.7 * t + 2.0) + 0.5 * std::sin(2.0 * M_PI * 5.3 * t + 0.5);
  const Vec3 a_des = -0.8 * p - 1.6 * vel + Vec3(0.0, 0.0, thrust_exc);
  const Vec3 z_des = (a_des + Vec3(0.0, 0.0, kGravity)).normalized();
  // Chirps on roll, pitch, yaw (rad) about the hold attitude.
  const double roll = 0.18 * chirp(t, 0.1, 5.0, 20.0, 0.0);
  const double pitch = 0.18 * chirp(t, 0.1, 5.0, 17.0, 1.3);
  const double yaw = 0.5 * chirp(t, 0.05, 2.0, 23.0, 0.7);
  const Vec3 x_c(std::cos(yaw), std::sin(yaw), 0.0);
  const Vec3 y_des = z_des.cross(x_c).normalized();
  Mat3 R_hold;
  R_hold << y_des.cross(z_des), y_des, z_des;
  const Mat3 R_des =
      R_hold * (Eigen::AngleAxisd(roll, Vec3::UnitX()) * Eigen::AngleAxisd(pitch, Vec3::UnitY())).toRotationMatrix();
  const Mat3 E = R_des.transpose() * R - R.transpose() * R_des;
  const Vec3 e_R(0.5 * E(2, 1), 0.5 * E(0, 2), 0.5 * E(1, 0));
  const Mat3& J = v.inertia_kgm2;
  const Vec3 torque = J * (-70.0 * e_R - 13.0 * w) + w.cross(J * w);
  const double thrust = v.mass_kg * (a_des + Vec3(0.0, 0.0, kGravity)).dot(R.col(2));
  // Allocation: solve the wrench map for the squared speeds.
  Mat4 A;
  for (int i = 0; i < kNumRotors; ++i) {
    Vec4 unit_speed = Vec4::Zero();
    unit_speed[i] = 1.0;
    A.col(i) = Plant::wrench(v, unit_speed);
  }
  Vec4 target;
  target << thrust, torque;
  const Vec4 squared = A.partialPivLu().solve(target);
  const double lo = v.rotor_speed_min_rad_s * v.rotor_speed_min_rad_s;
  const double hi = v.rotor_speed_max_rad_s * v.rotor_speed_max_rad_s;
  return squared.cwiseMax(lo).cwiseMin(hi).cwiseSqrt();
}

}  // namespace independent_flight_detail

/// The flight as identification data: rotor speeds (measured) with the commands beside them.
inline IdentificationData generateIndependentFlight(const IndependentFlight& s) {
  using namespace independent_flight_detail;
  const int log_every = s.integration_rate_hz / s.log_rate_hz;
  const int command_every = s.integration_rate_hz / s.command_rate_hz;
  const double dt = 1.0 / s.integration_rate_hz;
  const std::int64_t steps = static_cast<std::int64_t>(std::llround(s.duration_s * s.integration_rate_hz));
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double scale = s.noise ? 1.0 : 0.0;
  auto white3 = [&](double sigma) { return Vec3(scale * sigma * unit(rng), scale * sigma * unit(rng), scale * sigma * unit(rng)); };
  // AR(1) with stationary standard deviation sigma: e_k = rho e_k-1 + sqrt(1 - rho^2) sigma n_k.
  auto ar1 = [&](Vec3& e, double sigma, double rho) {
    e = rho * e + std::sqrt(1.0 - rho * rho) * white3(sigma);
    return e;
  };
  Vec3 gyro_noise = white3(s.gyro_noise_radps), accel_noise = white3(s.accel_noise_mps2);

  State x = State::Zero();
  x.segment<3>(0) = Vec3(0.0, 0.0, 5.0);
  x[6] = 1.0;
  const double hover = std::sqrt(s.vehicle.mass_kg * kGravity / (kNumRotors * s.vehicle.thrust_coefficient));
  x.segment<4>(13).setConstant(hover);
  Plant plant{&s, Vec4::Constant(hover)};

  IdentificationData d;
  d.rotor_input_kind = RotorInputKind::kRotorSpeed;
  d.has.position = d.has.velocity = d.has.attitude = d.has.body_rate = d.has.specific_force_B = true;
  d.has.rotor_input = d.has.rotor_command = true;
  d.resize(static_cast<std::size_t>(steps / log_every));
  std::size_t row = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    // The controller updates first: a log row at the same instant records the new command.
    if (k % command_every == 0) plant.command = command(s, x, t);
    if (k % log_every == 0 && row < d.size()) {
      d.t_s[row] = t;
      d.p_W[row] = x.segment<3>(0) + white3(s.position_noise_m);
      d.v_W[row] = x.segment<3>(3) + white3(s.velocity_noise_mps);
      d.q_WB[row] = Quat(x[6], x[7], x[8], x[9]).normalized();
      d.w_B[row] = x.segment<3>(10) + ar1(gyro_noise, s.gyro_noise_radps, s.gyro_noise_correlation);
      d.f_B[row] = plant.specificForce(x) + ar1(accel_noise, s.accel_noise_mps2, s.accel_noise_correlation);
      for (int i = 0; i < kNumRotors; ++i) {
        d.rotor_input[row][i] = x[13 + i] + scale * s.rotor_speed_noise_rad_s * unit(rng);
      }
      d.rotor_command[row] = plant.command;
      ++row;
    }
    plant.rk4(x, dt);
  }
  return d;
}

}  // namespace flemc::test
