#include "flemc/control/emc_model.hpp"

#include <algorithm>
#include <cassert>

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
  const int N = n + m;
  const int p = spec.measured.count;
  const DiscreteChain chain = zohIntegratorChain(n, spec.step_s);

  EmbeddedModel model;
  model.spec = spec;
  model.chain_order = n;
  model.num_states = N;
  model.num_outputs = p;
  model.A = EmcMatrix::Zero(N, N);
  model.A.topLeftCorner(n, n) = chain.A;
  model.A.block(0, n, n, 1) = chain.B;  // d enters where v does
  model.A.bottomRightCorner(m, m) = disturbanceDynamics(spec.disturbance_order, spec.step_s);
  model.B = EmcVector::Zero(N);
  model.B.head(n) = chain.B;
  model.C = EmcOutputMatrix::Zero(p, N);
  for (int j = 0; j < p; ++j) model.C(j, spec.measured.index[j]) = 1.0;
  model.scale = EmcVector::Ones(N);
  for (int k = 1; k < N; ++k) model.scale(k) = model.scale(k - 1) * spec.step_s;
  return model;
}

}  // namespace flemc
