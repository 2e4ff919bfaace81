#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sim/test_controller.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "flemc/tune/closed_loop_cost.hpp"
#include "flemc/tune/safety_gate.hpp"
#include "flemc/tune/thread_pool.hpp"
#include "flemc/tune/tuner.hpp"
#include "tune/test_functions.hpp"

namespace flemc {
namespace {

/// The simulator's PD test controller as a tunable design: position bandwidth w [rad/s] and
/// damping ratio z give kp = w^2, kd = 2 z w. Its "linear check" declares w above
/// kUnstableBandwidth unstable (rho = w / kUnstableBandwidth), to exercise the rejection path.
class PdDesign final : public TunableController {
 public:
  static constexpr double kUnstableBandwidth = 12.0;  // [rad/s]
  explicit PdDesign(const Vehicle& vehicle, double w = 1.0, double z = 0.3) : vehicle_(vehicle) {
    parameters_ = {
        {"position_bandwidth", "position loop bandwidth [rad/s]", w, 0.5, 20.0,
         ParameterScale::kLog, true},
        {"damping", "position loop damping ratio [-]", z, 0.1, 2.0, ParameterScale::kLog, true},
        {"velocity_filter", "velocity filter weight [-]", 0.5, 0.05, 1.0, ParameterScale::kLinear,
         false}};
  }
  std::string_view name() const override { return "pd"; }
  const std::vector<TunableParameter>& parameters() const override { return parameters_; }
  std::optional<double> linearSpectralRadius(std::span<const double> v,
                                             const Scenario&) const override {
    return v[0] / kUnstableBandwidth;
  }
  std::unique_ptr<Controller> make(std::span<const double> v, const Scenario&) const override {
    made_.fetch_add(1);
    testing::TestControllerGains g;
    g.kp_per_s2 = v[0] * v[0];
    g.kd_per_s = 2.0 * v[1] * v[0];
    g.velocity_filter = v[2];
    return std::make_unique<testing::TestController>(vehicle_, g);
  }
  std::size_t made() const { return made_.load(); }

 private:
  Vehicle vehicle_;
  std::vector<TunableParameter> parameters_;
  mutable std::atomic<std::size_t> made_{0};
};

Vehicle hummingbird() {
  Vehicle v;
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.1).asDiagonal();  // so that wind acts on the vehicle
  return v;
}

std::vector<Scenario> hoverScenarios() {
  std::vector<Scenario> list;
  for (int i = 0; i < 3; ++i) {
    Scenario s;
    s.name = "hover_" + std::to_string(i);
    s.duration_s = 3.0;
    s.seed = 100 + static_cast<std::uint64_t>(i);
    s.initial_error.position_W_m = Vec3(0.1, -0.05 * i, 0.05);
    s.wind.mean_W_m_s = Vec3(1.0 * i, 0.5, 0.0);
    s.wind.turbulence.intensity_m_s = Vec3::Constant(0.1);
    list.push_back(s);
  }
  return list;
}

TEST(TuneRunCost, WeightedSumOfTheMetrics) {
  SimulationMetrics m;
  m.rms_position_error_m = 0.2;
  m.rms_yaw_error_rad = 0.1;
  m.rms_torque_Nm = 0.05;
  m.saturation_fraction = 0.25;
  TuneCostConfig w;
  w.position_per_m = 10.0;
  w.yaw_per_rad = 2.0;
  w.effort_per_Nm = 4.0;
  w.saturation = 1.0;
  EXPECT_DOUBLE_EQ(runCost(m, 5.0, w), 2.0 + 0.2 + 0.2 + 0.25);
}

TEST(TuneRunCost, DivergenceIsFiniteAndGraded) {
  TuneCostConfig w;
  SimulationMetrics m;
  m.diverged = true;
  m.diverged_at_s = 1.0;
  const double early = runCost(m, 4.0, w);
  m.diverged_at_s = 3.0;
  const double late = runCost(m, 4.0, w);
  EXPECT_GT(early, late);
  EXPECT_DOUBLE_EQ(early, w.divergence + 0.75 * w.divergence_slope);
  m.diverged_at_s = 0.0;
  EXPECT_DOUBLE_EQ(runCost(m, 4.0, w), w.divergence + w.divergence_slope);
  // A diverged run costs more than a poor but finished one with the defaults.
  SimulationMetrics poor;
  poor.rms_position_error_m = 4.0;  // just under the default divergence bound of 5 m
  EXPECT_LT(runCost(poor, 4.0, w), late);
  // Non-finite metrics never leak out.
  SimulationMetrics bad;
  bad.rms_position_error_m = NAN;
  EXPECT_DOUBLE_EQ(runCost(bad, 4.0, w), w.divergence + w.divergence_slope);
  bad.diverged = true;
  bad.diverged_at_s = INFINITY;
  EXPECT_TRUE(std::isfinite(runCost(bad, 4.0, w)));
}

TEST(TuneRunCost, UnstableDesignsCostMoreThanAnyDivergenceAndPointBack) {
  TuneCostConfig w;
  const double at_zero = w.divergence + w.divergence_slope;
  EXPECT_GE(unstableDesignCost(1.0, w), at_zero);
  EXPECT_GT(unstableDesignCost(1.5, w), unstableDesignCost(1.1, w));
  EXPECT_EQ(unstableDesignCost(5.0, w), unstableDesignCost(2.0, w));
  EXPECT_TRUE(std::isfinite(unstableDesignCost(NAN, w)));
}

TEST(TuneTunedParameters, DefaultSetChosenSetAndErrors) {
  const PdDesign design(hummingbird(), 2.0, 0.5);
  const TunedParameters defaults(design, {});
  EXPECT_EQ(defaults.space().names(), (std::vector<std::string>{"position_bandwidth", "damping"}));
  EXPECT_EQ(defaults.initial(), (ParameterValues{2.0, 0.5}));
  EXPECT_EQ(defaults.fullValues({3.0, 0.7}), (std::vector<double>{3.0, 0.7, 0.5}));

  const TunedParameters chosen(
      design, {test::parameter("velocity_filter", 0.1, 0.9, ParameterScale::kLinear)});
  EXPECT_EQ(chosen.fullValues({0.25}), (std::vector<double>{2.0, 0.5, 0.25}));
  // An initial value in the config overrides the design's as the starting point.
  const TunedParameters started(design,
                                {test::parameter("damping", 0.1, 2.0, ParameterScale::kLog, 1.25)});
  EXPECT_EQ(started.initial(), (ParameterValues{1.25}));

  try {
    TunedParameters(design, {test::parameter("kp", 1.0, 2.0, ParameterScale::kLog)});
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown parameter 'kp'"), std::string::npos) << m;
    EXPECT_NE(m.find("position_bandwidth, damping, velocity_filter"), std::string::npos) << m;
  }
  try {
    TunedParameters(design,
                    {test::parameter("position_bandwidth", 5.0, 10.0, ParameterScale::kLog)});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outside its bounds"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      TunedParameters(design, {test::parameter("damping", -1.0, 1.0, ParameterScale::kLog)}),
      std::invalid_argument);
}

TEST(TuneClosedLoopCost, DeterministicAndBitIdenticalOnThePool) {
  const Vehicle vehicle = hummingbird();
  const PdDesign design(vehicle);
  const TunedParameters tuned(design, {});
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.3, 3.0);
  const ClosedLoopCostEvaluator evaluator(design, tuned, vehicle, reference, hoverScenarios(), {});
  ThreadPool serial(1);
  ThreadPool parallel(3);
  const ParameterValues x{3.0, 0.8};
  const auto a = evaluateCandidate(evaluator, x, CostAggregation{}, &serial);
  const auto b = evaluateCandidate(evaluator, x, CostAggregation{}, &parallel);
  const auto c = evaluateCandidate(evaluator, x, CostAggregation{}, &parallel);
  EXPECT_EQ(a.scenario_costs, b.scenario_costs);
  EXPECT_EQ(b.scenario_costs, c.scenario_costs);
  EXPECT_EQ(a.cost, b.cost);
  // Different scenarios (seeds, winds) give different costs: each uses its own noise.
  EXPECT_NE(a.scenario_costs[0], a.scenario_costs[1]);
  EXPECT_EQ(evaluator.scenarioName(2), "hover_2");
  for (const double cost : a.scenario_costs) EXPECT_LT(cost, TuneCostConfig{}.divergence);
}

TEST(TuneClosedLoopCost, AScenarioFliesTheReferenceItsDrawChose) {
  // A robust tune's draw can replace the hover by a figure-eight: that scenario is flown along
  // it (a moving reference costs a slow PD loop far more than holding a point).
  const Vehicle vehicle = hummingbird();
  const PdDesign design(vehicle);
  const TunedParameters tuned(design, {});
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.3, 3.0);
  std::vector<Scenario> scenarios = hoverScenarios();
  scenarios.push_back(scenarios[0]);
  scenarios.back().name = "figure_eight";
  scenarios.back().reference_override.kind = ReferenceKind::kFigureEight;
  scenarios.back().reference_override.figure_eight_amplitude_m = 1.0;
  scenarios.back().reference_override.figure_eight_period_s = 3.0;
  const ClosedLoopCostEvaluator evaluator(design, tuned, vehicle, reference, scenarios, {});
  const ParameterValues x{3.0, 0.8};
  const SimulationResult held = evaluator.simulate(x, 0);
  const SimulationResult moving = evaluator.simulate(x, 3);
  EXPECT_GT(moving.metrics.rms_position_error_m, 2.0 * held.metrics.rms_position_error_m);
}

TEST(TuneClosedLoopCost, PreCheckRejectsWithoutSimulating) {
  const Vehicle vehicle = hummingbird();
  const PdDesign design(vehicle);
  const TunedParameters tuned(design, {});
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, 3.0);
  const ClosedLoopCostEvaluator evaluator(design, tuned, vehicle, reference, hoverScenarios(), {});
  // Construction builds the design once at each bound of each searched number (one controller
  // rate here), and flies nothing.
  const std::size_t built_by_the_bound_check = 2 * tuned.space().size();
  EXPECT_EQ(design.made(), built_by_the_bound_check);
  const auto rejected = evaluateCandidate(evaluator, {15.0, 0.8}, CostAggregation{}, nullptr);
  EXPECT_TRUE(rejected.rejected);
  EXPECT_EQ(design.made(), built_by_the_bound_check);  // rejected: no controller made to fly
  EXPECT_DOUBLE_EQ(rejected.cost, unstableDesignCost(15.0 / PdDesign::kUnstableBandwidth, {}));
  // Validation flies what the check would reject: the cost is that of the flights.
  const ClosedLoopCostEvaluator flown(design, tuned, vehicle, reference, hoverScenarios(), {},
                                      LinearPreCheck::kFly);
  const std::size_t before_flying = design.made();
  const auto measured = evaluateCandidate(flown, {15.0, 0.8}, CostAggregation{}, nullptr);
  EXPECT_FALSE(measured.rejected);
  EXPECT_EQ(design.made() - before_flying, hoverScenarios().size());
  for (std::size_t i = 0; i < measured.scenario_costs.size(); ++i) {
    EXPECT_EQ(measured.scenario_costs[i], flown.scenarioCost({15.0, 0.8}, i)) << i;
  }
  EXPECT_THROW(ClosedLoopCostEvaluator(design, tuned, vehicle, reference, {}, {}),
               std::invalid_argument);
}

TEST(TuneClosedLoopCost, TuningAPoorDesignHalvesTheCostAndHoldsOnHeldOutScenarios) {
  const Vehicle vehicle = hummingbird();
  const PdDesign design(vehicle, 0.5, 1.5);  // slow and over-damped, but stable
  const TunedParameters tuned(design, {});
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, 3.0);
  const ClosedLoopCostEvaluator training(design, tuned, vehicle, reference, hoverScenarios(), {});
  auto held_out = hoverScenarios();
  for (auto& s : held_out) {
    s.seed += 1000;
    s.wind.mean_W_m_s = -s.wind.mean_W_m_s;
    s.name += "_validation";
  }
  const ClosedLoopCostEvaluator validation(design, tuned, vehicle, reference, held_out, {});
  ThreadPool pool(2);
  TunerOptions options;
  options.max_evaluations = 60;
  const auto s = runTuner(training, tuned.space(), tuned.initial(), options, &pool);
  EXPECT_LE(s.best_cost.cost, 0.5 * s.initial_cost.cost);
  const double before =
      evaluateCandidate(validation, tuned.initial(), CostAggregation{}, &pool).cost;
  const double after =
      evaluateCandidate(validation, s.best_parameters, CostAggregation{}, &pool).cost;
  EXPECT_LE(after, 0.6 * before);
}

/// The gate's verdict on one design, recomputed from the flights themselves.
GateCheck judgedByHand(const ClosedLoopCostEvaluator& gate, const ParameterValues& initial,
                       const ParameterValues& candidate, double max_ratio) {
  GateCheck c;
  double sum = 0.0;
  int both = 0;
  for (std::size_t i = 0; i < gate.scenarioCount(); ++i) {
    const SimulationMetrics a = gate.simulate(initial, i).metrics, b = gate.simulate(candidate, i).metrics;
    if (a.diverged) continue;
    if (b.diverged) {
      ++c.diverged;
      continue;
    }
    const double q = b.rms_position_error_m / a.rms_position_error_m;
    c.above_ratio += q > max_ratio ? 1 : 0;
    c.worst_ratio = std::max(c.worst_ratio, q);
    sum += q;
    ++both;
  }
  c.mean_ratio = both > 0 ? sum / both : 0.0;
  return c;
}

/// Gate draws: the hovers, and each again 0.4 m off with a tight divergence bound, which a
/// slow loop breaks in the stronger winds.
std::vector<Scenario> gateScenarios() {
  std::vector<Scenario> list = hoverScenarios();
  for (int i = 0; i < 3; ++i) {
    Scenario s = list[static_cast<std::size_t>(i)];
    s.name = "tight_" + std::to_string(i);
    s.initial_error.position_W_m = Vec3(0.4, 0.0, 0.0);
    s.divergence_position_error_m = 0.6;
    list.push_back(s);
  }
  return list;
}

TEST(TuneSafetyGate, AWorseTunedDesignMovesBackToTheFirstStepThatPasses) {
  const Vehicle vehicle = hummingbird();
  const PdDesign design(vehicle);
  const TunedParameters tuned(design, {});
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, 3.0);
  const ClosedLoopCostEvaluator gate(design, tuned, vehicle, reference, gateScenarios(), {}, LinearPreCheck::kFly);
  const ParameterValues initial{3.0, 0.8}, sloppy{0.6, 0.15};
  ThreadPool pool(2);
  // The default steps all fail here (the initial design is kept); finer ones find a passing
  // design close to the initial one.
  SafetyGateOptions fine;
  fine.steps = {1.0, 0.5, 0.05};
  for (const SafetyGateOptions& options : {SafetyGateOptions{}, fine}) {
    const SafetyGateOutcome g = runSafetyGate(gate, tuned.space(), initial, sloppy, options, &pool);
    EXPECT_EQ(g.draws, gateScenarios().size());
    EXPECT_EQ(g.initial_diverged, 0u);
    ASSERT_GE(g.checks.size(), 2u);
    // The sloppy design breaks the gate; every step's counts are those of its own flights.
    EXPECT_FALSE(g.checks.front().passed());
    EXPECT_GT(g.checks.front().diverged, 0u);
    const std::vector<double> u0 = tuned.space().toUnit(initial), u1 = tuned.space().toUnit(sloppy);
    for (const GateCheck& c : g.checks) {
      std::printf("  step %.2f: diverged %zu, above %.1f x %zu, mean ratio %.3f, worst %.3f\n", c.step,
                  c.diverged, options.max_ratio, c.above_ratio, c.mean_ratio, c.worst_ratio);
      std::vector<double> u(u0.size());
      for (std::size_t i = 0; i < u.size(); ++i) u[i] = u0[i] + c.step * (u1[i] - u0[i]);
      const ParameterValues x = c.step == 1.0 ? sloppy : tuned.space().fromUnit(u);
      const GateCheck by_hand = judgedByHand(gate, initial, x, options.max_ratio);
      EXPECT_EQ(c.diverged, by_hand.diverged) << c.step;
      EXPECT_EQ(c.above_ratio, by_hand.above_ratio) << c.step;
      EXPECT_DOUBLE_EQ(c.worst_ratio, by_hand.worst_ratio) << c.step;
      EXPECT_DOUBLE_EQ(c.mean_ratio, by_hand.mean_ratio) << c.step;
      if (c.step == g.step) {
        EXPECT_EQ(g.parameters, x);
      }
    }
    // Kept: the first passing step, or the initial design when none passes.
    for (std::size_t i = 0; i + 1 < g.checks.size(); ++i) EXPECT_FALSE(g.checks[i].passed());
    if (options.steps == fine.steps) {
      EXPECT_EQ(g.step, 0.05);
      EXPECT_TRUE(g.checks.back().passed());
    } else {
      EXPECT_EQ(g.step, 0.0);
      EXPECT_EQ(g.checks.size(), options.steps.size());
      EXPECT_EQ(g.parameters, initial);
    }
  }
}

TEST(TuneSafetyGate, ABetterTunedDesignIsKeptAsItIs) {
  const Vehicle vehicle = hummingbird();
  const PdDesign design(vehicle, 1.0, 0.3);
  const TunedParameters tuned(design, {});
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.0, 3.0);
  const ClosedLoopCostEvaluator gate(design, tuned, vehicle, reference, hoverScenarios(), {}, LinearPreCheck::kFly);
  const ParameterValues initial{1.0, 0.3}, better{3.0, 0.8};
  const SafetyGateOutcome g = runSafetyGate(gate, tuned.space(), initial, better, SafetyGateOptions{}, nullptr);
  ASSERT_EQ(g.checks.size(), 1u);
  EXPECT_TRUE(g.checks.front().passed());
  EXPECT_LT(g.checks.front().worst_ratio, 1.0);
  EXPECT_EQ(g.step, 1.0);
  EXPECT_EQ(g.parameters, better);
}

TEST(TuneSafetyGate, BadOptionsAreRefused) {
  SafetyGateOptions o;
  o.max_ratio = 0.9;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = SafetyGateOptions{};
  o.steps = {0.5, 0.75};
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.steps = {1.5};
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
