#include "flemc/tune/tuner.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>

#include "flemc/tune/process_group.hpp"
#include "flemc/tune/thread_pool.hpp"

namespace flemc {

namespace {

nlopt_algorithm toNlopt(GlobalAlgorithm a) {
  switch (a) {
    case GlobalAlgorithm::kCrs2Lm:
      return NLOPT_GN_CRS2_LM;
    case GlobalAlgorithm::kIsres:
      return NLOPT_GN_ISRES;
    case GlobalAlgorithm::kDirectL:
      return NLOPT_GN_DIRECT_L;
    case GlobalAlgorithm::kEsch:
      return NLOPT_GN_ESCH;
    case GlobalAlgorithm::kNone:
      break;
  }
  return NLOPT_NUM_ALGORITHMS;
}
nlopt_algorithm toNlopt(LocalAlgorithm a) {
  switch (a) {
    case LocalAlgorithm::kBobyqa:
      return NLOPT_LN_BOBYQA;
    case LocalAlgorithm::kSbplx:
      return NLOPT_LN_SBPLX;
    case LocalAlgorithm::kNone:
      break;
  }
  return NLOPT_NUM_ALGORITHMS;
}

using Clock = std::chrono::steady_clock;

/// Requests past a stage's evaluation share tolerated before the stage is force-stopped (an
/// algorithm that never checks maxeval would otherwise ask forever).
constexpr std::size_t kMaxOverBudgetRequests = 16;

/// Owns an nlopt_opt.
struct NloptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using NloptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, NloptDeleter>;

/// State of one tuning session; the NLopt objective is a member function.
class TuneRun {
 public:
  TuneRun(const CostEvaluator& evaluator, const ParameterSpace& space, const TunerOptions& options,
          ThreadPool* pool, const TuneHooks& hooks, const TuneResume& resume, ProcessGroup& group)
      : evaluator_(evaluator),
        space_(space),
        options_(options),
        pool_(pool),
        group_(group),
        hooks_(hooks),
        resume_(resume),
        start_(Clock::now()),
        aggregate_(options.aggregate),
        seed_(options.seed) {}

  TuneSummary run(const ParameterValues& initial);

 private:
  static double objective(unsigned n, const double* x, double* grad, void* data);
  /// Evaluates (or replays) one candidate given in unit coordinates (and, for the initial design,
  /// its exact physical values); false when the run must stop instead.
  bool evaluate(const std::vector<double>& unit, double& cost_out,
                const ParameterValues* exact = nullptr);
  bool mustStop();
  double sessionElapsed() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }
  double elapsed() const { return resume_.previous_wall_time_s + sessionElapsed(); }
  StageOutcome runStage(nlopt_algorithm algorithm, TuneStage stage, std::size_t budget,
                        std::vector<double>& unit);
  /// A global stage from `unit`, then a local one from the best point, together `budget`
  /// evaluations (the global stage gets global_fraction of them when both run).
  void runPhase(std::size_t budget, std::vector<double>& unit, TuneStage global_stage,
                TuneStage local_stage, StageOutcome& global, StageOutcome& local);
  /// Scores every evaluation so far by aggregate_ and makes the best of them the best.
  void rescoreHistory();
  /// Makes (cost, parameters, evaluation, unit) the best when it is the first or strictly
  /// lower (ties keep the earlier candidate: deterministic).
  void takeIfBest(const CandidateCost& cost, const ParameterValues& parameters,
                  std::size_t evaluation, const std::vector<double>& unit, bool first);

  const CostEvaluator& evaluator_;
  const ParameterSpace& space_;
  const TunerOptions& options_;
  ThreadPool* pool_;
  ProcessGroup& group_;
  const TuneHooks& hooks_;
  const TuneResume& resume_;
  Clock::time_point start_;

  /// The current phase's score (the strict phase's, then options_.aggregate) and NLopt seed.
  CostAggregation aggregate_;
  unsigned long seed_;
  TuneSummary summary_;
  std::vector<double> best_unit_;
  std::vector<std::vector<double>> units_;  ///< per evaluation: its unit coordinates
  TuneStage stage_ = TuneStage::kInitial;
  nlopt_opt current_ = nullptr;
  std::size_t stage_evaluations_ = 0;
  std::size_t stage_budget_ = 0;
  std::size_t over_budget_requests_ = 0;
  std::exception_ptr error_;
  bool stopped_ = false;
};

/// Rank 0's verdict on the things that differ between ranks (signals, the clock).
enum class StopVerdict : int { kContinue = 0, kInterrupt = 1, kWallTime = 2 };

bool TuneRun::mustStop() {
  if (stopped_) return true;
  const bool budget_spent = summary_.history.size() >= options_.max_evaluations;
  StopVerdict verdict = StopVerdict::kContinue;
  if (group_.isRoot()) {
    if (hooks_.stop_requested != nullptr && hooks_.stop_requested->load()) {
      verdict = StopVerdict::kInterrupt;
    } else if (!budget_spent &&
               summary_.history.size() >= std::max<std::size_t>(1, resume_.records.size()) &&
               elapsed() >= options_.max_wall_time_s) {
      // The initial design is always evaluated (the summary reports its cost), and replayed
      // evaluations are never cut by the clock, so a resume retraces the whole record.
      verdict = StopVerdict::kWallTime;
    }
  }
  verdict = static_cast<StopVerdict>(group_.broadcastCode(static_cast<int>(verdict)));
  if (verdict == StopVerdict::kInterrupt) {
    summary_.stop_reason = TuneStopReason::kInterrupted;
    stopped_ = true;
  } else if (budget_spent) {
    summary_.stop_reason = TuneStopReason::kEvaluationBudget;
    stopped_ = true;
  } else if (verdict == StopVerdict::kWallTime) {
    summary_.stop_reason = TuneStopReason::kWallTimeBudget;
    stopped_ = true;
  }
  return stopped_;
}

bool TuneRun::evaluate(const std::vector<double>& unit, double& cost_out,
                       const ParameterValues* exact) {
  if (mustStop()) return false;
  EvaluationRecord record;
  record.evaluation = summary_.history.size();
  record.stage = stage_;
  record.parameters = exact != nullptr ? *exact : space_.fromUnit(unit);
  if (record.evaluation < resume_.records.size()) {
    const auto& stored = resume_.records[record.evaluation];
    if (stored.parameters != record.parameters || stored.stage != record.stage) {
      throw std::invalid_argument(
          "resume: evaluation " + std::to_string(record.evaluation) +
          " of the stored history differs from what the optimiser asks now; the config "
          "(algorithm, budgets, bounds, seed or initial design) changed since that run");
    }
    record = stored;
    ++summary_.replayed_evaluations;
  } else {
    // Relative costs compare with the initial design, the first record (its own ratios are 1).
    const std::span<const double> initial_costs =
        summary_.history.empty() ? std::span<const double>{}
                                 : std::span<const double>(summary_.history.front().cost.scenario_costs);
    record.cost = evaluateCandidate(evaluator_, record.parameters, aggregate_, pool_, &group_,
                                    initial_costs);
    const double previous_best = summary_.history.empty() ? std::numeric_limits<double>::infinity()
                                                          : summary_.best_cost.cost;
    record.best_cost = std::min(previous_best, record.cost.cost);
  }
  takeIfBest(record.cost, record.parameters, record.evaluation, unit, summary_.history.empty());
  summary_.history.push_back(record);
  units_.push_back(unit);
  ++stage_evaluations_;
  if (hooks_.on_evaluation && group_.isRoot()) {
    TuneProgress p;
    p.evaluations = summary_.history.size();
    p.replayed = summary_.replayed_evaluations;
    p.max_evaluations = options_.max_evaluations;
    p.best_cost = summary_.best_cost.cost;
    p.elapsed_s = elapsed();
    p.session_elapsed_s = sessionElapsed();
    p.max_wall_time_s = options_.max_wall_time_s;
    p.stage = stage_;
    hooks_.on_evaluation(summary_.history.back(), p);
  }
  cost_out = record.cost.cost;
  return true;
}

double TuneRun::objective(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto& self = *static_cast<TuneRun*>(data);
  // Nothing may propagate through NLopt's C code: park the exception and stop the optimiser.
  double cost = self.summary_.best_cost.cost;
  try {
    if (self.stage_evaluations_ >= self.stage_budget_) {
      // Some algorithms (CRS2's reflection + mutation pair) ask once more before they check
      // maxeval. Such a request is answered "infinitely bad" without an evaluation, so the stage
      // ends with NLopt's own MAXEVAL_REACHED and the history stays within the budget.
      if (++self.over_budget_requests_ > kMaxOverBudgetRequests) nlopt_force_stop(self.current_);
      return HUGE_VAL;
    }
    if (!self.evaluate(std::vector<double>(x, x + n), cost)) nlopt_force_stop(self.current_);
  } catch (...) {
    self.error_ = std::current_exception();
    self.stopped_ = true;
    nlopt_force_stop(self.current_);
  }
  return cost;
}

StageOutcome TuneRun::runStage(nlopt_algorithm algorithm, TuneStage stage, std::size_t budget,
                               std::vector<double>& unit) {
  StageOutcome out;
  if (budget == 0 || mustStop()) return out;
  const unsigned n = static_cast<unsigned>(space_.size());
  NloptHandle opt(nlopt_create(algorithm, n));
  if (!opt) throw std::runtime_error("NLopt could not create the optimiser");
  const std::vector<double> lower(n, 0.0);
  const std::vector<double> upper(n, 1.0);
  nlopt_set_lower_bounds(opt.get(), lower.data());
  nlopt_set_upper_bounds(opt.get(), upper.data());
  nlopt_set_min_objective(opt.get(), &TuneRun::objective, this);
  nlopt_set_maxeval(opt.get(), static_cast<int>(budget));
  if (isGlobalStage(stage)) {
    if (options_.population > 0) nlopt_set_population(opt.get(), options_.population);
  } else {
    const std::vector<double> step(n, options_.local_initial_step);
    nlopt_set_initial_step(opt.get(), step.data());
    nlopt_set_xtol_abs1(opt.get(), options_.local_xtol);
  }
  stage_ = stage;
  stage_evaluations_ = 0;
  stage_budget_ = budget;
  over_budget_requests_ = 0;
  current_ = opt.get();
  nlopt_srand(seed_);
  double minimum = 0.0;
  const nlopt_result result = nlopt_optimize(opt.get(), unit.data(), &minimum);
  current_ = nullptr;
  if (error_) std::rethrow_exception(error_);
  out.ran = true;
  out.nlopt_result = static_cast<int>(result);
  out.nlopt_result_name = nlopt_result_to_string(result);
  out.evaluations = stage_evaluations_;
  if (result < 0 && result != NLOPT_FORCED_STOP && result != NLOPT_ROUNDOFF_LIMITED) {
    throw std::runtime_error("NLopt failed in the " + std::string(toString(stage)) +
                             " stage: " + out.nlopt_result_name);
  }
  return out;
}

TuneSummary TuneRun::run(const ParameterValues& initial) {
  options_.validate();
  if (space_.empty()) throw std::invalid_argument("tune: no parameters to tune");
  space_.checkInside(initial);
  if (evaluator_.scenarioCount() == 0) throw std::invalid_argument("tune: no scenarios");
  summary_.initial_parameters = initial;
  summary_.stop_reason = TuneStopReason::kConverged;

  std::vector<double> unit = space_.toUnit(initial);
  stage_ = TuneStage::kInitial;
  stage_budget_ = 1;
  stage_evaluations_ = 0;
  double cost = 0.0;
  if (!evaluate(unit, cost, &initial)) {
    throw std::invalid_argument("tune: the run stopped before the initial design was evaluated");
  }
  summary_.initial_cost = summary_.history.front().cost;

  const std::size_t after_initial = options_.max_evaluations - 1;
  if (options_.strict_share > 0.0) {
    aggregate_.allowed_regression = 0.0;
    const auto strict_budget = static_cast<std::size_t>(
        std::llround(options_.strict_share * static_cast<double>(after_initial)));
    runPhase(strict_budget, unit, TuneStage::kStrictGlobal, TuneStage::kStrictLocal,
             summary_.strict_global, summary_.strict_local);
    aggregate_ = options_.aggregate;
    seed_ = options_.seed + 1;
    rescoreHistory();
    unit = best_unit_;
  }
  const std::size_t used = summary_.history.size();
  runPhase(options_.max_evaluations > used ? options_.max_evaluations - used : 0, unit,
           TuneStage::kGlobal, TuneStage::kLocal, summary_.global, summary_.local);
  if (!stopped_ && summary_.history.size() >= options_.max_evaluations) {
    summary_.stop_reason = TuneStopReason::kEvaluationBudget;
  }
  summary_.evaluations = summary_.history.size();
  summary_.session_wall_time_s = sessionElapsed();
  summary_.wall_time_s = elapsed();
  return std::move(summary_);
}

void TuneRun::runPhase(std::size_t budget, std::vector<double>& unit, TuneStage global_stage,
                       TuneStage local_stage, StageOutcome& global, StageOutcome& local) {
  const bool has_global = options_.global_algorithm != GlobalAlgorithm::kNone;
  const bool has_local = options_.local_algorithm != LocalAlgorithm::kNone;
  const std::size_t end = summary_.history.size() + budget;
  if (has_global) {
    const std::size_t global_budget =
        has_local ? std::min(budget, static_cast<std::size_t>(std::llround(
                                         options_.global_fraction * static_cast<double>(budget))))
                  : budget;
    global = runStage(toNlopt(options_.global_algorithm), global_stage, global_budget, unit);
  }
  if (has_local) {
    unit = best_unit_;
    const std::size_t used = summary_.history.size();
    local = runStage(toNlopt(options_.local_algorithm), local_stage, end > used ? end - used : 0, unit);
  }
}

void TuneRun::rescoreHistory() {
  const auto& history = summary_.history;
  if (history.empty()) return;
  const std::span<const double> initial_costs(history.front().cost.scenario_costs);
  for (std::size_t i = 0; i < history.size(); ++i) {
    CandidateCost scored = history[i].cost;
    scored.cost = aggregateCosts(scored.scenario_costs, aggregate_,
                                 i == 0 ? std::span<const double>{} : initial_costs);
    takeIfBest(scored, history[i].parameters, history[i].evaluation, units_[i], i == 0);
  }
}

void TuneRun::takeIfBest(const CandidateCost& cost, const ParameterValues& parameters,
                         std::size_t evaluation, const std::vector<double>& unit, bool first) {
  if (!first && !(cost.cost < summary_.best_cost.cost)) return;
  summary_.best_cost = cost;
  summary_.best_parameters = parameters;
  summary_.best_evaluation = evaluation;
  best_unit_ = unit;
}

}  // namespace

GlobalAlgorithm parseGlobalAlgorithm(std::string_view name) {
  if (const auto a = enumFromName<GlobalAlgorithm>(name)) return *a;
  throw std::invalid_argument("unknown global algorithm '" + std::string(name) + "' (expected " +
                              enumChoices<GlobalAlgorithm>() + ")");
}

LocalAlgorithm parseLocalAlgorithm(std::string_view name) {
  if (const auto a = enumFromName<LocalAlgorithm>(name)) return *a;
  throw std::invalid_argument("unknown local algorithm '" + std::string(name) + "' (expected " +
                              enumChoices<LocalAlgorithm>() + ")");
}

std::string_view toString(GlobalAlgorithm algorithm) { return enumName(algorithm); }
std::string_view toString(LocalAlgorithm algorithm) { return enumName(algorithm); }

std::string_view toString(TuneStopReason reason) {
  switch (reason) {
    case TuneStopReason::kConverged:
      return "converged";
    case TuneStopReason::kEvaluationBudget:
      return "evaluation_budget";
    case TuneStopReason::kWallTimeBudget:
      return "wall_time_budget";
    case TuneStopReason::kInterrupted:
      return "interrupted";
  }
  return "?";
}

void TunerOptions::validate() const {
  const auto fail = [](const std::string& rule) { throw std::invalid_argument("tune: " + rule); };
  if (global_algorithm == GlobalAlgorithm::kNone && local_algorithm == LocalAlgorithm::kNone) {
    fail("the global and the local algorithm are both 'none'");
  }
  if (max_evaluations < 2) fail("max_evaluations must be at least 2 (the initial design + one)");
  if (!(max_wall_time_s > 0.0) || !std::isfinite(max_wall_time_s)) {
    fail("max_wall_time_s must be a positive number of seconds");
  }
  if (!(global_fraction > 0.0 && global_fraction <= 1.0)) {
    fail("global_fraction must be in (0, 1]");
  }
  if (!(local_initial_step > 0.0 && local_initial_step <= 0.5)) {
    fail("local_initial_step must be in (0, 0.5] (unit coordinates)");
  }
  if (!(local_xtol > 0.0) || !std::isfinite(local_xtol)) fail("local_xtol must be positive");
  if (!(strict_share >= 0.0 && strict_share < 1.0)) fail("strict_share must be in [0, 1)");
  if (strict_share > 0.0 && !(aggregate.allowed_regression > 0.0)) {
    fail("strict_share needs an allowed_regression above 0 (without one every phase is strict)");
  }
}

TuneSummary runTuner(const CostEvaluator& evaluator, const ParameterSpace& space,
                     const ParameterValues& initial, const TunerOptions& options, ThreadPool* pool,
                     const TuneHooks& hooks, const TuneResume& resume, ProcessGroup* group) {
  TuneRun run(evaluator, space, options, pool, hooks, resume,
              group != nullptr ? *group : ProcessGroup::serial());
  return run.run(initial);
}

}  // namespace flemc
