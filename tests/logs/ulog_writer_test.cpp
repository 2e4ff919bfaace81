// The ULog writer against flemc's own ULog reader: a flight log written as ULog and read back
// gives the same signals in flemc frames, each topic at its own rate, in a file PX4's format
// rules accept (clean parse, flag bits, info messages).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "support/config_test_util.hpp"
#include "support/flight_logs.hpp"
#include "flemc/logs/ulog_flight_log.hpp"
#include "flemc/logs/ulog_reader.hpp"
#include "flemc/logs/ulog_writer.hpp"

namespace flemc {
namespace {

constexpr double kLogRateHz = 200.0;
constexpr double kDurationS = 4.0;
constexpr double kMotorSpeedMaxRadps = 2500.0;
// ULog stores the signals as float32: rounding to nearest keeps 24 significant bits, so a value
// reads back within half an ulp, 2^-24 of its size. One ulp of the column's largest magnitude
// (2^-23 x max |x|) bounds the error of every sample of the column with a factor 2 to spare.
constexpr double kFloat32RelativeUlp = 1.0 / (1 << 23);
// PX4 logs rotor speeds as an integer rpm: half an rpm of rounding, in rad/s.
constexpr double kRpmRoundingRadps = 0.5 * 2.0 * std::numbers::pi / 60.0;

// Smooth signals on every axis with different frequencies, so a swapped or unflipped axis shows.
FlightLog syntheticLog() {
  const auto n = static_cast<Eigen::Index>(kDurationS * kLogRateHz) + 1;
  FlightLog log = test::rotorSpeedFlightLog(n);
  log.source = "synthetic";
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / kLogRateHz;
    log.t_s[i] = t;
    for (int k = 0; k < 3; ++k) {
      const double f = 0.7 + 0.4 * k;  // [rad/s]
      log.p_W_m(i, k) = (1.0 + k) * std::sin(f * t) + 2.0 * k;
      log.v_W_mps(i, k) = (1.0 + k) * f * std::cos(f * t);
      log.w_B_radps(i, k) = 0.5 * (k + 1) * std::sin(1.3 * f * t + k);
      log.f_B_mps2(i, k) = (k == 2 ? 9.81 : 0.0) + std::cos(2.1 * f * t);
    }
    const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
    const double angle = 0.4 * std::sin(0.9 * t) + 1.0;
    log.q_WB_wxyz.row(i) << std::cos(angle / 2), std::sin(angle / 2) * axis.transpose();
    for (int k = 0; k < 4; ++k) {
      log.motor_cmd(i, k) = 1200.0 + 150.0 * std::sin(2.0 * t + k);
      log.rotor_speed_radps(i, k) = 1190.0 + 140.0 * std::sin(2.0 * t + k - 0.1);
    }
  }
  return log;
}

ULogWriteOptions everyTopicAtLogRate() {
  ULogWriteOptions o;
  for (const std::string& topic : ulogWriterTopics()) o.rates_hz[topic] = kLogRateHz;
  o.motor_speed_max_radps = kMotorSpeedMaxRadps;
  return o;
}

template <typename A, typename B>
void expectColumnsNear(const A& read, const B& truth, double extra_tolerance, const char* what) {
  ASSERT_EQ(read.rows(), truth.rows()) << what;
  ASSERT_EQ(read.cols(), truth.cols()) << what;
  for (Eigen::Index c = 0; c < truth.cols(); ++c) {
    const double tol = kFloat32RelativeUlp * truth.col(c).cwiseAbs().maxCoeff() + extra_tolerance;
    const double err = (read.col(c) - truth.col(c)).cwiseAbs().maxCoeff();
    EXPECT_LE(err, tol) << what << " column " << c;
  }
}

ULogData parse(const std::vector<std::uint8_t>& bytes) { return parseULog(bytes, "written.ulg"); }

TEST(ULogWriter, EverySignalReadsBackInFlemcFramesWithinFloat32Rounding) {
  const FlightLog truth = syntheticLog();
  const ULogData ulog = parse(ulogBytesFromFlightLog(truth, everyTopicAtLogRate()));
  EXPECT_TRUE(ulog.clean());
  EXPECT_EQ(ulog.version, 1);
  EXPECT_TRUE(ulog.flags.present);
  ASSERT_TRUE(ulog.info.count("sys_name"));
  EXPECT_EQ(ulog.info.at("sys_name").text, "flemc");

  const FlightLog read = flightLogFromULog(ulog);
  ASSERT_EQ(read.size(), truth.size());
  EXPECT_LE((read.t_s - truth.t_s).cwiseAbs().maxCoeff(), 1e-9);  // 1 us stamps, exact here
  expectColumnsNear(read.p_W_m, truth.p_W_m, 0.0, "position");
  expectColumnsNear(read.v_W_mps, truth.v_W_mps, 0.0, "velocity");
  expectColumnsNear(read.q_WB_wxyz, truth.q_WB_wxyz, 0.0, "attitude");
  expectColumnsNear(read.w_B_radps, truth.w_B_radps, 0.0, "body rate");
  expectColumnsNear(read.f_B_mps2, truth.f_B_mps2, 0.0, "specific force");
  ASSERT_EQ(read.motor_cmd_unit, MotorCommandUnit::kNormalized);
  expectColumnsNear(FlightLog::Matrix4Col(read.motor_cmd * kMotorSpeedMaxRadps), truth.motor_cmd,
                    0.0, "motor commands");
  expectColumnsNear(read.rotor_speed_radps, truth.rotor_speed_radps, kRpmRoundingRadps,
                    "rotor speeds");
}

TEST(ULogWriter, WritesPx4FrameConventionsInTheRawFields) {
  // One sample checked field by field: NED/FRD (y and z flipped), q = (w, x, -y, -z).
  const FlightLog truth = syntheticLog();
  const ULogData ulog = parse(ulogBytesFromFlightLog(truth, everyTopicAtLogRate()));
  const ULogTopic* pos = ulog.findTopic("vehicle_local_position");
  const ULogTopic* att = ulog.findTopic("vehicle_attitude");
  const ULogTopic* imu = ulog.findTopic("sensor_combined");
  ASSERT_TRUE(pos && att && imu);
  const Eigen::Index i = 17;
  const auto u = static_cast<std::size_t>(i);
  EXPECT_FLOAT_EQ(pos->column("x")[u], truth.p_W_m(i, 0));
  EXPECT_FLOAT_EQ(pos->column("y")[u], -truth.p_W_m(i, 1));
  EXPECT_FLOAT_EQ(pos->column("vz")[u], -truth.v_W_mps(i, 2));
  EXPECT_FLOAT_EQ(att->column("q[0]")[u], truth.q_WB_wxyz(i, 0));
  EXPECT_FLOAT_EQ(att->column("q[1]")[u], truth.q_WB_wxyz(i, 1));
  EXPECT_FLOAT_EQ(att->column("q[2]")[u], -truth.q_WB_wxyz(i, 2));
  EXPECT_FLOAT_EQ(att->column("q[3]")[u], -truth.q_WB_wxyz(i, 3));
  EXPECT_FLOAT_EQ(imu->column("accelerometer_m_s2[2]")[u], -truth.f_B_mps2(i, 2));
  EXPECT_EQ(pos->timestamp_us[u], ULogWriteOptions{}.start_timestamp_us + 5000u * u);
  EXPECT_EQ(pos->column("timestamp_sample")[u], static_cast<double>(pos->timestamp_us[u]));
}

TEST(ULogWriter, EachTopicIsWrittenAtItsOwnRate) {
  const FlightLog truth = syntheticLog();
  ULogWriteOptions options;
  options.motor_speed_max_radps = kMotorSpeedMaxRadps;
  options.rates_hz["sensor_combined"] = 50.0;
  const ULogData ulog = parse(ulogBytesFromFlightLog(truth, options));
  ASSERT_TRUE(ulog.clean());
  for (const std::string& topic : ulogWriterTopics()) {
    const ULogTopic* t = ulog.findTopic(topic);
    ASSERT_NE(t, nullptr) << topic;
    // Samples at 0, 1/rate, ..., kDurationS: duration x rate + 1 (the rates divide 200 Hz).
    const double rate = options.rates_hz.at(topic);
    EXPECT_EQ(t->message_count, static_cast<std::size_t>(std::lround(kDurationS * rate)) + 1)
        << topic;
    EXPECT_NEAR(t->timestamp_us[1] - t->timestamp_us[0], 1e6 / rate, 1.0) << topic;
  }
  // The reader's grid follows the densest kinematic topic: 50 Hz here.
  const FlightLog read = flightLogFromULog(ulog);
  EXPECT_NEAR(read.t_s[1] - read.t_s[0], 1.0 / 50.0, 1e-9);
}

TEST(ULogWriter, TopicsWithoutTheirSignalAreLeftOut) {
  FlightLog truth = syntheticLog();
  truth.rotor_speed_radps.resize(0, 4);
  ULogWriteOptions options;  // motor_speed_max_radps 0: no actuator_motors
  const ULogData ulog = parse(ulogBytesFromFlightLog(truth, options));
  EXPECT_EQ(ulog.findTopic("esc_status"), nullptr);
  EXPECT_EQ(ulog.findTopic("actuator_motors"), nullptr);
  EXPECT_NE(ulog.findTopic("vehicle_attitude"), nullptr);
}

TEST(ULogWriter, RefusesRatesThatAreNotPositiveNamingTheTopic) {
  const FlightLog truth = syntheticLog();
  for (double bad : {0.0, -5.0, std::nan(""), HUGE_VAL}) {
    ULogWriteOptions options;
    options.rates_hz["vehicle_attitude"] = bad;
    try {
      (void)ulogBytesFromFlightLog(truth, options);
      ADD_FAILURE() << "rate " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("rates_hz.vehicle_attitude"), std::string::npos) << e.what();
    }
  }
  ULogWriteOptions unknown;
  unknown.rates_hz["vehicle_gps_position"] = 5.0;
  EXPECT_THROW((void)ulogBytesFromFlightLog(truth, unknown), std::invalid_argument);
}

TEST(ULogWriter, WritesTheFileWholeAndTheFileReaderReadsIt) {
  testing::TempFolder tmp;
  const auto path = tmp.path() / "sub" / "log.ulg";
  writeFlightLogULog(path, syntheticLog(), everyTopicAtLogRate());
  const FlightLog read = readULogFlightLog(path.string());
  EXPECT_EQ(read.size(), syntheticLog().size());
  EXPECT_TRUE(read.has(FlightSignal::kRotorSpeed));
}

}  // namespace
}  // namespace flemc
