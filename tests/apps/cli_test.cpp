// The flemc executable: sub-commands, exit codes (0 ok, 1 runtime failure, 2 usage/config
// error) and `flemc config` end to end.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/command_test_fixture.hpp"
#include "flemc/config/config.hpp"

namespace flemc {
namespace {

namespace fs = std::filesystem;
using test::RunResult;
using test::slurp;

class Cli : public test::CommandTest {};

const std::string kDemo = std::string(FLEMC_SOURCE_DIR) + "/data/configs/demo.yaml";

TEST_F(Cli, HelpListsEverySubCommand) {
  const RunResult r = run("--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const std::string sub :
       {"plan", "simulate", "analyze", "campaign", "tune", "identify", "demo", "config", "log"}) {
    EXPECT_NE(r.out.find("\n  " + sub + " "), std::string::npos) << sub << " missing in:\n" << r.out;
  }
}

TEST_F(Cli, Version) {
  const RunResult r = run("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("flemc ", 0), 0u) << r.out;
}

TEST_F(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("no-such-command").exit_code, 2);
  EXPECT_EQ(run("config").exit_code, 2);
  EXPECT_EQ(run("config --defaults --check x.yaml").exit_code, 2);
}

TEST_F(Cli, LogSummarisesAUlogAndRejectsAMissingFile) {
  const RunResult ok = run("log '" + std::string(FLEMC_SOURCE_DIR) + "/data/logs/cubeorange-mc-hop.ulg'");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("vehicle_attitude[0]"), std::string::npos) << ok.out;
  const RunResult missing = run("log '" + (dir_ / "absent.ulg").string() + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("absent.ulg"), std::string::npos) << missing.err;
}

// The demo on a small-budget copy of every demo.yaml section (tests/apps/data/demo-quick.yaml):
// each stage's files exist and the summary has a row per stage, read back from those files.
TEST_F(Cli, DemoRunsEveryStageAndPrintsTheSummary) {
  const fs::path out = dir_ / "demo";
  const RunResult r = run("demo '" + std::string(FLEMC_SOURCE_DIR) +
                          "/tests/apps/data/demo-quick.yaml' --no-plot -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  for (const char* file : {"plan/trajectory.yaml", "plan/summary.yaml", "simulate/metrics.yaml",
                           "simulate/windy/fl_emc/log.csv", "tune/gains.yaml", "tune/summary.yaml",
                           "simulate-tuned/metrics.yaml", "identify/vehicle.yaml",
                           "identify/identification.yaml"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  for (const char* row : {"hover rotor speed [rad/s]", "segments, duration [s]",
                          "windy fl_emc rms pos [mm] default -> tuned",
                          "windy se3 rms pos [mm] default -> tuned",
                          "fl_emc training cost initial -> tuned",
                          "k_f/m [N/(kg (rad/s)^2)] identified / true", "wall time [s]"}) {
    EXPECT_NE(r.out.find(row), std::string::npos) << row << " missing in:\n" << r.out;
  }
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
}

TEST_F(Cli, DemoConfigIsValid) {
  const RunResult r = run("config --check '" + kDemo + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(Cli, DemoStopsAtTheFirstFailingStage) {
  // One waypoint is no plan: the demo stops there (at loading or in the plan stage).
  const fs::path config = write("bad-demo.yaml", "vehicle: hummingbird\nplan:\n  waypoints: [[0, 0, 1]]\n");
  const RunResult r = run("demo '" + config.string() + "' --no-plot -o '" + (dir_ / "bad").string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("plan"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "simulate")) << "later stages must not run";
}
TEST_F(Cli, DefaultsPrintValidYamlThatChecksAndLoadsBack) {
  const RunResult defaults = run("config --defaults");
  ASSERT_EQ(defaults.exit_code, 0) << defaults.err;
  const fs::path file = write("defaults.yaml", defaults.out);
  EXPECT_EQ(loadConfigFile(file).vehicle, Config{}.vehicle);
  const RunResult check = run("config --check '" + file.string() + "'");
  EXPECT_EQ(check.exit_code, 0) << check.err;
}

TEST_F(Cli, CheckPrintsTheResolvedVehicleAndDerivedFigures) {
  const RunResult r = run("config --check '" + kDemo + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Vehicle hummingbird = loadConfigString("vehicle: hummingbird\n", "<text>").vehicle;
  // The output is itself a config: the resolved vehicle, presets expanded.
  EXPECT_EQ(loadConfigFile(write("resolved.yaml", r.out)).vehicle, hummingbird);
  for (const std::string key : {"hover_rotor_speed: 441.684 rad/s", "zeta_min:", "zeta_max:",
                                "torque_limits:"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " missing in:\n" << r.out;
  }
}

// With an identified disturbance model the check says where each group's predictor gains came
// from: a coloured channel gives a Kalman block, a white one the bandwidth design.
TEST_F(Cli, CheckSaysWhereThePredictorGainsCameFrom) {
  const std::string white =
      "{model: white, sigma: 0.0, correlation_time_s: 0.0, intensity: 0.0, white_noise_sigma: "
      "0.05, emc_disturbance_order: 1}\n";
  write("identification.yaml",
        "disturbance:\n"
        "  specific_force_x: {model: gauss_markov, sigma: 0.034, correlation_time_s: 0.0156, "
        "intensity: 0.1499, white_noise_sigma: 0.0488, emc_disturbance_order: 1}\n"
        "  specific_force_y: " + white + "  specific_force_z: " + white +
        "  angular_acceleration_x: " + white + "  angular_acceleration_y: " + white +
        "  angular_acceleration_z: " + white);
  const std::string base = "vehicle: hummingbird\nsimulation: {hover: {position: [0, 0, 1], duration: 1}}\n";
  const RunResult with_model = run(
      "config --check '" +
      write("model.yaml", base + "controller:\n  fl_emc:\n    disturbance_model: {file: identification.yaml}\n")
          .string() +
      "'");
  ASSERT_EQ(with_model.exit_code, 0) << with_model.err;
  for (const std::string line : {"#   fl_emc disturbance model: ", "#   fl_emc   horizontal: order",
                                 "from specific_force_x, Kalman predictor gain",
                                 "predictor from bandwidths (identified channel white)"}) {
    EXPECT_NE(with_model.out.find(line), std::string::npos) << line << " missing in:\n" << with_model.out;
  }
  const RunResult without = run("config --check '" + write("plain.yaml", base).string() + "'");
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_EQ(without.out.find("#   fl_emc disturbance model:"), std::string::npos) << without.out;
}

TEST_F(Cli, BadConfigExitsWithTwoAndNamesKeyFileAndLine) {
  const fs::path file = write("bad.yaml", "vehicle:\n  preset: iris\n  mass: -1\n");
  const RunResult r = run("config --check '" + file.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(file.string() + ":3:9: vehicle.mass: must be > 0"), std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  const RunResult missing = run("config --check '" + (dir_ / "nope.yaml").string() + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no such file"), std::string::npos) << missing.err;

  const fs::path typo = write("typo.yaml", "vehicle:\n  preset: iris\n  inertai: [1, 1, 1]\n");
  const RunResult t = run("config --check '" + typo.string() + "'");
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find(":3:3: vehicle.inertai: unknown key; did you mean 'inertia'?"),
            std::string::npos)
      << t.err;
}

// The check applies the commands' up-front rules too: a tune parameter the controller does not
// offer stops the check as it would stop tune.
TEST_F(Cli, CheckAppliesTheRulesOfEveryCommand) {
  const fs::path tune = write("tune.yaml",
                              "vehicle: hummingbird\ntune:\n  controllers: [fl_emc]\n  parameters:\n"
                              "    fl_emc: [{name: no.such.gain, lower: 1, upper: 2}]\n"
                              "  training: [{name: a}]\n");
  const RunResult t = run("config --check '" + tune.string() + "'");
  EXPECT_EQ(t.exit_code, 2) << t.err;
  EXPECT_NE(t.err.find("tune: fl_emc: tune.parameters.fl_emc: unknown parameter 'no.such.gain'"),
            std::string::npos)
      << t.err;
}

}  // namespace
}  // namespace flemc
