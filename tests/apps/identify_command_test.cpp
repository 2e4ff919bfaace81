// `flemc identify CONFIG -o DIR` end to end: outputs usable by the other commands, and bad input
// (missing columns, duplicate/backwards timestamps, NaN rows, no airborne data) reported
// clearly with counts, never a crash.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flemc/config/vehicle.hpp"
#include "flemc/model/types.hpp"
#include "flemc/logs/output_folder.hpp"

#include "support/command_test_fixture.hpp"

namespace flemc {
namespace {

namespace fs = std::filesystem;
using test::RunResult;
using test::slurp;

const std::string kCrazyflieLog = std::string(FLEMC_SOURCE_DIR) + "/data/logs/crazyflie-motor_E8_log00.csv";

/// The example Crazyflie config with the log path (and optionally more) replaced.
std::string crazyflieConfig(const std::string& log, const std::string& airborne = "{min_altitude: 0.1}") {
  std::string text = slurp(std::string(FLEMC_SOURCE_DIR) + "/data/configs/identify-crazyflie.yaml");
  auto replaceLine = [&](const std::string& key, const std::string& value) {
    const auto at = text.find("  " + key + ":");
    const auto end = text.find('\n', at);
    text.replace(at, end - at, "  " + key + ": " + value);
  };
  replaceLine("log", "'" + log + "'");
  replaceLine("airborne", airborne);
  return text;
}

class IdentifyCommand : public test::CommandTest {
 protected:
  /// Runs `flemc identify CONFIG [extra] -o DIR`; `extra` is pasted into the command line.
  int run(const std::string& config_text, std::string& err, const std::string& extra = "") const {
    const fs::path config = write("config.yaml", config_text);
    const RunResult r = CommandTest::run("identify '" + config.string() + "' " + extra + " -o '" +
                                         (dir_ / "out").string() + "'");
    err = r.err;
    return r.exit_code;
  }
};

TEST_F(IdentifyCommand, WritesVehicleIdentificationAndResiduals) {
  std::string err;
  ASSERT_EQ(run(crazyflieConfig(kCrazyflieLog), err), 0) << err;
  const fs::path out = dir_ / "out";
  // vehicle.yaml is a vehicle file the other commands load.
  const Vehicle v = loadVehicleFile(out / "vehicle.yaml");
  EXPECT_EQ(v.name, "crazyflie");
  EXPECT_GT(v.motor_time_constant_up_s, 0.0);
  const YAML::Node id = YAML::LoadFile((out / "identification.yaml").string());
  EXPECT_GT(id["validation"]["specific_force"]["z"]["r2"].as<double>(), 0.9);
  EXPECT_LT(id["validation"]["specific_force"]["z"]["baseline_r2"].as<double>(), 0.1);
  EXPECT_TRUE(id["translational"]["parameters"]["battery_gain_per_V"]["std_dev"].IsScalar());
  EXPECT_FALSE(id["translational"]["parameters"]["thrust_c1_mps2"]["identifiable"].as<bool>(true));
  const std::string residuals = slurp(out / "residuals.csv");
  EXPECT_EQ(residuals.rfind("t,fit,validation,f_meas_x", 0), 0u);
  // No temporary files left behind (the marker says the folder is a flemc result).
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_TRUE(entry.path().filename() == "vehicle.yaml" || entry.path().filename() == "identification.yaml" ||
                entry.path().filename() == "residuals.csv" || entry.path().filename() == kOutputMarkerFile)
        << entry.path();
  }
  // Nor staging folders or the lock beside it.
  for (const auto& entry : fs::directory_iterator(out.parent_path()))
    EXPECT_FALSE(entry.path().filename().string().starts_with(".out.")) << entry.path();
}

// A PWM log gives thrust as a function of the command: vehicle.yaml states it as a thrust curve
// that flies in `flemc simulate`: FL-EMC and INDI hold a hover with an initial offset. (SE(3)'s
// default gains do not hold the identified 83 ms rotor lag, with the curve or with the preset's
// k_f alike, so it is not asked to here.)
TEST_F(IdentifyCommand, APwmLogGivesAThrustCurveVehicleThatFlies) {
  std::string err;
  ASSERT_EQ(run(crazyflieConfig(kCrazyflieLog), err), 0) << err;
  const fs::path vehicle_file = dir_ / "out" / "vehicle.yaml";
  const std::string text = slurp(vehicle_file);
  EXPECT_NE(text.find("\nthrust_curve:"), std::string::npos) << text;
  EXPECT_EQ(text.find("\nthrust_coefficient:"), std::string::npos) << text;
  const Vehicle v = loadVehicleFile(vehicle_file);
  ASSERT_TRUE(v.thrust_curve.has_value());
  // The identified curve lifts the vehicle inside the flown commands: the hover thrust per
  // rotor lies between the curve's values at its lowest command and at full command.
  const double hover_per_rotor_N = v.mass_kg * kGravity / kNumRotors;
  EXPECT_GT(v.thrust_curve->thrustN(1.0), hover_per_rotor_N);
  EXPECT_LT(v.thrust_curve->thrustN(v.thrust_curve->command_min), hover_per_rotor_N);

  const fs::path sim_config = write("fly.yaml", "vehicle: '" + vehicle_file.string() + R"('
simulation:
  controllers: [fl_emc, indi]
  hover: {position: [0, 0, 1], duration: 4}
  scenarios:
    - name: offset
      initial_error: {position: [0.1, 0, -0.05]}
)");
  const fs::path sim_out = dir_ / "sim";
  const RunResult r = CommandTest::run("simulate '" + sim_config.string() + "' -o '" + sim_out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const YAML::Node metrics = YAML::LoadFile((sim_out / "metrics.yaml").string());
  for (const std::string controller : {"fl_emc", "indi"}) {
    const YAML::Node m = metrics["scenarios"]["offset"][controller];
    EXPECT_FALSE(m["diverged"].as<bool>()) << controller;
    // Started 0.112 m off: a loop that holds brings the RMS over 4 s below the initial error.
    EXPECT_LT(m["rms_position_error_m"].as<double>(), 0.1) << controller;
  }
}

TEST_F(IdentifyCommand, MissingColumnNamesFileAndColumn) {
  std::string text = crazyflieConfig(kCrazyflieLog);
  text.replace(text.find("pm.vbatMV"), 9, "pm.vbat_missing");
  std::string err;
  EXPECT_EQ(run(text, err), 2);
  EXPECT_NE(err.find("pm.vbat_missing"), std::string::npos) << err;
  EXPECT_NE(err.find("crazyflie-motor_E8_log00.csv"), std::string::npos) << err;
}

TEST_F(IdentifyCommand, BadRowsAreDroppedAndCounted) {
  // A copy of the log with one duplicate timestamp, one row going back in time, one NaN row.
  std::ifstream in(kCrazyflieLog);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_GT(lines.size(), 1000u);
  lines.insert(lines.begin() + 500, lines[500]);                   // duplicate time
  lines.insert(lines.begin() + 800, lines[700]);                   // backwards in time
  std::string nan_row = lines[900];
  nan_row.replace(nan_row.find(','), 1, ",nan,");                 // a NaN in motor.m1
  nan_row.erase(nan_row.find(",nan,") + 5, nan_row.find(',', nan_row.find(",nan,") + 5) - (nan_row.find(",nan,") + 5) + 1);
  lines.insert(lines.begin() + 901, nan_row);
  const fs::path log = dir_ / "bad.csv";
  {
    std::ofstream outf(log);
    for (const auto& l : lines) outf << l << "\n";
  }
  std::string text = crazyflieConfig(log.string());
  text.replace(text.find("pwm.m1_pwm"), 10, "motor.m1");  // the NaN column must be read
  std::string err;
  ASSERT_EQ(run(text, err), 0) << err;
  const YAML::Node id = YAML::LoadFile((dir_ / "out" / "identification.yaml").string());
  EXPECT_EQ(id["log"]["dropped_duplicate_time"].as<int>(), 1);
  EXPECT_EQ(id["log"]["dropped_non_monotonic"].as<int>(), 1);
  bool nan_reported = false;
  for (const auto& w : id["warnings"]) nan_reported = nan_reported || w.as<std::string>().find("1 CSV rows with missing") != std::string::npos;
  EXPECT_TRUE(nan_reported);
}

TEST_F(IdentifyCommand, NoAirborneDataIsAClearError) {
  std::string err;
  EXPECT_EQ(run(crazyflieConfig(kCrazyflieLog, "{min_altitude: 100.0}"), err), 2);
  EXPECT_NE(err.find("no airborne data"), std::string::npos) << err;
}

/// The Crazyflie config without its `log:` line.
std::string crazyflieConfigWithoutLog() {
  std::string text = crazyflieConfig("unused");
  const auto at = text.find("  log:");
  text.erase(at, text.find('\n', at) - at + 1);
  return text;
}

TEST_F(IdentifyCommand, LogOptionOverridesTheConfig) {
  // The config names a log that does not exist; --log names the real one and wins.
  std::string err;
  ASSERT_EQ(run(crazyflieConfig((dir_ / "no_such_log.csv").string()), err,
                "--log '" + kCrazyflieLog + "'"),
            0)
      << err;
  const YAML::Node id = YAML::LoadFile((dir_ / "out" / "identification.yaml").string());
  EXPECT_NE(id["log"]["source"].as<std::string>().find("crazyflie-motor_E8_log00.csv"),
            std::string::npos);
}

TEST_F(IdentifyCommand, LogOptionWithoutLogInTheConfig) {
  std::string err;
  EXPECT_EQ(run(crazyflieConfigWithoutLog(), err, "--log '" + kCrazyflieLog + "'"), 0) << err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "vehicle.yaml"));
}

TEST_F(IdentifyCommand, NoLogAnywhereIsAUsageErrorNamingTheKey) {
  std::string err;
  EXPECT_EQ(run(crazyflieConfigWithoutLog(), err), 2);
  EXPECT_NE(err.find("identify.log"), std::string::npos) << err;
  EXPECT_NE(err.find("--log"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "vehicle.yaml"));
}

TEST_F(IdentifyCommand, MissingLogFileIsAUsageError) {
  std::string err;
  EXPECT_EQ(run(crazyflieConfigWithoutLog(), err, "--log '" + (dir_ / "absent.csv").string() + "'"),
            2);
  EXPECT_NE(err.find("absent.csv"), std::string::npos) << err;
}

TEST_F(IdentifyCommand, UnknownConfigKeyNamesIt) {
  std::string text = crazyflieConfig(kCrazyflieLog);
  text += "  no_such_option: 1\n";
  std::string err;
  EXPECT_EQ(run(text, err), 2);
  EXPECT_NE(err.find("no_such_option"), std::string::npos) << err;
}


/// The first `rows` data rows of the Crazyflie log (with its header), written to `name`.
fs::path truncatedCrazyflieLog(const fs::path& dir, const std::string& name, std::size_t rows) {
  std::ifstream in(kCrazyflieLog);
  std::ofstream out(dir / name);
  std::string line;
  for (std::size_t i = 0; i <= rows && std::getline(in, line); ++i) out << line << "\n";
  return dir / name;
}

TEST_F(IdentifyCommand, SecondLogResidualsHoldBothLogsWithTheirFlags) {
  // The validation log is shorter than the fit log: residuals.csv once read the validation
  // flags past the end of the shorter log (garbage flags; an invalid read under ASan).
  constexpr std::size_t kValidationRows = 1400;  // 14 s at 100 Hz: the first hop
  const fs::path validation = truncatedCrazyflieLog(dir_, "validation.csv", kValidationRows);
  std::string text = crazyflieConfig(kCrazyflieLog);
  text.replace(text.find("{mode: fraction, fit_fraction: 0.7}"), 35,
               "{mode: second_log, log: '" + validation.string() + "'}");
  std::string err;
  ASSERT_EQ(run(text, err), 0) << err;
  const YAML::Node id = YAML::LoadFile((dir_ / "out" / "identification.yaml").string());
  const auto fit_rows = id["log"]["rows_used"].as<std::size_t>();
  const auto validation_samples = id["log"]["validation_samples"].as<std::size_t>();
  ASSERT_GT(validation_samples, 0u);
  std::ifstream csv(dir_ / "out" / "residuals.csv");
  std::string header;
  std::getline(csv, header);
  ASSERT_EQ(header.rfind("t,fit,validation,", 0), 0u) << header;
  ASSERT_NE(header.find(",log"), std::string::npos) << header;
  std::size_t rows[2] = {0, 0}, fit_flags[2] = {0, 0}, validation_flags[2] = {0, 0};
  for (std::string line; std::getline(csv, line);) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    const auto log = static_cast<std::size_t>(v.back());
    ASSERT_LT(log, 2u) << line;
    ASSERT_TRUE(v[1] == 0.0 || v[1] == 1.0) << line;
    ASSERT_TRUE(v[2] == 0.0 || v[2] == 1.0) << line;
    ++rows[log];
    fit_flags[log] += v[1] == 1.0;
    validation_flags[log] += v[2] == 1.0;
  }
  EXPECT_EQ(rows[0], fit_rows);
  EXPECT_EQ(rows[1], kValidationRows);
  EXPECT_EQ(validation_flags[0], 0u);  // the fit log validates nothing
  EXPECT_EQ(fit_flags[1], 0u);         // the validation log fits nothing
  EXPECT_EQ(validation_flags[1], validation_samples);
  EXPECT_EQ(fit_flags[0], id["log"]["fit_samples"].as<std::size_t>());
}

TEST_F(IdentifyCommand, NoValidationSampleIsSaidAndRefused) {
  std::string text = crazyflieConfig(kCrazyflieLog);
  text.replace(text.find("{mode: fraction, fit_fraction: 0.7}"), 35,
               "{mode: time_ranges, ranges: [[1000, 1001]]}");
  std::string err;
  const RunResult r = CommandTest::run("identify '" + write("config.yaml", text).string() + "' -o '" +
                                       (dir_ / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("none (no validation samples)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("rmse 0 / 0"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("no held-out samples"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "vehicle.yaml"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "identification.yaml"));  // the diagnosis stays
}

TEST_F(IdentifyCommand, MessagesCarryOnePrefix) {
  std::string err;
  EXPECT_EQ(run(crazyflieConfigWithoutLog(), err), 2);
  EXPECT_EQ(err.rfind("flemc: identify: ", 0), 0u) << err;
  EXPECT_EQ(err.find("flemc: flemc"), std::string::npos) << err;
}

TEST_F(IdentifyCommand, EmptyULogIsBadInput) {
  const fs::path empty = write("empty.ulg", "");
  std::string err;
  EXPECT_EQ(run("vehicle: iris\nidentify: {log: '" + empty.string() + "'}\n", err), 2) << err;
  EXPECT_NE(err.find("empty.ulg"), std::string::npos) << err;
  EXPECT_NE(err.find("0 bytes"), std::string::npos) << err;
}

TEST_F(IdentifyCommand, AFailedRunLeavesNoEarlierResult) {
  std::string err;
  ASSERT_EQ(run(crazyflieConfig(kCrazyflieLog), err), 0) << err;
  ASSERT_TRUE(fs::exists(dir_ / "out" / "vehicle.yaml"));
  EXPECT_EQ(run(crazyflieConfig(kCrazyflieLog, "{min_altitude: 100.0}"), err), 2);
  EXPECT_TRUE(fs::is_directory(dir_ / "out"));
  for (const auto& entry : fs::directory_iterator(dir_ / "out"))
    EXPECT_EQ(entry.path().filename(), kOutputMarkerFile) << entry.path();
}

TEST_F(IdentifyCommand, ShortOrSlowLogIsRefusedUpFrontWithItsNumbers) {
  std::string err;
  // Airborne time: the Crazyflie flies ~16 s; ask for more.
  std::string text = crazyflieConfig(kCrazyflieLog);
  text += "  min_airborne: 60\n";
  EXPECT_EQ(run(text, err), 1);
  EXPECT_NE(err.find("s airborne, the fit needs at least 60 s"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "vehicle.yaml"));
  // Input rate: its PWM updates at the 100 Hz log rate; ask for more.
  text = crazyflieConfig(kCrazyflieLog) + "  min_input_rate: 150\n";
  EXPECT_EQ(run(text, err), 1);
  EXPECT_NE(err.find("Hz"), std::string::npos) << err;
  EXPECT_NE(err.find("identify.min_input_rate"), std::string::npos) << err;
}

/// Real PX4 logs: about 1 s airborne and 10 Hz motor outputs. Each is refused with the numbers
/// (never a vehicle.yaml from a fit worse than hovering).
class IdentifyPx4Log : public IdentifyCommand, public ::testing::WithParamInterface<const char*> {};

TEST_P(IdentifyPx4Log, IsRefusedWithAClearMessage) {
  const std::string log = std::string(FLEMC_SOURCE_DIR) + "/data/logs/" + GetParam();
  std::string err;
  const int code = run("vehicle: iris\nidentify: {log: '" + log + "'}\n", err);
  EXPECT_EQ(code, 1) << err;
  EXPECT_NE(err.find("not enough to identify from"), std::string::npos) << err;
  EXPECT_NE(err.find("s airborne"), std::string::npos) << err;
  EXPECT_NE(err.find("Hz"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "vehicle.yaml"));
  // With the up-front checks off the fit runs, and the held-out check refuses its result.
  EXPECT_EQ(run("vehicle: iris\nidentify: {log: '" + log + "', min_airborne: 0, min_input_rate: 0}\n", err), 1)
      << err;
  EXPECT_NE(err.find("no better than the hover baseline"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "vehicle.yaml"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "identification.yaml"));
}

INSTANTIATE_TEST_SUITE_P(RealLogs, IdentifyPx4Log,
                         ::testing::Values("cubeorange-mc-hop.ulg", "f450-hop.ulg"));

/// The Crazyflie config with `identify.logs` (a YAML flow list) instead of `identify.log`.
std::string crazyflieConfigWithLogs(const std::string& logs) {
  std::string text = crazyflieConfigWithoutLog();
  const auto at = text.find("identify:\n");
  return text.insert(at + std::string("identify:\n").size(), "  logs: " + logs + "\n");
}

TEST_F(IdentifyCommand, LogsFitsEachFlightAndReportsTheSpread) {
  // The same flight twice: two full results and a spread of exactly zero (the fit is
  // deterministic), with the single-flight sigma beside it.
  std::string err;
  const std::string log = "'" + kCrazyflieLog + "'";
  ASSERT_EQ(run(crazyflieConfigWithLogs("[" + log + ", " + log + "]"), err), 0) << err;
  const fs::path out = dir_ / "out";
  for (const char* f : {"flight_1", "flight_2"}) {
    EXPECT_TRUE(fs::exists(out / f / "vehicle.yaml")) << f;
    EXPECT_TRUE(fs::exists(out / f / "identification.yaml")) << f;
  }
  const YAML::Node y = YAML::LoadFile((out / "flights.yaml").string());
  ASSERT_EQ(y["flights"].size(), 2u);
  EXPECT_EQ(y["flights"][1]["folder"].as<std::string>(), "flight_2");
  const YAML::Node gain = y["translational"]["battery_gain_per_V"];
  ASSERT_TRUE(gain) << slurp(out / "flights.yaml");
  EXPECT_EQ(gain["flights"].as<int>(), 2);
  EXPECT_EQ(gain["spread"].as<double>(), 0.0);
  EXPECT_GT(gain["median_std_dev"].as<double>(), 0.0);
  // The joint fit: a vehicle, the shared drag, each flight's own battery gain - the same
  // in both flights (the same data), the shared sigma smaller than one flight's.
  const Vehicle v = loadVehicleFile(out / "vehicle.yaml");
  EXPECT_GT(v.mass_kg, 0.0);
  const YAML::Node joint = YAML::LoadFile((out / "identification.yaml").string());
  EXPECT_TRUE(joint["result"]["accepted"].as<bool>());
  const YAML::Node drag = joint["shared"]["parameters"]["drag_z_per_s"];
  ASSERT_TRUE(drag) << slurp(out / "identification.yaml");
  const YAML::Node single = YAML::LoadFile((out / "flight_1" / "identification.yaml").string());
  const double single_sigma = single["translational"]["parameters"]["drag_z_per_s"]["std_dev"].as<double>();
  EXPECT_LT(drag["std_dev"].as<double>(), single_sigma);
  ASSERT_EQ(joint["flights"].size(), 2u);
  EXPECT_DOUBLE_EQ(joint["flights"][0]["own"]["battery_gain_per_V"]["value"].as<double>(),
                   joint["flights"][1]["own"]["battery_gain_per_V"]["value"].as<double>());
}

TEST_F(IdentifyCommand, LogAndLogsTogetherIsAConfigError) {
  std::string err;
  std::string text = crazyflieConfig(kCrazyflieLog);
  text.insert(text.find("identify:\n") + std::string("identify:\n").size(), "  logs: ['" + kCrazyflieLog + "']\n");
  EXPECT_EQ(run(text, err), 2) << err;
  EXPECT_NE(err.find("identify.logs"), std::string::npos) << err;
  EXPECT_NE(err.find("exclusive"), std::string::npos) << err;
}

TEST_F(IdentifyCommand, EmptyLogsIsAConfigError) {
  std::string err;
  EXPECT_EQ(run(crazyflieConfigWithLogs("[]"), err), 2) << err;
  EXPECT_NE(err.find("identify.logs"), std::string::npos) << err;
  EXPECT_NE(err.find("at least one log"), std::string::npos) << err;
}

TEST_F(IdentifyCommand, MissingFileInLogsIsNamed) {
  std::string err;
  const std::string absent = (dir_ / "absent_hop.csv").string();
  EXPECT_EQ(run(crazyflieConfigWithLogs("['" + kCrazyflieLog + "', '" + absent + "']"), err), 2) << err;
  EXPECT_NE(err.find("identify.logs[1]"), std::string::npos) << err;
  EXPECT_NE(err.find("absent_hop.csv"), std::string::npos) << err;
  // Found before the first log is fitted: no output folder with the first flight's result.
  EXPECT_FALSE(fs::exists(dir_ / "out")) << err;
}

TEST_F(IdentifyCommand, AnUnreadableLaterLogLeavesNoFlightsResult) {
  std::string err;
  const fs::path bad = write("bad_hop.csv", "t_s,stateEstimate.x\n0,1\n");
  EXPECT_EQ(run(crazyflieConfigWithLogs("['" + kCrazyflieLog + "', '" + bad.string() + "']"), err), 2) << err;
  EXPECT_NE(err.find("identify.logs[1]"), std::string::npos) << err;
  // The first flight was fitted, but the run stopped: it is not published as a result.
  EXPECT_FALSE(fs::exists(dir_ / "out" / "flight_1")) << err;
}

TEST_F(IdentifyCommand, LogOptionReplacesLogs) {
  std::string err;
  ASSERT_EQ(run(crazyflieConfigWithLogs("['" + (dir_ / "absent_hop.csv").string() + "']"), err,
                "--log '" + kCrazyflieLog + "'"),
            0)
      << err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "vehicle.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "flights.yaml"));
}

}  // namespace
}  // namespace flemc
