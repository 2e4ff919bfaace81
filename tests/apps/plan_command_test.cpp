// `flemc plan CONFIG -o DIR` end to end: the files and their columns, and every class of bad
// input (clear message, non-zero exit, nothing left behind).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "flemc/logs/output_folder.hpp"
#include "support/command_test_fixture.hpp"

namespace flemc {
namespace {

namespace fs = std::filesystem;
using test::RunResult;
using test::slurp;

class PlanCommand : public test::CommandTest {
 protected:
  /// A config with the hummingbird preset and the given plan section.
  fs::path config(const std::string& plan) const {
    const fs::path file = dir_ / "config.yaml";
    std::ofstream(file) << "vehicle: hummingbird\nplan:\n" << plan;
    return file;
  }
  /// Runs plan on `plan`, expects failure with `fragment` in the message and no output folder.
  void expectRejected(const std::string& plan, const std::string& fragment, int code) const {
    const fs::path out = dir_ / "out";
    const RunResult r = run("plan '" + config(plan).string() + "' -o '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "message: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << "output left behind for: " << plan;
  }

};

const std::string kWaypoints = "  waypoints: [[0, 0, 1], [2, 1, 1.5], [4, 0, 1.2], [3, 3, 2]]\n";

TEST_F(PlanCommand, DemoWritesEveryFileWithTheDocumentedColumns) {
  const fs::path out = dir_ / "plan";
  const RunResult r =
      run("plan '" + std::string(FLEMC_SOURCE_DIR) + "/data/configs/demo.yaml' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"trajectory.csv", "trajectory.yaml", "crazyswarm.csv", "summary.yaml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  std::istringstream csv(slurp(out / "trajectory.csv"));
  std::string header, first, line, last;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "t,x,y,z,vx,vy,vz,ax,ay,az,jx,jy,jz,sx,sy,sz,yaw,yaw_rate,yaw_acc,roll,pitch,wx,wy,wz,zeta,"
            "chi,u1_ddot,ux,uy,uz,thrust,tau_x,tau_y,tau_z");
  std::getline(csv, first);
  int rows = 1;
  while (std::getline(csv, line)) {
    last = line;
    ++rows;
  }
  EXPECT_EQ(first.substr(0, 2), "0,");
  const std::string summary = slurp(out / "summary.yaml");
  for (const char* key : {"total_time_s:", "cost:", "segments: 7", "solve_time_ms:", "feasible: true",
                          "max_speed:", "max_tilt:", "max_torque_z:", "margin:"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  }
  // 100 Hz from 0 to the end, both end points included.
  const double total = std::stod(summary.substr(summary.find("total_time_s:") + 13));
  const int steps = static_cast<int>(std::floor(total * 100.0));
  EXPECT_EQ(rows, steps + 1 + (total - steps / 100.0 > 1e-9 ? 1 : 0));
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), total, 1e-9);
  const std::string cs = slurp(out / "crazyswarm.csv");
  EXPECT_EQ(cs.substr(0, cs.find('\n')).substr(0, 20), "Duration,x^0,x^1,x^2");
  EXPECT_NE(slurp(out / "trajectory.yaml").find("vehicle: hummingbird"), std::string::npos);
  // No temporary files remain (the marker says the folder is a flemc result), nor staging
  // folders or the lock beside it.
  for (const auto& e : fs::directory_iterator(out)) {
    if (e.path().filename() == kOutputMarkerFile) continue;
    EXPECT_NE(e.path().filename().string()[0], '.');
  }
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_FALSE(e.path().filename().string().starts_with(".plan.")) << e.path();
}

TEST_F(PlanCommand, BadInputIsRejectedWithAClearMessageAndNoOutput) {
  expectRejected("  waypoints: [[0, 0, 1]]\n", "at least two waypoints", 2);
  expectRejected("  waypoints: [[0, 0, 1], [1, 0, 1], [1, 0, 1]]\n", "waypoints[2]", 2);
  expectRejected(kWaypoints + "  segment_times: [1, 0, 1]\n  time_allocation: {method: fixed}\n",
                 "segment_times", 2);
  expectRejected(kWaypoints + "  segment_times: [1, .inf, 1]\n  time_allocation: {method: fixed}\n",
                 "finite", 2);
  expectRejected("  waypoints: [[0, 0, 1], [.nan, 0, 1]]\n", "waypoints[1][0]", 2);
  expectRejected(kWaypoints + "  start: {velocity: [5, 0, 0]}\n  limits: {max_velocity: 3}\n",
                 "max_velocity", 2);
  expectRejected(kWaypoints + "  limits: {max_tilt: 1.6}\n", "max_tilt", 2);
  expectRejected(kWaypoints + "  yaw: {mode: waypoints, values: [0, 1]}\n", "one value per waypoint", 2);
  expectRejected(kWaypoints + "  no_such_key: 1\n", "no_such_key", 2);
}

TEST_F(PlanCommand, ATrajectoryBreakingALimitFailsUnlessAllowed) {
  // Fixed durations too short for 3 m/s: exit 1 naming the limit, no output; with
  // --allow-infeasible the files are written and a warning says what is broken.
  const std::string tight = kWaypoints + "  segment_times: [1.4, 1.4, 1.4]\n"
                                         "  time_allocation: {method: fixed}\n";
  expectRejected(tight, "violates the limits: max_speed", 1);
  const fs::path out = dir_ / "allowed";
  const RunResult r =
      run("plan '" + config(tight).string() + "' -o '" + out.string() + "' --allow-infeasible");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: the trajectory violates limits: max_speed"), std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
}

TEST_F(PlanCommand, IpoptStoppedByItsIterationLimitWritesItsFastestFeasiblePlanWithAWarning) {
  // One iteration does not converge; the points ipopt evaluated include ones that meet every
  // limit (its start), so the plan is written (exit 0) with a warning, and summary.yaml says
  // converged: false beside feasible: true.
  const fs::path out = dir_ / "out";
  const RunResult r = run("plan '" +
                          config(kWaypoints + "  time_allocation: {method: ipopt, max_iterations: 1}\n").string() +
                          "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("did not converge"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not a proven optimum"), std::string::npos) << r.err;
  const YAML::Node summary = YAML::LoadFile((out / "summary.yaml").string());
  EXPECT_FALSE(summary["converged"].as<bool>());
  EXPECT_TRUE(summary["feasible"].as<bool>());
}

const std::string kExcitation =
    "  mode: excitation\n"
    "  excitation: {center: [0, 0, 1.5], duration: 12, ramp: 1.5, min_frequency: 0.2, "
    "max_frequency: 1.0, max_iterations: 1, information_rate: 20}\n";

TEST_F(PlanCommand, ExcitationWritesThePlanFilesAndTheDesign) {
  const fs::path out = dir_ / "excite";
  const RunResult r = run("plan '" + config(kExcitation).string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("limiting:"), std::string::npos) << r.out;
  for (const char* f : {"trajectory.csv", "trajectory.yaml", "crazyswarm.csv", "summary.yaml", "excitation.yaml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_NE(slurp(out / "summary.yaml").find("feasible: true"), std::string::npos);
  const std::string design = slurp(out / "excitation.yaml");
  for (const char* key : {"scale:", "limiting:", "information_gain:", "information_gain_initial:", "psi_rad:",
                          "phases_rad:", "inertia_zz_kgm2:", "predicted_sigma:"}) {
    EXPECT_NE(design.find(key), std::string::npos) << key;
  }
  // A min-snap trajectory.yaml of 0.05 s knots: 240 segments, read back by simulate.
  EXPECT_NE(slurp(out / "summary.yaml").find("segments: 240"), std::string::npos);
}

TEST_F(PlanCommand, ExcitationThatCannotFitIsRefused) {
  // Too short for two ramps and a period of min_frequency: a config error naming the keys.
  expectRejected("  mode: excitation\n  excitation: {duration: 5, ramp: 2, min_frequency: 0.5}\n",
                 "plan.excitation.duration", 2);
  // A tilt limit of half a degree leaves almost no amplitude: a runtime failure naming the limit.
  expectRejected(kExcitation + "  limits: {max_tilt: 0.0087}\n", "max_tilt", 1);
  expectRejected(kExcitation + kWaypoints, "remove plan.waypoints", 2);
  expectRejected("  mode: excitation\n  excitation: {knot_interval: 0.2}\n", "knot_interval", 2);
}

}  // namespace
}  // namespace flemc
