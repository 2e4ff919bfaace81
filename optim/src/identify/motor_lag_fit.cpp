#include "flemc/identify/motor_lag_fit.hpp"

#include <cmath>
#include <stdexcept>

#include <ceres/ceres.h>

namespace flemc {
namespace {

/// Window length of the output-error lag fit [s]: long against the lag, short enough that a
/// restart from the measured speed happens often.
constexpr double kWindowS = 1.0;

/// Output error of one rotor over one window: the lag is simulated from the commands (exact
/// response to a command linear over each step, up or down constant by the sign of the
/// command error) from the measured speed at the window start, and compared with the measured
/// speeds. Simulating avoids the errors-in-variables bias of regressing on noisy speeds.
struct LagWindowResidual {
  const IdentificationData* d;
  std::size_t begin, end;
  int rotor;
  double inv_sigma;
  bool hold;
  template <class T>
  bool operator()(const T* tau_up, const T* tau_down, T* r) const {
    using std::exp;
    T x = T(d->rotor_input[begin][rotor]);
    for (std::size_t k = begin; k + 1 < end; ++k) {
      const double c0 = d->rotor_command[k][rotor];
      const double c1 = hold ? c0 : d->rotor_command[k + 1][rotor];
      const double h = d->t_s[k + 1] - d->t_s[k];
      const T& tau = c0 > x ? tau_up[0] : tau_down[0];
      const double slope = (c1 - c0) / h;
      x = c1 - slope * tau + (x - c0 + slope * tau) * exp(-h / tau);
      r[k - begin] = (x - d->rotor_input[k + 1][rotor]) * inv_sigma;
    }
    return true;
  }
};

}  // namespace

void MotorLagFitOptions::validate() const {
  if (!(rotor_speed_noise_rad_s > 0.0)) throw std::invalid_argument("motor lag: rotor_speed_noise must be > 0");
  if (!(tau_min_s > 0.0 && tau_max_s > tau_min_s)) throw std::invalid_argument("motor lag: need 0 < tau_min < tau_max");
  if (!(min_error_rad_s >= 0.0)) throw std::invalid_argument("motor lag: min_error must be >= 0");
  uncertainty.validate();
}

MotorLagFitResult fitMotorLag(const IdentificationData& d, const MotorLagFitOptions& o) {
  o.validate();
  if (!d.has.rotor_command || d.rotor_input_kind != RotorInputKind::kRotorSpeed) {
    throw std::invalid_argument("motor lag: needs commanded and measured rotor speeds");
  }
  MotorLagFitResult res;
  double tau_up = 0.03, tau_down = 0.03;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (!d.airborne[k]) continue;
    for (int i = 0; i < 4; ++i) {
      const double e = d.rotor_command[k][i] - d.rotor_input[k][i];
      if (e > o.min_error_rad_s) ++res.samples_up;
      if (e < -o.min_error_rad_s) ++res.samples_down;
    }
  }
  if (res.samples_up < 10 || res.samples_down < 10) {
    throw std::invalid_argument("motor lag: too few speed-up or slow-down samples (" +
                                std::to_string(res.samples_up) + " up, " +
                                std::to_string(res.samples_down) + " down)");
  }
  ceres::Problem problem;
  for (const auto& s : airborneSegments(d, 3)) {
    std::size_t b = s[0];
    while (b + 2 < s[1]) {
      std::size_t e = b;
      while (e < s[1] && d.t_s[e] - d.t_s[b] < kWindowS) ++e;
      for (int i = 0; i < 4; ++i) {
        auto* f = new LagWindowResidual{&d, b, e, i, 1.0 / o.rotor_speed_noise_rad_s, o.command_zero_order_hold};
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<LagWindowResidual, ceres::DYNAMIC, 1, 1>(f, static_cast<int>(e - b - 1)),
            nullptr, &tau_up, &tau_down);
      }
      b = e;
    }
  }
  for (double* tau : {&tau_up, &tau_down}) {
    problem.SetParameterLowerBound(tau, 0, o.tau_min_s);
    problem.SetParameterUpperBound(tau, 0, o.tau_max_s);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  res.ceres_report = summary.BriefReport();
  res.tau_up_s = tau_up;
  res.tau_down_s = tau_down;
  res.command_zero_order_hold = o.command_zero_order_hold;
  for (double* tau : {&tau_up, &tau_down}) {
    UncertaintySummary u = analyseUncertainty(
        problem, tau, {tau == &tau_up ? "motor_time_constant_up_s" : "motor_time_constant_down_s"}, {false},
        o.uncertainty);
    res.uncertainty.parameters.push_back(u.parameters.front());
    for (auto& w : u.warnings) res.uncertainty.warnings.push_back(w);
    res.uncertainty.covariance_ok = u.covariance_ok;
  }
  return res;
}

}  // namespace flemc

namespace flemc {

double laggedRotorSpeed(double speed0, double command0, double command1, double h, double s,
                        const MotorLagFitResult& lag) {
  const double c1 = lag.command_zero_order_hold ? command0 : command1;
  const double tau = command0 > speed0 ? lag.tau_up_s : lag.tau_down_s;
  const double slope = (c1 - command0) / h;
  return command0 + slope * s - slope * tau +
         (speed0 - command0 + slope * tau) * std::exp(-s / tau);
}

std::vector<Vec4> simulateRotorSpeeds(const IdentificationData& d, const MotorLagFitResult& lag) {
  std::vector<Vec4> out = d.rotor_input;
  if (!d.has.rotor_command) return out;
  for (const auto& s : airborneSegments(d, 2)) {
    Vec4 x = d.rotor_input[s[0]];
    out[s[0]] = x;
    for (std::size_t k = s[0]; k + 1 < s[1]; ++k) {
      const double h = d.t_s[k + 1] - d.t_s[k];
      for (int i = 0; i < 4; ++i) {
        x[i] = laggedRotorSpeed(x[i], d.rotor_command[k][i], d.rotor_command[k + 1][i], h, h, lag);
      }
      out[k + 1] = x;
    }
  }
  return out;
}

}  // namespace flemc
