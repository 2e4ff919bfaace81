#include "flemc/tune/safety_gate.hpp"

#include <algorithm>
#include <span>
#include <stdexcept>

#include "flemc/tune/process_group.hpp"
#include "flemc/tune/thread_pool.hpp"

namespace flemc {
namespace {

/// What the gate keeps of one flight: all it judges, and trivially copyable, so the ranks can
/// exchange it.
struct GateFlight {
  double rms_position_error_m = 0.0;
  bool diverged = false;
};

/// One design on every draw: this rank's block on its pool, then every rank's blocks.
std::vector<GateFlight> flyGate(const ClosedLoopCostEvaluator& gate,
                                const ParameterValues& design, ThreadPool* pool,
                                ProcessGroup& group) {
  return group.computeIndexed<GateFlight>(
      gate.scenarioCount(), [&](IndexRange range, std::span<GateFlight> out) {
        parallelForOrSerial(pool, range.size(), [&](std::size_t k) {
          const SimulationMetrics m = gate.simulate(design, range.begin + k).metrics;
          out[k] = {m.rms_position_error_m, m.diverged};
        });
      });
}

GateCheck judge(double step, const std::vector<GateFlight>& initial,
                const std::vector<GateFlight>& candidate, double max_ratio) {
  GateCheck check;
  check.step = step;
  double sum = 0.0;
  std::size_t both = 0;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    if (initial[i].diverged) continue;
    if (candidate[i].diverged) {
      ++check.diverged;
      continue;
    }
    const double ratio = candidate[i].rms_position_error_m / initial[i].rms_position_error_m;
    sum += ratio;
    ++both;
    check.worst_ratio = std::max(check.worst_ratio, ratio);
    if (ratio > max_ratio) ++check.above_ratio;
  }
  check.mean_ratio = both > 0 ? sum / static_cast<double>(both) : 0.0;
  return check;
}

}  // namespace

void SafetyGateOptions::validate() const {
  if (!(max_ratio >= 1.0)) throw std::invalid_argument("safety gate: max_ratio must be >= 1");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (!(steps[i] > 0.0 && steps[i] <= 1.0)) throw std::invalid_argument("safety gate: every step must be in (0, 1]");
    if (i > 0 && !(steps[i] < steps[i - 1])) throw std::invalid_argument("safety gate: steps must decrease");
  }
}

SafetyGateOutcome runSafetyGate(const ClosedLoopCostEvaluator& gate, const ParameterSpace& space,
                                const ParameterValues& initial, const ParameterValues& tuned,
                                const SafetyGateOptions& options, ThreadPool* pool,
                                ProcessGroup* group) {
  options.validate();
  ProcessGroup& ranks = group != nullptr ? *group : ProcessGroup::serial();
  SafetyGateOutcome out;
  out.draws = gate.scenarioCount();
  out.max_ratio = options.max_ratio;
  const std::vector<GateFlight> base = flyGate(gate, initial, pool, ranks);
  for (const GateFlight& r : base) {
    // A zero RMS cannot be beaten by a ratio; it only happens in a run that never moved.
    if (!r.diverged && !(r.rms_position_error_m > 0.0)) {
      throw std::invalid_argument("safety gate: the initial design has zero RMS position error on a draw");
    }
    out.initial_diverged += r.diverged ? 1 : 0;
  }
  const std::vector<double> u0 = space.toUnit(initial), u1 = space.toUnit(tuned);
  for (double step : options.steps) {
    ParameterValues candidate = tuned;  // step 1: the tuned values exactly, not through fromUnit
    if (step < 1.0) {
      std::vector<double> u(u0.size());
      for (std::size_t i = 0; i < u.size(); ++i) u[i] = u0[i] + step * (u1[i] - u0[i]);
      candidate = space.fromUnit(u);
    }
    out.checks.push_back(judge(step, base, flyGate(gate, candidate, pool, ranks), options.max_ratio));
    if (out.checks.back().passed()) {
      out.step = step;
      out.parameters = std::move(candidate);
      return out;
    }
  }
  out.step = 0.0;
  out.parameters = initial;
  return out;
}

}  // namespace flemc
