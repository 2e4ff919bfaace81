#include "flemc/tune/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>

namespace flemc {

void ProgressOptions::validate() const {
  if (!(live_period_s > 0.0) || !(plain_period_s > 0.0)) {
    throw std::invalid_argument("progress: the print periods must be positive");
  }
}

double estimateRemainingTime(const TuneProgress& p) {
  const double by_clock = std::max(0.0, p.max_wall_time_s - p.elapsed_s);
  const std::size_t fresh = p.evaluations - std::min(p.replayed, p.evaluations);
  if (fresh == 0) return -1.0;
  const std::size_t left = p.max_evaluations - std::min(p.evaluations, p.max_evaluations);
  const double by_rate =
      static_cast<double>(left) * p.session_elapsed_s / static_cast<double>(fresh);
  return std::min(by_clock, by_rate);
}

std::string formatProgressLine(const TuneProgress& p) {
  char buffer[200];
  const double left = estimateRemainingTime(p);
  char left_text[32];
  if (left < 0.0) {
    std::snprintf(left_text, sizeof left_text, "?");
  } else {
    std::snprintf(left_text, sizeof left_text, "~%.0f s", std::ceil(left));
  }
  std::snprintf(buffer, sizeof buffer, "eval %zu/%zu  best %.6g  elapsed %.1f s  left %s  (%s)",
                p.evaluations, p.max_evaluations, p.best_cost, p.elapsed_s, left_text,
                std::string(toString(p.stage)).c_str());
  return buffer;
}

ProgressReporter::ProgressReporter(std::ostream& out, const ProgressOptions& options)
    : out_(out), options_(options) {
  options_.validate();
}

void ProgressReporter::print() {
  const std::string line = options_.label + ": " + formatProgressLine(last_);
  if (options_.live) {
    // Pad with spaces so a shorter line fully covers the previous one.
    out_ << '\r' << line
         << std::string(last_width_ > line.size() ? last_width_ - line.size() : 0, ' ');
    last_width_ = line.size();
  } else {
    out_ << line << '\n';
  }
  out_.flush();
  printed_ = true;
  last_print_s_ = last_.session_elapsed_s;
}

void ProgressReporter::update(const TuneProgress& progress) {
  last_ = progress;
  has_update_ = true;
  const double period = options_.live ? options_.live_period_s : options_.plain_period_s;
  if (!printed_ || progress.session_elapsed_s - last_print_s_ >= period) print();
}

void ProgressReporter::finish() {
  if (!has_update_) return;
  print();
  if (options_.live) out_ << '\n';
  out_.flush();
}

}  // namespace flemc
