// flemc simulate end to end: logs, metrics.yaml, the table, determinism, bad configs.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/command_test_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using flemc::test::RunResult;
using flemc::test::slurp;

class Simulate : public flemc::test::CommandTest {};

const std::string kConfig = R"(vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3]
  hover: {position: [0, 0, 1], duration: 2}
  scenarios:
    - name: offset
      initial_error: {position: [0.2, 0, -0.1]}
    - name: noisy
      sensors:
        position: {noise: 0.002}
        gyro: {noise: 0.005}
      wind: {mean: [2, 0, 0], turbulence: {intensity: [0.3, 0.3, 0.1]}}
      seed: 7
)";

TEST_F(Simulate, WritesLogsMetricsAndTable) {
  const fs::path config = write("sim.yaml", kConfig);
  const fs::path out = dir_ / "out";
  const RunResult r = run("simulate '" + config.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const std::string scenario : {"offset", "noisy"}) {
    for (const std::string controller : {"fl_emc", "se3"}) {
      const fs::path log = out / scenario / controller / "log.csv";
      ASSERT_TRUE(fs::exists(log)) << log;
      std::ifstream in(log);
      std::string header, line;
      std::getline(in, header);
      EXPECT_EQ(header.rfind("t,px,py,pz,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ax,ay,az,m1,m2,m3,m4,"
                             "rpm1,rpm2,rpm3,rpm4,px_ref,py_ref,pz_ref,yaw_ref",
                             0),
                0u)
          << header;
      int rows = 0;
      while (std::getline(in, line)) {
        ++rows;
        EXPECT_EQ(line.find("nan"), std::string::npos);
        EXPECT_EQ(line.find("inf"), std::string::npos);
      }
      EXPECT_EQ(rows, 1000);  // 2 s at 500 Hz
      EXPECT_NE(r.out.find(controller), std::string::npos);
    }
    EXPECT_NE(r.out.find(scenario), std::string::npos) << r.out;
  }
  const YAML::Node metrics = YAML::LoadFile((out / "metrics.yaml").string());
  for (const std::string key : {"rms_position_error_m", "max_position_error_m", "rms_yaw_error_rad",
                                "max_tilt_rad", "saturation_fraction", "rms_torque_Nm", "diverged",
                                "diverged_at_s", "wall_time_s"}) {
    EXPECT_TRUE(metrics["scenarios"]["offset"]["fl_emc"][key]) << key;
  }
  // The initial error is 0.224 m, so the maximum error is at least that.
  EXPECT_GE(metrics["scenarios"]["offset"]["se3"]["max_position_error_m"].as<double>(), 0.2236);
  EXPECT_FALSE(metrics["scenarios"]["noisy"]["fl_emc"]["diverged"].as<bool>());
  EXPECT_NE(r.out.find("relative to fl_emc"), std::string::npos) << r.out;
  // No temporary files left next to the outputs.
  for (const auto& entry : fs::recursive_directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
}

TEST_F(Simulate, SameConfigGivesIdenticalLogs) {
  const fs::path config = write("sim.yaml", kConfig);
  ASSERT_EQ(run("simulate '" + config.string() + "' -o '" + (dir_ / "a").string() + "'").exit_code, 0);
  ASSERT_EQ(run("simulate '" + config.string() + "' -o '" + (dir_ / "b").string() + "'").exit_code, 0);
  for (const std::string controller : {"fl_emc", "se3"}) {
    const std::string log = "noisy/" + controller + "/log.csv";
    EXPECT_EQ(slurp(dir_ / "a" / log), slurp(dir_ / "b" / log)) << log;
  }
}

TEST_F(Simulate, BadScenarioConfigExitsWithTwoNamingKeyAndLine) {
  std::string text = kConfig;
  text.replace(text.find("seed: 7"), 7, "controller_rate: 300");
  const fs::path config = write("bad.yaml", text);
  const RunResult r = run("simulate '" + config.string() + "' -o '" + (dir_ / "o").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml:13:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("simulation.scenarios[1].controller_rate: must divide physics_rate"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "o" / "metrics.yaml"));

  const fs::path no_reference = write("noref.yaml", "vehicle: hummingbird\n");
  const RunResult n = run("simulate '" + no_reference.string() + "' -o '" + (dir_ / "o").string() + "'");
  EXPECT_EQ(n.exit_code, 2);
  EXPECT_NE(n.err.find("simulation"), std::string::npos) << n.err;

  EXPECT_EQ(run("simulate").exit_code, 2);
  EXPECT_EQ(run("simulate '" + (dir_ / "missing.yaml").string() + "'").exit_code, 2);
}

TEST_F(Simulate, IndiFliesBesideTheOthersAndItsBadGainsExitWithTwo) {
  std::string text = kConfig;
  text.replace(text.find("[fl_emc, se3]"), 13, "[fl_emc, se3, indi]");
  const fs::path config = write("indi.yaml", text);
  const fs::path out = dir_ / "out";
  const RunResult r = run("simulate '" + config.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "noisy" / "indi" / "log.csv"));
  const YAML::Node metrics = YAML::LoadFile((out / "metrics.yaml").string());
  EXPECT_FALSE(metrics["scenarios"]["noisy"]["indi"]["diverged"].as<bool>());
  EXPECT_NE(r.out.find("indi"), std::string::npos) << r.out;

  // A field rule (with the file and line) and the rule that needs the scenario's rate: both
  // before any output is written.
  const fs::path bad_gain = write("bad_gain.yaml", text + "controller:\n  indi: {kOmega: -3}\n");
  const RunResult g = run("simulate '" + bad_gain.string() + "' -o '" + (dir_ / "g").string() + "'");
  EXPECT_EQ(g.exit_code, 2);
  EXPECT_NE(g.err.find("bad_gain.yaml:15:"), std::string::npos) << g.err;
  EXPECT_NE(g.err.find("controller.indi.kOmega"), std::string::npos) << g.err;
  const fs::path nyquist = write("nyquist.yaml", text + "controller: {indi: {filter_cutoff: 250}}\n");
  const RunResult n = run("simulate '" + nyquist.string() + "' -o '" + (dir_ / "n").string() + "'");
  EXPECT_EQ(n.exit_code, 2);
  EXPECT_NE(n.err.find("controller.indi.filter_cutoff: must be below half the controller rate"),
            std::string::npos)
      << n.err;
  EXPECT_FALSE(fs::exists(dir_ / "n"));
}

// A short planned reference (fixed allocation: no optimiser in the test) and one scenario
// with noise, so that the logs depend on every sample of the reference and on the gains.
const std::string kPlanConfig = R"(vehicle: hummingbird
plan:
  waypoints: [[0, 0, 1], [1, 0.5, 1.2], [2, 0, 1]]
  segment_times: [1.5, 1.5]
  yaw: {mode: waypoints, values: [0, 0.5, 1.0]}
  time_allocation: {method: fixed}
simulation:
  controllers: [fl_emc, se3]
  scenarios:
    - name: planned
      sensors: {position: {noise: 0.002}, gyro: {noise: 0.005}}
      seed: 3
)";

std::string withoutWallTime(const std::string& metrics) {
  std::istringstream in(metrics);
  std::string line, out;
  while (std::getline(in, line))
    if (line.find("wall_time_s") == std::string::npos) out += line + "\n";
  return out;
}

TEST_F(Simulate, TrajectoryFileFliesTheSameReferenceAsThePlanSection) {
  const fs::path config = write("plan.yaml", kPlanConfig);
  ASSERT_EQ(run("plan '" + config.string() + "' -o '" + (dir_ / "plan").string() + "'").exit_code,
            0);
  // No reference key: the plan: section is planned; --trajectory: the file plan wrote.
  const RunResult a = run("simulate '" + config.string() + "' -o '" + (dir_ / "a").string() + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const RunResult b = run("simulate '" + config.string() + "' --trajectory '" +
                          (dir_ / "plan" / "trajectory.yaml").string() + "' -o '" +
                          (dir_ / "b").string() + "'");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  for (const std::string controller : {"fl_emc", "se3"}) {
    const std::string log = "planned/" + controller + "/log.csv";
    const std::string text = slurp(dir_ / "a" / log);
    EXPECT_GT(text.size(), 1000u);
    EXPECT_EQ(text, slurp(dir_ / "b" / log)) << log;
  }
  EXPECT_EQ(withoutWallTime(slurp(dir_ / "a" / "metrics.yaml")),
            withoutWallTime(slurp(dir_ / "b" / "metrics.yaml")));
  // The reference is the plan: 3 s at 500 Hz.
  std::ifstream in(dir_ / "a" / "planned" / "fl_emc" / "log.csv");
  std::string line;
  int rows = -1;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 1500);
  // --trajectory replaces a hover reference of the config as well.
  std::string hover = kPlanConfig;
  hover.replace(hover.find("  controllers"), 0, "  hover: {position: [5, 5, 5], duration: 1}\n");
  const fs::path hover_config = write("hover.yaml", hover);
  const RunResult c = run("simulate '" + hover_config.string() + "' --trajectory '" +
                          (dir_ / "plan" / "trajectory.yaml").string() + "' -o '" +
                          (dir_ / "c").string() + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(slurp(dir_ / "a" / "planned/fl_emc/log.csv"),
            slurp(dir_ / "c" / "planned/fl_emc/log.csv"));
}

TEST_F(Simulate, GainsFileReplacesTheControllerSection) {
  const std::string gains_text =
      "fl_emc:\n  horizontal: {control: {bandwidth: 0.8}, predictor: {bandwidth: 4}}\n"
      "se3:\n  kx: 16\n";
  const fs::path gains = write("gains.yaml", gains_text);
  std::string inline_config = kPlanConfig;
  std::string indented;
  {
    std::istringstream in(gains_text);
    std::string line;
    while (std::getline(in, line)) indented += "  " + line + "\n";
  }
  inline_config.replace(inline_config.find("simulation:"), 0, "controller:\n" + indented);
  const fs::path config = write("plan.yaml", kPlanConfig);
  const fs::path with_section = write("inline.yaml", inline_config);
  const auto simulate = [&](const fs::path& cfg, const std::string& extra, const std::string& out) {
    const RunResult r =
        run("simulate '" + cfg.string() + "' " + extra + " -o '" + (dir_ / out).string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return slurp(dir_ / out / "planned" / "fl_emc" / "log.csv") +
           slurp(dir_ / out / "planned" / "se3" / "log.csv");
  };
  const std::string defaults = simulate(config, "", "defaults");
  const std::string from_file = simulate(config, "--gains '" + gains.string() + "'", "file");
  const std::string from_section = simulate(with_section, "", "section");
  EXPECT_NE(defaults, from_file);
  EXPECT_EQ(from_file, from_section);
  // --gains overrides the config's own controller: section.
  EXPECT_EQ(simulate(with_section, "--gains '" + write("empty.yaml", "{}\n").string() + "'",
                     "reset"),
            defaults);
}

TEST_F(Simulate, BadTrajectoryOrGainsFilesExitWithTwoNamingTheFile) {
  const fs::path config = write("plan.yaml", kPlanConfig);
  const std::string out = " -o '" + (dir_ / "o").string() + "'";
  const auto expectUsageError = [&](const std::string& args, const std::string& fragment) {
    const RunResult r = run("simulate '" + config.string() + "' " + args + out);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "o" / "metrics.yaml"));
  };
  const std::string missing = (dir_ / "missing.yaml").string();
  expectUsageError("--trajectory '" + missing + "'", missing);
  expectUsageError("--gains '" + missing + "'", missing);
  const fs::path broken = write("broken_trajectory.yaml",
                                "position_degree: 7\nyaw_degree: 0\nyaw_mode: constant\n"
                                "segments:\n  - {duration: 1, x: [0], y: [0], z: [1], yaw: [0]}\n");
  expectUsageError("--trajectory '" + broken.string() + "'",
                   broken.string() + ":5: segments[0].x: expected 8 coefficients");
  const fs::path csv = write("trajectory.csv", "t,x\n0,0\n");
  expectUsageError("--trajectory '" + csv.string() + "'", csv.string());
  const fs::path bad_gains = write("bad_gains.yaml", "fl_emc:\n  horizontl: {}\n");
  expectUsageError("--gains '" + bad_gains.string() + "'", "bad_gains.yaml:2");
  // A trajectory: key in the config is relative to the config's folder and named on error.
  std::string keyed = kPlanConfig;
  keyed.replace(keyed.find("  controllers"), 0, "  trajectory: nowhere/trajectory.yaml\n");
  const fs::path keyed_config = write("keyed.yaml", keyed);
  const RunResult r = run("simulate '" + keyed_config.string() + "'" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir_ / "nowhere" / "trajectory.yaml").string()), std::string::npos)
      << r.err;
}

}  // namespace
