#pragma once
// The flemc tuning cost: a candidate design is flown through every scenario of a list in the
// closed-loop simulator, each run scored from its metrics (TuneCostConfig). Each scenario
// carries its own seed, so every candidate meets the same noise and wind (common random
// numbers) and the cost is a deterministic function of the candidate.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "flemc/config/tune.hpp"
#include "flemc/control/controller.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/scenario.hpp"
#include "flemc/tune/cost_evaluator.hpp"
#include "flemc/tune/tunable_controller.hpp"

namespace flemc {

/// Cost of one run (always finite). Not diverged: the weighted sum of RMS position error, RMS
/// yaw error, RMS torque and saturated fraction. Diverged at t of a planned duration T:
/// divergence + divergence_slope * (1 - t/T), so an earlier divergence costs more. A metric that
/// is not finite counts as a divergence at t = 0.
double runCost(const SimulationMetrics& metrics, double planned_duration_s,
               const TuneCostConfig& weights);

/// Cost given to a candidate whose linearised loop is unstable (spectral radius rho >= 1),
/// without simulating: above every diverged run and growing with rho (a slope back toward
/// stability): divergence + divergence_slope * (1 + min(rho - 1, 1)).
double unstableDesignCost(double spectral_radius, const TuneCostConfig& weights);

/// Whether a candidate the design's linear check finds unstable is scored without flying
/// (training: it saves the runs and gives the optimiser a slope back to stability) or flown like
/// any other (validation: it measures what the design does, it does not screen it).
enum class LinearPreCheck { kReject, kFly };

class ClosedLoopCostEvaluator final : public CostEvaluator {
 public:
  /// design, tuned and reference must outlive the evaluator. Scenarios are validated here
  /// (ConfigError naming the key) and must be non-empty (std::invalid_argument).
  ClosedLoopCostEvaluator(const TunableController& design, const TunedParameters& tuned,
                          const Vehicle& vehicle, const FlatReference& reference,
                          std::vector<Scenario> scenarios, const TuneCostConfig& weights,
                          LinearPreCheck pre_check = LinearPreCheck::kReject);

  std::size_t scenarioCount() const override { return scenarios_.size(); }
  std::string scenarioName(std::size_t i) const override { return scenarios_.at(i).name; }
  /// With LinearPreCheck::kReject: rejects when the design's linear check finds any scenario
  /// unstable (the worst radius sets the cost, unstableDesignCost); kFly: never.
  std::optional<double> rejectionCost(const ParameterValues& candidate) const override;
  double scenarioCost(const ParameterValues& candidate, std::size_t scenario) const override;

  /// The full simulation result of one scenario (for reports and tests).
  SimulationResult simulate(const ParameterValues& candidate, std::size_t scenario) const;
  /// Every scenario's result, on the pool (serially when null), in scenario order.
  std::vector<SimulationResult> simulateAll(const ParameterValues& candidate,
                                            ThreadPool* pool) const;
  const std::vector<Scenario>& scenarios() const { return scenarios_; }

 private:
  /// Every searched number at each of its bounds (the others at their start) builds the
  /// controller at each scenario's rate: a bound the design refuses there (a latency beyond
  /// what it compensates at that rate) is named before the first evaluation instead of stopping
  /// the tune midway. Throws std::invalid_argument naming the parameter, bound and scenario.
  void checkEveryBoundBuilds() const;

  const TunableController& design_;
  const TunedParameters& tuned_;
  Vehicle vehicle_;
  const FlatReference& reference_;
  std::vector<Scenario> scenarios_;
  TuneCostConfig weights_;
  LinearPreCheck pre_check_;
};

}  // namespace flemc
