// Every hostile or careless input of the hardening work, through the flemc program: a clear
// message, exit code 2 (bad input) or 1 (a failed run), within 10 s and 2 GB, and no output
// files; a log that is merely odd is summarised (exit 0) within the same bounds. The small
// inputs are the files of tests/fuzz/corpus; the large ones are made here.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/command_test_fixture.hpp"

namespace flemc {
namespace {

namespace fs = std::filesystem;
using test::RunResult;

const fs::path kCorpus = fs::path(FLEMC_SOURCE_DIR) / "tests/fuzz/corpus";
// The bounds every reproducer must keep. Under AddressSanitizer (which reserves terabytes of
// address space) the memory cap cannot be set; its run checks the time only.
constexpr double kMaxSeconds = 10.0;
constexpr long kMaxMemoryKiB = 2L * 1024 * 1024;

class HostileInput : public test::CommandTest {
 protected:
  /// `flemc <args>` under the memory cap; fails the test when it takes longer than kMaxSeconds.
  RunResult bounded(const std::string& args) const {
#if defined(__SANITIZE_ADDRESS__)
    const std::string cap;
#else
    const std::string cap = "ulimit -v " + std::to_string(kMaxMemoryKiB) + "; ";
#endif
    const fs::path out = dir_ / "stdout.txt";
    const fs::path err = dir_ / "stderr.txt";
    const std::string command = "bash -c \"" + cap + "exec '" + FLEMC_BINARY + "' " + args +
                                "\" >'" + out.string() + "' 2>'" + err.string() + "'";
    const auto start = std::chrono::steady_clock::now();
    const int status = std::system(command.c_str());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LE(seconds, kMaxSeconds) << args;
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, test::slurp(out), test::slurp(err)};
  }

  void expectRefused(const std::string& args, int code, const std::string& fragment) const {
    SCOPED_TRACE(args);
    const RunResult r = bounded(args);
    EXPECT_EQ(r.exit_code, code) << r.err << r.out;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "missing '" << fragment << "' in: " << r.err;
  }

  static std::string quoted(const fs::path& p) {
    std::string q = p.string();  // not "'" + p.string(): g++ 12 warns falsely (-Wrestrict)
    q.insert(q.begin(), '\'');
    q += '\'';
    return q;
  }
};

TEST_F(HostileInput, ConfigsThatLoopOrNestWithoutBoundAreRefused) {
  expectRefused("config --check " + quoted(kCorpus / "config/bomb_comma.yaml"), 2, "one YAML document");
  expectRefused("config --check " + quoted(kCorpus / "config/bomb_flow_comma.yaml"), 2,
                "one YAML document");
  expectRefused("config --check " + quoted(kCorpus / "config/bomb_nesting.yaml"), 2, "nest deeper than");
  expectRefused("config --check " + quoted(kCorpus / "config/nul_byte.yaml"), 2, "NUL byte");
  expectRefused("config --check /dev/zero", 2, "not a regular file");
  const RunResult tagged = bounded("config --check " + quoted(kCorpus / "config/tag_float.yaml"));
  EXPECT_EQ(tagged.exit_code, 0) << tagged.err;
}

TEST_F(HostileInput, VehiclesThatCannotFlyFailTheCheckAndEveryCommand) {
  const std::pair<const char*, const char*> cases[] = {
      {"vehicle_rotor_speed_max_1e300.yaml", "not finite"},
      {"vehicle_mass_denormal.yaml", "vehicle.mass"},
      {"vehicle_arm_length_1e308.yaml", "vehicle.arm_length: principal moment"},
      {"vehicle_inertia_1e-300.yaml", "radius of gyration"},
      {"vehicle_inertia_1e308.yaml", "radius of gyration"}};
  for (const auto& [file, fragment] : cases) {
    const fs::path config = kCorpus / "config" / file;
    expectRefused("config --check " + quoted(config), 2, fragment);
    const fs::path out = dir_ / "out";
    expectRefused("simulate " + quoted(config) + " -o " + quoted(out), 2, fragment);
    EXPECT_FALSE(fs::exists(out)) << file;
  }
}

TEST_F(HostileInput, OversizedPlansAreRefusedUpFront) {
  expectRefused("config --check " + quoted(kCorpus / "config/plan_sample_rate_1e300.yaml"), 2,
                "plan.sample_rate_hz");
  expectRefused("config --check " + quoted(kCorpus / "config/plan_sample_rate_1e7.yaml"), 2,
                "plan.sample_rate_hz");
  // More waypoints than a config list may hold (10^6 of them exceed the file size limit too).
  std::string many = "vehicle: iris\nplan:\n  waypoints:\n";
  for (int i = 0; i < 20000; ++i) {
    many += "    - [";
    many += std::to_string(i);
    many += ", 0, 1]\n";
  }
  const fs::path many_file = write("many.yaml", many);
  expectRefused("config --check " + quoted(many_file), 2, "plan.waypoints");
  std::string huge = "vehicle: iris\nplan:\n  waypoints: [";
  for (int i = 0; i < 1000000; ++i) {
    huge += '[';
    huge += std::to_string(i);
    huge += ",0,1],";
  }
  huge += "]\n";
  expectRefused("config --check " + quoted(write("huge.yaml", huge)), 2, "a config file may have");
  // A trajectory.csv beyond plan.max_samples is refused with the estimate, before sampling.
  const fs::path rows = write("rows.yaml",
                              "vehicle: hummingbird\nplan:\n  waypoints: [[0, 0, 1], [4, 0, 1], "
                              "[4, 4, 1]]\n  sample_rate_hz: 10000\n  max_samples: 1000\n");
  const fs::path out = dir_ / "plan";
  expectRefused("plan " + quoted(rows) + " -o " + quoted(out), 2, "more than plan.max_samples 1000");
  EXPECT_FALSE(fs::exists(out));
}

// A simulation far longer than simulation.max_log_rows is refused before it starts (1e7 s at
// 500 Hz ended in bad_alloc), by the check as by simulate.
TEST_F(HostileInput, OverlongSimulationsAreRefusedUpFront) {
  const fs::path config = write("long.yaml",
                                "vehicle: hummingbird\nsimulation:\n  hover: {position: [0, 0, 1], "
                                "duration: 1e7}\n");
  expectRefused("config --check " + quoted(config), 2, "more than simulation.max_log_rows 1000000");
  const fs::path out = dir_ / "sim";
  expectRefused("simulate " + quoted(config) + " -o " + quoted(out), 2,
                "5000000000 control steps (its log.csv rows), more than simulation.max_log_rows");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(HostileInput, LogBombsAreSummarisedWithinBounds) {
  for (const char* file : {"bomb_element_fanout.ulg", "bomb_element_fanout_deeper.ulg",
                           "bomb_layout.ulg", "bomb_time_grid.ulg"}) {
    SCOPED_TRACE(file);
    const RunResult r = bounded("log " + quoted(kCorpus / "ulog" / file));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.find("bad_alloc"), std::string::npos) << r.out;
  }
  const RunResult grid = bounded("log " + quoted(kCorpus / "ulog/bomb_time_grid.ulg"));
  EXPECT_NE(grid.out.find("corrupted timestamps"), std::string::npos) << grid.out;
  // identify cannot use it: bad input, exit 2, no output.
  const fs::path config = write("id.yaml", "vehicle: iris\n");
  const fs::path out = dir_ / "id";
  expectRefused("identify " + quoted(config) + " --log " + quoted(kCorpus / "ulog/bomb_time_grid.ulg") +
                    " -o " + quoted(out),
                2, "corrupted timestamps");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(HostileInput, BadLogFilesExitWithTwoLikeBadConfigs) {
  expectRefused("log /dev/zero", 2, "not a regular file");
  expectRefused("log " + quoted(write("not.ulg", "ULog? no, just text\n")), 2, "");
  const fs::path header_only = write("h.csv", "t,x\n");
  expectRefused("log " + quoted(header_only), 2, "h.csv");
}

TEST_F(HostileInput, AWideCsvHeaderIsReadInLinearTime) {
  std::string header, row;
  for (int i = 0; i < 100000; ++i) {
    header += i ? ",c" : "c";
    header += std::to_string(i);
    row += i ? ",1" : "1";
  }
  const fs::path wide = write("wide.csv", header + "\n" + row + "\n" + row + "\n");
  const RunResult r = bounded("log " + quoted(wide));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace flemc
