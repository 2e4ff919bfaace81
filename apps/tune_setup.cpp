#include "tune_setup.hpp"

namespace flemc::cli {

TunerOptions tunerOptions(const TuneConfig& t) {
  TunerOptions o;
  o.global_algorithm = t.algorithm;
  o.local_algorithm = t.local_algorithm;
  o.max_evaluations = static_cast<std::size_t>(t.max_evaluations);
  o.max_wall_time_s = t.max_wall_time_s;
  o.global_fraction = t.global_fraction;
  o.population = static_cast<unsigned>(t.population);
  o.local_initial_step = t.local_initial_step;
  o.local_xtol = t.local_xtol;
  o.seed = static_cast<unsigned long>(t.seed);
  o.aggregate = t.aggregation();
  o.strict_share = t.strict_share;
  return o;
}

std::vector<std::string> scenarioNames(const std::vector<Scenario>& scenarios) {
  std::vector<std::string> names;
  for (const auto& s : scenarios) names.push_back(s.name);
  return names;
}

std::vector<TuneSession> makeTuneSessions(const Config& config) {
  std::vector<TuneSession> sessions;
  for (const ControllerKind kind : config.tune.controllers) {
    TuneSession s;
    s.kind = kind;
    s.name = std::string(enumName(kind));
    s.design = makeTunableController(kind, config);
    sessions.push_back(std::move(s));
  }
  return sessions;
}

void prepareTuneSession(TuneSession& s, const Config& config, const FlatReference& reference,
                        const TunerOptions& options) {
  const TuneConfig& tune = config.tune;
  const auto& chosen =
      s.kind == ControllerKind::kFlEmc ? tune.parameters.fl_emc
      : s.kind == ControllerKind::kSe3 ? tune.parameters.se3
                                        : tune.parameters.indi;
  s.tuned = asUsageError("", [&] { return std::make_unique<TunedParameters>(*s.design, chosen); });
  const std::vector<Scenario> training = trainingScenarios(tune);
  const std::vector<Scenario> validation = validationScenarios(tune);
  s.training = asUsageError("tune.training: ", [&] {
    return std::make_unique<ClosedLoopCostEvaluator>(*s.design, *s.tuned, config.vehicle,
                                                     reference, training, tune.cost);
  });
  if (!validation.empty()) {
    s.validation = asUsageError("tune.validation: ", [&] {
      // Validation measures: every scenario is flown, whatever the linear check says.
      return std::make_unique<ClosedLoopCostEvaluator>(*s.design, *s.tuned, config.vehicle,
                                                       reference, validation, tune.cost,
                                                       LinearPreCheck::kFly);
    });
  }
  const std::vector<Scenario> gate = gateScenarios(tune);
  if (!gate.empty()) {
    s.gate = asUsageError("tune.gate_draws: ", [&] {
      return std::make_unique<ClosedLoopCostEvaluator>(*s.design, *s.tuned, config.vehicle, reference,
                                                       gate, tune.cost, LinearPreCheck::kFly);
    });
    s.gate_options.max_ratio = tune.gate_max_ratio;
  }
  s.report.controller = s.name;
  s.report.space = s.tuned->space();
  s.report.global_algorithm = options.global_algorithm;
  s.report.local_algorithm = options.local_algorithm;
  s.report.aggregate = options.aggregate;
  s.report.strict_share = options.strict_share;
  s.report.training_scenarios = scenarioNames(training);
  s.report.validation_scenarios = scenarioNames(validation);
}

void gateTuneSession(TuneSession& s, ThreadPool* pool, ProcessGroup* ranks) {
  if (!s.gate) return;
  s.report.gate = runSafetyGate(*s.gate, s.tuned->space(), s.tuned->initial(),
                                s.report.summary.best_parameters, s.gate_options, pool, ranks);
}

void validateTuneSession(TuneSession& s, const TunerOptions& options, ThreadPool* pool,
                         ProcessGroup* ranks) {
  if (!s.validation) return;
  s.report.validation_initial =
      evaluateCandidate(*s.validation, s.tuned->initial(), options.aggregate, pool, ranks);
  s.report.validation_tuned =
      evaluateCandidate(*s.validation, s.report.keptParameters(), options.aggregate, pool,
                        ranks, s.report.validation_initial->scenario_costs);
  // The per-scenario metrics are for the report, which only rank 0 writes.
  if (ranks != nullptr && !ranks->isRoot()) return;
  const auto before = s.validation->simulateAll(s.tuned->initial(), pool);
  const auto after = s.validation->simulateAll(s.report.keptParameters(), pool);
  for (std::size_t i = 0; i < before.size(); ++i) {
    s.report.validation_metrics.push_back(
        {s.report.validation_scenarios[i], before[i].metrics, after[i].metrics});
  }
}

TuneOutcome tuneOutcome(const std::vector<TuneSession>& sessions) {
  TuneOutcome out;
  for (const auto& s : sessions) {
    if (!s.started || s.report.summary.evaluations == 0) continue;
    out.designs.push_back({s.kind, s.tuned->fullValues(s.report.keptParameters())});
    out.reports.push_back(s.report);
  }
  return out;
}

}  // namespace flemc::cli
