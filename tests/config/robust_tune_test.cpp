// Robust tuning's scenario sets: the training draws on top of the training scenarios in turn,
// the same for every call (common random numbers), held-out and shifted validation draws from
// their own streams, and the widened distribution's bounds.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "flemc/config/config.hpp"
#include "support/config_test_util.hpp"

namespace flemc {
namespace {

TuneConfig robustTune(int draws) {
  TuneConfig t;
  Scenario a, b;
  a.name = "calm";
  b.name = "windy";
  b.wind.mean_W_m_s = Vec3(3.0, 0.0, 0.0);
  t.training = {a, b};
  t.uncertainty.mass_scale = ScalarDistribution::uniform(0.8, 1.2);
  t.draws = draws;
  return t;
}

TEST(RobustTune, TrainingDrawsCycleThroughTheTrainingScenarios) {
  const TuneConfig t = robustTune(5);
  const std::vector<Scenario> s = trainingScenarios(t);
  ASSERT_EQ(s.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(s[k].name, "draw_" + std::to_string(k));
    EXPECT_EQ(s[k].wind.mean_W_m_s.x(), k % 2 == 0 ? 0.0 : 3.0) << k;
    EXPECT_GE(s[k].mismatch.mass_scale, 0.8);
    EXPECT_LE(s[k].mismatch.mass_scale, 1.2);
  }
  // The same draws on every call: every candidate is scored on the same scenarios.
  const std::vector<Scenario> again = trainingScenarios(t);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(again[k].mismatch.mass_scale, s[k].mismatch.mass_scale);
    EXPECT_EQ(again[k].seed, s[k].seed);
  }
  EXPECT_EQ(trainingScenarios(robustTune(0)).size(), 2u);  // off: the scenarios as written
}

TEST(RobustTune, ValidationDrawsAreIndependentAndTheShiftedOnesWider) {
  TuneConfig t = robustTune(40);
  t.validation_draws = 200;
  const std::vector<Scenario> v = validationScenarios(t);
  ASSERT_EQ(v.size(), 400u);
  std::set<std::uint64_t> training_seeds;
  for (const Scenario& s : trainingScenarios(t)) training_seeds.insert(s.seed);
  double shifted_min = 10.0, shifted_max = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const bool shifted = i >= 200;
    EXPECT_EQ(v[i].name, (shifted ? "shifted_" : "heldout_") + std::to_string(i % 200));
    EXPECT_EQ(training_seeds.count(v[i].seed), 0u) << v[i].name;
    if (!shifted) {
      EXPECT_GE(v[i].mismatch.mass_scale, 0.8);
      EXPECT_LE(v[i].mismatch.mass_scale, 1.2);
    } else {
      shifted_min = std::min(shifted_min, v[i].mismatch.mass_scale);
      shifted_max = std::max(shifted_max, v[i].mismatch.mass_scale);
    }
  }
  // Widened x1.5 about 1: [0.7, 1.3]; 200 uniform draws reach beyond the training range.
  EXPECT_LT(shifted_min, 0.8);
  EXPECT_GT(shifted_max, 1.2);
  EXPECT_GE(shifted_min, 0.7);
  EXPECT_LE(shifted_max, 1.3);
  t.shift_widening = 1.0;
  EXPECT_EQ(validationScenarios(t).size(), 200u);  // no shifted set
}

TEST(RobustTune, WideningKeepsScalesPositiveAndLatenciesNonNegative) {
  const ScalarDistribution u = ScalarDistribution::uniform(0.7, 1.3).widened(1.5, 0.0);
  EXPECT_DOUBLE_EQ(u.lower, 0.55);
  EXPECT_DOUBLE_EQ(u.upper, 1.45);
  ScenarioDistribution d;
  d.mass_scale = ScalarDistribution::uniform(0.2, 1.8);
  d.unstated_latency_s = ScalarDistribution::uniform(0.0, 0.01);
  const ScenarioDistribution w = d.widened(2.0);
  EXPECT_DOUBLE_EQ(w.mass_scale.lower, 0.1);  // 1 - 2 x 0.8 < 0: kept at 0.2 / 2
  EXPECT_DOUBLE_EQ(w.mass_scale.upper, 2.6);
  EXPECT_DOUBLE_EQ(w.unstated_latency_s.lower, 0.0);
  EXPECT_DOUBLE_EQ(w.unstated_latency_s.upper, 0.015);
  EXPECT_EQ(ScalarDistribution::fixed(1.0).widened(3.0, 0.0), ScalarDistribution::fixed(1.0));
}

TEST(RobustTune, BadInputNamesTheKey) {
  const auto load = [](const std::string& tune) {
    return [tune] { loadConfigString("vehicle: hummingbird\ntune:\n" + tune, "t.yaml"); };
  };
  testing::expectConfigError(load("  draws: 4\n  training: []\n"), "tune.training", 4, "t.yaml",
                             "needs a training scenario");
  testing::expectConfigError(
      load("  draws: 4\n  training: [{name: a}]\n  validation: [{name: heldout_2}]\n"),
      "tune.validation[0].name", 5, "t.yaml", "rename");
  testing::expectConfigError(load("  draws: -1\n"), "tune.draws", 3, "t.yaml", "");
  testing::expectConfigError(load("  cvar_share: 0\n"), "tune.cvar_share", 3, "t.yaml", "");
  testing::expectConfigError(load("  cvar_share: 1.5\n"), "tune.cvar_share", 3, "t.yaml", "");
  testing::expectConfigError(load("  shift_widening: 0.5\n"), "tune.shift_widening", 3, "t.yaml",
                             "");
  testing::expectConfigError(
      load("  relative_to_initial: true\n  cost: {position: 0, yaw: 0, effort: 0}\n"),
      "tune.relative_to_initial", 3, "t.yaml", "no ratio exists");
  EXPECT_NO_THROW(load("  relative_to_initial: true\n  cost: {position: 0, yaw: 1}\n")());
  // An allowed regression bounds the largest ratio: only with max of relative costs.
  testing::expectConfigError(load("  allowed_regression: 0.05\n  aggregate: max\n"),
                             "tune.allowed_regression", 3, "t.yaml", "relative_to_initial: true");
  testing::expectConfigError(
      load("  allowed_regression: 0.05\n  aggregate: cvar\n  relative_to_initial: true\n"),
      "tune.allowed_regression", 3, "t.yaml", "aggregate: max");
  testing::expectConfigError(load("  allowed_regression: -0.1\n"), "tune.allowed_regression", 3,
                             "t.yaml", "");
  EXPECT_NO_THROW(
      load("  allowed_regression: 0.05\n  aggregate: max\n  relative_to_initial: true\n")());
  // A strict phase first: only with an allowed regression to follow it, and below the whole run.
  const std::string bounded = "  allowed_regression: 0.05\n  aggregate: max\n  relative_to_initial: true\n";
  testing::expectConfigError(load("  strict_share: 0.5\n"), "tune.strict_share", 3, "t.yaml",
                             "needs allowed_regression above 0");
  testing::expectConfigError(load("  strict_share: 1\n" + bounded), "tune.strict_share", 3,
                             "t.yaml", "< 1");
  testing::expectConfigError(load("  strict_share: -0.5\n" + bounded), "tune.strict_share", 3,
                             "t.yaml", "");
  EXPECT_NO_THROW(load("  strict_share: 0.5\n" + bounded)());
  // The safety gate draws from the robust distribution: only with draws.
  testing::expectConfigError(load("  gate_draws: 100\n"), "tune.gate_draws", 3, "t.yaml", "needs draws above 0");
  testing::expectConfigError(load("  gate_draws: -1\n"), "tune.gate_draws", 3, "t.yaml", "");
  testing::expectConfigError(load("  draws: 4\n  training: [{name: a}]\n  gate_max_ratio: 0.9\n"),
                             "tune.gate_max_ratio", 5, "t.yaml", "");
  testing::expectConfigError(load("  gate_max_ratio: .nan\n"), "tune.gate_max_ratio", 3, "t.yaml", "");
  EXPECT_NO_THROW(load("  draws: 4\n  training: [{name: a}]\n  gate_draws: 100\n  gate_max_ratio: 1.5\n")());
}

TEST(RobustTune, GateDrawsAreAStreamOfTheirOwn) {
  const Config c = loadConfigString(
      "vehicle: hummingbird\ntune:\n  training: [{name: a}]\n  draws: 3\n  validation_draws: 3\n"
      "  gate_draws: 5\n  uncertainty: {mass_scale: {distribution: uniform, lower: 0.8, upper: 1.2}}\n",
      "t.yaml");
  const std::vector<Scenario> gate = gateScenarios(c.tune);
  ASSERT_EQ(gate.size(), 5u);
  EXPECT_EQ(gate[4].name, "gate_4");
  const std::vector<Scenario> training = trainingScenarios(c.tune), held_out = validationScenarios(c.tune);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NE(gate[k].mismatch.mass_scale, training[k].mismatch.mass_scale) << k;
    EXPECT_NE(gate[k].mismatch.mass_scale, held_out[k].mismatch.mass_scale) << k;
  }
  Config none = c;
  none.tune.gate_draws = 0;
  EXPECT_TRUE(gateScenarios(none.tune).empty());
}

}  // namespace
}  // namespace flemc
