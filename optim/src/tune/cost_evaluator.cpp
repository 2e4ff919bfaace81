#include "flemc/tune/cost_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "flemc/sim/run_statistics.hpp"
#include "flemc/tune/process_group.hpp"
#include "flemc/tune/thread_pool.hpp"

namespace flemc {

CostAggregate parseCostAggregate(std::string_view word) {
  if (const auto aggregate = enumFromName<CostAggregate>(word)) return *aggregate;
  throw std::invalid_argument("unknown aggregate '" + std::string(word) + "' (expected " +
                              enumChoices<CostAggregate>() + ")");
}

std::string_view toString(CostAggregate aggregate) { return enumName(aggregate); }

namespace {

/// cost_i / initial_i; the initial design's own costs (initial_costs empty) give exactly 1 each.
std::vector<double> relativeCosts(const std::vector<double>& scenario_costs,
                                  std::span<const double> initial_costs) {
  if (initial_costs.empty()) return std::vector<double>(scenario_costs.size(), 1.0);
  if (initial_costs.size() != scenario_costs.size()) {
    throw std::invalid_argument("relative_to_initial: " + std::to_string(scenario_costs.size()) +
                                " scenario costs against " + std::to_string(initial_costs.size()) +
                                " initial ones");
  }
  std::vector<double> ratios(scenario_costs.size());
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    if (!(initial_costs[i] > 0.0)) {
      throw std::invalid_argument("relative_to_initial: the initial design costs " +
                                  std::to_string(initial_costs[i]) + " on scenario " +
                                  std::to_string(i) + ", nothing to compare against");
    }
    ratios[i] = scenario_costs[i] / initial_costs[i];
  }
  return ratios;
}

/// In index order: the same floating-point sum whatever produced the values.
double meanOf(const std::vector<double>& costs) {
  double sum = 0.0;
  for (const double c : costs) sum += c;
  return sum / static_cast<double>(costs.size());
}

}  // namespace

double aggregateCosts(const std::vector<double>& given_costs, const CostAggregation& aggregate,
                      std::span<const double> initial_costs) {
  if (given_costs.empty()) throw std::invalid_argument("no scenario costs to aggregate");
  const std::vector<double> ratios = aggregate.relative_to_initial
                                         ? relativeCosts(given_costs, initial_costs)
                                         : std::vector<double>{};
  const std::vector<double>& scenario_costs = aggregate.relative_to_initial ? ratios : given_costs;
  switch (aggregate.kind) {
    case CostAggregate::kMax: {
      const double largest = *std::max_element(scenario_costs.begin(), scenario_costs.end());
      if (!(aggregate.relative_to_initial && aggregate.allowed_regression > 0.0)) return largest;
      const double excess = std::max(0.0, largest - (1.0 + aggregate.allowed_regression));
      return meanOf(scenario_costs) + kRegressionPenaltyPerUnit * excess;
    }
    case CostAggregate::kCvar:
      return worstShareMean(scenario_costs, aggregate.cvar_share);
    case CostAggregate::kQuantile: {
      std::vector<double> sorted = scenario_costs;
      std::sort(sorted.begin(), sorted.end());
      return sortedQuantile(sorted, aggregate.quantile_level);
    }
    case CostAggregate::kMean:
      break;
  }
  return meanOf(scenario_costs);
}

CandidateCost evaluateCandidate(const CostEvaluator& evaluator, const ParameterValues& candidate,
                                const CostAggregation& aggregate, ThreadPool* pool,
                                ProcessGroup* group, std::span<const double> initial_costs) {
  const std::size_t n = evaluator.scenarioCount();
  if (n == 0) throw std::invalid_argument("the cost evaluator has no scenarios");
  CandidateCost out;
  if (const auto penalty = evaluator.rejectionCost(candidate)) {
    if (!std::isfinite(*penalty)) {
      throw std::logic_error("the pre-check returned a non-finite rejection cost");
    }
    out.scenario_costs.assign(n, *penalty);
    out.rejected = true;
  } else {
    // The pre-check is deterministic in the candidate, so every rank takes this branch alike.
    ProcessGroup& ranks = group != nullptr ? *group : ProcessGroup::serial();
    out.scenario_costs = ranks.computeIndexed<double>(
        n, [&](IndexRange mine, std::span<double> costs) {
          parallelForOrSerial(pool, mine.size(), [&](std::size_t k) {
            costs[k] = evaluator.scenarioCost(candidate, mine.begin + k);
          });
        });
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(out.scenario_costs[i])) {
        throw std::logic_error("scenario '" + evaluator.scenarioName(i) +
                               "' returned a non-finite cost");
      }
    }
  }
  out.cost = aggregateCosts(out.scenario_costs, aggregate, initial_costs);
  return out;
}

}  // namespace flemc
