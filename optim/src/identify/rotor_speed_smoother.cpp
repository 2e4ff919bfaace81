#include "flemc/identify/rotor_speed_smoother.hpp"

#include <algorithm>

#include "flemc/model/vehicle.hpp"

namespace flemc {

RotorSpeedNoise estimateRotorSpeedNoise(const IdentificationData& d, const MotorLagFitResult& lag) {
  RotorSpeedNoise out;
  if (!d.has.rotor_command) return out;
  // Sums over consecutive one-step errors of each rotor: e_k^2, e_k e_k+1 and the decays.
  double sum_e2 = 0.0, sum_cross = 0.0, sum_a = 0.0, sum_a2 = 0.0;
  std::size_t n = 0, pairs = 0;
  for (const auto& s : airborneSegments(d, 3)) {
    for (int r = 0; r < kNumRotors; ++r) {
      double previous = 0.0;
      bool have_previous = false;
      for (std::size_t k = s[0]; k + 1 < s[1]; ++k) {
        const double h = d.t_s[k + 1] - d.t_s[k];
        const LaggedStep step = laggedRotorStep(d.rotor_input[k][r], d.rotor_command[k][r], d.rotor_command[k + 1][r], h, lag);
        const double e = d.rotor_input[k + 1][r] - step.speed;
        sum_e2 += e * e;
        sum_a += step.slope;
        sum_a2 += step.slope * step.slope;
        ++n;
        if (have_previous) {
          sum_cross += previous * e;
          ++pairs;
        }
        previous = e;
        have_previous = true;
      }
    }
  }
  if (n < 2 || pairs < 1) return out;
  const double var = sum_e2 / static_cast<double>(n);
  const double cov1 = sum_cross / static_cast<double>(pairs);
  const double a = sum_a / static_cast<double>(n);
  const double a2 = sum_a2 / static_cast<double>(n);
  out.steps = n;
  out.measurement_var = a > 0.0 ? std::max(0.0, -cov1 / a) : 0.0;
  out.process_var = std::max(0.0, var - out.measurement_var * (1.0 + a2));
  return out;
}

std::vector<Vec4> smoothRotorSpeeds(const IdentificationData& d, const MotorLagFitResult& lag,
                                    const RotorSpeedNoise& noise) {
  std::vector<Vec4> out = d.rotor_input;
  if (!d.has.rotor_command) return out;
  const double R = noise.measurement_var, Q = noise.process_var;
  std::vector<double> x_f, P_f, x_p, P_p, slope;
  for (const auto& s : airborneSegments(d, 2)) {
    const std::size_t n = s[1] - s[0];
    for (int r = 0; r < kNumRotors; ++r) {
      x_f.assign(n, 0.0);
      P_f.assign(n, 0.0);
      x_p.assign(n, 0.0);
      P_p.assign(n, 0.0);
      slope.assign(n, 0.0);
      x_f[0] = d.rotor_input[s[0]][r];
      P_f[0] = R;
      for (std::size_t j = 0; j + 1 < n; ++j) {
        const std::size_t k = s[0] + j;
        const double h = d.t_s[k + 1] - d.t_s[k];
        const LaggedStep step = laggedRotorStep(x_f[j], d.rotor_command[k][r], d.rotor_command[k + 1][r], h, lag);
        slope[j] = step.slope;
        x_p[j + 1] = step.speed;
        P_p[j + 1] = step.slope * step.slope * P_f[j] + Q;
        // Both variances zero (a noise-free log the model fits exactly): trust the measurement.
        const double gain = P_p[j + 1] + R > 0.0 ? P_p[j + 1] / (P_p[j + 1] + R) : 1.0;
        x_f[j + 1] = x_p[j + 1] + gain * (d.rotor_input[k + 1][r] - x_p[j + 1]);
        P_f[j + 1] = (1.0 - gain) * P_p[j + 1];
      }
      double x_s = x_f[n - 1];
      out[s[0] + n - 1][r] = x_s;
      for (std::size_t j = n - 1; j-- > 0;) {
        const double C = P_p[j + 1] > 0.0 ? P_f[j] * slope[j] / P_p[j + 1] : 0.0;
        x_s = x_f[j] + C * (x_s - x_p[j + 1]);
        out[s[0] + j][r] = x_s;
      }
    }
  }
  return out;
}

}  // namespace flemc
