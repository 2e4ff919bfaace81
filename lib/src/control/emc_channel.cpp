#include "flemc/control/emc_channel.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "flemc/control/pole_placement.hpp"
#include "flemc/control/riccati.hpp"

namespace flemc {
namespace {

/// Single-output gain of one predictor block for samples every gap steps, in normalised
/// coordinates: the block (A_b, c = e_1^T) gets L_b = A_b^-(gap-1) L' with
/// eig(A_b^gap - L' c) = eigenvalues^gap. A_gap_minus_1 = A_b^(gap-1) (unit upper triangular,
/// like A_b).
EmcVector placeBlockGain(const EmcMatrix& A_b, const EmcMatrix& A_gap_minus_1,
                         std::span<const double> eigenvalues, int gap) {
  const int nb = static_cast<int>(A_b.rows());
  const EmcMatrix A_gap = A_gap_minus_1 * A_b;
  // Q = diag(gap^k) makes Q A_gap Q^-1 O(1) (A_gap(i, j) grows like gap^(j-i)); c Q^-1 = c.
  EmcVector q(nb);
  q(0) = 1.0;
  for (int k = 1; k < nb; ++k) q(k) = q(k - 1) * gap;
  const EmcMatrix A_scaled = q.asDiagonal() * A_gap * q.cwiseInverse().asDiagonal();
  EmcRow c = EmcRow::Zero(nb);
  c(0) = 1.0;
  std::array<double, kMaxEmcStates> powered{};
  for (int k = 0; k < nb; ++k) powered[k] = std::pow(eigenvalues[k], gap);
  const EmcVector L_scaled =
      placeOutputInjection(A_scaled, c, std::span<const double>(powered.data(), nb));
  const EmcVector L_prime = q.cwiseInverse().asDiagonal() * L_scaled;
  return A_gap_minus_1.triangularView<Eigen::UnitUpper>().solve(L_prime);
}

/// The same for poles given as complex roots (conjugate pairs) of the block at gap 1: the
/// gap-step block gets them to the gap-th power.
EmcVector placeBlockGainAtRoots(const EmcMatrix& A_b, const EmcMatrix& A_gap_minus_1,
                                std::span<const std::complex<double>> roots, int gap) {
  const int nb = static_cast<int>(A_b.rows());
  const EmcMatrix A_gap = A_gap_minus_1 * A_b;
  std::array<std::complex<double>, kMaxEmcStates> powered{};
  for (int k = 0; k < nb; ++k) powered[k] = std::pow(roots[k], gap);
  EmcRow c = EmcRow::Zero(nb);
  c(0) = 1.0;
  const EmcVector L_prime = placeOutputInjection(
      A_gap, c,
      monicPolynomialFromRoots(std::span<const std::complex<double>>(powered.data(), nb)));
  return A_gap_minus_1.triangularView<Eigen::UnitUpper>().solve(L_prime);
}

/// Kalman gain of the block at samples every `gap` steps: the gap-step model A_b^gap with the
/// process noise accumulated over the gap, Q_gap = sum_{k<gap} A_b^k Q A_b^kT; the gain is
/// applied like a placed one (L = A_b^-(gap-1) L').
EmcVector kalmanBlockGain(const EmcMatrix& A_b, const EmcMatrix& A_gap_minus_1,
                          const EmcMatrix& Q_gap, double r, bool* converged) {
  const int nb = static_cast<int>(A_b.rows());
  EmcRow c = EmcRow::Zero(nb);
  c(0) = 1.0;
  // Scaled by r: the gain is unchanged, the Riccati solution is O(Q / r).
  const RiccatiSolution s = solvePredictorRiccati(A_gap_minus_1 * A_b, c, Q_gap / r, 1.0);
  if (converged != nullptr) *converged = s.converged;
  return A_gap_minus_1.triangularView<Eigen::UnitUpper>().solve(s.L);
}

// A Kalman pole within this relative distance of the lag's own eigenvalue is the lag's mode,
// which no measurement excites: the design keeps it (round-off of the eigen-solver is ~1e-12).
constexpr double kLagPoleTolerance = 1e-6;

}  // namespace

EmcChannelDesign::EmcChannelDesign(const EmbeddedModelSpec& spec,
                                   std::span<const double> control_eigenvalues,
                                   std::span<const double> predictor_eigenvalues,
                                   const std::optional<DisturbanceBlockNoise>& kalman)
    : model_(makeEmbeddedModel(spec)) {
  const int n = model_.chain_order;
  const int c = model_.controlledStates();
  const int N = model_.num_states;
  const int p = model_.num_outputs;
  assert(static_cast<int>(control_eigenvalues.size()) == c);
  assert(static_cast<int>(predictor_eigenvalues.size()) == N);
  std::copy(control_eigenvalues.begin(), control_eigenvalues.end(), control_eigenvalues_.begin());
  std::copy(predictor_eigenvalues.begin(), predictor_eigenvalues.end(),
            predictor_eigenvalues_.begin());

  // Normalised model: A~ = D A D^-1, B~ = D B / T^n (v~ = T^n v).
  const EmcVector& d = model_.scale;
  const double T_n = d(n - 1) * spec.step_s;
  const EmcMatrix A_n = d.asDiagonal() * model_.A * d.cwiseInverse().asDiagonal();
  const EmcVector B_n = d.cwiseProduct(model_.B) / T_n;

  // K = K~ D_c / T^n (the controlled states: the chain, and the lag state).
  const EmcRow K_n = placeStateFeedback(A_n.topLeftCorner(c, c), B_n.head(c), control_eigenvalues);
  K_ = K_n.cwiseProduct(d.head(c).transpose()) / T_n;

  // L = D^-1 L~ D_y, column by column and block by block; A_b^(gap-1) carried across gaps.
  for (EmcFixedGain& L : L_by_gap_) L.setZero();
  for (int j = 0; j < p; ++j) {
    const int begin = blockBegin(j);
    const int size = blockEnd(j) - begin;
    const EmcMatrix A_b = A_n.block(begin, begin, size, size);
    const auto poles =
        predictor_eigenvalues.subspan(static_cast<size_t>(begin), static_cast<size_t>(size));
    const bool kalman_block = kalman.has_value() && j + 1 == p;
    // Kalman block, in normalised coordinates: w_d on the block's last state (x~ = D x), the
    // output scaled like the block's first state (y~ = d(begin) y).
    EmcMatrix Q_step = EmcMatrix::Zero(size, size);
    double r_n = 0.0;
    if (kalman_block) {
      assert(kalman->disturbance_variance > 0.0 && kalman->measurement_variance > 0.0);
      Q_step(size - 1, size - 1) = kalman->disturbance_variance * d(N - 1) * d(N - 1);
      const int extra = kalman->extra_noise_derivative < n ? kalman->extra_noise_derivative
                                                           : model_.disturbanceIndex();
      if (kalman->extra_noise_derivative >= 0 && extra >= begin && extra < N) {
        Q_step(extra - begin, extra - begin) +=
            kalman->extra_noise_variance * d(extra) * d(extra);
      }
      r_n = kalman->measurement_variance * d(begin) * d(begin);
      kalman_.used = true;
      kalman_.begin = begin;
      kalman_.size = size;
      bool converged = false;
      const EmcVector L_1 =
          kalmanBlockGain(A_b, EmcMatrix::Identity(size, size), Q_step, r_n, &converged);
      kalman_.riccati_converged = converged;
      EmcRow c_b = EmcRow::Zero(size);
      c_b(0) = 1.0;
      const Eigen::EigenSolver<EmcMatrix> eig(A_b - L_1 * c_b, false);
      const double lag_eigenvalue =
          model_.lag_states > 0 ? std::exp(-spec.step_s / spec.actuator_time_constant_s) : 0.0;
      const double r_min =
          std::exp(-2.0 * std::numbers::pi * kalman->max_bandwidth_hz * spec.step_s);
      const double r_max =
          std::exp(-2.0 * std::numbers::pi * kalman->min_bandwidth_hz * spec.step_s);
      for (int k = 0; k < size; ++k) {
        const std::complex<double> lambda = eig.eigenvalues()(k);
        kalman_.kalman_poles[k] = lambda;
        kalman_.poles[k] = lambda;
        const bool lag_pole = model_.lag_states > 0 && std::abs(lambda - lag_eigenvalue) <=
                                                           kLagPoleTolerance * lag_eigenvalue;
        const double modulus = std::abs(lambda);
        if (lag_pole || (modulus >= r_min && modulus <= r_max)) continue;
        const double clamped = std::clamp(modulus, r_min, r_max);
        kalman_.poles[k] = modulus > 0.0 ? lambda * (clamped / modulus) : clamped;
        ++kalman_.clamped_poles;
      }
      for (int k = 0; k < size; ++k) predictor_eigenvalues_[begin + k] = std::abs(kalman_.poles[k]);
    }
    const std::span<const std::complex<double>> kalman_roots(kalman_.poles.data(),
                                                             static_cast<size_t>(size));
    EmcMatrix A_power = EmcMatrix::Identity(size, size);
    EmcMatrix Q_gap = Q_step;  // noise accumulated over the gap
    for (int gap = 1; gap <= kMaxSampleGap; ++gap) {
      EmcVector L_block;
      if (!kalman_block) {
        L_block = placeBlockGain(A_b, A_power, poles, gap);
      } else if (kalman_.clamped_poles > 0) {
        L_block = placeBlockGainAtRoots(A_b, A_power, kalman_roots, gap);
      } else {
        L_block = kalmanBlockGain(A_b, A_power, Q_gap, r_n, nullptr);
      }
      for (int i = 0; i < size; ++i) {
        L_by_gap_[gap - 1](begin + i, j) = L_block(i) * d(begin) / d(begin + i);
      }
      A_power = (A_power * A_b).eval();
      Q_gap = (A_b * Q_gap * A_b.transpose()).eval() + Q_step;
    }
  }
  A_padded_.setZero();
  A_padded_.topLeftCorner(N, N) = model_.A;
  B_padded_.setZero();
  B_padded_.head(N) = model_.B;
}

int EmcChannelDesign::blockEnd(int output) const {
  return output + 1 < model_.num_outputs ? model_.spec.measured.index[output + 1]
                                         : model_.num_states;
}

EmcGainMatrix EmcChannelDesign::predictorGain(int gap_steps) const {
  return paddedPredictorGain(gap_steps).topLeftCorner(model_.num_states, model_.num_outputs);
}

void EmcChannel::reset(const EmcChannelDesign& design, const EmcVector& x0) {
  const EmbeddedModelSpec& spec = design.model().spec;
  assert(x0.size() == design.model().num_states);
  num_states_ = design.model().num_states;
  x_hat_.setZero();
  x_hat_.head(num_states_) = x0;
  x_delayed_ = x_hat_;
  steps_since_sample_.fill(0);
  const int D = spec.maxDelay();
  commands_.reset(D, 0.0);
  history_filled_ = false;
  for (int j = 0; j < kMaxEmcOutputs; ++j) {
    aligners_[j].reset(j < spec.measured.count ? D - spec.delay_steps[j] : 0, Sample{});
  }
}

double EmcChannel::control(const EmcChannelDesign& design, const EmcVector& x_ref,
                           double u_ref) const {
  const EmbeddedModel& model = design.model();
  const int c = model.controlledStates();
  assert(x_ref.size() == c);
  const double d_hat = x_hat_(model.disturbanceIndex());
  EmcVector error = x_hat_.head(c) - x_ref;
  if (model.lag_states > 0) error(model.chain_order) += d_hat;  // q + d follows q_ref
  return u_ref - design.stateFeedback().dot(error) - d_hat;
}

void EmcChannel::predict(const EmcChannelDesign& design, double w, const EmcOutputVector& y,
                         const FreshSamples& fresh) {
  const EmbeddedModel& model = design.model();
  const int D = commands_.delay();
  if (!history_filled_) {
    for (int k = 0; k < D; ++k) commands_.push(w);
    history_filled_ = true;
  }
  // Innovations use the (delayed) prediction before it is advanced. Padded fixed-size
  // arithmetic: the states beyond N stay zero (zero rows and columns in A, B and L).
  EmcFixedVector correction = EmcFixedVector::Zero();
  for (int j = 0; j < model.num_outputs; ++j) {
    const Sample aligned = aligners_[j].push(Sample{fresh[j] ? y(j) : 0.0, fresh[j]});
    ++steps_since_sample_[j];
    if (!aligned.fresh) continue;
    const double innovation = aligned.value - x_delayed_(model.spec.measured.index[j]);
    correction += design.paddedPredictorGain(steps_since_sample_[j]).col(j) * innovation;
    steps_since_sample_[j] = 0;
  }
  const double w_then = commands_.push(w);  // w(i - D); w itself when D = 0
  x_delayed_ = design.paddedA() * x_delayed_ + design.paddedB() * w_then + correction;
  x_hat_ = x_delayed_;
  for (int k = 0; k < D; ++k) {
    x_hat_ = design.paddedA() * x_hat_ + design.paddedB() * commands_.at(k);
  }
}

}  // namespace flemc
