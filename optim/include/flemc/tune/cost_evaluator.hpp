#pragma once
// What the tuner minimises, independent of any controller: a candidate (parameter values) is
// scored on a fixed list of scenarios, each giving a finite cost; the scenario costs are then
// aggregated (mean or max). Each scenario's random numbers are fixed by the scenario itself
// (common random numbers), so the cost is a deterministic function of the candidate.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/config/tune.hpp"  // CostAggregate
#include "flemc/tune/parameter_space.hpp"

namespace flemc {

class ProcessGroup;
class ThreadPool;

class CostEvaluator {
 public:
  virtual ~CostEvaluator() = default;
  virtual std::size_t scenarioCount() const = 0;
  virtual std::string scenarioName(std::size_t scenario) const = 0;
  /// A cheap check before any scenario runs: returns a finite penalty cost when the candidate is
  /// rejected outright (every scenario then gets this cost), nothing when it must be simulated.
  virtual std::optional<double> rejectionCost(const ParameterValues& /*candidate*/) const {
    return std::nullopt;
  }
  /// Cost of one scenario: finite, deterministic in (candidate, scenario), and safe to call
  /// concurrently from several threads for different scenarios.
  virtual double scenarioCost(const ParameterValues& candidate, std::size_t scenario) const = 0;
};

/// "mean", "max", "cvar" or "quantile"; throws std::invalid_argument otherwise.
CostAggregate parseCostAggregate(std::string_view word);
std::string_view toString(CostAggregate aggregate);

struct CandidateCost {
  std::vector<double> scenario_costs;  ///< one per scenario, in the evaluator's order
  double cost = 0.0;                   ///< aggregate of scenario_costs
  bool rejected = false;               ///< rejected by the pre-check (no scenario simulated)
};

/// Aggregates in index order (the same floating-point sum whatever produced the values). CVaR
/// averages the ceil(share n) largest costs; the quantile interpolates as numpy's default.
/// With `relative_to_initial`, `initial_costs` (the initial design's costs on the same scenarios,
/// all positive) divide the costs first; empty: `scenario_costs` are the initial design's own,
/// and every ratio is 1. Throws std::invalid_argument on a size mismatch or a non-positive
/// initial cost (nothing to compare against).
double aggregateCosts(const std::vector<double>& scenario_costs, const CostAggregation& aggregate,
                      std::span<const double> initial_costs = {});

/// Scores one candidate: the pre-check, then every scenario on the pool (or serially when pool
/// is null), then the aggregate. With a distributed group (collective: every rank calls it with
/// the same candidate) each rank flies its block of the scenarios on its pool and every rank
/// gets all costs, in scenario order, before the same aggregate: the result is bit-identical
/// for any rank count. Throws std::logic_error naming the scenario if the evaluator breaks its
/// contract (a non-finite cost), and rethrows what a scenario throws.
/// `initial_costs`: as for aggregateCosts (used only with `relative_to_initial`).
CandidateCost evaluateCandidate(const CostEvaluator& evaluator, const ParameterValues& candidate,
                                const CostAggregation& aggregate, ThreadPool* pool,
                                ProcessGroup* group = nullptr,
                                std::span<const double> initial_costs = {});

}  // namespace flemc
