#pragma once
// A stopping rule for a minimiser that is not a fixed count: it has stalled when its best
// objective improved by less than a relative tolerance over the last `window` evaluations.
// Trial points (a line search's overshoots) do not reset it: only the best value counts.

#include <cmath>
#include <limits>

namespace flemc {

class StallRule {
 public:
  StallRule(int window, double relative_tolerance)
      : window_(window), relative_tolerance_(relative_tolerance) {}

  /// Records one evaluation with the best objective so far; true once the rule says stop.
  bool stalled(double best_objective) {
    if (++evaluations_ < window_) return false;
    evaluations_ = 0;
    const double reference = reference_;
    reference_ = best_objective;
    // The first window (or one without a finite best yet) only sets the reference.
    if (!std::isfinite(reference) || !std::isfinite(best_objective)) return false;
    return reference - best_objective < relative_tolerance_ * std::abs(reference);
  }

  int window() const { return window_; }
  double relativeTolerance() const { return relative_tolerance_; }

 private:
  int window_;
  double relative_tolerance_;
  int evaluations_ = 0;
  double reference_ = std::numeric_limits<double>::infinity();
};

}  // namespace flemc
