#include "flemc/core/emc_channel.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <Eigen/LU>

#include "flemc/core/pole_placement.hpp"

namespace flemc {
namespace {

/// Single-output gain of one predictor block for samples every gap steps, in normalised
/// coordinates: the block (A_b, c = e_1^T) gets L_b = A_b^-(gap-1) L' with
/// eig(A_b^gap - L' c) = eigenvalues^gap.
EmcVector placeBlockGain(const EmcMatrix& A_b, std::span<const double> eigenvalues, int gap) {
  const int nb = static_cast<int>(A_b.rows());
  EmcMatrix A_gap_minus_1 = EmcMatrix::Identity(nb, nb);
  for (int k = 1; k < gap; ++k) A_gap_minus_1 = (A_gap_minus_1 * A_b).eval();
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
  return A_gap_minus_1.partialPivLu().solve(L_prime);
}

}  // namespace

EmcChannelDesign::EmcChannelDesign(const EmbeddedModelSpec& spec,
                                   std::span<const double> control_eigenvalues,
                                   std::span<const double> predictor_eigenvalues)
    : model_(makeEmbeddedModel(spec)) {
  const int n = model_.chain_order;
  const int N = model_.num_states;
  const int p = model_.num_outputs;
  assert(static_cast<int>(control_eigenvalues.size()) == n);
  assert(static_cast<int>(predictor_eigenvalues.size()) == N);
  std::copy(control_eigenvalues.begin(), control_eigenvalues.end(), control_eigenvalues_.begin());
  std::copy(predictor_eigenvalues.begin(), predictor_eigenvalues.end(),
            predictor_eigenvalues_.begin());

  // Normalised model: A~ = D A D^-1, B~ = D B / T^n (v~ = T^n v).
  const EmcVector& d = model_.scale;
  const double T_n = d(n - 1) * spec.step_s;
  const EmcMatrix A_n = d.asDiagonal() * model_.A * d.cwiseInverse().asDiagonal();
  const EmcVector B_n = d.cwiseProduct(model_.B) / T_n;

  // K = K~ D_c / T^n.
  const EmcRow K_n = placeStateFeedback(A_n.topLeftCorner(n, n), B_n.head(n), control_eigenvalues);
  K_ = K_n.cwiseProduct(d.head(n).transpose()) / T_n;

  // L = D^-1 L~ D_y, column by column and block by block.
  for (int gap = 1; gap <= kMaxSampleGap; ++gap) {
    EmcGainMatrix& L = L_by_gap_[gap - 1];
    L = EmcGainMatrix::Zero(N, p);
    for (int j = 0; j < p; ++j) {
      const int begin = blockBegin(j);
      const int size = blockEnd(j) - begin;
      const EmcVector L_block = placeBlockGain(
          A_n.block(begin, begin, size, size),
          predictor_eigenvalues.subspan(static_cast<size_t>(begin), static_cast<size_t>(size)),
          gap);
      for (int i = 0; i < size; ++i) L(begin + i, j) = L_block(i) * d(begin) / d(begin + i);
    }
  }
}

int EmcChannelDesign::blockEnd(int output) const {
  return output + 1 < model_.num_outputs ? model_.spec.measured.index[output + 1]
                                         : model_.num_states;
}

const EmcGainMatrix& EmcChannelDesign::predictorGain(int gap_steps) const {
  return L_by_gap_[std::clamp(gap_steps, 1, kMaxSampleGap) - 1];
}

void EmcChannel::reset([[maybe_unused]] const EmcChannelDesign& design, const EmcVector& x0) {
  assert(x0.size() == design.model().num_states);
  x_hat_ = x0;
  steps_since_sample_.fill(0);
}

double EmcChannel::control(const EmcChannelDesign& design, const EmcVector& x_ref,
                           double u_ref) const {
  const int n = design.model().chain_order;
  assert(x_ref.size() == n);
  return u_ref - design.stateFeedback().dot(x_hat_.head(n) - x_ref) - x_hat_(n);
}

void EmcChannel::predict(const EmcChannelDesign& design, double w, const EmcOutputVector& y,
                         const FreshSamples& fresh) {
  const EmbeddedModel& model = design.model();
  // Innovations use the prediction x^(i) before it is advanced.
  EmcVector correction = EmcVector::Zero(model.num_states);
  for (int j = 0; j < model.num_outputs; ++j) {
    ++steps_since_sample_[j];
    if (!fresh[j]) continue;
    const double innovation = y(j) - x_hat_(model.spec.measured.index[j]);
    correction += design.predictorGain(steps_since_sample_[j]).col(j) * innovation;
    steps_since_sample_[j] = 0;
  }
  x_hat_ = model.A * x_hat_ + model.B * w + correction;
}

}  // namespace flemc
