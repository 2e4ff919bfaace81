// flemc tune end to end: files, exit codes, determinism, interrupt and resume.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "flemc/config/config.hpp"
#include "flemc/control/fl_emc_options.hpp"
#include "flemc/control/se3_controller.hpp"
#include "flemc/schema/reader.hpp"
#include "flemc/tune/history.hpp"
#include "flemc/tune/text_io.hpp"

extern char** environ;

#include "support/command_test_fixture.hpp"

namespace flemc {
namespace {

namespace fs = std::filesystem;
using test::RunResult;

/// A small tune config: hover reference, two short training scenarios, one validation one.
std::string tuneConfig(const std::string& controllers, int max_evaluations,
                       const std::string& extra = "") {
  return "vehicle: hummingbird\n"
         "simulation:\n"
         "  hover: {position: [0, 0, 1], yaw: 0.1, duration: 2}\n"
         "tune:\n"
         "  controllers: " +
         controllers +
         "\n"
         "  max_evaluations: " +
         std::to_string(max_evaluations) +
         "\n"
         "  checkpoint_every: 5\n"
         "  threads: 2\n" +
         extra +
         "  training:\n"
         "    - {name: wind, initial_error: {position: [0.2, -0.1, 0.1]}, wind: {mean: [2, 0, 0]}, "
         "seed: 11}\n"
         "    - {name: mass, initial_error: {position: [-0.1, 0.2, 0]}, mismatch: {mass_scale: "
         "1.15}, "
         "seed: 12}\n"
         "  validation:\n"
         "    - {name: wind_v, initial_error: {position: [0.1, 0.2, -0.1]}, wind: {mean: [0, 2, "
         "0]}, "
         "seed: 21}\n";
}

class TuneCommand : public test::CommandTest {
 protected:
  RunResult tune(const fs::path& config, const std::string& args) const {
    return run("tune '" + config.string() + "' " + args);
  }
};

/// gains.yaml read back with the config reader, as the controller: section.
struct GainsFile {
  FlEmcOptions fl_emc;
  Se3Options se3;
  IndiOptions indi;
  template <class V>
  void visit(V& v) {
    v.field("fl_emc", fl_emc, "");
    v.field("se3", se3, "");
    v.field("indi", indi, "");
  }
};

TEST_F(TuneCommand, WritesGainsHistoryAndSummary) {
  const fs::path config = write("c.yaml", tuneConfig("[fl_emc]", 24));
  const fs::path out = dir_ / "out";
  const RunResult r = tune(config, "-o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("fl_emc: training cost"), std::string::npos) << r.out;
  // Not a terminal: plain lines, no carriage returns.
  EXPECT_EQ(r.out.find('\r'), std::string::npos);

  GainsFile gains;
  ConfigReader reader;
  ASSERT_NO_THROW(reader.readFile(out / "gains.yaml", gains));

  const Config c = loadConfigFile(config);
  const YAML::Node summary = YAML::LoadFile((out / "summary.yaml").string());
  EXPECT_EQ(summary["status"].as<std::string>(), "finished");
  const YAML::Node fl = summary["controllers"]["fl_emc"];
  EXPECT_EQ(fl["evaluations"].as<int>(), 24);
  EXPECT_EQ(fl["global"]["nlopt_result_name"].as<std::string>(), "MAXEVAL_REACHED");
  EXPECT_TRUE(fl["tuned"]["validation_cost"]);
  EXPECT_GT(fl["validation_metrics"]["wind_v"]["rms_position_error_m"]["tuned"].as<double>(), 0.0);
  EXPECT_FALSE(fl["validation_metrics"]["wind_v"]["diverged"]["tuned"].as<bool>());
  EXPECT_LE(fl["tuned"]["training_cost"].as<double>(), fl["initial"]["training_cost"].as<double>());
  // The tuned parameters in the summary are the ones in gains.yaml.
  EXPECT_EQ(fl["tuned"]["parameters"]["horizontal.predictor.bandwidth"].as<double>(),
            gains.fl_emc.horizontal.predictor.bandwidth_hz);

  // The history: every evaluation, parseable with the tuned space's columns.
  const std::string history = readWholeFile(out / "history.csv");
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'), 25);  // header + 24
  EXPECT_EQ(history.rfind("evaluation,stage,horizontal.control.bandwidth,", 0), 0u) << history;
  // No temporary files are left behind.
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST_F(TuneCommand, TwoRunsGiveTheSameGainsAndHistory) {
  const fs::path config = write("c.yaml", tuneConfig("[fl_emc, se3]", 16));
  ASSERT_EQ(tune(config, "-o '" + (dir_ / "a").string() + "'").exit_code, 0);
  // A different thread count must not change anything either.
  ASSERT_EQ(tune(config, "--threads 1 -o '" + (dir_ / "b").string() + "'").exit_code, 0);
  for (const std::string file : {"gains.yaml", "history_fl_emc.csv", "history_se3.csv"}) {
    EXPECT_EQ(readWholeFile(dir_ / "a" / file), readWholeFile(dir_ / "b" / file)) << file;
  }
}

TEST_F(TuneCommand, ResumeFromAPartialHistoryEndsLikeAnUninterruptedRun) {
  const fs::path config = write("c.yaml", tuneConfig("[fl_emc]", 30));
  const fs::path full = dir_ / "full";
  ASSERT_EQ(tune(config, "-o '" + full.string() + "'").exit_code, 0);
  // What an interrupted run leaves: its files with the first 17 evaluations in the history.
  const fs::path part = dir_ / "part";
  fs::copy(full, part, fs::copy_options::recursive);
  const std::string history = readWholeFile(full / "history.csv");
  std::size_t cut = 0;
  for (int line = 0; line < 1 + 17; ++line) cut = history.find('\n', cut) + 1;
  std::ofstream(part / "history.csv") << history.substr(0, cut);
  const RunResult r = tune(config, "--resume '" + part.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(17 replayed)"), std::string::npos) << r.out;
  EXPECT_EQ(readWholeFile(part / "history.csv"), history);
  EXPECT_EQ(readWholeFile(part / "gains.yaml"), readWholeFile(full / "gains.yaml"));
  // A history from another config is refused.
  const fs::path other = write("other.yaml", tuneConfig("[fl_emc]", 30, "  seed: 5\n"));
  const RunResult refused = tune(other, "--resume '" + full.string() + "'");
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("differs from the stored run at tune.seed"), std::string::npos)
      << refused.err;
}

// Any change of what the run computes is refused, naming the key; the wall-clock limit, the
// threads and the progress and checkpoint rates may change.
TEST_F(TuneCommand, ResumeRefusesAChangedConfigNamingTheFirstKeyThatDiffers) {
  const fs::path config = write("c.yaml", tuneConfig("[fl_emc]", 12));
  const fs::path out = dir_ / "out";
  ASSERT_EQ(tune(config, "-o '" + out.string() + "'").exit_code, 0);
  const fs::path weights = write(
      "weights.yaml", tuneConfig("[fl_emc]", 12, "  cost: {position: 20, yaw: 1, effort: 0}\n"));
  RunResult r = tune(weights, "--resume '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("at tune.cost.position (stored 10.0, now 20.0)"), std::string::npos) << r.err;
  std::string heavier = tuneConfig("[fl_emc]", 12);
  const std::string preset_line = "vehicle: hummingbird";
  ASSERT_NE(heavier.find(preset_line), std::string::npos);
  heavier.replace(heavier.find(preset_line), preset_line.size(),
                  "vehicle: {preset: hummingbird, mass: 0.7}");
  const fs::path vehicle = write("vehicle.yaml", heavier);
  r = tune(vehicle, "--resume '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("at vehicle.mass"), std::string::npos) << r.err;
  const std::string before = readWholeFile(out / "history.csv");
  const fs::path budget = write(
      "budget.yaml", tuneConfig("[fl_emc]", 12, "  max_wall_time: 900\n  progress_period: 3\n"));
  r = tune(budget, "--threads 1 --resume '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(readWholeFile(out / "history.csv"), before);
}

// A wall-clock stop depends on the machine's speed: the gains are published for inspection,
// but the run fails and says so.
TEST_F(TuneCommand, AWallTimeStopIsReportedAsAFailureNotAsTunedGains) {
  const fs::path config = write("c.yaml", tuneConfig("[fl_emc]", 100000, "  max_wall_time: 0.3\n"));
  const fs::path out = dir_ / "out";
  const RunResult r = tune(config, "-o '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("stopped by tune.max_wall_time"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not the outcome of the budget"), std::string::npos) << r.err;
  const YAML::Node summary = YAML::LoadFile((out / "summary.yaml").string());
  EXPECT_EQ(summary["status"].as<std::string>(), "stopped_by_wall_time");
  EXPECT_LT(summary["controllers"]["fl_emc"]["evaluations"].as<int>(), 100000);
}

TEST_F(TuneCommand, ASecondTuneIntoTheSameFolderIsRefusedWhileTheFirstRuns) {
  const fs::path config = write("c.yaml", tuneConfig("[fl_emc]", 100000));
  const fs::path out = dir_ / "out";
  const std::string binary = FLEMC_BINARY;
  std::vector<std::string> args{binary, "tune", config.string(), "-o", out.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  constexpr auto kPoll = std::chrono::milliseconds(20);
  constexpr int kMaxPolls = 1500;  // 30 s: only reached if the command hangs
  for (int i = 0; i < kMaxPolls && !fs::exists(out / "history.csv"); ++i)
    std::this_thread::sleep_for(kPoll);
  const RunResult second = tune(config, "-o '" + out.string() + "'");
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_EQ(second.exit_code, 1) << second.err;
  EXPECT_NE(second.err.find("in use by another flemc process (process id " + std::to_string(pid)),
            std::string::npos)
      << second.err;
  // The first run's result is its own: one config, one history.
  const YAML::Node summary = YAML::LoadFile((out / "summary.yaml").string());
  const std::string history = readWholeFile(out / "history.csv");
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'),
            summary["controllers"]["fl_emc"]["evaluations"].as<int>() + 1);
}

TEST_F(TuneCommand, SigintLeavesHistoryAndBestGainsAndSaysHowToResume) {
  const fs::path config = write("c.yaml", tuneConfig("[fl_emc]", 5000));
  const fs::path out = dir_ / "out";
  const std::string binary = FLEMC_BINARY;
  const std::string log = (dir_ / "log.txt").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, (log + ".err").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> args{binary, "tune", config.string(), "-o", out.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // Wait (bounded) for the first checkpoint, then interrupt.
  constexpr auto kPoll = std::chrono::milliseconds(20);
  constexpr int kMaxPolls = 1500;  // 30 s: only reached if the command hangs
  for (int i = 0; i < kMaxPolls && !fs::exists(out / "history.csv"); ++i) {
    std::this_thread::sleep_for(kPoll);
  }
  ASSERT_TRUE(fs::exists(out / "history.csv"));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping gracefully";
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = readWholeFile(log + ".err");
  EXPECT_NE(err.find("interrupted after"), std::string::npos) << err;
  EXPECT_NE(err.find("--resume"), std::string::npos) << err;

  const YAML::Node summary = YAML::LoadFile((out / "summary.yaml").string());
  EXPECT_EQ(summary["status"].as<std::string>(), "interrupted");
  EXPECT_EQ(summary["controllers"]["fl_emc"]["stop_reason"].as<std::string>(), "interrupted");
  const int evaluations = summary["controllers"]["fl_emc"]["evaluations"].as<int>();
  EXPECT_LT(evaluations, 5000);
  const std::string history = readWholeFile(out / "history.csv");
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'), evaluations + 1);
  GainsFile gains;
  ConfigReader reader;
  EXPECT_NO_THROW(reader.readFile(out / "gains.yaml", gains));
}

TEST_F(TuneCommand, BadInputExitsWithTwoAndAClearMessage) {
  struct Case {
    std::string extra;
    std::string expected;
  };
  const Case cases[] = {
      {"  algorithm: GN_MLSL\n", "tune.algorithm"},
      {"  local_algorithm: LN_NEWUOA\n", "tune.local_algorithm"},
      {"  max_wall_time: 0\n", "tune.max_wall_time"},
      {"  parameters:\n    fl_emc:\n      - {name: yaw.control.bandwidth, lower: 3, upper: 1}\n",
       "must be above the lower bound"},
      {"  parameters:\n    fl_emc:\n      - {name: yaw.control.bandwidth, lower: 0, upper: 3}\n",
       "log-scale"},
      {"  parameters:\n    fl_emc:\n      - {name: yaw.bandwidth, lower: 1, upper: 3}\n",
       "unknown parameter 'yaw.bandwidth'"},
      {"  parameters:\n    fl_emc:\n      - {name: yaw.control.bandwidth, lower: 3, upper: 5}\n",
       "outside its bounds"},
      // 100 ms is 50 control steps at 500 Hz, more than the predictors compensate: refused
      // before the first evaluation, not when the search first gets there.
      {"  parameters:\n    fl_emc:\n      - {name: measurement_latency.position, lower: 0, "
       "upper: 0.1, scale: linear}\n",
       "'measurement_latency.position' at its upper bound 0.1 builds no controller at scenario "
       "'wind' (500 Hz)"},
  };
  for (const auto& c : cases) {
    const fs::path config = write("bad.yaml", tuneConfig("[fl_emc]", 10, c.extra));
    const RunResult r = tune(config, "-o '" + (dir_ / "out").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << c.extra << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.extra << r.err;
  }
  const fs::path zero = write("zero.yaml", tuneConfig("[fl_emc]", 0));
  RunResult r = tune(zero, "-o '" + (dir_ / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("tune.max_evaluations"), std::string::npos) << r.err;

  const fs::path empty = write("empty.yaml", "vehicle: hummingbird\nsimulation:\n  hover: {}\n");
  r = tune(empty, "-o '" + (dir_ / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("tune.training: the training scenario list is empty"), std::string::npos)
      << r.err;

  const fs::path ok = write("ok.yaml", tuneConfig("[fl_emc]", 10));
  r = tune(ok, "--resume '" + (dir_ / "nowhere").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no such folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));  // nothing written for a refused config
}

}  // namespace
}  // namespace flemc
