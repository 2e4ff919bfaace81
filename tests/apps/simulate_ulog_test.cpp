// flemc simulate with simulation.ulog: log.ulg beside log.csv, the same flight in PX4's format,
// read by `flemc log` and `flemc identify` like a PX4 log; bad rates exit 2 naming the key.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "flemc/logs/flight_log_csv.hpp"
#include "flemc/logs/ulog_flight_log.hpp"
#include "flemc/logs/ulog_reader.hpp"
#include "flemc/logs/ulog_writer.hpp"
#include "support/command_test_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using flemc::test::RunResult;

class SimulateULog : public flemc::test::CommandTest {};

// The short demo flight of tests/apps/data/demo-quick.yaml (a planned path in wind through
// noisy sensors, on a truth heavier than the model), FL-EMC only, at the 500 Hz log rate.
std::string config(const std::string& ulog) {
  return R"(vehicle: hummingbird
plan:
  waypoints:
    - [0.0, 0.0, 1.0]
    - [1.5, 0.8, 1.4]
    - [3.0, 0.0, 1.0]
  yaw: {mode: waypoints, values: [0.0, 0.6, 1.2]}
  time_allocation: {method: heuristic}
  limits: {max_velocity: 2.0, max_acceleration: 3.0}
simulation:
  controllers: [fl_emc]
  )" + ulog + R"(
  scenarios:
    - name: windy
      mismatch: {mass_scale: 1.1, inertia_scale: 1.1}
      wind: {mean: [1.0, 0.5, 0.0]}
      sensors:
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      seed: 1
identify:
  airborne: {min_altitude: -1.0}
  thrust_terms: [2]
  drag_axes: xyz
  motor_lag: false   # a ULog holds normalised motor commands, not rotor speed commands
  rotational: true
  validation: {mode: fraction, fit_fraction: 0.7, open_loop_horizon: 0.5}
  residual_axes: z
  min_airborne: 3.0
)";
}

const std::string kEveryTopicAtLogRate =
    "ulog: {write: true, rates: {vehicle_local_position: 500, vehicle_attitude: 500, "
    "vehicle_angular_velocity: 500, sensor_combined: 500, actuator_motors: 500, esc_status: 500}}";

TEST_F(SimulateULog, WritesTheSameFlightAsULogThatLogAndIdentifyRead) {
  const fs::path cfg = write("sim.yaml", config(kEveryTopicAtLogRate));
  const fs::path out = dir_ / "out";
  const RunResult r = run("simulate '" + cfg.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path run_dir = out / "windy" / "fl_emc";
  ASSERT_TRUE(fs::exists(run_dir / "log.ulg"));

  // Same signals as the CSV, sample for sample, within float32 rounding (2^-23 of a column's
  // largest magnitude, one ulp) and, for the integer-rpm ESC speeds, half an rpm.
  const flemc::FlightLog csv = flemc::readFlightLogCsv(run_dir / "log.csv");
  const flemc::FlightLog ulg = flemc::readULogFlightLog((run_dir / "log.ulg").string());
  // The reader's grid runs from the first to the last sample at the median rate; its end can
  // fall a rounding short of the last sample (floor of 1639.99999 steps), one sample fewer.
  ASSERT_LE(ulg.size(), csv.size());
  ASSERT_GE(ulg.size() + 1, csv.size());
  const Eigen::Index n = ulg.size();
  EXPECT_LE((ulg.t_s - csv.t_s.head(n)).cwiseAbs().maxCoeff(), 1e-6);  // 1 us stamps
  constexpr double kFloat32RelativeUlp = 1.0 / (1 << 23);
  constexpr double kRpmRoundingRadps = 0.5 * 2.0 * 3.141592653589793 / 60.0;
  const auto same = [&](const auto& a, const auto& b, double extra, const char* what) {
    for (Eigen::Index c = 0; c < b.cols(); ++c)
      EXPECT_LE((a.col(c) - b.col(c).head(n)).cwiseAbs().maxCoeff(),
                kFloat32RelativeUlp * b.col(c).cwiseAbs().maxCoeff() + extra)
          << what << " " << c;
  };
  same(ulg.p_W_m, csv.p_W_m, 0.0, "position");
  same(ulg.v_W_mps, csv.v_W_mps, 0.0, "velocity");
  same(ulg.q_WB_wxyz, csv.q_WB_wxyz, 0.0, "attitude");
  same(ulg.w_B_radps, csv.w_B_radps, 0.0, "gyro");
  same(ulg.f_B_mps2, csv.f_B_mps2, 0.0, "accelerometer");
  same(ulg.rotor_speed_radps, csv.rotor_speed_radps, kRpmRoundingRadps, "rotor speeds");

  const RunResult log = run("log '" + (run_dir / "log.ulg").string() + "'");
  ASSERT_EQ(log.exit_code, 0) << log.err;
  for (const std::string topic : {"vehicle_local_position", "vehicle_attitude", "sensor_combined",
                                  "esc_status"})
    EXPECT_NE(log.out.find(topic), std::string::npos) << log.out;

  // Identification from either file gives the same vehicle.
  double thrust[2] = {0, 0};
  double inertia[2][3] = {};
  int k = 0;
  for (const std::string file : {"log.csv", "log.ulg"}) {
    const fs::path id_out = dir_ / ("identify-" + file);
    const RunResult id = run("identify '" + cfg.string() + "' --log '" + (run_dir / file).string() +
                             "' -o '" + id_out.string() + "'");
    ASSERT_EQ(id.exit_code, 0) << file << ": " << id.err << id.out;
    const YAML::Node v = YAML::LoadFile((id_out / "vehicle.yaml").string());
    thrust[k] = v["thrust_coefficient"].as<double>();
    const YAML::Node j = v["inertia"];  // the diagonal, or the full matrix
    for (int a = 0; a < 3; ++a) inertia[k][a] = (j[0].IsSequence() ? j[a][a] : j[a]).as<double>();
    ++k;
  }
  std::cout << "k_f csv " << thrust[0] << " ulg " << thrust[1] << "; J csv " << inertia[0][0] << ", "
            << inertia[0][1] << ", " << inertia[0][2] << " ulg " << inertia[1][0] << ", "
            << inertia[1][1] << ", " << inertia[1][2] << "\n";
  // float32 rounding is far below the flight's sensor noise: the two fits agree to 0.1 %.
  constexpr double kSameFitRelative = 1e-3;
  EXPECT_NEAR(thrust[1], thrust[0], kSameFitRelative * thrust[0]);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(inertia[1][a], inertia[0][a], kSameFitRelative * inertia[0][a]) << a;
}

TEST_F(SimulateULog, DefaultRatesArePx4LikeAndEachTopicKeepsItsOwn) {
  const fs::path cfg = write("sim.yaml", config("ulog: {write: true}"));
  const fs::path out = dir_ / "out";
  const RunResult r = run("simulate '" + cfg.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const flemc::ULogData u = flemc::readULog((out / "windy" / "fl_emc" / "log.ulg").string());
  EXPECT_TRUE(u.clean());
  for (const auto& [topic, rate_hz] : flemc::ulogDefaultRatesHz()) {
    const flemc::ULogTopic* t = u.findTopic(topic);
    ASSERT_NE(t, nullptr) << topic;
    const double span_s = 1e-6 * static_cast<double>(t->timestamp_us.back() - t->timestamp_us.front());
    EXPECT_NEAR(static_cast<double>(t->message_count - 1) / span_s, rate_hz, 0.05 * rate_hz) << topic;
  }
}

TEST_F(SimulateULog, BadRatesExitWithTwoNamingTheKey) {
  for (const std::string bad : {"0", "-1", ".nan", "1000"}) {  // 1000: above the 500 Hz log
    const fs::path cfg =
        write("bad.yaml", config("ulog: {write: true, rates: {vehicle_attitude: " + bad + "}}"));
    const RunResult r = run("simulate '" + cfg.string() + "' -o '" + (dir_ / "out").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("simulation.ulog.rates.vehicle_attitude"), std::string::npos) << bad << ": " << r.err;
  }
}

}  // namespace
