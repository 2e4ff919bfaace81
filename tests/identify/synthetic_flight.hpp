#pragma once
// Synthetic flights for the identification tests, generated with an integrator different from
// the identifier's (explicit Euler on a fine sub-step instead of RK4 on the sample grid).

#include <cmath>
#include <random>

#include "flemc/identify/identification_data.hpp"
#include "flemc/identify/translational_fit.hpp"
#include "flemc/identify/translational_model.hpp"

namespace flemc::test {

struct SyntheticTruth {
  std::array<double, kNumTranslationParams> theta{};
  TranslationModelConstants constants;  ///< input_scale 1, lag in the thrust path
  double duration_s = 20.0;
  double sample_rate_hz = 100.0;
  int substeps = 10;                 ///< Euler steps per sample
  double accel_noise_mps2 = 0.05;
  double velocity_noise_mps = 0.01;
  double tilt_amplitude_rad = 0.3;   ///< roll/pitch excitation
  double command_amplitude = 0.08;   ///< per-rotor command excitation
  double battery_start_V = 16.4;     ///< battery sag from start to end [V]
  double battery_end_V = 14.8;
  unsigned seed = 1;
};

/// Default truth: normalised commands, quadratic thrust map with a linear term, drag, bias, lag.
inline SyntheticTruth defaultTruth() {
  SyntheticTruth t;
  t.theta.fill(0.0);
  t.theta[kThrustC1] = 1.0;
  t.theta[kThrustC2] = 6.0;
  t.theta[kDragX] = 0.30;
  t.theta[kDragY] = 0.35;
  t.theta[kDragZ] = 0.10;
  t.theta[kAccelBiasX] = 0.05;
  t.theta[kAccelBiasY] = -0.03;
  t.theta[kAccelBiasZ] = 0.08;
  t.theta[kMotorTau] = 0.04;
  return t;
}

inline IdentificationData generateFlight(const SyntheticTruth& truth) {
  std::mt19937 rng(truth.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double* th = truth.theta.data();
  const int n = static_cast<int>(truth.duration_s * truth.sample_rate_hz);
  const double dt = 1.0 / (truth.sample_rate_hz * truth.substeps);
  IdentificationData d;
  d.rotor_input_kind = RotorInputKind::kNormalisedCommand;
  d.has.velocity = d.has.attitude = d.has.specific_force_B = d.has.rotor_input = true;
  d.has.battery = truth.theta[kBatteryGain] != 0.0;
  d.resize(static_cast<std::size_t>(n));
  Vec3 v = Vec3::Zero();
  Vec4 x = Vec4::Constant(0.55);
  double t = 0.0;
  // Hover command for the truth's map (per-rotor thrust g/4), found by bisection.
  double lo = 0.0, hi = 1.5;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double per_rotor = th[kThrustC0] + mid * (th[kThrustC1] + mid * (th[kThrustC2] + mid * th[kThrustC3]));
    (per_rotor < kGravity / 4.0 ? lo : hi) = mid;
  }
  const double hover = 0.5 * (lo + hi);
  x = Vec4::Constant(hover);
  const std::array<double, 4> freq{0.7, 1.3, 2.1, 3.4};
  const std::array<double, 4> phase{0.0, 1.0, 2.0, 3.0};
  auto battery = [&](double time) {
    return truth.battery_start_V + (truth.battery_end_V - truth.battery_start_V) * time / truth.duration_s;
  };
  TranslationModelConstants c = truth.constants;
  for (int k = 0; k < n; ++k) {
    for (int s = 0; s < truth.substeps; ++s) {
      // Attitude: excitation plus velocity damping so the flight stays bounded.
      const double phi = truth.tilt_amplitude_rad * std::sin(0.9 * t) + 0.2 * v.y();
      const double theta = truth.tilt_amplitude_rad * std::sin(0.6 * t + 0.5) - 0.2 * v.x();
      const double psi = 0.8 * std::sin(0.15 * t);
      const Mat3 R = (Eigen::AngleAxisd(phi, Vec3::UnitX()) * Eigen::AngleAxisd(theta, Vec3::UnitY()) *
                      Eigen::AngleAxisd(psi, Vec3::UnitZ())).toRotationMatrix();
      Vec4 u;
      for (int i = 0; i < 4; ++i) {
        u[i] = hover * (1.0 - 0.3 * v.z()) + truth.command_amplitude * std::sin(freq[static_cast<std::size_t>(i)] * t + phase[static_cast<std::size_t>(i)]) +
               0.5 * truth.command_amplitude * std::sin(7.0 * t + i);
      }
      if (s == 0) {
        d.t_s[static_cast<std::size_t>(k)] = t;
        d.q_WB[static_cast<std::size_t>(k)] = Quat(R);
        d.rotor_input[static_cast<std::size_t>(k)] = u;
        d.battery_V[static_cast<std::size_t>(k)] = battery(t);
        const Vec3 fB = specificForceB(th, R, v, x, battery(t), c);
        Vec3 noise_f(unit(rng), unit(rng), unit(rng));
        Vec3 noise_v(unit(rng), unit(rng), unit(rng));
        d.f_B[static_cast<std::size_t>(k)] = fB + accelBias(th) + truth.accel_noise_mps2 * noise_f;
        d.v_W[static_cast<std::size_t>(k)] = v + truth.velocity_noise_mps * noise_v;
      }
      const Vec3 a = R * specificForceB(th, R, v, x, battery(t), c) + gravityW();
      x += dt * (u - x) / th[kMotorTau];
      v += dt * a;
      t += dt;
    }
  }
  return d;
}

/// The equation-error fit of a synthetic flight with constant wind: thrust c1 and c2, wind,
/// horizontal drag (vertical wind needs vertical drag: the horizontal case is kept), noise as
/// generated, the lag held at the truth's.
inline TranslationalFitOptions windFitOptions(const SyntheticTruth& truth) {
  TranslationalFitOptions o;
  o.thrust_terms = {false, true, true, false};
  o.wind = true;
  o.drag = {true, true, false};
  o.specific_force_noise_mps2 = truth.accel_noise_mps2;
  o.velocity_noise_mps = truth.velocity_noise_mps;
  o.output_error = false;
  o.motor_lag = false;
  o.motor_tau_initial_s = truth.theta[kMotorTau];
  return o;
}

}  // namespace flemc::test
