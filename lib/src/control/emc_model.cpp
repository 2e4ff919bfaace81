#include "flemc/control/emc_model.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace flemc {

DiscreteChain zohIntegratorChain(int order, double step_s) {
  assert(order >= 1 && order <= kMaxEmcStates);
  assert(step_s > 0.0);
  // coefficient[k] = T^k / k!
  std::array<double, kMaxEmcStates + 1> coefficient{};
  coefficient[0] = 1.0;
  for (int k = 1; k <= order; ++k) coefficient[k] = coefficient[k - 1] * step_s / k;
  DiscreteChain chain{EmcMatrix::Zero(order, order), EmcVector::Zero(order)};
  for (int i = 0; i < order; ++i) {
    for (int j = i; j < order; ++j) chain.A(i, j) = coefficient[j - i];
    chain.B(i) = coefficient[order - i];
  }
  return chain;
}

DiscreteChain zohDiscretise(const EmcMatrix& A, const EmcVector& B, double step_s) {
  const int N = static_cast<int>(A.rows());
  assert(N >= 1 && N <= kMaxEmcStates && B.size() == N && step_s > 0.0);
  using Augmented = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxEmcStates + 1,
                                  kMaxEmcStates + 1>;
  Augmented M = Augmented::Zero(N + 1, N + 1);
  M.topLeftCorner(N, N) = A * step_s;
  M.topRightCorner(N, 1) = B * step_s;
  // Scale to a norm <= 1/2, where 18 Taylor terms are exact to round-off (1/2^18/18! ~ 1e-21),
  // then square back.
  const double norm = M.cwiseAbs().rowwise().sum().maxCoeff();
  const int squarings = norm > 0.5 ? static_cast<int>(std::ceil(std::log2(norm / 0.5))) : 0;
  M /= std::ldexp(1.0, squarings);
  constexpr int kTaylorTerms = 18;
  Augmented E = Augmented::Identity(N + 1, N + 1);
  Augmented term = Augmented::Identity(N + 1, N + 1);
  for (int k = 1; k <= kTaylorTerms; ++k) {
    term = (term * M / k).eval();
    E += term;
  }
  for (int k = 0; k < squarings; ++k) E = (E * E).eval();
  return {E.topLeftCorner(N, N), E.topRightCorner(N, 1)};
}

EmcMatrix disturbanceDynamics(DisturbanceOrder order, double step_s) {
  return zohIntegratorChain(stateCount(order), step_s).A;
}

MeasuredDerivatives MeasuredDerivatives::of(std::span<const int> derivatives) {
  assert(derivatives.size() <= static_cast<size_t>(kMaxEmcOutputs));
  MeasuredDerivatives m;
  for (int k : derivatives) m.index[m.count++] = k;
  return m;
}

const char* EmbeddedModelSpec::violatedRule() const {
  if (chain_order < 1 || chain_order > kMaxChainOrder) return "chain order must be in [1, 4]";
  if (disturbance_order != DisturbanceOrder::kRandomWalk &&
      disturbance_order != DisturbanceOrder::kRandomDrift) {
    return "disturbance order must be 1 (random walk) or 2 (random drift)";
  }
  if (!(step_s > 0.0)) return "step must be positive";
  if (!(actuator_time_constant_s >= 0.0) || !std::isfinite(actuator_time_constant_s)) {
    return "actuator time constant must be non-negative (0: no lag)";
  }
  if (measured.count < 1 || measured.index[0] != 0) {
    return "the channel output (chain derivative 0) must be measured";
  }
  for (int j = 0; j < measured.count; ++j) {
    if (delay_steps[j] < 0 || delay_steps[j] > kMaxCompensatedDelay) {
      return "measurement delays must be in [0, 32] control steps";
    }
  }
  for (int j = 1; j < measured.count; ++j) {
    if (measured.index[j] <= measured.index[j - 1] || measured.index[j] >= chain_order) {
      return "measured derivatives must be ascending and below the chain order";
    }
  }
  return nullptr;
}

int EmbeddedModelSpec::maxDelay() const {
  int delay = 0;
  for (int j = 0; j < measured.count; ++j) delay = std::max(delay, delay_steps[j]);
  return delay;
}

EmbeddedModel makeEmbeddedModel(const EmbeddedModelSpec& spec) {
  assert(spec.violatedRule() == nullptr);
  const int n = spec.chain_order;
  const int m = stateCount(spec.disturbance_order);
  const int l = spec.hasLag() ? 1 : 0;
  const int N = n + l + m;
  const int p = spec.measured.count;

  EmbeddedModel model;
  model.spec = spec;
  model.chain_order = n;
  model.lag_states = l;
  model.num_states = N;
  model.num_outputs = p;
  if (spec.hasLag()) {
    // Continuous model [x_c; q; x_d]: chain shift, q and d into the last chain state, the lag,
    // the disturbance chain.
    const double tau = spec.actuator_time_constant_s;
    EmcMatrix A = EmcMatrix::Zero(N, N);
    for (int k = 0; k + 1 < n; ++k) A(k, k + 1) = 1.0;
    A(n - 1, n) = 1.0;
    A(n - 1, n + 1) = 1.0;
    A(n, n) = -1.0 / tau;
    for (int k = n + 1; k + 1 < N; ++k) A(k, k + 1) = 1.0;
    EmcVector B = EmcVector::Zero(N);
    B(n) = 1.0 / tau;
    const DiscreteChain discrete = zohDiscretise(A, B, spec.step_s);
    model.A = discrete.A;
    model.B = discrete.B;
  } else {
    const DiscreteChain chain = zohIntegratorChain(n, spec.step_s);
    model.A = EmcMatrix::Zero(N, N);
    model.A.topLeftCorner(n, n) = chain.A;
    model.A.block(0, n, n, 1) = chain.B;  // d enters where v does
    model.A.bottomRightCorner(m, m) = disturbanceDynamics(spec.disturbance_order, spec.step_s);
    model.B = EmcVector::Zero(N);
    model.B.head(n) = chain.B;
  }
  model.C = EmcOutputMatrix::Zero(p, N);
  for (int j = 0; j < p; ++j) model.C(j, spec.measured.index[j]) = 1.0;
  // Derivative order of each state: chain k -> k, q and d -> n, d's rate -> n + 1; T^order by
  // repeated products.
  std::array<double, kMaxEmcStates> power{};
  power[0] = 1.0;
  for (int k = 1; k < kMaxEmcStates; ++k) power[k] = power[k - 1] * spec.step_s;
  model.scale = EmcVector(N);
  for (int k = 0; k < N; ++k) model.scale(k) = power[k <= n ? k : k - l];
  return model;
}

}  // namespace flemc
