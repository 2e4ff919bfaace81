#pragma once
// The generic tuner: an NLopt global stage over the unit box of a ParameterSpace, then a local
// polish from the best point found, under an evaluation budget and a wall-clock budget.
//
// Determinism: the cost is a deterministic function of the candidate (common random numbers),
// NLopt's random generator is seeded with options.seed right before each stage, and every
// reduction runs in a fixed order, so two runs of one config ask for the same candidates and
// return the same gains. The wall-clock budget is a safety limit; only the evaluation budget
// gives a reproducible stopping point.
//
// Resume (replay): given the records of an earlier, interrupted run, the tuner restarts the
// same optimiser with the same seed and answers its first requests from the records instead of
// evaluating (checking that each requested candidate equals the recorded one bit for bit). The
// optimiser therefore retraces exactly the same trajectory and continues where the run stopped:
// an interrupted-then-resumed run ends with the same history and gains as an uninterrupted one.

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/config/tune.hpp"  // GlobalAlgorithm, LocalAlgorithm
#include "flemc/tune/cost_evaluator.hpp"
#include "flemc/tune/history.hpp"
#include "flemc/tune/parameter_space.hpp"

namespace flemc {

class ProcessGroup;
class ThreadPool;

/// NLopt names: "GN_CRS2_LM", "GN_ISRES", "GN_DIRECT_L", "GN_ESCH" or "none".
GlobalAlgorithm parseGlobalAlgorithm(std::string_view name);
/// NLopt names: "LN_BOBYQA", "LN_SBPLX" or "none".
LocalAlgorithm parseLocalAlgorithm(std::string_view name);
std::string_view toString(GlobalAlgorithm algorithm);
std::string_view toString(LocalAlgorithm algorithm);

struct TunerOptions {
  GlobalAlgorithm global_algorithm = GlobalAlgorithm::kCrs2Lm;
  LocalAlgorithm local_algorithm = LocalAlgorithm::kBobyqa;
  /// Total evaluations, the initial design included (>= 2).
  std::size_t max_evaluations = 200;
  /// Wall-clock limit of the whole run, earlier sessions of a resumed run included [s] (> 0).
  double max_wall_time_s = 3600.0;
  /// Share of the evaluations after the initial one given to the global stage, in (0, 1];
  /// the local stage gets the rest. Ignored when either stage is "none".
  double global_fraction = 0.7;
  /// Population of CRS2/ISRES/ESCH; 0 keeps NLopt's default.
  unsigned population = 0;
  /// First step of the local stage in unit coordinates (0 < step <= 0.5).
  double local_initial_step = 0.1;
  /// The local stage stops when a step changes every unit coordinate by less than this (> 0).
  double local_xtol = 1e-4;
  /// Seed of NLopt's random generator (set before each stage).
  unsigned long seed = 1;
  CostAggregation aggregate;
  /// With aggregate.allowed_regression > 0: the share of the evaluations after the initial one
  /// spent first on a strict phase (its own global and local stage, scored by the largest ratio
  /// itself: no scenario worse). Then every evaluation so far is scored by `aggregate` and the
  /// rest of the budget searches from the best of them (NLopt seeded with seed + 1, a fresh
  /// population). The result is then at least as good, by `aggregate`, as the strict phase's
  /// and the search does not hinge on one random path. 0: no strict phase. In [0, 1).
  double strict_share = 0.0;
  /// Throws std::invalid_argument naming the broken rule.
  void validate() const;
};

/// Why the run ended.
enum class TuneStopReason { kConverged, kEvaluationBudget, kWallTimeBudget, kInterrupted };
std::string_view toString(TuneStopReason reason);

/// Outcome of one NLopt stage.
struct StageOutcome {
  bool ran = false;
  int nlopt_result = 0;  ///< nlopt_result code (e.g. 5 = MAXEVAL_REACHED, -5 = FORCED_STOP)
  std::string nlopt_result_name;  ///< NLopt's name of the code ("MAXEVAL_REACHED", ...)
  std::size_t evaluations = 0;
};

/// Live state handed to the progress hook after every evaluation.
struct TuneProgress {
  std::size_t evaluations = 0;  ///< done so far (replayed ones included)
  std::size_t replayed = 0;     ///< of which answered from the resumed history
  std::size_t max_evaluations = 0;
  double best_cost = 0.0;
  double elapsed_s = 0.0;          ///< wall time of the run, earlier sessions included
  double session_elapsed_s = 0.0;  ///< wall time of this session
  double max_wall_time_s = 0.0;
  TuneStage stage = TuneStage::kInitial;
};

struct TuneHooks {
  /// Called after every evaluation (also replayed ones) in evaluation order. May throw; the
  /// run then stops and the exception propagates out of runTuner.
  std::function<void(const EvaluationRecord&, const TuneProgress&)> on_evaluation;
  /// Polled before every evaluation; when it becomes true the run stops gracefully
  /// (nlopt force_stop) and returns what it has, with stop reason kInterrupted.
  const std::atomic<bool>* stop_requested = nullptr;
};

/// An earlier session to continue (see the replay note at the top of this file).
struct TuneResume {
  std::vector<EvaluationRecord> records;
  double previous_wall_time_s = 0.0;
};

struct TuneSummary {
  ParameterValues initial_parameters;
  CandidateCost initial_cost;
  ParameterValues best_parameters;
  CandidateCost best_cost;
  std::size_t best_evaluation = 0;
  std::size_t evaluations = 0;  ///< records in history (replayed ones included)
  std::size_t replayed_evaluations = 0;
  StageOutcome global;
  StageOutcome local;
  StageOutcome strict_global;  ///< the strict phase's stages (ran only with strict_share > 0)
  StageOutcome strict_local;
  TuneStopReason stop_reason = TuneStopReason::kConverged;
  double wall_time_s = 0.0;  ///< whole run, earlier sessions included
  double session_wall_time_s = 0.0;
  std::vector<EvaluationRecord> history;
};

/// Runs the tuner from `initial` (inside the space's bounds). The pool (may be null: serial)
/// runs the scenarios of each candidate. With a distributed group every rank calls runTuner
/// alike (lockstep): each flies its block of every candidate's scenarios, all run the same
/// NLopt on the same gathered costs, and rank 0 alone polls the stop flag and the clock and
/// broadcasts the decision before every evaluation, so the ranks stop together and return the
/// same summary (rank 0's wall times); the hooks are called on rank 0 only. Throws std::invalid_argument for bad options, bounds or
/// a resume history that does not belong to this config; exceptions of the evaluator and hooks
/// propagate (after NLopt has been stopped cleanly).
TuneSummary runTuner(const CostEvaluator& evaluator, const ParameterSpace& space,
                     const ParameterValues& initial, const TunerOptions& options, ThreadPool* pool,
                     const TuneHooks& hooks = {}, const TuneResume& resume = {},
                     ProcessGroup* group = nullptr);

}  // namespace flemc
