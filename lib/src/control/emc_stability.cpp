#include "flemc/control/emc_stability.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace flemc {

namespace {

/// Relative slack for "period x rate / controller rate is an integer" and for sample instants
/// that fall on a control instant (both exact up to round-off).
constexpr double kScheduleTolerance = 1e-9;

/// Index of the last sample instant k / rate at or before control instant i (rate/controller
/// rate = ratio): floor(i * ratio) up to round-off.
long lastSampleIndex(int i, double ratio) {
  return static_cast<long>(std::floor(i * ratio + kScheduleTolerance));
}

}  // namespace

const char* ChannelLoopConditions::violatedRule() const {
  for (double rate : sample_rate_hz) {
    if (!(rate >= 0.0)) return "sample rates must be non-negative (0: never sampled)";
  }
  for (int delay : delay_steps) {
    if (delay < 0) return "measurement delays must be non-negative";
  }
  if (!(actuator_time_constant_s >= 0.0) || !std::isfinite(actuator_time_constant_s)) {
    return "actuator time constant must be non-negative";
  }
  if (!(plant_gain > 0.0) || !std::isfinite(plant_gain)) return "plant gain must be positive";
  return nullptr;
}

ChannelStability checkChannelStability(const EmcChannelDesign& design,
                                       const ChannelLoopConditions& conditions) {
  if (const char* rule = conditions.violatedRule()) {
    throw std::invalid_argument(std::string("channel loop conditions: ") + rule);
  }
  const EmbeddedModel& model = design.model();
  const int n = model.chain_order;
  const int N = model.num_states;
  const int p = model.num_outputs;
  const bool lag = conditions.actuator_time_constant_s > 0.0;
  const double T = model.spec.step_s;

  // Sample schedule: ratio = samples per control step (>= 1: every step, 0: never). The pattern
  // repeats after `period` steps when period * ratio is an integer for every output.
  std::array<double, kMaxEmcOutputs> ratio{};
  for (int j = 0; j < p; ++j) ratio[j] = std::min(1.0, conditions.sample_rate_hz[j] * T);
  int period = 0;
  for (int candidate = 1; candidate <= kMaxCommonSamplePeriod && period == 0; ++candidate) {
    bool whole = true;
    for (int j = 0; j < p; ++j) {
      const double samples = candidate * ratio[j];
      whole = whole && std::abs(samples - std::round(samples)) <= kScheduleTolerance * candidate;
    }
    if (whole) period = candidate;
  }
  if (period == 0) {
    throw std::invalid_argument(
        "channel loop conditions: the sample rates have no common period within " +
        std::to_string(kMaxCommonSamplePeriod) + " control steps");
  }
  // fresh[j][i]: output j has a new sample at step i of the period; gap[j][i] the steps since
  // the previous one (what EmcChannel uses to pick its gain).
  std::vector<std::array<bool, kMaxEmcOutputs>> fresh(period);
  std::vector<std::array<int, kMaxEmcOutputs>> gap(period);
  for (int j = 0; j < p; ++j) {
    if (ratio[j] == 0.0) continue;
    int last_fresh = -1;
    for (int i = 0; i < 2 * period; ++i) {  // second pass: gaps across the period boundary
      const bool is_fresh =
          i == 0 || lastSampleIndex(i, ratio[j]) > lastSampleIndex(i - 1, ratio[j]);
      if (!is_fresh) continue;
      if (i >= period) {
        fresh[i - period][j] = true;
        gap[i - period][j] = i - last_fresh;
      }
      last_fresh = i;
    }
  }

  // Closed-loop state: [plant x_p (n) | lag u_a (0/1) | delay lines y_j(i-1..i-d_j) | x^ (N)].
  std::array<int, kMaxEmcOutputs> i_delay{};
  int next = n + (lag ? 1 : 0);
  for (int j = 0; j < p; ++j) {
    i_delay[j] = next;
    next += conditions.delay_steps[j];
  }
  const int i_lag = n;
  const int i_hat = next;
  const int dim = i_hat + N;

  // Command w = -F x^ with F = [K, 1, 0...]: the control law with a zero reference.
  Eigen::RowVectorXd F = Eigen::RowVectorXd::Zero(N);
  F.head(n) = design.stateFeedback();
  F(n) = 1.0;

  // Lag: u_a(i+1) = alpha u_a + (1 - alpha) w; the plant sees its mean over the step,
  // beta u_a + (1 - beta) w.
  const double alpha = lag ? std::exp(-T / conditions.actuator_time_constant_s) : 0.0;
  const double beta = lag ? conditions.actuator_time_constant_s / T * (1.0 - alpha) : 0.0;
  const Eigen::MatrixXd A_c = model.A.topLeftCorner(n, n);
  const Eigen::VectorXd B_c = model.B.head(n) * conditions.plant_gain;

  Eigen::MatrixXd base = Eigen::MatrixXd::Zero(dim, dim);
  base.block(0, 0, n, n) = A_c;
  if (lag) {
    base.block(0, i_lag, n, 1) = B_c * beta;
    base.block(0, i_hat, n, N) = -(1.0 - beta) * B_c * F;
    base(i_lag, i_lag) = alpha;
    base.block(i_lag, i_hat, 1, N) = -(1.0 - alpha) * F;
  } else {
    base.block(0, i_hat, n, N) = -B_c * F;
  }
  for (int j = 0; j < p; ++j) {
    const int delay = conditions.delay_steps[j];
    if (delay == 0) continue;
    base(i_delay[j], model.spec.measured.index[j]) = 1.0;  // y_j(i - 1)
    for (int k = 1; k < delay; ++k) base(i_delay[j] + k, i_delay[j] + k - 1) = 1.0;
  }
  const Eigen::MatrixXd A_model = model.A;
  base.block(i_hat, i_hat, N, N) = A_model - Eigen::VectorXd(model.B) * F;

  // Work in normalised coordinates (emc_model.hpp): each state scaled by T^(its derivative
  // order), the lag state like the command (T^n), so every entry is O(1) and the eigenvalue
  // solver's backward error stays at round-off level.
  Eigen::VectorXd scale(dim);
  scale.head(n) = model.scale.head(n);
  if (lag) scale(i_lag) = model.scale(n - 1) * T;
  for (int j = 0; j < p; ++j) {
    scale.segment(i_delay[j], conditions.delay_steps[j])
        .setConstant(model.scale(model.spec.measured.index[j]));
  }
  scale.tail(N) = model.scale;
  const auto toNormalised = [&](const Eigen::MatrixXd& M) {
    return Eigen::MatrixXd(scale.asDiagonal() * M * scale.cwiseInverse().asDiagonal());
  };

  // The product is renormalised every step (eig(c M) = c eig(M)); log_scale accumulates the
  // factors, so long periods neither overflow nor underflow.
  Eigen::MatrixXd monodromy = Eigen::MatrixXd::Identity(dim, dim);
  double log_scale = 0.0;
  for (int step = 0; step < period; ++step) {
    Eigen::MatrixXd M = base;
    for (int j = 0; j < p; ++j) {
      if (!fresh[step][j]) continue;
      const Eigen::VectorXd L_j = design.predictorGain(gap[step][j]).col(j);
      const int delay = conditions.delay_steps[j];
      const int measured_column =
          delay == 0 ? model.spec.measured.index[j] : i_delay[j] + delay - 1;
      M.block(i_hat, measured_column, N, 1) += L_j;
      M.block(i_hat, i_hat + model.spec.measured.index[j], N, 1) -= L_j;
    }
    monodromy = (toNormalised(M) * monodromy).eval();
    const double norm = monodromy.lpNorm<Eigen::Infinity>();
    if (!(norm > 0.0) || !std::isfinite(norm)) break;  // nilpotent or non-finite: handled below
    monodromy /= norm;
    log_scale += std::log(norm);
  }

  ChannelStability result;
  result.period_steps = period;
  if (!monodromy.allFinite()) {
    result.spectral_radius = std::numeric_limits<double>::infinity();
    return result;
  }
  const Eigen::VectorXcd scaled =
      Eigen::EigenSolver<Eigen::MatrixXd>(monodromy, false).eigenvalues();
  result.monodromy_eigenvalues = scaled * std::exp(log_scale);
  const double rho_scaled = scaled.cwiseAbs().maxCoeff();
  result.spectral_radius =
      rho_scaled > 0.0 ? std::exp((std::log(rho_scaled) + log_scale) / period) : 0.0;
  return result;
}

}  // namespace flemc
