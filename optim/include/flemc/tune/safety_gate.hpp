#pragma once
// The last check of a tuned design before it is written. On fresh draws of the training
// distribution, wherever the initial design holds, the tuned one must hold too and keep its
// RMS position error within max_ratio of the initial design's. The search scores each
// candidate on a few dozen draws, and failures rarer than that (a heavy truth on slow rotors,
// saturated) it cannot see. A few thousand flights of one design are cheap beside the search.
// A design that fails moves back along the straight line to the initial design (in unit
// coordinates) in fixed steps, and the first step that passes is kept. The initial design
// itself passes by definition.

#include <cstddef>
#include <vector>

#include "flemc/tune/closed_loop_cost.hpp"
#include "flemc/tune/parameter_space.hpp"

namespace flemc {

class ProcessGroup;
class ThreadPool;

struct SafetyGateOptions {
  /// Largest tuned / initial RMS position error on a draw both hold (>= 1).
  double max_ratio = 1.2;
  /// Shares of the way from the initial design to the tuned one, tried in this order (each in
  /// (0, 1], decreasing); when none passes, the initial design is kept.
  std::vector<double> steps{1.0, 0.75, 0.5, 0.25};
  /// Throws std::invalid_argument naming the broken rule.
  void validate() const;
};

/// One design flown on the gate's draws, judged where the initial design holds.
struct GateCheck {
  double step = 0.0;             ///< share of the way from the initial design (1: the tuned one)
  std::size_t diverged = 0;      ///< draws it diverges on where the initial design holds
  std::size_t above_ratio = 0;   ///< draws both hold with a ratio above max_ratio
  double mean_ratio = 0.0;       ///< mean RMS ratio over the draws both hold (0: none)
  double worst_ratio = 0.0;      ///< largest of those ratios
  bool passed() const { return diverged == 0 && above_ratio == 0; }
};

struct SafetyGateOutcome {
  std::size_t draws = 0;
  std::size_t initial_diverged = 0;  ///< draws the initial design diverges on (not judged)
  double max_ratio = 0.0;
  std::vector<GateCheck> checks;     ///< in the order tried; the last passed unless step is 0
  double step = 0.0;                 ///< the step kept (0: the initial design)
  ParameterValues parameters;        ///< the design kept
};

/// Flies the initial design and then each step's design on every scenario of `gate` (which
/// should fly every candidate: LinearPreCheck::kFly), on the pool (serially when null).
/// Deterministic: the same draws for every design, and steps tried in a fixed order. With a
/// distributed group (collective: every rank calls it with the same designs) each rank flies
/// its block of the draws and every rank judges all of them, in draw order: the outcome is the
/// same for any rank count.
SafetyGateOutcome runSafetyGate(const ClosedLoopCostEvaluator& gate, const ParameterSpace& space,
                                const ParameterValues& initial, const ParameterValues& tuned,
                                const SafetyGateOptions& options, ThreadPool* pool,
                                ProcessGroup* group = nullptr);

}  // namespace flemc
