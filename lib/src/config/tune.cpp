#include "flemc/config/tune.hpp"

#include <string>

#include "flemc/sim/random.hpp"

namespace flemc {

void TuneParameterConfig::check(const CheckContext& c) const {
  c.require(lower < upper, "upper",
            "parameter '" + name + "': upper bound " + formatConfigNumber(upper) +
                " must be above the lower bound " + formatConfigNumber(lower));
  c.require(scale != ParameterScale::kLog || lower > 0.0, "lower",
            "parameter '" + name + "': a log-scale parameter needs a positive lower bound, got " +
                formatConfigNumber(lower) + " (use scale: linear)");
  c.require(!initial || (*initial >= lower && *initial <= upper), "initial",
            "parameter '" + name + "': initial value " +
                (initial ? formatConfigNumber(*initial) : std::string()) +
                " is outside the bounds [" + formatConfigNumber(lower) + ", " +
                formatConfigNumber(upper) + "]");
}

namespace {

template <class T, class NameOf>
void requireUniqueNames(const CheckContext& c, const std::vector<T>& list, std::string_view key,
                        NameOf nameOf, std::string_view what) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      c.require(nameOf(list[i]) != nameOf(list[j]), elementKeyPath(key, i) + ".name",
                std::string(what) + " '" + nameOf(list[i]) + "' is listed twice");
    }
  }
}

}  // namespace

void TuneParameterSets::check(const CheckContext& c) const {
  const auto name = [](const TuneParameterConfig& p) { return p.name; };
  requireUniqueNames(c, fl_emc, "fl_emc", name, "parameter");
  requireUniqueNames(c, se3, "se3", name, "parameter");
  requireUniqueNames(c, indi, "indi", name, "parameter");
}

void TuneConfig::check(const CheckContext& c) const {
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      c.require(controllers[i] != controllers[j], elementKeyPath("controllers", i),
                "controller '" + std::string(enumName(controllers[i])) + "' is listed twice");
    }
  }
  const auto name = [](const Scenario& s) { return s.name; };
  requireUniqueNames(c, training, "training", name, "scenario");
  requireUniqueNames(c, validation, "validation", name, "scenario");
  // Ratios need a positive initial cost on every scenario: some weight on what a flight that
  // holds does (a divergence alone costs something, a held flight then nothing).
  c.require(!relative_to_initial || cost.position_per_m > 0.0 || cost.yaw_per_rad > 0.0 ||
                cost.effort_per_Nm > 0.0,
            "relative_to_initial",
            "needs a positive cost.position, cost.yaw or cost.effort weight (with only "
            "saturation and divergence weighted a flight that holds costs 0: no ratio exists)");
  c.require(allowed_regression == 0.0 || (aggregate == CostAggregate::kMax && relative_to_initial),
            "allowed_regression",
            "bounds the largest cost ratio to the initial design: it needs aggregate: max and "
            "relative_to_initial: true");
  c.require(strict_share == 0.0 || allowed_regression > 0.0, "strict_share",
            "needs allowed_regression above 0 (without it every evaluation is strict already)");
  c.require(gate_draws == 0 || draws > 0, "gate_draws",
            "the safety gate draws from the uncertainty distribution of robust tuning: it needs "
            "draws above 0");
  if (draws == 0) return;
  c.require(!training.empty(), "training", "robust tuning (draws > 0) needs a training scenario to draw on");
  for (std::size_t i = 0; i < validation.size(); ++i) {
    for (std::string_view prefix : {kHeldOutDrawPrefix, kShiftedDrawPrefix})
      c.require(validation[i].name.rfind(prefix, 0) != 0, elementKeyPath("validation", i) + ".name",
                "names starting with '" + std::string(prefix) +
                    "' are the robust validation draws'; rename the scenario");
  }
}

namespace {

/// Seeds of the four sets of draws, apart from each other.
enum class DrawSet : std::uint64_t { kTraining = 0, kHeldOut = 1, kShifted = 2, kGate = 3 };

std::vector<Scenario> drawSet(const ScenarioDistribution& distribution,
                              const std::vector<Scenario>& bases, std::uint64_t seed, DrawSet set,
                              int count, std::string_view prefix) {
  std::vector<Scenario> out;
  const std::uint64_t set_seed = deriveSeed(seed, static_cast<std::uint64_t>(set));
  for (int k = 0; k < count; ++k) {
    Scenario s = distribution.draw(bases[static_cast<std::size_t>(k) % bases.size()], set_seed,
                                   static_cast<std::uint64_t>(k));
    s.name = std::string(prefix) + std::to_string(k);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

std::vector<Scenario> trainingScenarios(const TuneConfig& tune) {
  if (tune.draws == 0 || tune.training.empty()) return tune.training;
  return drawSet(tune.uncertainty, tune.training, tune.draw_seed, DrawSet::kTraining, tune.draws,
                 kTrainingDrawPrefix);
}

std::vector<Scenario> validationScenarios(const TuneConfig& tune) {
  std::vector<Scenario> out = tune.validation;
  if (tune.draws == 0 || tune.training.empty()) return out;
  const std::vector<Scenario>& bases = tune.validation.empty() ? tune.training : tune.validation;
  const int count = tune.validationDraws();
  for (Scenario& s : drawSet(tune.uncertainty, bases, tune.draw_seed, DrawSet::kHeldOut, count,
                             kHeldOutDrawPrefix))
    out.push_back(std::move(s));
  if (tune.shift_widening > 1.0) {
    for (Scenario& s : drawSet(tune.uncertainty.widened(tune.shift_widening), bases,
                               tune.draw_seed, DrawSet::kShifted, count, kShiftedDrawPrefix))
      out.push_back(std::move(s));
  }
  return out;
}

std::vector<Scenario> gateScenarios(const TuneConfig& tune) {
  if (tune.gate_draws == 0 || tune.training.empty()) return {};
  return drawSet(tune.uncertainty, tune.training, tune.draw_seed, DrawSet::kGate, tune.gate_draws,
                 kGateDrawPrefix);
}

}  // namespace flemc
