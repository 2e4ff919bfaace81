#include <gtest/gtest.h>

#include <string>

#include "flemc/config/config.hpp"
#include "flemc/schema/error.hpp"

namespace flemc {
namespace {

Config load(const std::string& tune_section) {
  return loadConfigString("vehicle: hummingbird\ntune:\n" + tune_section, "test.yaml");
}

/// The ConfigError text of loading `tune_section` (fails the test if it loads).
std::string errorOf(const std::string& tune_section) {
  try {
    load(tune_section);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << tune_section;
  return {};
}

TEST(TuneConfig, ReadsEveryKey) {
  const Config c = load(
      "  controllers: [fl_emc, se3]\n"
      "  algorithm: GN_DIRECT_L\n"
      "  local_algorithm: LN_SBPLX\n"
      "  max_evaluations: 40\n"
      "  max_wall_time: 12.5\n"
      "  aggregate: max\n"
      "  seed: 9\n"
      "  cost: {position: 3, divergence: 50}\n"
      "  parameters:\n"
      "    fl_emc:\n"
      "      - {name: a, lower: 0.5, upper: 5}\n"
      "      - {name: b, lower: -1, upper: 1, scale: linear, initial: 0.5}\n"
      "  training:\n"
      "    - {name: hover, duration: 2, seed: 3}\n"
      "  validation:\n"
      "    - {name: hover_v, duration: 2, seed: 4}\n");
  const TuneConfig& t = c.tune;
  EXPECT_EQ(t.controllers,
            (std::vector<ControllerKind>{ControllerKind::kFlEmc, ControllerKind::kSe3}));
  EXPECT_EQ(t.algorithm, GlobalAlgorithm::kDirectL);
  EXPECT_EQ(t.local_algorithm, LocalAlgorithm::kSbplx);
  EXPECT_EQ(t.max_evaluations, 40);
  EXPECT_EQ(t.max_wall_time_s, 12.5);
  EXPECT_EQ(t.aggregate, CostAggregate::kMax);
  EXPECT_EQ(t.seed, 9u);
  EXPECT_EQ(t.cost.position_per_m, 3.0);
  EXPECT_EQ(t.cost.divergence, 50.0);
  ASSERT_EQ(t.parameters.fl_emc.size(), 2u);
  EXPECT_EQ(t.parameters.fl_emc[1].scale, ParameterScale::kLinear);
  EXPECT_EQ(t.parameters.fl_emc[0].scale, ParameterScale::kLog);
  EXPECT_FALSE(t.parameters.fl_emc[0].initial.has_value());
  EXPECT_EQ(t.parameters.fl_emc[1].initial, 0.5);
  ASSERT_EQ(t.training.size(), 1u);
  EXPECT_EQ(t.training[0].seed, 3u);
  EXPECT_EQ(t.validation[0].name, "hover_v");
}

TEST(TuneConfig, BadInputNamesKeyAndLine) {
  const auto expectIn = [](const std::string& message, const std::string& part) {
    EXPECT_NE(message.find(part), std::string::npos) << message;
  };
  std::string m = errorOf("  algorithm: GN_MLSL\n");
  expectIn(m, "test.yaml:3");
  expectIn(m, "tune.algorithm");
  m = errorOf("  parameters:\n    fl_emc:\n      - {name: a, lower: 5, upper: 1}\n");
  expectIn(m, "tune.parameters.fl_emc[0].upper");
  expectIn(m, "must be above");
  m = errorOf("  parameters:\n    se3:\n      - {name: kx, lower: 0, upper: 1}\n");
  expectIn(m, "tune.parameters.se3[0].lower");
  expectIn(m, "log-scale");
  m = errorOf(
      "  parameters:\n    se3:\n      - {name: kx, lower: 1, upper: 2}\n"
      "      - {name: kx, lower: 1, upper: 3}\n");
  expectIn(m, "listed twice");
  m = errorOf("  parameters:\n    se3:\n      - {name: kx, lower: 1, upper: 2, initial: 3}\n");
  expectIn(m, "tune.parameters.se3[0].initial");
  m = errorOf("  max_evaluations: 0\n");
  expectIn(m, "tune.max_evaluations");
  m = errorOf("  max_wall_time: 0\n");
  expectIn(m, "tune.max_wall_time");
  m = errorOf("  training: [{name: a}, {name: a}]\n");
  expectIn(m, "tune.training[1].name");
  m = errorOf("  controllers: [se3, se3]\n");
  expectIn(m, "tune.controllers[1]");
  m = errorOf("  controllers: []\n");
  expectIn(m, "tune.controllers");
  m = errorOf("  max_evals: 3\n");
  expectIn(m, "max_evals");
}

TEST(TuneConfig, DefaultsRoundTripThroughYaml) {
  Config c;
  c.tune.max_evaluations = 77;
  TuneParameterConfig kx;
  kx.name = "kx";
  kx.lower = 1.0;
  kx.upper = 20.0;
  c.tune.parameters.se3.push_back(kx);
  const Config back = loadConfigString(configToYaml(c), "round.yaml");
  EXPECT_EQ(back.tune.max_evaluations, 77);
  ASSERT_EQ(back.tune.parameters.se3.size(), 1u);
  EXPECT_EQ(back.tune.parameters.se3[0].upper, 20.0);
}

}  // namespace
}  // namespace flemc
