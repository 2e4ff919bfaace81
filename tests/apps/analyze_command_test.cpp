// flemc analyze end to end: the files it writes, the margins line of config --check, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/command_test_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using flemc::test::RunResult;
using flemc::test::slurp;

class Analyze : public flemc::test::CommandTest {};

// A small grid and map keep the test fast; the numbers are checked in tests/sim.
const std::string kConfig = R"(vehicle: crazyflie
analyze:
  uncertainty: {points: 2}
  map: {x: mass_scale, y: unstated_latency, points: 4}
)";

TEST_F(Analyze, WritesMarginsUncertaintyAndMap) {
  const fs::path config = write("a.yaml", kConfig);
  const fs::path out = dir_ / "out";
  const RunResult r = run("analyze '" + config.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("margins: delay"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("uncertainty set (32 points)"), std::string::npos) << r.out;
  const std::string yaml = slurp(out / "analysis.yaml");
  EXPECT_NE(yaml.find("delay_margin_s: "), std::string::npos);
  EXPECT_NE(yaml.find("rotor_time_constant_s: 0.072"), std::string::npos) << yaml;
  const std::string margins = slurp(out / "margins.csv");
  EXPECT_EQ(margins.rfind("group,spectral_radius,gain_margin_lower,gain_margin_upper,"
                          "phase_margin_deg,delay_margin_ms\nhorizontal,",
                          0),
            0u)
      << margins;
  const std::string map = slurp(out / "stability_map.csv");
  EXPECT_EQ(map.rfind("mass_scale,unstated_latency,worst_spectral_radius,worst_group\n", 0), 0u);
  EXPECT_EQ(std::count(map.begin(), map.end(), '\n'), 1 + 16);
  EXPECT_EQ(map.find("nan"), std::string::npos);
}

TEST_F(Analyze, ConfigCheckPrintsTheMarginsInOneLine) {
  const fs::path config = write("a.yaml", kConfig);
  const RunResult r = run("config --check '" + config.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("#   fl_emc margins: delay "), std::string::npos) << r.out;
}

TEST_F(Analyze, BadInputExitsWithTwoNamingTheKey) {
  const fs::path reversed =
      write("reversed.yaml", "vehicle: hummingbird\nanalyze:\n  uncertainty:\n"
                             "    mass_scale: {lower: 1.3, upper: 0.7}\n");
  const RunResult r = run("analyze '" + reversed.string() + "' -o '" + (dir_ / "o").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("analyze.uncertainty.mass_scale.lower"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "o" / "analysis.yaml"));

  const fs::path negative_delay = write(
      "delay.yaml",
      "vehicle: hummingbird\ncontroller: {fl_emc: {measurement_latency: {position: -0.01}}}\n");
  const RunResult d =
      run("analyze '" + negative_delay.string() + "' -o '" + (dir_ / "o").string() + "'");
  EXPECT_EQ(d.exit_code, 2);
  EXPECT_NE(d.err.find("controller.fl_emc.measurement_latency.position"), std::string::npos)
      << d.err;

  const fs::path config = write("a.yaml", kConfig);
  const RunResult s = run("analyze '" + config.string() + "' --scenario nope -o '" +
                          (dir_ / "o").string() + "'");
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("--scenario nope"), std::string::npos) << s.err;
  EXPECT_EQ(run("analyze").exit_code, 2);
}

}  // namespace
