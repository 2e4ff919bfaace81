// flemc tune with robust tuning: trained on draws, validated on held-out and shifted draws,
// every set summarised in the output and in summary.yaml.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/command_test_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using flemc::test::RunResult;
using flemc::test::slurp;

class RobustTune : public flemc::test::CommandTest {};

// A tiny budget and short hovers: this checks the plumbing; experiments/robust_tuning measures.
const std::string kConfig = R"(vehicle: hummingbird
simulation:
  hover: {position: [0, 0, 1], duration: 2}
tune:
  controllers: [se3]
  max_evaluations: 4
  aggregate: cvar
  cvar_share: 0.5
  training: [{name: base}]
  uncertainty:
    mass_scale: {distribution: uniform, lower: 0.9, upper: 1.1}
    wind_speed: {distribution: uniform, lower: 0, upper: 3}
  draws: 3
  validation_draws: 2
)";

/// kConfig with its cvar aggregate lines replaced by `aggregate` and its budget by `evaluations`.
std::string withAggregate(const std::string& aggregate, int evaluations = 4) {
  std::string text = kConfig;
  const std::string cvar = "  aggregate: cvar\n  cvar_share: 0.5\n";
  text.replace(text.find(cvar), cvar.size(), aggregate);
  const std::string budget = "  max_evaluations: 4\n";
  text.replace(text.find(budget), budget.size(),
               "  max_evaluations: " + std::to_string(evaluations) + "\n");
  return text;
}

TEST_F(RobustTune, ReportsTheHeldOutAndShiftedDraws) {
  const fs::path config = write("t.yaml", kConfig);
  const fs::path out = dir_ / "out";
  const RunResult r = run("tune '" + config.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("3 training and 4 validation scenario(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("heldout draws (2): mean RMS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shifted draws (2): mean RMS"), std::string::npos) << r.out;
  const std::string summary = slurp(out / "summary.yaml");
  EXPECT_NE(summary.find("aggregate: cvar"), std::string::npos) << summary;
  EXPECT_NE(summary.find("cvar_share: 0.5"), std::string::npos) << summary;
  EXPECT_NE(summary.find("validation_sets:"), std::string::npos) << summary;
  EXPECT_NE(summary.find("heldout:"), std::string::npos) << summary;
  EXPECT_NE(summary.find("worst_rms_ratio"), std::string::npos) << summary;
  const std::string history = slurp(out / "history.csv");
  EXPECT_NE(history.find("draw_2"), std::string::npos) << history.substr(0, 300);
}

TEST_F(RobustTune, RelativeToInitialScoresTheDefaultsAtOne) {
  const fs::path config =
      write("t.yaml", withAggregate("  aggregate: max\n  relative_to_initial: true\n"));
  const fs::path out = dir_ / "out";
  const RunResult r = run("tune '" + config.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  // The initial design against itself: exactly 1 on training and validation.
  EXPECT_NE(r.out.find("se3: training cost (relative) 1 -> "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", validation 1 -> "), std::string::npos) << r.out;
  const std::string summary = slurp(out / "summary.yaml");
  EXPECT_NE(summary.find("relative_to_initial: true"), std::string::npos) << summary;
}

TEST_F(RobustTune, AStrictShareRunsItsOwnStagesFirstAndSaysSo) {
  const fs::path config = write(
      "t.yaml", withAggregate("  aggregate: max\n  relative_to_initial: true\n"
                              "  allowed_regression: 0.05\n  strict_share: 0.5\n",
                              12));
  const fs::path out = dir_ / "out";
  const RunResult r = run("tune '" + config.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find(", strict global "), std::string::npos) << r.out;
  const std::string summary = slurp(out / "summary.yaml");
  for (const char* key : {"strict_share: 0.5", "strict_global:", "strict_local:", "global:"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
  // The strict stages come first in the history, then the others.
  const std::string history = slurp(out / "history.csv");
  const auto strict = history.find(",strict_global,");
  const auto after = history.find(",global,");
  ASSERT_NE(strict, std::string::npos) << history.substr(0, 600);
  ASSERT_NE(after, std::string::npos) << history.substr(0, 600);
  EXPECT_LT(strict, after);
  EXPECT_EQ(history.find(",strict_", after), std::string::npos);
}

TEST_F(RobustTune, ASafetyGateChecksTheTunedDesignAndSaysSo) {
  const fs::path config = write("t.yaml", kConfig + "  gate_draws: 6\n  gate_max_ratio: 1.5\n");
  const fs::path out = dir_ / "out";
  const RunResult r = run("tune '" + config.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("safety gate (6 fresh draws, "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("above 1.5 x on "), std::string::npos) << r.out;
  const std::string summary = slurp(out / "summary.yaml");
  for (const char* key : {"safety_gate:", "draws: 6", "max_ratio: 1.5", "checks:", "step_kept:", "kept:"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
  // Without the key there is no gate, and nothing about one.
  const fs::path plain = write("p.yaml", kConfig);
  const RunResult p = run("tune '" + plain.string() + "' -o '" + (dir_ / "plain").string() + "'");
  ASSERT_EQ(p.exit_code, 0) << p.err << p.out;
  EXPECT_EQ(p.out.find("safety gate"), std::string::npos) << p.out;
  EXPECT_EQ(slurp(dir_ / "plain" / "summary.yaml").find("safety_gate"), std::string::npos);
}

}  // namespace
