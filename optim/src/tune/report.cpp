#include "flemc/tune/report.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "flemc/config/tune.hpp"
#include "flemc/schema/rules.hpp"
#include "flemc/sim/run_statistics.hpp"
#include "flemc/tune/text_io.hpp"

namespace flemc {

std::string_view toString(TuneRunStatus status) {
  switch (status) {
    case TuneRunStatus::kRunning:
      return "running";
    case TuneRunStatus::kFinished:
      return "finished";
    case TuneRunStatus::kInterrupted:
      return "interrupted";
    case TuneRunStatus::kStoppedByWallTime:
      return "stopped_by_wall_time";
  }
  return "?";
}

namespace {

void emitNumber(YAML::Emitter& out, std::string_view key, double value) {
  out << YAML::Key << std::string(key) << YAML::Value << formatConfigNumber(value);
}

void emitParameters(YAML::Emitter& out, const ParameterSpace& space, const ParameterValues& v) {
  out << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
  for (std::size_t i = 0; i < space.size() && i < v.size(); ++i) {
    emitNumber(out, space.spec(i).name, v[i]);
  }
  out << YAML::EndMap;
}

void emitScenarioCosts(YAML::Emitter& out, std::string_view key,
                       const std::vector<std::string>& names, const CandidateCost& initial,
                       const CandidateCost& tuned) {
  out << YAML::Key << std::string(key) << YAML::Value << YAML::BeginMap;
  for (std::size_t i = 0; i < names.size(); ++i) {
    out << YAML::Key << names[i] << YAML::Value << YAML::Flow << YAML::BeginMap;
    emitNumber(out, "initial", initial.scenario_costs.at(i));
    emitNumber(out, "tuned", tuned.scenario_costs.at(i));
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

void emitStage(YAML::Emitter& out, std::string_view key, std::string_view algorithm,
               const StageOutcome& stage) {
  out << YAML::Key << std::string(key) << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "algorithm" << YAML::Value << std::string(algorithm);
  out << YAML::Key << "ran" << YAML::Value << stage.ran;
  if (stage.ran) {
    out << YAML::Key << "nlopt_result" << YAML::Value << stage.nlopt_result;
    out << YAML::Key << "nlopt_result_name" << YAML::Value << stage.nlopt_result_name;
    out << YAML::Key << "evaluations" << YAML::Value << stage.evaluations;
  }
  out << YAML::EndMap;
}

void emitMetrics(YAML::Emitter& out, const std::vector<ScenarioComparison>& rows) {
  out << YAML::Key << "validation_metrics" << YAML::Value << YAML::BeginMap;
  for (const auto& r : rows) {
    out << YAML::Key << r.scenario << YAML::Value << YAML::BeginMap;
    const auto pair = [&](std::string_view key, double initial, double tuned) {
      out << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginMap;
      emitNumber(out, "initial", initial);
      emitNumber(out, "tuned", tuned);
      out << YAML::EndMap;
    };
    pair("rms_position_error_m", r.initial.rms_position_error_m, r.tuned.rms_position_error_m);
    pair("max_position_error_m", r.initial.max_position_error_m, r.tuned.max_position_error_m);
    pair("rms_yaw_error_rad", r.initial.rms_yaw_error_rad, r.tuned.rms_yaw_error_rad);
    pair("saturation_fraction", r.initial.saturation_fraction, r.tuned.saturation_fraction);
    pair("rms_torque_Nm", r.initial.rms_torque_Nm, r.tuned.rms_torque_Nm);
    out << YAML::Key << "diverged" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "initial" << YAML::Value << r.initial.diverged;
    out << YAML::Key << "tuned" << YAML::Value << r.tuned.diverged;
    out << YAML::EndMap;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

double ratio(double tuned, double initial) { return initial > 0.0 ? tuned / initial : 0.0; }

void emitValidationSets(YAML::Emitter& out, const std::vector<ValidationSetSummary>& sets) {
  out << YAML::Key << "validation_sets" << YAML::Value << YAML::BeginMap;
  for (const auto& v : sets) {
    out << YAML::Key << v.set << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "scenarios" << YAML::Value << v.scenarios;
    const auto pair = [&](std::string_view key, double initial, double tuned) {
      out << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginMap;
      emitNumber(out, "initial", initial);
      emitNumber(out, "tuned", tuned);
      out << YAML::EndMap;
    };
    out << YAML::Key << "diverged" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "initial" << YAML::Value << v.initial_diverged;
    out << YAML::Key << "tuned" << YAML::Value << v.tuned_diverged;
    out << YAML::Key << "tuned_where_initial_held" << YAML::Value
        << v.tuned_diverged_where_initial_held;
    out << YAML::EndMap;
    pair("mean_rms_position_m", v.initial_mean_rms_m, v.tuned_mean_rms_m);
    pair("cvar_rms_position_m", v.initial_cvar_rms_m, v.tuned_cvar_rms_m);
    pair("worst_rms_position_m", v.initial_worst_rms_m, v.tuned_worst_rms_m);
    emitNumber(out, "mean_rms_ratio", v.mean_rms_ratio);
    emitNumber(out, "worst_rms_ratio", v.worst_rms_ratio);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

void emitSafetyGate(YAML::Emitter& out, const ParameterSpace& space, const SafetyGateOutcome& g) {
  out << YAML::Key << "safety_gate" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "draws" << YAML::Value << g.draws;
  emitNumber(out, "max_ratio", g.max_ratio);
  out << YAML::Key << "initial_diverged" << YAML::Value << g.initial_diverged;
  out << YAML::Key << "checks" << YAML::Value << YAML::BeginSeq;
  for (const GateCheck& c : g.checks) {
    out << YAML::Flow << YAML::BeginMap;
    emitNumber(out, "step", c.step);
    out << YAML::Key << "diverged" << YAML::Value << c.diverged;
    out << YAML::Key << "above_ratio" << YAML::Value << c.above_ratio;
    emitNumber(out, "mean_ratio", c.mean_ratio);
    emitNumber(out, "worst_ratio", c.worst_ratio);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  emitNumber(out, "step_kept", g.step);
  out << YAML::Key << "kept" << YAML::Value << YAML::BeginMap;
  emitParameters(out, space, g.parameters);
  out << YAML::EndMap;
  out << YAML::EndMap;
}

std::string_view setOf(const std::string& name) {
  if (name.rfind(kHeldOutDrawPrefix, 0) == 0) return "heldout";
  if (name.rfind(kShiftedDrawPrefix, 0) == 0) return "shifted";
  return "written";
}

}  // namespace

std::vector<ValidationSetSummary> summarizeValidationSets(
    const std::vector<ScenarioComparison>& rows, double cvar_share) {
  std::vector<ValidationSetSummary> out;
  for (std::string_view set : {"written", "heldout", "shifted"}) {
    ValidationSetSummary v;
    v.set = std::string(set);
    std::vector<double> initial_rms, tuned_rms;
    double ratio_sum = 0.0;
    int both = 0;
    for (const auto& r : rows) {
      if (setOf(r.scenario) != set) continue;
      ++v.scenarios;
      if (r.initial.diverged) ++v.initial_diverged;
      else initial_rms.push_back(r.initial.rms_position_error_m);
      if (r.tuned.diverged) {
        ++v.tuned_diverged;
        if (!r.initial.diverged) ++v.tuned_diverged_where_initial_held;
      } else {
        tuned_rms.push_back(r.tuned.rms_position_error_m);
      }
      if (!r.initial.diverged && !r.tuned.diverged && r.initial.rms_position_error_m > 0.0) {
        const double q = r.tuned.rms_position_error_m / r.initial.rms_position_error_m;
        ratio_sum += q;
        v.worst_rms_ratio = std::max(v.worst_rms_ratio, q);
        ++both;
      }
    }
    if (v.scenarios == 0) continue;
    const auto mean = [](const std::vector<double>& x) {
      double s = 0.0;
      for (double e : x) s += e;
      return x.empty() ? 0.0 : s / static_cast<double>(x.size());
    };
    v.initial_mean_rms_m = mean(initial_rms);
    v.tuned_mean_rms_m = mean(tuned_rms);
    v.initial_cvar_rms_m = worstShareMean(initial_rms, cvar_share);
    v.tuned_cvar_rms_m = worstShareMean(tuned_rms, cvar_share);
    v.initial_worst_rms_m =
        initial_rms.empty() ? 0.0 : *std::max_element(initial_rms.begin(), initial_rms.end());
    v.tuned_worst_rms_m =
        tuned_rms.empty() ? 0.0 : *std::max_element(tuned_rms.begin(), tuned_rms.end());
    v.mean_rms_ratio = both > 0 ? ratio_sum / both : 0.0;
    out.push_back(std::move(v));
  }
  return out;
}

std::string formatTuneSummaryYaml(const std::vector<ControllerTuneReport>& reports,
                                  TuneRunStatus status) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "status" << YAML::Value << std::string(toString(status));
  out << YAML::Key << "controllers" << YAML::Value << YAML::BeginMap;
  for (const auto& r : reports) {
    const auto& s = r.summary;
    out << YAML::Key << r.controller << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "stop_reason" << YAML::Value << std::string(toString(s.stop_reason));
    out << YAML::Key << "evaluations" << YAML::Value << s.evaluations;
    out << YAML::Key << "replayed_evaluations" << YAML::Value << s.replayed_evaluations;
    emitNumber(out, "wall_time_s", s.wall_time_s);
    out << YAML::Key << "aggregate" << YAML::Value << std::string(toString(r.aggregate.kind));
    if (r.aggregate.kind == CostAggregate::kCvar) emitNumber(out, "cvar_share", r.aggregate.cvar_share);
    if (r.aggregate.kind == CostAggregate::kQuantile)
      emitNumber(out, "quantile_level", r.aggregate.quantile_level);
    if (r.aggregate.relative_to_initial) {
      out << YAML::Key << "relative_to_initial" << YAML::Value << true;
    }
    if (r.aggregate.allowed_regression > 0.0) {
      emitNumber(out, "allowed_regression", r.aggregate.allowed_regression);
    }
    if (r.strict_share > 0.0) {
      emitNumber(out, "strict_share", r.strict_share);
      emitStage(out, "strict_global", toString(r.global_algorithm), s.strict_global);
      emitStage(out, "strict_local", toString(r.local_algorithm), s.strict_local);
    }
    emitStage(out, "global", toString(r.global_algorithm), s.global);
    emitStage(out, "local", toString(r.local_algorithm), s.local);

    const bool has_validation = r.validation_initial && r.validation_tuned;
    out << YAML::Key << "initial" << YAML::Value << YAML::BeginMap;
    emitParameters(out, r.space, s.initial_parameters);
    emitNumber(out, "training_cost", s.initial_cost.cost);
    if (has_validation) emitNumber(out, "validation_cost", r.validation_initial->cost);
    out << YAML::EndMap;

    out << YAML::Key << "tuned" << YAML::Value << YAML::BeginMap;
    emitParameters(out, r.space, s.best_parameters);
    out << YAML::Key << "best_evaluation" << YAML::Value << s.best_evaluation;
    emitNumber(out, "training_cost", s.best_cost.cost);
    if (has_validation) emitNumber(out, "validation_cost", r.validation_tuned->cost);
    emitNumber(out, "training_ratio", ratio(s.best_cost.cost, s.initial_cost.cost));
    if (has_validation) {
      emitNumber(out, "validation_ratio",
                 ratio(r.validation_tuned->cost, r.validation_initial->cost));
    }
    out << YAML::EndMap;

    if (r.gate) emitSafetyGate(out, r.space, *r.gate);
    emitScenarioCosts(out, "training", r.training_scenarios, s.initial_cost, s.best_cost);
    if (has_validation) {
      emitScenarioCosts(out, "validation", r.validation_scenarios, *r.validation_initial,
                        *r.validation_tuned);
    }
    if (!r.validation_metrics.empty()) {
      emitValidationSets(out, summarizeValidationSets(r.validation_metrics, r.aggregate.cvar_share));
      emitMetrics(out, r.validation_metrics);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::EndMap;
  if (!out.good()) throw std::logic_error("summary.yaml emitter: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

TuneSummary summarizeRecords(const std::vector<EvaluationRecord>& records, double wall_time_s) {
  if (records.empty()) throw std::invalid_argument("summarizeRecords: no records");
  TuneSummary s;
  s.initial_parameters = records.front().parameters;
  s.initial_cost = records.front().cost;
  std::size_t best = 0;
  for (std::size_t i = 1; i < records.size(); ++i) {
    if (records[i].cost.cost < records[best].cost.cost) best = i;
  }
  s.best_parameters = records[best].parameters;
  s.best_cost = records[best].cost;
  s.best_evaluation = best;
  s.evaluations = records.size();
  s.wall_time_s = wall_time_s;
  return s;
}

double previousTuneWallTime(std::string_view summary_yaml, std::string_view controller) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(summary_yaml));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("summary.yaml: ") + e.what());
  }
  if (!root.IsMap()) return 0.0;
  const auto node = root["controllers"][std::string(controller)]["wall_time_s"];
  if (!node || !node.IsScalar()) return 0.0;
  return parseExact(node.Scalar(), "summary.yaml wall_time_s");
}

}  // namespace flemc
