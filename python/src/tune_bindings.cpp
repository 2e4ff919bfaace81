// flemc.tune: the tune: section's search, through the sessions `flemc tune` uses
// (apps/tune_setup.hpp), without its files; the summary as a dict, the gains as YAML text.
#include <Python.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "simulation_setup.hpp"
#include "tune_setup.hpp"

namespace flemc::python {
namespace {

py::dict namedValues(const ParameterSpace& space, const ParameterValues& values) {
  py::dict d;
  for (std::size_t i = 0; i < space.size(); ++i) d[py::str(space.spec(i).name)] = values.at(i);
  return d;
}

/// The evaluations as columns: evaluation, stage, each parameter, cost, best_cost, rejected.
py::dict historyDict(const ParameterSpace& space, const std::vector<EvaluationRecord>& history) {
  const auto n = static_cast<py::ssize_t>(history.size());
  py::array_t<double> cost(n), best(n);
  py::array_t<bool> rejected(n);
  py::list stages;
  std::vector<py::array_t<double>> parameters;
  for (std::size_t p = 0; p < space.size(); ++p) parameters.emplace_back(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const EvaluationRecord& r = history[static_cast<std::size_t>(i)];
    cost.mutable_at(i) = r.cost.cost;
    best.mutable_at(i) = r.best_cost;
    rejected.mutable_at(i) = r.cost.rejected;
    stages.append(std::string(toString(r.stage)));
    for (std::size_t p = 0; p < space.size(); ++p) parameters[p].mutable_at(i) = r.parameters[p];
  }
  py::dict d;
  d["stage"] = stages;
  for (std::size_t p = 0; p < space.size(); ++p) d[py::str(space.spec(p).name)] = parameters[p];
  d["cost"] = cost;
  d["best_cost"] = best;
  d["rejected"] = rejected;
  return d;
}

py::dict controllerDict(const cli::TuneSession& s) {
  const TuneSummary& sum = s.report.summary;
  py::dict d;
  d["initial_cost"] = sum.initial_cost.cost;
  d["tuned_cost"] = sum.best_cost.cost;
  d["evaluations"] = sum.evaluations;
  d["wall_time_s"] = sum.wall_time_s;
  d["stop_reason"] = std::string(toString(sum.stop_reason));
  d["initial_parameters"] = namedValues(s.tuned->space(), sum.initial_parameters);
  d["tuned_parameters"] = namedValues(s.tuned->space(), sum.best_parameters);
  // What gains_yaml holds: the safety gate's design, else the search's best.
  d["kept_parameters"] = namedValues(s.tuned->space(), s.report.keptParameters());
  d["gate_step"] = valueOrNone(s.report.gate.has_value(), s.report.gate ? s.report.gate->step : 0.0);
  const auto& initial = s.report.validation_initial;
  const auto& tuned = s.report.validation_tuned;
  d["validation_initial_cost"] = valueOrNone(initial.has_value(), initial ? initial->cost : 0.0);
  d["validation_tuned_cost"] = valueOrNone(tuned.has_value(), tuned ? tuned->cost : 0.0);
  d["history"] = historyDict(s.tuned->space(), sum.history);
  return d;
}

py::dict tune(const PyConfig& c, std::optional<int> max_evaluations, std::optional<int> threads,
              const py::object& progress) {
  Config config = c.config;
  if (max_evaluations) config.tune.max_evaluations = *max_evaluations;
  validateConfig(config);  // the overrides obey the reader's rules
  const TuneConfig& tune = config.tune;
  if (tune.training.empty()) {
    throw std::invalid_argument("tune.training: the training scenario list is empty (name at "
                                "least one scenario)");
  }
  std::vector<cli::TuneSession> sessions = cli::makeTuneSessions(config);
  const TunerOptions options = cli::tunerOptions(tune);
  options.validate();
  const std::unique_ptr<FlatReference> reference =
      withoutGil([&] { return cli::makeSimulationReference(config, c.base_dir); });
  for (auto& s : sessions) cli::prepareTuneSession(s, config, *reference, options);
  if (threads && *threads < 0) throw std::invalid_argument("threads: must be >= 0 (0: all cores)");
  ThreadPool pool(static_cast<std::size_t>(threads.value_or(tune.threads)));

  for (auto& s : sessions) {
    s.started = true;
    TuneHooks hooks;
    hooks.on_evaluation = [&](const EvaluationRecord& /*record*/, const TuneProgress& p) {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C stops the run
      if (!progress.is_none()) {
        progress(s.name, p.evaluations, p.max_evaluations, p.best_cost, p.elapsed_s);
      }
    };
    withoutGil([&] {
      s.report.summary =
          runTuner(*s.training, s.tuned->space(), s.tuned->initial(), options, &pool, hooks);
      cli::gateTuneSession(s, &pool, nullptr);
      cli::validateTuneSession(s, options, &pool);
    });
    s.finished = true;
  }
  const cli::TuneOutcome outcome = cli::tuneOutcome(sessions);
  py::dict controllers;
  for (const auto& s : sessions) controllers[py::str(s.name)] = controllerDict(s);
  py::dict out;
  out["controllers"] = controllers;
  out["gains_yaml"] = tunedControllerYaml(config, outcome.designs);
  out["summary_yaml"] = formatTuneSummaryYaml(outcome.reports, TuneRunStatus::kFinished);
  return out;
}

}  // namespace

void bindTune(py::module_& m) {
  m.def("tune", &tune, py::arg("config"), py::arg("max_evaluations") = py::none(),
        py::arg("threads") = py::none(), py::arg("progress") = py::none(),
        "tune(config, max_evaluations=None, threads=None, progress=None) -> dict\n\n"
        "Tunes the controllers of the config's tune: section against the simulated closed "
        "loop, as `flemc tune` does (an NLopt global stage, then a local polish; deterministic "
        "for a given config), without writing files.\n\n"
        "max_evaluations: per controller, replaces tune.max_evaluations; threads: for the "
        "scenarios of a candidate, replaces tune.threads (0 = all cores). progress: called "
        "after every evaluation as progress(controller, evaluations, max_evaluations, "
        "best_cost, elapsed_s [s]). Releases the GIL; Ctrl-C stops the run "
        "(KeyboardInterrupt).\n\n"
        "Returns {'gains_yaml': the tuned controller: section (what gains.yaml holds; "
        "flemc.simulate(config, gains=...) flies it), 'summary_yaml': summary.yaml's text, "
        "'controllers': {name: {initial_cost, tuned_cost, evaluations, wall_time_s [s], "
        "stop_reason, initial_parameters, tuned_parameters (name -> value, each in its own "
        "unit: see `flemc tune --list-parameters`), kept_parameters (the design gains_yaml "
        "holds: the safety gate's with tune.gate_draws, else tuned_parameters), gate_step "
        "(the share of the way from the initial design the gate kept; None without a gate), "
        "validation_initial_cost, "
        "validation_tuned_cost (None without validation scenarios), history (arrays per "
        "evaluation: stage, each parameter, cost, best_cost, rejected)}}}.");
}

}  // namespace flemc::python
