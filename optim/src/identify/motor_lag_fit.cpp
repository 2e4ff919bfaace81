#include "flemc/identify/motor_lag_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <ceres/ceres.h>

namespace flemc {
namespace {

/// Window length of the output-error lag fit [s]: long against the lag, short enough that a
/// restart from the measured speed happens often.
constexpr double kWindowS = 1.0;

/// Rotor speed s seconds into a step of length h from speed x, the command going from c0 to c1
/// in `holds` held pieces (0: linear), tau up/down by the direction at each piece's start (at
/// the step start when linear). The one formula the fit (autodiff) and laggedRotorSpeed share.
template <class T>
T lagStep(T x, double c0, double c1, double h, double s, const T& tau_up, const T& tau_down, int holds) {
  using std::exp;
  if (holds <= 0) {
    const T& tau = c0 > x ? tau_up : tau_down;
    const double slope = (c1 - c0) / h;
    return c0 + slope * s - slope * tau + (x - c0 + slope * tau) * exp(-s / tau);
  }
  const double piece = h / holds;
  double start = 0.0;
  for (int j = 0; j < holds && start < s; ++j) {
    const double c = c0 + (c1 - c0) * j / holds;
    const double dt = std::min(piece, s - start);
    const T& tau = c > x ? tau_up : tau_down;
    x = c + (x - c) * exp(-dt / tau);
    start += piece;
  }
  return x;
}

/// Output error of one rotor over one window: the lag is simulated from the commands (exact
/// response to the command shape over each step) from the measured speed at the window start,
/// and compared with the measured speeds. Simulating avoids the errors-in-variables bias of
/// regressing on noisy speeds.
struct LagWindowResidual {
  const IdentificationData* d;
  std::size_t begin, end;
  int rotor;
  double inv_sigma;
  int holds;
  template <class T>
  bool operator()(const T* tau_up, const T* tau_down, T* r) const {
    T x = T(d->rotor_input[begin][rotor]);
    for (std::size_t k = begin; k + 1 < end; ++k) {
      const double h = d->t_s[k + 1] - d->t_s[k];
      x = lagStep(x, d->rotor_command[k][rotor], d->rotor_command[k + 1][rotor], h, h, tau_up[0], tau_down[0], holds);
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
  if (command_shapes.empty()) throw std::invalid_argument("motor lag: command_shapes must not be empty");
  for (int n : command_shapes) {
    if (n < 0) throw std::invalid_argument("motor lag: command_shapes must be >= 0 (0: linear)");
  }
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
  // One fit per command shape; the smallest cost wins (every shape fits the same residuals).
  // The held shapes are tried in the order given (increasing piece counts), stopping at the
  // first whose cost rises.
  // Each candidate's tau blocks stay alive beside its problem (Ceres keeps pointers to them).
  std::vector<std::array<double, 2>> taus(o.command_shapes.size(), {tau_up, tau_down});
  std::unique_ptr<ceres::Problem> best;
  std::size_t best_index = 0;
  for (std::size_t c = 0; c < o.command_shapes.size(); ++c) {
    const int holds = o.command_shapes[c];
    auto problem = std::make_unique<ceres::Problem>();
    if (best) taus[c] = taus[best_index];  // start from the best so far: few iterations
    double& up = taus[c][0];
    double& down = taus[c][1];
    for (const auto& s : airborneSegments(d, 3)) {
      std::size_t b = s[0];
      while (b + 2 < s[1]) {
        std::size_t e = b;
        while (e < s[1] && d.t_s[e] - d.t_s[b] < kWindowS) ++e;
        for (int i = 0; i < 4; ++i) {
          auto* f = new LagWindowResidual{&d, b, e, i, 1.0 / o.rotor_speed_noise_rad_s, holds};
          problem->AddResidualBlock(
              new ceres::AutoDiffCostFunction<LagWindowResidual, ceres::DYNAMIC, 1, 1>(f, static_cast<int>(e - b - 1)),
              nullptr, &up, &down);
        }
        b = e;
      }
    }
    for (double* tau : {&up, &down}) {
      problem->SetParameterLowerBound(tau, 0, o.tau_min_s);
      problem->SetParameterUpperBound(tau, 0, o.tau_max_s);
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    ceres::Solver::Summary summary;
    ceres::Solve(so, problem.get(), &summary);
    if (best && !(summary.final_cost < res.cost)) {
      // The held shapes come in increasing piece counts: the model's delay falls with each, so
      // once the cost rises more pieces fit worse still; skip to the linear shape.
      while (c + 1 < o.command_shapes.size() && o.command_shapes[c + 1] > holds) ++c;
      continue;
    }
    res.ceres_report = summary.BriefReport();
    res.cost = summary.final_cost;
    res.command_holds_per_step = holds;
    best_index = c;
    best = std::move(problem);
  }
  double* up_block = &taus[best_index][0];
  double* down_block = &taus[best_index][1];
  res.tau_up_s = *up_block;
  res.tau_down_s = *down_block;
  for (double* block : {up_block, down_block}) {
    UncertaintySummary u = analyseUncertainty(
        *best, block, {block == up_block ? "motor_time_constant_up_s" : "motor_time_constant_down_s"}, {false},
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
  return lagStep(speed0, command0, command1, h, s, lag.tau_up_s, lag.tau_down_s, lag.command_holds_per_step);
}

LaggedStep laggedRotorStep(double speed0, double command0, double command1, double h,
                           const MotorLagFitResult& lag) {
  using Dual = ceres::Jet<double, 1>;
  const Dual end = lagStep(Dual(speed0, 0), command0, command1, h, h, Dual(lag.tau_up_s), Dual(lag.tau_down_s),
                           lag.command_holds_per_step);
  return {end.a, end.v[0]};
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
