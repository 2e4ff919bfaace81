#pragma once
// Embedded Model Control, building block 2: one channel's gains (EmcChannelDesign, immutable,
// placed once at configure time) and its run-time state (EmcChannel: noise estimator + state
// predictor and control law; allocation-free).
//
// Control law (the chain part x_c of the state):  v = u_ref - K (x^_c - x_ref) - d^.
// With an actuator lag (emc_model.hpp) K also feeds back the lag state, through q^ + d^ - q_ref:
// the chain is driven by q + d, so q + d is what has to follow the reference input q_ref, and
// u_ref is the command that makes the lag's output follow it (u_ref = q_ref + tau dq_ref/dt).
// State predictor (prediction form, DESIGN.md):   x^(i+1) = A x^ + B v + sum_j L_j (y_j - C_j x^),
// the sum over the outputs j with a fresh sample this step (a missing sample: no correction).
//
// Gain placement.
// - K places eig(A_c - B_c K) at the control eigenvalues (n of them; n + 1 with the lag state).
// - L is block-triangular: output j (chain derivative k_j) corrects only the states from k_j up to
//   the next measured derivative (the last output also corrects the disturbance states). The chain
//   is upper triangular, so A - L C is block upper triangular and its eigenvalues are those of the
//   blocks: each block is a single-output placement, exact and unique, and its eigenvalues are the
//   next entries of the predictor eigenvalue list, in state order.
// - Sensors may be slower than the controller. A sample of output j that arrives gap = M steps
//   after the previous one is corrected with L_M = A_b^-(M-1) L'_M, where L'_M places
//   eig(A_b^M - L'_M c) at lambda_k^M: with periodic samples the error of block b then evolves
//   over one sample period as A_b^(M-1) (A_b - L_M c) = A_b^M - L'_M c, whose eigenvalues are the
//   requested ones taken to the M-th power (the same continuous bandwidths). Gaps up to
//   kMaxSampleGap are tabulated; longer gaps use the last entry.
// - All placement runs in normalised coordinates (emc_model.hpp), further scaled by diag(M^k)
//   for the M-step block models, so Ackermann's formula only sees O(1) numbers.
//
// Sensor latency (spec.delay_steps). With D the largest delay, the predictor above runs D steps
// in the past: its state x^_D estimates x(i - D), every output's samples are held until they
// describe time i - D (output j by D - d_j steps), and the commands of the last D steps are
// kept. The current prediction x^(i) = A^D x^_D + sum A^(D-1-k) B w(i-D+k) feeds the control
// law. The model is exact, so the prediction error evolves as designed, only D steps later.

#include <algorithm>
#include <array>
#include <complex>
#include <optional>
#include <span>

#include "flemc/control/emc_model.hpp"

namespace flemc {

/// Longest gap between two samples of one sensor, in control steps, with its own predictor gain.
inline constexpr int kMaxSampleGap = 64;

/// Run-time storage: fixed maximum size, unused states zero (fixed-size arithmetic is unrolled).
using EmcFixedVector = Eigen::Matrix<double, kMaxEmcStates, 1>;
using EmcFixedMatrix = Eigen::Matrix<double, kMaxEmcStates, kMaxEmcStates>;
using EmcFixedGain = Eigen::Matrix<double, kMaxEmcStates, kMaxEmcOutputs>;

/// A steady-state Kalman design of the block that holds the disturbance states (the last
/// output's block) in place of its listed eigenvalues (riccati.hpp). Process noise drives the
/// last disturbance state (d for a random walk, its rate for a random drift), as the embedded
/// model's w_d, and optionally one more state of the block (where an identified disturbance acts,
/// e.g. the acceleration of a position chain); the measurement noise is that of the last output's
/// samples. The resulting poles
/// are kept in a band: a pole whose bandwidth -ln|lambda| / (2 pi T) falls outside
/// [min_bandwidth_hz, max_bandwidth_hz] is moved radially onto the nearer edge and the block is
/// placed at the moved poles (the actuator lag's own pole is left where the Kalman design puts
/// it, its own eigenvalue: the lag state is driven by the known command only).
struct DisturbanceBlockNoise {
  double disturbance_variance = 0.0;  ///< var(w_d) per control step [d's unit^2]
  /// Chain derivative the other noise acts on (the chain order: the chain's input, i.e. the
  /// disturbance d); -1 none, or a derivative outside the block: none.
  int extra_noise_derivative = -1;
  double extra_noise_variance = 0.0;  ///< its variance per control step [that state's unit^2]
  double measurement_variance = 0.0;  ///< of the last output's samples [its unit^2]
  double min_bandwidth_hz = 0.0;
  double max_bandwidth_hz = 0.0;
};

/// What a Kalman block design did (EmcChannelDesign::kalmanBlock()).
struct KalmanBlockReport {
  bool used = false;
  int begin = 0;  ///< first state of the block
  int size = 0;   ///< states in the block
  /// Poles of the block's prediction error (samples every step), after any clamping.
  std::array<std::complex<double>, kMaxEmcStates> poles{};
  std::array<std::complex<double>, kMaxEmcStates> kalman_poles{};  ///< before clamping
  int clamped_poles = 0;
  bool riccati_converged = false;
};

class EmcChannelDesign {
 public:
  /// control_eigenvalues: model().controlledStates() values (the chain's, then the lag state's);
  /// predictor_eigenvalues: model().num_states values, per control step, in state order (chain,
  /// lag state, disturbance). All real, |lambda| < 1 is not
  /// required here (the stability check reports it); callers validate user input first (asserted
  /// sizes and spec consistency).
  /// With `kalman`, the last output's block is a Kalman design (DisturbanceBlockNoise) and its
  /// entries of predictor_eigenvalues are not used (predictorEigenvalues() then holds the moduli
  /// of the block's poles there). Its variances must be positive (asserted).
  EmcChannelDesign(const EmbeddedModelSpec& spec, std::span<const double> control_eigenvalues,
                   std::span<const double> predictor_eigenvalues,
                   const std::optional<DisturbanceBlockNoise>& kalman = std::nullopt);

  const EmbeddedModel& model() const { return model_; }
  /// K (1 x controlled states) in physical units: v [unit/s^n] = -K (x_c - x_ref) (with the lag
  /// state's entry last).
  const EmcRow& stateFeedback() const { return K_; }
  /// The N x p predictor gain used when output j's sample arrives gap_steps after its previous
  /// one (column j; gap_steps clamped to [1, kMaxSampleGap]).
  EmcGainMatrix predictorGain(int gap_steps) const;
  /// The same, zero-padded to the maximum size (run time).
  const EmcFixedGain& paddedPredictorGain(int gap_steps) const {
    return L_by_gap_[std::clamp(gap_steps, 1, kMaxSampleGap) - 1];
  }
  const EmcFixedMatrix& paddedA() const { return A_padded_; }
  const EmcFixedVector& paddedB() const { return B_padded_; }
  /// First state corrected by output j; output j corrects states [blockBegin(j), blockEnd(j)).
  int blockBegin(int output) const { return model_.spec.measured.index[output]; }
  int blockEnd(int output) const;

  std::span<const double> controlEigenvalues() const {
    return {control_eigenvalues_.data(), static_cast<size_t>(model_.controlledStates())};
  }
  std::span<const double> predictorEigenvalues() const {
    return {predictor_eigenvalues_.data(), static_cast<size_t>(model_.num_states)};
  }
  const KalmanBlockReport& kalmanBlock() const { return kalman_; }

 private:
  EmbeddedModel model_;
  EmcRow K_;
  std::array<EmcFixedGain, kMaxSampleGap> L_by_gap_;
  EmcFixedMatrix A_padded_;
  EmcFixedVector B_padded_;
  std::array<double, kMaxEmcStates> control_eigenvalues_{};
  std::array<double, kMaxEmcStates> predictor_eigenvalues_{};
  KalmanBlockReport kalman_;
};

/// Which outputs have a fresh sample this step.
using FreshSamples = std::array<bool, kMaxEmcOutputs>;

/// Fixed-capacity delay line: push(x) returns the value pushed `delay` calls earlier.
template <typename T, int Capacity>
class DelayLine {
 public:
  void reset(int delay, const T& fill) {
    delay_ = delay;
    head_ = 0;
    values_.fill(fill);
  }
  T push(const T& x) {
    if (delay_ == 0) return x;
    const T out = values_[head_];
    values_[head_] = x;
    head_ = (head_ + 1) % delay_;
    return out;
  }
  /// The k-th oldest value held (k in [0, delay)).
  const T& at(int k) const { return values_[(head_ + k) % delay_]; }
  int delay() const { return delay_; }

 private:
  std::array<T, Capacity> values_{};
  int delay_ = 0;
  int head_ = 0;
};

/// Run-time state of one channel. The design is passed to every call (model/data split), so a
/// controller may share one design between channels (x and y).
class EmcChannel {
 public:
  /// x^ = x0 (size N), sample counters cleared; with delays, x^_D = x0 too and the command
  /// history is filled with the first command predict() receives.
  void reset(const EmcChannelDesign& design, const EmcVector& x0);

  /// w = u_ref - K (x^_c - x_ref) - d^. x_ref: the chain part (size n), then with a lag state
  /// the reference of the chain input, q_ref; u_ref: the command that realises the reference
  /// (the chain input itself without lag).
  double control(const EmcChannelDesign& design, const EmcVector& x_ref, double u_ref) const;

  /// One predictor step with the command w that was actually applied; y holds one value per
  /// output (as sampled, i.e. delay_steps[j] old), read only where fresh[j] is true.
  void predict(const EmcChannelDesign& design, double w, const EmcOutputVector& y,
               const FreshSamples& fresh);

  /// x^ (the N states of the channel), the prediction for the current step.
  Eigen::VectorBlock<const EmcFixedVector> state() const { return x_hat_.head(num_states_); }
  double disturbance(const EmcChannelDesign& design) const {
    return x_hat_(design.model().disturbanceIndex());
  }

 private:
  struct Sample {
    double value = 0.0;
    bool fresh = false;
  };
  EmcFixedVector x_hat_ = EmcFixedVector::Zero();
  EmcFixedVector x_delayed_ = EmcFixedVector::Zero();  ///< x^_D (= x^ without delays)
  int num_states_ = 0;
  std::array<int, kMaxEmcOutputs> steps_since_sample_{};
  bool history_filled_ = false;
  DelayLine<double, kMaxCompensatedDelay> commands_;
  std::array<DelayLine<Sample, kMaxCompensatedDelay>, kMaxEmcOutputs> aligners_;
};

}  // namespace flemc
