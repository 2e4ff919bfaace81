#pragma once
// Embedded Model Control, building block 1: the embedded model of one channel (DESIGN.md,
// "EMC in one page").
//
// A channel is an integrator chain of order n (x, y, z: n = 4, states r, v, a, s; yaw: n = 2,
// states psi, eta) driven by the command v and a disturbance d that is the first state of a
// disturbance chain of order m (1: random walk, 2: random drift):
//   x_c(i+1) = A_c x_c(i) + B_c (v(i) + d(i)),      A_c, B_c: exact ZOH of the chain,
//   x_d(i+1) = A_d x_d(i) + w_d(i),                 d = x_d[0],
//   y(i)     = C x(i),                              C picks the measured chain derivatives.
// The full state is x = [x_c; x_d] (N = n + m <= kMaxEmcStates). Matrices are Eigen types with a
// fixed maximum size and a run-time size: they live inline and never touch the heap.
//
// Actuator lag (spec.actuator_time_constant_s = tau > 0). The rotors do not realise a command at
// once: the chain is driven by q + d, where q follows the command through a first-order lag,
//   tau dq/dt = v - q,
// and the disturbance enters after the lag (it is what acts on the vehicle). The state is then
// x = [x_c; q; x_d] (N = n + 1 + m) and A, B are the exact ZOH of this continuous model (v held
// over the step, q and the chain moving within it). Without the lag state a slow actuator
// looks to the predictor like a fast disturbance, which it fights.
//
// Normalised coordinates: with D = diag(1, T, T^2, ..., T^(N-1)) and v~ = T^n v, the model in
// x~ = D x has matrices that do not depend on T (entries 1/k!). Gains are placed there, where the
// numbers are O(1), and mapped back exactly (emc_channel.hpp).

#include <Eigen/Core>
#include <array>
#include <span>

namespace flemc {

inline constexpr int kMaxChainOrder = 4;        ///< position channels: r, v, a, s
inline constexpr int kMaxDisturbanceOrder = 2;  ///< random drift: d and its rate
inline constexpr int kMaxLagStates = 1;         ///< first-order actuator lag
inline constexpr int kMaxEmcStates = kMaxChainOrder + kMaxLagStates + kMaxDisturbanceOrder;
inline constexpr int kMaxEmcOutputs = kMaxChainOrder;  ///< at most one per chain derivative

using EmcVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxEmcStates, 1>;
using EmcRow = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxEmcStates>;
using EmcMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxEmcStates, kMaxEmcStates>;
/// p x N output matrix.
using EmcOutputMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxEmcOutputs, kMaxEmcStates>;
/// N x p predictor gain.
using EmcGainMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxEmcStates, kMaxEmcOutputs>;
using EmcOutputVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxEmcOutputs, 1>;

/// Exact zero-order-hold discretisation of the continuous chain x^(n) = u with step T:
///   A = sum_k T^k/k! S^k (S the upper shift), i.e. A(i, j) = T^(j-i)/(j-i)! for j >= i,
///   B = sum_k T^(k+1)/(k+1)! S^k e_n,          i.e. B(i)    = T^(n-i)/(n-i)!.
struct DiscreteChain {
  EmcMatrix A;
  EmcVector B;
};
/// order in [1, kMaxEmcStates], step_s > 0 (asserted: both come from validated options).
DiscreteChain zohIntegratorChain(int order, double step_s);

/// Exact ZOH of dx/dt = A x + B u with u held over step_s: [A_d B_d] is the top of
/// exp([[A, B], [0, 0]] step_s) (scaling and squaring of its Taylor series; sizes up to
/// kMaxEmcStates, asserted).
DiscreteChain zohDiscretise(const EmcMatrix& A, const EmcVector& B, double step_s);

/// Disturbance dynamics of the embedded model.
enum class DisturbanceOrder {
  kRandomWalk = 1,   ///< d(i+1) = d(i) + w
  kRandomDrift = 2,  ///< d(i+1) = d(i) + T d_rate(i) + w_1, d_rate(i+1) = d_rate(i) + w_2
};
inline int stateCount(DisturbanceOrder order) { return static_cast<int>(order); }

/// A_d: the ZOH chain of the disturbance order (d_rate in units of d per second).
EmcMatrix disturbanceDynamics(DisturbanceOrder order, double step_s);

/// Which chain derivatives a channel measures, ascending, starting with 0 (the output itself:
/// position or heading). Position channels: {0}, {0, 2} (+ accelerometer-derived acceleration),
/// {0, 2, 3} (+ gyro-derived jerk). Yaw: {0} or {0, 1} (+ gyro-derived rate).
struct MeasuredDerivatives {
  std::array<int, kMaxEmcOutputs> index{};
  int count = 0;

  static MeasuredDerivatives of(std::span<const int> derivatives);
  std::span<const int> view() const { return {index.data(), static_cast<size_t>(count)}; }
};

/// Longest measurement delay a channel compensates [control steps].
inline constexpr int kMaxCompensatedDelay = 32;

struct EmbeddedModelSpec {
  int chain_order = kMaxChainOrder;
  DisturbanceOrder disturbance_order = DisturbanceOrder::kRandomWalk;
  MeasuredDerivatives measured = MeasuredDerivatives::of(std::array{0});
  double step_s = 0.002;  ///< controller period T [s]
  /// Output j's samples describe the state delay_steps[j] control steps earlier (sensor
  /// latency); the predictor compensates it (emc_channel.hpp). In [0, kMaxCompensatedDelay].
  std::array<int, kMaxEmcOutputs> delay_steps{};
  /// First-order actuator lag between the command and the chain [s]; 0: none (no lag state).
  double actuator_time_constant_s = 0.0;

  bool hasLag() const { return actuator_time_constant_s > 0.0; }
  /// The largest delay over the outputs.
  int maxDelay() const;

  /// nullptr when the spec is consistent, else the violated rule.
  const char* violatedRule() const;
};

/// The embedded model of one channel, x = [x_c; q; x_d] (q only with an actuator lag).
struct EmbeddedModel {
  EmbeddedModelSpec spec;
  int chain_order = 0;
  int lag_states = 0;   ///< 1 with an actuator lag, else 0
  int num_states = 0;   ///< N = chain order + lag states + disturbance order
  int num_outputs = 0;  ///< p
  EmcMatrix A;          ///< N x N
  EmcVector B;          ///< N: without lag the command enters like the disturbance
  EmcOutputMatrix C;    ///< p x N: row j selects chain derivative spec.measured.index[j]
  /// D's diagonal (x~ = D x): T^k for chain state k, T^n for q and d, T^(n+1) for d's rate.
  EmcVector scale;

  /// The states the control law feeds back: the chain and the lag state.
  int controlledStates() const { return chain_order + lag_states; }
  /// Index of the disturbance d (the first disturbance state).
  int disturbanceIndex() const { return chain_order + lag_states; }
};
/// spec must be consistent (asserted).
EmbeddedModel makeEmbeddedModel(const EmbeddedModelSpec& spec);

}  // namespace flemc
