#include "flemc/tune/recorder.hpp"

#include <stdexcept>

#include "flemc/logs/atomic_file.hpp"
#include "flemc/tune/text_io.hpp"

namespace flemc {

void RecorderOptions::validate() const {
  if (flush_every_evaluations == 0) {
    throw std::invalid_argument("recorder: flush_every_evaluations must be at least 1");
  }
  if (!(flush_period_s > 0.0)) throw std::invalid_argument("recorder: flush_period_s must be > 0");
}

TuneRecorder::TuneRecorder(std::filesystem::path history_path, ParameterSpace space,
                           std::vector<std::string> scenario_names, const RecorderOptions& options,
                           FlushHook on_flush)
    : path_(std::move(history_path)),
      space_(std::move(space)),
      scenario_names_(std::move(scenario_names)),
      options_(options),
      on_flush_(std::move(on_flush)) {
  options_.validate();
  text_ = historyCsvHeader(space_, scenario_names_) + "\n";
}

void TuneRecorder::record(const EvaluationRecord& record, const TuneProgress& progress) {
  records_.push_back(record);
  text_ += historyCsvRow(record);
  const bool by_count = records_.size() - flushed_records_ >= options_.flush_every_evaluations;
  const bool by_time = progress.session_elapsed_s - last_flush_s_ >= options_.flush_period_s;
  if (by_count || by_time) {
    flush();
    last_flush_s_ = progress.session_elapsed_s;
  }
}

void TuneRecorder::flush() {
  writeFileAtomically(path_, text_);
  flushed_records_ = records_.size();
  ++flushes_;
  if (on_flush_) on_flush_(records_);
}

}  // namespace flemc
