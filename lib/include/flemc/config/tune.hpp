#pragma once
// The `tune:` configuration section: which controller to tune, the NLopt stages and budgets,
// the searched parameters with their bounds, the cost weights, and the training and held-out
// validation scenarios. Plain data (config structs, schema/fields.hpp); the tuner itself lives in
// optim/ (flemc/tune/tuner.hpp), which also names the parameters each controller offers.
//
//   tune:
//     controllers: [fl_emc]            # any of fl_emc, se3, indi (each tuned on its own)
//     algorithm: GN_CRS2_LM            # global stage
//     local_algorithm: LN_BOBYQA       # local polish
//     max_evaluations: 150
//     max_wall_time: 55                # [s]
//     parameters:
//       fl_emc:
//         - {name: horizontal_control_bandwidth, lower: 0.3, upper: 6}
//     training: [{name: hover_wind, wind: {mean: [2, 0, 0]}, seed: 11}]
//     validation: [{name: hover_wind_v, wind: {mean: [0, 2.5, 0]}, seed: 21}]
//     # Robust tuning: train on 64 draws of a distribution (on top of the training scenarios, in
//     # turn), validate on 64 independent draws and on 64 of the distribution widened x1.5.
//     uncertainty: {mass_scale: {distribution: uniform, lower: 0.8, upper: 1.2}}
//     draws: 64

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "flemc/config/simulation.hpp"  // ControllerKind
#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"
#include "flemc/sim/scenario.hpp"
#include "flemc/sim/scenario_distribution.hpp"

namespace flemc {

/// Most draws per robust training or validation set (each is a scenario flown per candidate).
inline constexpr double kMaxTuneDraws = 100000;

/// NLopt global algorithms the tuner offers (or none: local polish only).
enum class GlobalAlgorithm { kNone, kCrs2Lm, kIsres, kDirectL, kEsch };
/// NLopt local (derivative-free) algorithms for the polish (or none: global stage only).
enum class LocalAlgorithm { kNone, kBobyqa, kSbplx };
/// How a searched number maps to the optimiser's unit interval.
enum class ParameterScale { kLinear, kLog };
/// How scenario costs combine into one cost: their mean, their maximum, the mean of the worst
/// share (CVaR), or a quantile.
enum class CostAggregate { kMean, kMax, kCvar, kQuantile };

/// An aggregate with the level CVaR and quantile need.
struct CostAggregation {
  CostAggregate kind = CostAggregate::kMean;
  double cvar_share = 0.2;      ///< cvar: the worst share of the scenarios averaged, in (0, 1]
  double quantile_level = 0.9;  ///< quantile: its level, in [0, 1]
  /// Each scenario scored by its cost over the initial design's on the same scenario (paired by
  /// the common random numbers) before the aggregate: the initial design then scores exactly 1
  /// under every aggregate, and a candidate below 1 under `max` is worse on no scenario.
  bool relative_to_initial = false;
  /// With `max` of relative costs: the share a candidate may be worse than the initial design on
  /// a scenario. 0: the largest ratio itself is the cost (worse on no scenario). Above 0: the cost
  /// is the mean ratio while the largest stays within 1 + allowed_regression, and each unit of
  /// the largest beyond it adds kRegressionPenaltyPerUnit (continuous, for the optimisers): the
  /// tuner improves the typical scenario and bounds the worst, where a strict max can stop at
  /// the initial design because one scenario cannot be improved.
  double allowed_regression = 0.0;
  bool operator==(const CostAggregation&) const = default;
};

/// What each unit of the largest ratio beyond 1 + allowed_regression adds to the mean ratio:
/// steep enough that 1 % beyond the bound costs more than a 5 % better mean.
inline constexpr double kRegressionPenaltyPerUnit = 10.0;

template <>
struct EnumNames<GlobalAlgorithm> {
  static constexpr std::array<std::pair<GlobalAlgorithm, std::string_view>, 5> kNames{
      {{GlobalAlgorithm::kCrs2Lm, "GN_CRS2_LM"},
       {GlobalAlgorithm::kIsres, "GN_ISRES"},
       {GlobalAlgorithm::kDirectL, "GN_DIRECT_L"},
       {GlobalAlgorithm::kEsch, "GN_ESCH"},
       {GlobalAlgorithm::kNone, "none"}}};
};
template <>
struct EnumNames<LocalAlgorithm> {
  static constexpr std::array<std::pair<LocalAlgorithm, std::string_view>, 3> kNames{
      {{LocalAlgorithm::kBobyqa, "LN_BOBYQA"},
       {LocalAlgorithm::kSbplx, "LN_SBPLX"},
       {LocalAlgorithm::kNone, "none"}}};
};
template <>
struct EnumNames<ParameterScale> {
  static constexpr std::array<std::pair<ParameterScale, std::string_view>, 2> kNames{
      {{ParameterScale::kLog, "log"}, {ParameterScale::kLinear, "linear"}}};
};
template <>
struct EnumNames<CostAggregate> {
  static constexpr std::array<std::pair<CostAggregate, std::string_view>, 4> kNames{
      {{CostAggregate::kMean, "mean"},
       {CostAggregate::kMax, "max"},
       {CostAggregate::kCvar, "cvar"},
       {CostAggregate::kQuantile, "quantile"}}};
};

/// One searched number: a name the controller offers, bounds, and the scale of the search.
/// The search starts at `initial` when given, else at the controller section's value (either
/// must lie inside the bounds).
struct TuneParameterConfig {
  std::string name;
  double lower = 0.0;
  double upper = 0.0;
  ParameterScale scale = ParameterScale::kLog;
  std::optional<double> initial;

  template <class V>
  void visit(V& v) {
    v.field("name", name, "parameter name (flemc tune --list-parameters shows them)", NonEmpty{},
            Required{});
    v.field("lower", lower, "lower bound, in the parameter's unit", Required{});
    v.field("upper", upper, "upper bound, in the parameter's unit", Required{});
    v.field("scale", scale, "search scale; log needs positive bounds");
    v.field("initial", initial,
            "starting value of the search (default: the controller section's value)");
  }
  /// lower < upper; positive bounds on a log scale; initial inside the bounds.
  void check(const CheckContext& c) const;
};

/// The searched parameters per controller. An empty list keeps that controller's defaults.
struct TuneParameterSets {
  std::vector<TuneParameterConfig> fl_emc;
  std::vector<TuneParameterConfig> se3;
  std::vector<TuneParameterConfig> indi;

  template <class V>
  void visit(V& v) {
    v.field("fl_emc", fl_emc, "FL-EMC numbers to search; empty = the default set");
    v.field("se3", se3, "SE(3) gains to search; empty = the default set");
    v.field("indi", indi, "INDI gains to search; empty = the default set");
  }
  /// No name twice in one list.
  void check(const CheckContext& c) const;
};

/// Cost of one scenario run (every term dimensionless):
///   position * rms_position_error + yaw * rms_yaw_error + effort * rms_torque
///   + saturation * saturation_fraction,
/// and for a run that diverged at t of duration T instead
///   divergence + divergence_slope * (1 - t / T)   (earlier divergence costs more).
struct TuneCostConfig {
  double position_per_m = 10.0;     ///< weight of the RMS position error [1/m]
  double yaw_per_rad = 1.0;         ///< weight of the RMS yaw error [1/rad]
  double effort_per_Nm = 0.0;       ///< weight of the RMS body torque [1/(N m)]
  double saturation = 1.0;          ///< weight of the saturated fraction of control steps [-]
  double divergence = 100.0;        ///< cost of a run that diverged at its very end [-]
  double divergence_slope = 100.0;  ///< extra cost of a run that diverged at t = 0 [-]

  template <class V>
  void visit(V& v) {
    v.field("position", position_per_m, "weight of the RMS position error [1/m]", NonNegative{});
    v.field("yaw", yaw_per_rad, "weight of the RMS yaw error [1/rad]", NonNegative{});
    v.field("effort", effort_per_Nm, "weight of the RMS body torque [1/(N m)]", NonNegative{});
    v.field("saturation", saturation, "weight of the fraction of saturated control steps",
            NonNegative{});
    v.field("divergence", divergence,
            "cost of a diverged run (plus divergence_slope x the share of the run it missed)",
            Positive{});
    v.field("divergence_slope", divergence_slope,
            "extra cost of diverging at t = 0 over diverging at the end", NonNegative{});
  }
};

struct TuneConfig {
  std::vector<ControllerKind> controllers{ControllerKind::kFlEmc};
  GlobalAlgorithm algorithm = GlobalAlgorithm::kCrs2Lm;
  LocalAlgorithm local_algorithm = LocalAlgorithm::kBobyqa;
  int max_evaluations = 200;        ///< per tuned controller, the initial design included
  double max_wall_time_s = 600.0;   ///< per tuned controller [s]
  double global_fraction = 0.7;     ///< share of the evaluations for the global stage
  int population = 0;               ///< CRS2/ISRES/ESCH population; 0 = NLopt's default
  double local_initial_step = 0.1;  ///< first local step, in unit coordinates
  double local_xtol = 1e-4;         ///< local stop: step below this in unit coordinates
  std::uint64_t seed = 1;           ///< NLopt's random seed
  int threads = 0;                  ///< scenario threads; 0 = one per core
  CostAggregate aggregate = CostAggregate::kMean;
  double cvar_share = 0.2;
  double quantile_level = 0.9;
  bool relative_to_initial = false;  ///< aggregate cost ratios to the initial design's
  double allowed_regression = 0.0;   ///< max of ratios: the share worse a scenario may get
  double strict_share = 0.0;  ///< with allowed_regression: the evaluations searched strictly first
  TuneCostConfig cost;
  TuneParameterSets parameters;
  std::vector<Scenario> training;
  std::vector<Scenario> validation;
  ScenarioDistribution uncertainty;
  int draws = 0;                ///< training draws of `uncertainty`; 0: the training scenarios
  int validation_draws = 0;     ///< per validation set; 0: as many as `draws`
  std::uint64_t draw_seed = 1;  ///< the draws' campaign seed (training, held out, shifted)
  double shift_widening = 1.5;  ///< the shifted validation set widens every range by this
  int gate_draws = 0;           ///< safety gate: fresh draws the tuned design is checked on; 0: none
  double gate_max_ratio = 1.2;  ///< safety gate: largest tuned / initial RMS on a draw both hold
  double progress_period_s = 10.0;  ///< between two progress lines when not on a terminal [s]
  int checkpoint_every = 10;        ///< history.csv and gains.yaml are rewritten this often

  template <class V>
  void visit(V& v) {
    v.field("controllers", controllers, "controllers to tune, each on its own: fl_emc, se3, indi",
            NonEmpty{});
    v.field("algorithm", algorithm, "NLopt global stage (none: local polish only)");
    v.field("local_algorithm", local_algorithm, "NLopt local polish (none: global stage only)");
    v.field("max_evaluations", max_evaluations,
            "evaluation budget per controller, the initial design included", AtLeast{2.0});
    v.field("max_wall_time", max_wall_time_s, "wall-clock budget per controller [s]", Positive{});
    v.field("global_fraction", global_fraction,
            "share of the evaluations the global stage gets (the polish gets the rest)", Above{0.0},
            InRange{0.0, 1.0});
    v.field("population", population, "population of CRS2/ISRES/ESCH; 0 = NLopt's default",
            NonNegative{});
    v.field("local_initial_step", local_initial_step,
            "first step of the polish, as a share of each parameter's (log) range", Above{0.0},
            InRange{0.0, 0.5});
    v.field("local_xtol", local_xtol,
            "the polish stops when a step moves every parameter by less than this share of its "
            "range",
            Positive{});
    v.field("seed", seed, "seed of NLopt's random generator (same seed, same gains)");
    v.field("threads", threads, "threads running the scenarios of a candidate; 0 = all cores",
            NonNegative{});
    v.field("aggregate", aggregate,
            "how scenario costs combine: mean, max, cvar (mean of the worst cvar_share of them) "
            "or quantile (at quantile_level)");
    v.field("cvar_share", cvar_share, "the worst share of the scenarios cvar averages",
            Above{0.0}, InRange{0.0, 1.0});
    v.field("quantile_level", quantile_level, "the level of the quantile aggregate",
            InRange{0.0, 1.0});
    v.field("relative_to_initial", relative_to_initial,
            "aggregate each scenario's cost divided by the initial design's on the same scenario "
            "(same draws): the initial design scores 1, the tuner minimises regressions against "
            "it (with max: no scenario worse) instead of absolute costs");
    v.field("allowed_regression", allowed_regression,
            "with aggregate max and relative_to_initial: how much worse than the initial design "
            "a scenario may get (0.05: 5 %); above 0 the tuner minimises the mean ratio while the "
            "largest stays within 1 + this (beyond it the excess is penalised); 0: the largest "
            "ratio itself",
            NonNegative{});
    v.field("strict_share", strict_share,
            "with allowed_regression above 0: the share of the evaluations searched first with no "
            "scenario allowed worse (a strict phase, global then local stage); the rest then "
            "search, within allowed_regression, from the best candidate so far by that score, "
            "with a fresh population (seed + 1), so one unlucky random path does not decide the "
            "result; 0: no strict phase",
            NonNegative{}, Below{1.0});
    v.field("cost", cost, "weights of the scenario cost");
    v.field("parameters", parameters, "the searched numbers and their bounds");
    v.field("training", training, "scenarios the cost is computed on");
    v.field("validation", validation,
            "held-out scenarios (other seeds, winds): reported, never optimised on");
    v.field("uncertainty", uncertainty,
            "robust tuning: the distribution the draws come from (keys of campaign.uncertainty)");
    v.field("draws", draws,
            "robust tuning: train on this many draws of uncertainty (on top of the training "
            "scenarios in turn; the same draws for every candidate); 0 = the training scenarios "
            "as written",
            InRange{0.0, kMaxTuneDraws});
    v.field("validation_draws", validation_draws,
            "draws per robust validation set (independent, and widened by shift_widening); 0 = "
            "as many as draws",
            InRange{0.0, kMaxTuneDraws});
    v.field("draw_seed", draw_seed, "seed of the draws (training, held out and shifted apart)");
    v.field("shift_widening", shift_widening,
            "the shifted validation set: every range of uncertainty widened about its centre by "
            "this factor (1 = no shifted set)",
            AtLeast{1.0});
    v.field("gate_draws", gate_draws,
            "robust tuning: after the search, fly the initial and the tuned design on this many "
            "fresh draws of uncertainty; where the initial design holds, the tuned one must hold "
            "and keep its RMS position error within gate_max_ratio of it, else the design moves "
            "back toward the initial one (3/4, 1/2, 1/4 of the way, then the initial design) to "
            "the first that passes, and that one is written; 0 = no gate",
            InRange{0.0, kMaxTuneDraws});
    v.field("gate_max_ratio", gate_max_ratio,
            "the safety gate's largest tuned / initial RMS position error on a draw both hold",
            AtLeast{1.0});
    v.field("progress_period", progress_period_s,
            "seconds between progress lines when stdout is not a terminal", Positive{});
    v.field("checkpoint_every", checkpoint_every,
            "evaluations between two rewrites of history.csv and the best gains", AtLeast{1.0});
  }
  /// No controller twice; scenario names unique within training and within validation.
  void check(const CheckContext& c) const;
  CostAggregation aggregation() const {
    return {aggregate, cvar_share, quantile_level, relative_to_initial, allowed_regression};
  }
  /// Draws per robust validation set (0 without robust tuning).
  int validationDraws() const { return draws == 0 ? 0 : (validation_draws > 0 ? validation_draws : draws); }
};

/// Names of the drawn scenarios of robust tuning: <prefix><k>.
inline constexpr std::string_view kTrainingDrawPrefix = "draw_";
inline constexpr std::string_view kHeldOutDrawPrefix = "heldout_";
inline constexpr std::string_view kShiftedDrawPrefix = "shifted_";
inline constexpr std::string_view kGateDrawPrefix = "gate_";

/// The scenarios the cost is trained on: `training` as written, or with draws > 0 the draws
/// draw_0 .. of `uncertainty`, draw k on top of training[k mod n].
std::vector<Scenario> trainingScenarios(const TuneConfig& tune);
/// The validation scenarios: `validation` as written, then with draws > 0 the held-out draws
/// heldout_0 .. (an independent stream of the same distribution) and, with shift_widening > 1,
/// shifted_0 .. (the distribution widened), each on top of the validation scenarios in turn
/// (the training ones when there are none).
std::vector<Scenario> validationScenarios(const TuneConfig& tune);
/// The safety gate's draws gate_0 .. (gate_draws of them, a stream of their own) of
/// `uncertainty`, on top of the training scenarios in turn; empty without gate_draws.
std::vector<Scenario> gateScenarios(const TuneConfig& tune);

}  // namespace flemc
