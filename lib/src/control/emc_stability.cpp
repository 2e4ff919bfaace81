#include "flemc/control/emc_stability.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace flemc {

namespace {

using Complex = std::complex<double>;
using ComplexMatrix = Eigen::MatrixXcd;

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
  if (!(extra_delay_steps >= 0.0) || !std::isfinite(extra_delay_steps)) {
    return "the extra delay must be non-negative";
  }
  if (!std::isfinite(plant_phase_rad)) return "the plant phase must be finite";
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

  // The predictor runs D steps in the past (emc_channel.hpp): output j's samples reach its
  // innovation after the true delay and the channel's own alignment, D - d_j more steps, and the
  // sample pattern is shifted by the alignment.
  const EmbeddedModelSpec& spec = model.spec;
  const int D = spec.maxDelay();
  std::array<int, kMaxEmcOutputs> whole_delay{};
  double fraction = conditions.extra_delay_steps - std::floor(conditions.extra_delay_steps);
  if (fraction < kScheduleTolerance) fraction = 0.0;
  const int extra_whole = static_cast<int>(std::floor(conditions.extra_delay_steps + kScheduleTolerance));
  std::array<int, kMaxEmcOutputs> line_length{};
  for (int j = 0; j < p; ++j) {
    whole_delay[j] = conditions.delay_steps[j] + extra_whole + (D - spec.delay_steps[j]);
    line_length[j] = whole_delay[j] + (fraction > 0.0 ? 1 : 0);
  }

  // Closed-loop state s: [plant (n, + 1 with lag) | delay line j: y_j(i-1) .. y_j(i-L_j) |
  // commands w(i-D) .. w(i-1) | x^_D (N)].
  const int plant_states = n + (lag ? 1 : 0);
  std::array<int, kMaxEmcOutputs> i_line{};
  int next = plant_states;
  for (int j = 0; j < p; ++j) {
    i_line[j] = next;
    next += line_length[j];
  }
  const int i_history = next;
  const int i_hat = i_history + D;
  const int dim = i_hat + N;

  // Command w = -F x^ with a zero reference: F = [K, 1, 0...]; with a lag state q,
  // F = [K_c, K_q, 1 + K_q, 0...] (K_q multiplies q^ + d^). x^ = A^D x^_D + sum_k A^(D-1-k) B
  // w(i-D+k), so w = W s.
  const int c = model.controlledStates();
  Eigen::RowVectorXd F = Eigen::RowVectorXd::Zero(N);
  F.head(c) = design.stateFeedback();
  F(model.disturbanceIndex()) = 1.0 + (model.lag_states > 0 ? design.stateFeedback()(n) : 0.0);
  const Eigen::MatrixXd A_model = model.A;
  const Eigen::VectorXd B_model = model.B;
  Eigen::RowVectorXd W = Eigen::RowVectorXd::Zero(dim);
  {
    Eigen::RowVectorXd F_power = F;  // F A^m, m = 0 .. D
    for (int k = D - 1; k >= 0; --k) {
      W(i_history + k) = -(F_power * B_model)(0);
      F_power = (F_power * A_model).eval();
    }
    W.segment(i_hat, N) = -F_power;
  }

  // The plant: the chain driven by plant_gain x the command, through the lag when there is one
  // (continuous model [x_p; u_a], tau du_a/dt = w - u_a), discretised exactly with w held over
  // the step; the (possibly complex) gain multiplies its input.
  DiscreteChain plant;
  if (lag) {
    EmcMatrix A_continuous = EmcMatrix::Zero(plant_states, plant_states);
    for (int k = 0; k < n; ++k) A_continuous(k, k + 1) = 1.0;
    A_continuous(n, n) = -1.0 / conditions.actuator_time_constant_s;
    EmcVector B_continuous = EmcVector::Zero(plant_states);
    B_continuous(n) = 1.0 / conditions.actuator_time_constant_s;
    plant = zohDiscretise(A_continuous, B_continuous, T);
  } else {
    plant = zohIntegratorChain(n, T);
  }
  const Complex gain = std::polar(conditions.plant_gain, conditions.plant_phase_rad);

  ComplexMatrix base = ComplexMatrix::Zero(dim, dim);
  base.topLeftCorner(plant_states, plant_states) = Eigen::MatrixXd(plant.A).cast<Complex>();
  base.topRows(plant_states) +=
      gain * (Eigen::VectorXd(plant.B) * W).cast<Complex>();
  // Measurement row of output j: y_j delayed by whole_delay[j] + fraction steps (linear
  // interpolation between the two neighbouring samples).
  std::vector<Eigen::RowVectorXd> measurement(p, Eigen::RowVectorXd::Zero(dim));
  const auto delayedColumn = [&](int j, int steps) {
    return steps == 0 ? spec.measured.index[j] : i_line[j] + steps - 1;
  };
  for (int j = 0; j < p; ++j) {
    if (line_length[j] > 0) {
      base(i_line[j], spec.measured.index[j]) = 1.0;  // y_j(i - 1) next step
      for (int k = 1; k < line_length[j]; ++k) base(i_line[j] + k, i_line[j] + k - 1) = 1.0;
    }
    measurement[j](delayedColumn(j, whole_delay[j])) += 1.0 - fraction;
    if (fraction > 0.0) measurement[j](delayedColumn(j, whole_delay[j] + 1)) += fraction;
  }
  for (int k = 0; k + 1 < D; ++k) base(i_history + k, i_history + k + 1) = 1.0;
  if (D > 0) base.row(i_history + D - 1) = W.cast<Complex>();
  base.block(i_hat, i_hat, N, N) = A_model.cast<Complex>();
  base.middleRows(i_hat, N) +=
      (B_model * (D > 0 ? Eigen::RowVectorXd(Eigen::RowVectorXd::Unit(dim, i_history)) : W))
          .cast<Complex>();

  // Normalised coordinates (emc_model.hpp): each state scaled by T^(its derivative order), the
  // lag state and the commands like the command (T^n), so every entry is O(1) and the
  // eigenvalue solver's backward error stays at round-off level.
  Eigen::VectorXd scale(dim);
  scale.head(n) = model.scale.head(n);
  if (lag) scale(n) = model.scale(n - 1) * T;
  for (int j = 0; j < p; ++j) {
    scale.segment(i_line[j], line_length[j]).setConstant(model.scale(spec.measured.index[j]));
  }
  scale.segment(i_history, D).setConstant(model.scale(n - 1) * T);
  scale.tail(N) = model.scale;
  const auto toNormalised = [&](const ComplexMatrix& M) {
    return ComplexMatrix(scale.cast<Complex>().asDiagonal() * M *
                         scale.cwiseInverse().cast<Complex>().asDiagonal());
  };

  // The product is renormalised every step (eig(c M) = c eig(M)); log_scale accumulates the
  // factors, so long periods neither overflow nor underflow.
  ComplexMatrix monodromy = ComplexMatrix::Identity(dim, dim);
  double log_scale = 0.0;
  for (int step = 0; step < period; ++step) {
    ComplexMatrix M = base;
    for (int j = 0; j < p; ++j) {
      // The sample pattern as the innovation sees it: shifted by the channel's alignment.
      const int shifted = ((step - (D - spec.delay_steps[j])) % period + period) % period;
      if (!fresh[shifted][j]) continue;
      const Eigen::VectorXd L_j = design.predictorGain(gap[shifted][j]).col(j);
      Eigen::RowVectorXd innovation = measurement[j];
      innovation(i_hat + spec.measured.index[j]) -= 1.0;
      M.middleRows(i_hat, N) += (L_j * innovation).cast<Complex>();
    }
    monodromy = (toNormalised(M) * monodromy).eval();
    const double norm = monodromy.cwiseAbs().rowwise().sum().maxCoeff();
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
  const Eigen::VectorXcd scaled = Eigen::ComplexEigenSolver<ComplexMatrix>(monodromy, false).eigenvalues();
  result.monodromy_eigenvalues = scaled * std::exp(log_scale);
  const double rho_scaled = scaled.cwiseAbs().maxCoeff();
  result.spectral_radius =
      rho_scaled > 0.0 ? std::exp((std::log(rho_scaled) + log_scale) / period) : 0.0;
  return result;
}

}  // namespace flemc
