#pragma once
// Keeps a tuning run's history on disk while it runs: every evaluation is kept in memory and
// history.csv is rewritten atomically (temporary file + rename) every few evaluations or
// seconds, and once more at the end, so an interrupted or killed run leaves a complete,
// parseable history of everything up to its last flush. A flush hook lets the caller write
// its own files at the same moments (the best gains so far, a summary).

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "flemc/tune/history.hpp"
#include "flemc/tune/parameter_space.hpp"
#include "flemc/tune/tuner.hpp"

namespace flemc {

struct RecorderOptions {
  std::size_t flush_every_evaluations = 25;  ///< flush after this many new evaluations (>= 1)
  double flush_period_s = 5.0;               ///< ... or when this much time passed [s] (> 0)
  /// Throws std::invalid_argument naming the broken rule.
  void validate() const;
};

class TuneRecorder {
 public:
  /// Hook run after each history flush with the records written so far.
  using FlushHook = std::function<void(const std::vector<EvaluationRecord>&)>;

  TuneRecorder(std::filesystem::path history_path, ParameterSpace space,
               std::vector<std::string> scenario_names, const RecorderOptions& options = {},
               FlushHook on_flush = {});

  /// Keeps the record; flushes when due. Pass as (part of) TuneHooks::on_evaluation.
  void record(const EvaluationRecord& record, const TuneProgress& progress);
  /// Writes history.csv now (and runs the flush hook).
  void flush();

  const std::vector<EvaluationRecord>& records() const { return records_; }
  std::size_t flushes() const { return flushes_; }

 private:
  std::filesystem::path path_;
  ParameterSpace space_;
  std::vector<std::string> scenario_names_;
  RecorderOptions options_;
  FlushHook on_flush_;
  std::vector<EvaluationRecord> records_;
  std::string text_;  ///< the CSV, appended row by row
  std::size_t flushed_records_ = 0;
  double last_flush_s_ = 0.0;
  std::size_t flushes_ = 0;
};

}  // namespace flemc
