#pragma once
// summary.yaml of a tuning run: per tuned controller the outcome (evaluations, wall time, stop
// reason, NLopt result codes of both stages) and the initial and tuned design with their cost
// on the training scenarios and on the held-out validation scenarios.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/sim/closed_loop.hpp"
#include "flemc/tune/cost_evaluator.hpp"
#include "flemc/tune/parameter_space.hpp"
#include "flemc/tune/safety_gate.hpp"
#include "flemc/tune/tuner.hpp"

namespace flemc {

/// Metrics of one validation scenario flown with the initial and the tuned design.
struct ScenarioComparison {
  std::string scenario;
  SimulationMetrics initial;
  SimulationMetrics tuned;
};

/// One validation set, initial against tuned: the written validation scenarios ("written") or
/// robust tuning's held-out and shifted draws ("heldout", "shifted"). RMS statistics are over
/// the scenarios each design held; the ratios over those both held.
struct ValidationSetSummary {
  std::string set;
  int scenarios = 0;
  int initial_diverged = 0;
  int tuned_diverged = 0;
  int tuned_diverged_where_initial_held = 0;
  double initial_mean_rms_m = 0.0, tuned_mean_rms_m = 0.0;
  double initial_cvar_rms_m = 0.0, tuned_cvar_rms_m = 0.0;  ///< mean of the worst share
  double initial_worst_rms_m = 0.0, tuned_worst_rms_m = 0.0;
  double mean_rms_ratio = 0.0;   ///< mean over scenarios of tuned / initial RMS
  double worst_rms_ratio = 0.0;  ///< largest tuned / initial RMS
};

/// The sets of `rows`, by the scenarios' name prefixes (config/tune.hpp), in the order written,
/// heldout, shifted (a set without scenarios is left out). `cvar_share` as the aggregate's.
std::vector<ValidationSetSummary> summarizeValidationSets(
    const std::vector<ScenarioComparison>& rows, double cvar_share);

struct ControllerTuneReport {
  std::string controller;  ///< "fl_emc" or "se3"
  ParameterSpace space;
  GlobalAlgorithm global_algorithm = GlobalAlgorithm::kCrs2Lm;
  LocalAlgorithm local_algorithm = LocalAlgorithm::kBobyqa;
  CostAggregation aggregate;
  double strict_share = 0.0;  ///< TunerOptions::strict_share of the run
  TuneSummary summary;
  std::vector<std::string> training_scenarios;
  std::vector<std::string> validation_scenarios;
  std::optional<CandidateCost>
      validation_initial;  ///< absent when there are no validation scenarios
  std::optional<CandidateCost> validation_tuned;
  std::vector<ScenarioComparison> validation_metrics;  ///< empty when not computed
  /// The safety gate's verdict (absent without tune.gate_draws). Its parameters are the design
  /// written to gains.yaml and validated.
  std::optional<SafetyGateOutcome> gate;
  /// The design written: the gate's, else the search's best.
  const ParameterValues& keptParameters() const { return gate ? gate->parameters : summary.best_parameters; }
};

/// Run states written into summary.yaml.
/// kStoppedByWallTime: max_wall_time ended a controller's search before its evaluation budget;
/// its gains are the best so far, which depends on the machine's speed.
enum class TuneRunStatus { kRunning, kFinished, kInterrupted, kStoppedByWallTime };
std::string_view toString(TuneRunStatus status);

/// The whole summary.yaml text.
std::string formatTuneSummaryYaml(const std::vector<ControllerTuneReport>& reports,
                                  TuneRunStatus status);

/// A summary of a run still in progress (or killed), from its records: the initial design is
/// record 0, the best the first record with the lowest cost; stages and stop reason stay unset.
/// Throws std::invalid_argument when there are no records.
TuneSummary summarizeRecords(const std::vector<EvaluationRecord>& records, double wall_time_s);

/// Wall time [s] an earlier summary.yaml records for `controller` (0 when the file, the
/// controller or the key is missing). Throws std::invalid_argument if the text is not YAML.
double previousTuneWallTime(std::string_view summary_yaml, std::string_view controller);

}  // namespace flemc
