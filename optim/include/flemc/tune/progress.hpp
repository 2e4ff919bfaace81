#pragma once
// Progress output of a tuning run: on a terminal one live line rewritten in place
// (evaluations, best cost, elapsed, estimated remaining time); otherwise (a log file, CI) a plain
// line every period so the output stays readable.

#include <iosfwd>
#include <string>

#include "flemc/tune/tuner.hpp"

namespace flemc {

struct ProgressOptions {
  std::string label = "tune";    ///< printed before each line ("tune fl_emc")
  bool live = false;             ///< rewrite one line in place (stdout is a terminal)
  double live_period_s = 0.2;    ///< least time between two live redraws [s]
  double plain_period_s = 10.0;  ///< time between two plain lines [s]
  /// Throws std::invalid_argument naming the broken rule (periods must be positive).
  void validate() const;
};

/// Estimated wall time left [s]: the smaller of the wall-clock budget left and the evaluations
/// left at this session's rate (replayed evaluations excluded). Negative when unknown (no
/// evaluation of this session yet).
double estimateRemainingTime(const TuneProgress& progress);

/// "eval 37/200  best 1.234  elapsed 12.3 s  left ~45 s  (global)".
std::string formatProgressLine(const TuneProgress& progress);

class ProgressReporter {
 public:
  ProgressReporter(std::ostream& out, const ProgressOptions& options);
  /// Prints when the period has passed since the last print (always for the first update).
  void update(const TuneProgress& progress);
  /// Prints the last state and ends the live line.
  void finish();

 private:
  std::ostream& out_;
  ProgressOptions options_;
  TuneProgress last_{};
  bool has_update_ = false;
  bool printed_ = false;
  double last_print_s_ = 0.0;
  std::size_t last_width_ = 0;
  void print();
};

}  // namespace flemc
