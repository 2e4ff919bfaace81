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

namespace {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class Simulate : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("flemc_simulate_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  RunResult run(const std::string& args) const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string command = std::string("'") + FLEMC_BINARY + "' " + args + " >'" +
                                out.string() + "' 2>'" + err.string() + "'";
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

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

}  // namespace
