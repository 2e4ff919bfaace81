// Identification speed (issue: 60 s of log at 200 Hz identifies in <= 2 s) and, as counters,
// its quality on a synthetic 6-DOF flight with the noise levels (position 2 mm, gyro
// 0.005 rad/s, accelerometer 0.05 m/s^2): relative errors of k_f/m, drag, inertia, motor lag,
// and the largest |error| / reported sigma. The flight is generated once, outside the timing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "../tests/identify/synthetic_6dof.hpp"
#include "flemc/identify/motor_lag_fit.hpp"
#include "flemc/identify/rotational_fit.hpp"
#include "flemc/identify/translational_fit.hpp"
#include "flemc/identify/validation.hpp"

namespace {

using namespace flemc;

struct Outcome {
  TranslationalFitResult translational;
  RotationalFitResult rotational;
  MotorLagFitResult lag;
  double r2_z = 0.0;
};

Outcome identify(const IdentificationData& data, const test::Synthetic6Dof& truth) {
  Outcome out;
  const SplitData split = splitForValidation(data, SplitOptions{});
  TranslationalFitOptions to;
  to.specific_force_noise_mps2 = truth.accel_noise_mps2;
  to.velocity_noise_mps = truth.velocity_noise_mps;
  out.lag = fitMotorLag(split.fit, MotorLagFitOptions{});
  to.rotor_lag = out.lag;
  out.translational = fitTranslational(split.fit, to);
  IdentificationData smooth = split.fit;  // noise-free rotor speeds for the torque regressors
  smooth.rotor_input = simulateRotorSpeeds(split.fit, out.lag);
  RotationalFitOptions ro;
  ro.rotor_lag = out.lag;
  Vehicle prior = truth.vehicle;
  prior.inertia_kgm2 *= 1.5;  // start away from the truth, as a real prior would
  out.rotational = fitRotational(smooth, out.translational, prior, truth.vehicle.mass_kg, ro);
  const auto pred = predictSpecificForce(split.validation, out.translational);
  const ChannelMetrics m = channelMetrics(pred, split.validation.f_B, split.validation.airborne, 2);
  out.r2_z = m.r2;
  return out;
}

/// Relative errors [%] against the truth and the largest |error| / reported sigma.
struct Errors {
  double kf_over_m_pct = 0.0;
  double drag_max_pct = 0.0;
  double inertia_max_pct = 0.0;
  double tau_up_pct = 0.0;
  double tau_down_pct = 0.0;
  double worst_err_over_sigma = 0.0;
};

Errors errorsOf(const Outcome& out, const Vehicle& v) {
  Errors e;
  const bool verbose = std::getenv("FLEMC_BENCH_VERBOSE") != nullptr;
  auto sigmas = [&](const char* name, double est, double tru, double sd) {
    if (verbose) std::printf("  %-10s est %.6g true %.6g sigma %.3g -> %.2f sigma\n", name, est, tru, sd, std::abs(est - tru) / sd);
    e.worst_err_over_sigma = std::max(e.worst_err_over_sigma, std::abs(est - tru) / sd);
  };
  if (verbose) std::printf("  rotational: %s\n", out.rotational.ceres_report.c_str());
  const double kf = v.thrust_coefficient / v.mass_kg;
  e.kf_over_m_pct = 100.0 * std::abs(out.translational.thrustCoefficientPerMass() / kf - 1.0);
  const char* drag_names[] = {"drag_x", "drag_y", "drag_z"};
  const char* inertia_names[] = {"J_xx", "J_yy", "J_zz"};
  for (int a = 0; a < 3; ++a) {
    const auto& pd = out.translational.uncertainty.parameters[static_cast<std::size_t>(kDragX + a)];
    e.drag_max_pct = std::max(e.drag_max_pct, 100.0 * std::abs(pd.value / v.rotor_drag_per_s(a, a) - 1.0));
    sigmas(drag_names[a], pd.value, v.rotor_drag_per_s(a, a), pd.std_dev);
    const auto& pj = out.rotational.uncertainty.parameters[static_cast<std::size_t>(a)];
    e.inertia_max_pct = std::max(e.inertia_max_pct, 100.0 * std::abs(pj.value / v.inertia_kgm2(a, a) - 1.0));
    sigmas(inertia_names[a], pj.value, v.inertia_kgm2(a, a), pj.std_dev);
  }
  const auto& c2 = out.translational.uncertainty.parameters[kThrustC2];
  sigmas("k_f/m", out.translational.thrustCoefficientPerMass(), kf,
         c2.std_dev / (out.translational.constants.input_scale * out.translational.constants.input_scale));
  sigmas("tau_up", out.lag.tau_up_s, v.motor_time_constant_up_s, out.lag.uncertainty.parameters[0].std_dev);
  sigmas("tau_down", out.lag.tau_down_s, v.motor_time_constant_down_s, out.lag.uncertainty.parameters[1].std_dev);
  e.tau_up_pct = 100.0 * std::abs(out.lag.tau_up_s / v.motor_time_constant_up_s - 1.0);
  e.tau_down_pct = 100.0 * std::abs(out.lag.tau_down_s / v.motor_time_constant_down_s - 1.0);
  return e;
}

void setCounters(benchmark::State& state, const Errors& e) {
  state.counters["kf_over_m_err_pct"] = e.kf_over_m_pct;
  state.counters["drag_max_err_pct"] = e.drag_max_pct;
  state.counters["inertia_max_err_pct"] = e.inertia_max_pct;
  state.counters["tau_up_err_pct"] = e.tau_up_pct;
  state.counters["tau_down_err_pct"] = e.tau_down_pct;
  state.counters["worst_err_over_sigma"] = e.worst_err_over_sigma;
}

void BM_Identify60sAt200Hz(benchmark::State& state) {
  test::Synthetic6Dof truth;
  truth.duration_s = 60.0;
  truth.sample_rate_hz = 200.0;
  const IdentificationData data = test::generate6Dof(truth);
  Outcome out;
  for (auto _ : state) {
    out = identify(data, truth);
    benchmark::ClobberMemory();
  }
  setCounters(state, errorsOf(out, truth.vehicle));
  std::printf("held-out R2 of body-z specific force: %.4f\n", out.r2_z);
}
BENCHMARK(BM_Identify60sAt200Hz)->Unit(benchmark::kMillisecond)->Iterations(3);

// Accuracy against sensor noise and log length (issue 7's table): every noise level of the
// issue (position, velocity, gyro, accelerometer, rotor speed) times range(0) / 100, and
// range(1) seconds of log at 200 Hz. One iteration each: the counters are the measurement.
void BM_AccuracyVsNoiseAndLength(benchmark::State& state) {
  test::Synthetic6Dof truth;
  const double noise_scale = static_cast<double>(state.range(0)) / 100.0;
  truth.duration_s = static_cast<double>(state.range(1));
  truth.position_noise_m *= noise_scale;
  truth.velocity_noise_mps *= noise_scale;
  truth.gyro_noise_radps *= noise_scale;
  truth.accel_noise_mps2 *= noise_scale;
  truth.rotor_speed_noise_rad_s *= noise_scale;
  const IdentificationData data = test::generate6Dof(truth);
  Outcome out;
  for (auto _ : state) {
    out = identify(data, truth);
    benchmark::ClobberMemory();
  }
  setCounters(state, errorsOf(out, truth.vehicle));
}
BENCHMARK(BM_AccuracyVsNoiseAndLength)
    ->ArgNames({"noise_pct", "seconds"})
    ->ArgsProduct({{50, 100, 200, 400}, {15, 30, 60}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
