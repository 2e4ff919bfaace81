// Identification speed (issue: 60 s of log at 200 Hz identifies in <= 2 s) and, as counters,
// its quality on a synthetic 6-DOF flight with the noise levels (position 2 mm, gyro
// 0.005 rad/s, accelerometer 0.05 m/s^2): relative errors of k_f/m, drag, inertia, motor lag,
// and the largest |error| / reported sigma. The flight is generated once, outside the timing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "../tests/optim/synthetic_6dof.hpp"
#include "flemc/optim/motor_lag_fit.hpp"
#include "flemc/optim/rotational_fit.hpp"
#include "flemc/optim/translational_fit.hpp"
#include "flemc/optim/validation.hpp"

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
  out.translational = fitTranslational(split.fit, to);
  out.lag = fitMotorLag(split.fit, MotorLagFitOptions{});
  IdentificationData smooth = split.fit;  // noise-free rotor speeds for the torque regressors
  smooth.rotor_input = simulateRotorSpeeds(split.fit, out.lag);
  out.rotational = fitRotational(smooth, out.translational, truth.vehicle, truth.vehicle.mass_kg,
                                 RotationalFitOptions{});
  const auto pred = predictSpecificForce(split.validation, out.translational);
  const ChannelMetrics m = channelMetrics(pred, split.validation.f_B, split.validation.airborne, 2);
  out.r2_z = m.r2;
  return out;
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
  const Vehicle& v = truth.vehicle;
  double worst_sigma = 0.0;
  auto sigmas = [&](double est, double tru, double sd) {
    if (std::getenv("FLEMC_BENCH_VERBOSE")) std::printf("  est %.6g true %.6g sigma %.3g -> %.2f sigma\n", est, tru, sd, std::abs(est - tru) / sd);
    worst_sigma = std::max(worst_sigma, std::abs(est - tru) / sd);
  };
  const double kf = v.thrust_coefficient / v.mass_kg;
  state.counters["kf_over_m_err_pct"] = 100.0 * std::abs(out.translational.thrustCoefficientPerMass() / kf - 1.0);
  double drag = 0.0, inertia = 0.0;
  for (int a = 0; a < 3; ++a) {
    const auto& pd = out.translational.uncertainty.parameters[static_cast<std::size_t>(kDragX + a)];
    drag = std::max(drag, std::abs(pd.value / v.rotor_drag_per_s(a, a) - 1.0));
    sigmas(pd.value, v.rotor_drag_per_s(a, a), pd.std_dev);
    const auto& pj = out.rotational.uncertainty.parameters[static_cast<std::size_t>(a)];
    inertia = std::max(inertia, std::abs(pj.value / v.inertia_kgm2(a, a) - 1.0));
    sigmas(pj.value, v.inertia_kgm2(a, a), pj.std_dev);
  }
  const auto& c2 = out.translational.uncertainty.parameters[kThrustC2];
  sigmas(out.translational.thrustCoefficientPerMass(), kf,
         c2.std_dev / (out.translational.constants.input_scale * out.translational.constants.input_scale));
  sigmas(out.lag.tau_up_s, v.motor_time_constant_up_s, out.lag.uncertainty.parameters[0].std_dev);
  sigmas(out.lag.tau_down_s, v.motor_time_constant_down_s, out.lag.uncertainty.parameters[1].std_dev);
  state.counters["drag_max_err_pct"] = 100.0 * drag;
  state.counters["inertia_max_err_pct"] = 100.0 * inertia;
  state.counters["tau_up_err_pct"] = 100.0 * std::abs(out.lag.tau_up_s / v.motor_time_constant_up_s - 1.0);
  state.counters["tau_down_err_pct"] = 100.0 * std::abs(out.lag.tau_down_s / v.motor_time_constant_down_s - 1.0);
  state.counters["worst_err_over_sigma"] = worst_sigma;
  std::printf("held-out R2 of body-z specific force: %.4f\n", out.r2_z);
}
BENCHMARK(BM_Identify60sAt200Hz)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
