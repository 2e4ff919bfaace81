#include "flemc/tune/closed_loop_cost.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "flemc/sim/scenario_reference.hpp"
#include "flemc/tune/thread_pool.hpp"

namespace flemc {

double runCost(const SimulationMetrics& m, double planned_duration_s, const TuneCostConfig& w) {
  const double performance =
      w.position_per_m * m.rms_position_error_m + w.yaw_per_rad * m.rms_yaw_error_rad +
      w.effort_per_Nm * m.rms_torque_Nm + w.saturation * m.saturation_fraction;
  if (!m.diverged && std::isfinite(performance)) return performance;
  double missed = 1.0;  // share of the planned run it did not fly
  if (m.diverged && planned_duration_s > 0.0 && std::isfinite(m.diverged_at_s)) {
    missed = std::clamp(1.0 - m.diverged_at_s / planned_duration_s, 0.0, 1.0);
  }
  return w.divergence + w.divergence_slope * missed;
}

double unstableDesignCost(double spectral_radius, const TuneCostConfig& w) {
  const double excess =
      std::isfinite(spectral_radius) ? std::clamp(spectral_radius - 1.0, 0.0, 1.0) : 1.0;
  return w.divergence + w.divergence_slope * (1.0 + excess);
}

ClosedLoopCostEvaluator::ClosedLoopCostEvaluator(
    const TunableController& design, const TunedParameters& tuned, const Vehicle& vehicle,
    const FlatReference& reference, std::vector<Scenario> scenarios, const TuneCostConfig& weights,
    LinearPreCheck pre_check)
    : design_(design),
      tuned_(tuned),
      vehicle_(vehicle),
      reference_(reference),
      scenarios_(std::move(scenarios)),
      weights_(weights),
      pre_check_(pre_check) {
  if (scenarios_.empty()) throw std::invalid_argument("the scenario list is empty");
  for (const auto& s : scenarios_) s.validate();
  checkEveryBoundBuilds();
}

void ClosedLoopCostEvaluator::checkEveryBoundBuilds() const {
  const ParameterSpace& space = tuned_.space();
  for (std::size_t i = 0; i < space.size(); ++i) {
    const ParameterSpec& spec = space.spec(i);
    for (const auto& [side, bound] : {std::pair{"lower", spec.lower}, {"upper", spec.upper}}) {
      ParameterValues at = tuned_.initial();
      at[i] = bound;
      const std::vector<double> full = tuned_.fullValues(at);
      std::vector<double> rates_built;
      for (const Scenario& s : scenarios_) {
        if (std::find(rates_built.begin(), rates_built.end(), s.controller_rate_hz) !=
            rates_built.end()) {
          continue;
        }
        rates_built.push_back(s.controller_rate_hz);
        try {
          (void)design_.make(full, s);
        } catch (const std::exception& e) {
          std::ostringstream m;
          m << "tune.parameters." << design_.name() << ": '" << spec.name << "' at its " << side
            << " bound " << bound << " builds no controller at scenario '" << s.name << "' ("
            << s.controller_rate_hz << " Hz): " << e.what();
          throw std::invalid_argument(m.str());
        }
      }
    }
  }
}

std::optional<double> ClosedLoopCostEvaluator::rejectionCost(const ParameterValues& c) const {
  if (pre_check_ == LinearPreCheck::kFly) return std::nullopt;
  const std::vector<double> full = tuned_.fullValues(c);
  // The worst scenario decides (rates and sensors differ between scenarios).
  std::optional<double> worst;
  for (const auto& s : scenarios_) {
    const auto rho = design_.linearSpectralRadius(full, s);
    if (rho && (!worst || !(*rho <= *worst))) worst = rho;  // a NaN radius wins (unstable)
  }
  if (worst && !(*worst < 1.0)) return unstableDesignCost(*worst, weights_);
  return std::nullopt;
}

SimulationResult ClosedLoopCostEvaluator::simulate(const ParameterValues& c,
                                                   std::size_t scenario) const {
  const std::vector<double> full = tuned_.fullValues(c);
  const Scenario& s = scenarios_.at(scenario);
  const auto controller = design_.make(full, s);
  ClosedLoopSimulator simulator(vehicle_, s);
  const ScenarioReference flown(s, reference_);  // a drawn scenario may replace the reference
  return simulator.run(*controller, flown.get());
}

std::vector<SimulationResult> ClosedLoopCostEvaluator::simulateAll(const ParameterValues& c,
                                                                   ThreadPool* pool) const {
  std::vector<SimulationResult> results(scenarios_.size());
  parallelForOrSerial(pool, results.size(), [&](std::size_t i) { results[i] = simulate(c, i); });
  return results;
}

double ClosedLoopCostEvaluator::scenarioCost(const ParameterValues& c, std::size_t scenario) const {
  const Scenario& s = scenarios_.at(scenario);
  const double planned_s = s.duration_s > 0.0 ? s.duration_s : reference_.duration_s();
  return runCost(simulate(c, scenario).metrics, planned_s, weights_);
}

}  // namespace flemc
