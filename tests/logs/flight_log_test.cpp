#include "flemc/logs/flight_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <sstream>
#include <algorithm>

#include <Eigen/Geometry>

#include "flemc/logs/flight_log_csv.hpp"
#include "flemc/logs/time_series.hpp"
#include "flemc/logs/ulog_flight_log.hpp"
#include "flemc/model/ned_frames.hpp"
#include "support/test_paths.hpp"

namespace flemc {
namespace {

using std::numbers::pi;

const std::string kSampleLog = std::string(FLEMC_SOURCE_DIR) + "/data/logs/cubeorange-mc-hop.ulg";
const std::string kSharedPx4 = test::sharedDir() + "/flight-logs/px4/";

// Round-off of a handful of double operations.
constexpr double kExact = 1e-12;

Eigen::Quaterniond quat(const Eigen::RowVector4d& wxyz) {
  return {wxyz[0], wxyz[1], wxyz[2], wxyz[3]};
}

// ------------------------------------------------------------------ NED / FRD -> flemc frames

TEST(NedFrames, VectorConversionsRoundTrip) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 20; ++i) {
    const Vec3 v(u(rng), u(rng), u(rng));
    EXPECT_LT((nedFromWorld(worldFromNed(v)) - v).norm(), kExact);
    EXPECT_LT((frdFromBody(bodyFromFrd(v)) - v).norm(), kExact);
  }
  // Down in NED is up in W; north stays x; east is -y (y points west).
  EXPECT_EQ(worldFromNed(Vec3(0, 0, 1)), Vec3(0, 0, -1));
  EXPECT_EQ(worldFromNed(Vec3(0, 1, 0)), Vec3(0, -1, 0));
  EXPECT_EQ(worldFromNed(Vec3(1, 0, 0)), Vec3(1, 0, 0));
}

TEST(NedFrames, AttitudeIsTheConjugationBySAndRoundTrips) {
  const Mat3 S = Vec3(1, -1, -1).asDiagonal();
  std::mt19937 rng(11);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Quaterniond q_ned = Eigen::Quaterniond::UnitRandom();
    const Vec4 wxyz(q_ned.w(), q_ned.x(), q_ned.y(), q_ned.z());
    const Vec4 w = attitudeWxyzFromNedFrd(wxyz);
    const Mat3 R_WB = Eigen::Quaterniond(w[0], w[1], w[2], w[3]).toRotationMatrix();
    // Independent: R_WB = S R_NED_FRD S with matrices.
    EXPECT_LT((R_WB - S * q_ned.toRotationMatrix() * S).norm(), kExact);
    EXPECT_LT((nedFrdWxyzFromAttitude(w) - wxyz).norm(), kExact);
    // A body vector mapped to the world either way agrees.
    const Vec3 f_frd = Vec3::Random();
    EXPECT_LT((worldFromNed(q_ned * f_frd) - R_WB * bodyFromFrd(f_frd)).norm(), kExact);
  }
  (void)rng;
}

TEST(NedFrames, HeadingChangesSign) {
  // PX4 heading 30 deg (north towards east) -> the vehicle's x axis points north-east, which
  // in W (y west) has negative y: a ZYX yaw of -30 deg.
  const double heading = 30.0 * pi / 180.0;
  const Eigen::Quaterniond q_ned(Eigen::AngleAxisd(heading, Vec3::UnitZ()));
  const Vec4 w = attitudeWxyzFromNedFrd(Vec4(q_ned.w(), q_ned.x(), q_ned.y(), q_ned.z()));
  const Mat3 R = Eigen::Quaterniond(w[0], w[1], w[2], w[3]).toRotationMatrix();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), yawWorldFromNed(heading), kExact);
  EXPECT_NEAR(yawWorldFromNed(heading), -heading, kExact);
}

// ------------------------------------------------------------------ resampling and gaps

TEST(TimeSeries, LinearInterpolationIsExactOnLinesAndClampsAtEnds) {
  const std::vector<double> t{0.0, 0.1, 0.25, 0.7};
  Eigen::MatrixXd x(4, 2);
  for (int i = 0; i < 4; ++i) x.row(i) << 2.0 * t[i] + 1.0, -3.0 * t[i];
  const std::vector<double> q{-1.0, 0.0, 0.05, 0.3, 0.69, 2.0};
  const Eigen::MatrixXd y = interpolateLinear(t, x, q);
  for (std::size_t k = 0; k < q.size(); ++k) {
    const double tc = std::clamp(q[k], t.front(), t.back());
    EXPECT_NEAR(y(static_cast<Eigen::Index>(k), 0), 2.0 * tc + 1.0, kExact);
    EXPECT_NEAR(y(static_cast<Eigen::Index>(k), 1), -3.0 * tc, kExact);
  }
  EXPECT_THROW(interpolateLinear(t, Eigen::MatrixXd(3, 2), q), std::invalid_argument);
}

TEST(TimeSeries, SlerpFollowsTheRotationAndKeepsAHemisphere) {
  // Rotation about z at 1 rad/s, samples every 0.5 s, with alternating signs (q ~ -q).
  const std::vector<double> t{0.0, 0.5, 1.0, 1.5};
  Eigen::MatrixXd q(4, 4);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Quaterniond r(Eigen::AngleAxisd(t[static_cast<std::size_t>(i)], Vec3::UnitZ()));
    const double sign = i % 2 ? -1.0 : 1.0;
    q.row(i) << sign * r.w(), sign * r.x(), sign * r.y(), sign * r.z();
  }
  std::vector<double> grid;
  for (int k = 0; k <= 30; ++k) grid.push_back(0.05 * k);
  const Eigen::MatrixXd out = interpolateQuaternionWxyz(t, q, grid);
  for (Eigen::Index k = 0; k < out.rows(); ++k) {
    const Eigen::Quaterniond r = quat(out.row(k));
    EXPECT_NEAR(r.norm(), 1.0, kExact);
    const Eigen::Quaterniond truth(Eigen::AngleAxisd(grid[static_cast<std::size_t>(k)], Vec3::UnitZ()));
    EXPECT_NEAR(r.angularDistance(truth), 0.0, 1e-9);  // slerp is exact for a constant rate
    if (k > 0) {
      EXPECT_GT(out.row(k).dot(out.row(k - 1)), 0.0);  // no sign jumps
    }
  }
}

TEST(TimeSeries, HoldGapsAndOrdering) {
  const std::vector<double> t{0.0, 1.0, 2.0};
  Eigen::MatrixXd x(3, 1);
  x << 10, 20, 30;
  const Eigen::MatrixXd h = holdPrevious(t, x, std::vector<double>{-1.0, 0.5, 1.0, 2.5});
  EXPECT_EQ(h(0, 0), 10);
  EXPECT_EQ(h(1, 0), 10);
  EXPECT_EQ(h(2, 0), 20);
  EXPECT_EQ(h(3, 0), 30);

  std::vector<double> stamps;
  for (int i = 0; i < 100; ++i) stamps.push_back(0.01 * i + (i >= 50 ? 0.2 : 0.0));
  const GapReport r = findGaps("s", stamps, 5.0);
  EXPECT_NEAR(r.nominal_period_s, 0.01, kExact);
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_NEAR(r.gaps[0].start_s, 0.49, kExact);
  EXPECT_NEAR(r.gaps[0].duration_s, 0.21, kExact);
  EXPECT_NEAR(r.nominalRateHz(), 100.0, 1e-9);
  const std::vector<bool> inside = insideGaps(r, std::vector<double>{0.48, 0.5, 0.69, 0.70, 0.71});
  EXPECT_EQ(inside, (std::vector<bool>{false, true, true, false, false}));
  EXPECT_THROW(findGaps("s", stamps, 1.0), std::invalid_argument);

  std::size_t dropped = 0;
  const auto keep = strictlyIncreasingIndices(std::vector<double>{0, 1, 1, 0.5, 2, NAN, 3}, &dropped);
  EXPECT_EQ(keep, (std::vector<std::size_t>{0, 1, 4, 6}));
  EXPECT_EQ(dropped, 3u);
  // A single corrupted stamp far ahead must not discard everything after it.
  EXPECT_EQ(strictlyIncreasingIndices(std::vector<double>{0, 1, 1e9, 3, 4}),
            (std::vector<std::size_t>{0, 1, 3, 4}));
}

// ------------------------------------------------------------------ canonical CSV

// A synthetic hop at 100 Hz: 1 s on the ground, up to 1 m and back within 4 s, 1 s on the ground.
constexpr double kHopStart_s = 1.0;
constexpr double kHopLength_s = 4.0;
FlightLog syntheticHop() {
  constexpr int kSamples = 601;
  FlightLog log;
  log.source = "hop";
  log.t_s = Eigen::VectorXd::LinSpaced(kSamples, 0.0, 6.0);
  log.p_W_m.setZero(kSamples, 3);
  log.v_W_mps.setZero(kSamples, 3);
  log.q_WB_wxyz.setZero(kSamples, 4);
  log.w_B_radps.setZero(kSamples, 3);
  log.f_B_mps2.setZero(kSamples, 3);
  log.motor_cmd.setConstant(kSamples, 4, 400.0);
  log.motor_cmd_unit = MotorCommandUnit::kRotorSpeedRadPerS;
  log.rotor_speed_radps.setConstant(kSamples, 4, 399.5);
  for (int i = 0; i < kSamples; ++i) {
    const double t = log.t_s[i];
    const double tau = std::clamp(t - kHopStart_s, 0.0, kHopLength_s);
    const double s = std::sin(pi * tau / kHopLength_s);  // 0 -> 1 -> 0
    log.p_W_m.row(i) << 0.1 * t, -0.2, s * s;
    log.v_W_mps(i, 2) = 2.0 * s * std::cos(pi * tau / kHopLength_s) * pi / kHopLength_s;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * t, Vec3::UnitZ()));
    log.q_WB_wxyz.row(i) << q.w(), q.x(), q.y(), q.z();
    log.w_B_radps(i, 2) = 0.3;
    log.f_B_mps2(i, 2) = kGravity;
  }
  log.extra_names = {"px_ref"};
  log.extra = log.p_W_m.col(0);
  return log;
}

TEST(FlightLogCsv, WriteThenReadRoundTripsExactly) {
  const FlightLog log = syntheticHop();
  const auto dir = std::filesystem::temp_directory_path() / "flemc_flight_log_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "log.csv";
  writeFlightLogCsv(path, log);
  const FlightLog back = readFlightLogCsv(path);
  EXPECT_EQ(back.t_s, log.t_s);
  EXPECT_EQ(back.p_W_m, log.p_W_m);
  EXPECT_EQ(back.v_W_mps, log.v_W_mps);
  EXPECT_LT((back.q_WB_wxyz - log.q_WB_wxyz).cwiseAbs().maxCoeff(), kExact);  // renormalised
  EXPECT_EQ(back.w_B_radps, log.w_B_radps);
  EXPECT_EQ(back.f_B_mps2, log.f_B_mps2);
  EXPECT_EQ(back.motor_cmd, log.motor_cmd);
  EXPECT_EQ(back.rotor_speed_radps, log.rotor_speed_radps);
  EXPECT_EQ(back.motor_cmd_unit, MotorCommandUnit::kRotorSpeedRadPerS);
  EXPECT_EQ(back.extra_names, log.extra_names);
  EXPECT_EQ(back.extra, log.extra);
  EXPECT_EQ(back.gapCount(), 0u);
  std::filesystem::remove_all(dir);
}

TEST(FlightLogCsv, AirborneThresholdMatchesTheAnalyticTime) {
  FlightLog log = syntheticHop();
  AirborneThresholdOptions o;  // 0.3 m above the start
  detectAirborneByThreshold(log, o);
  ASSERT_TRUE(log.has(FlightSignal::kAirborne));
  EXPECT_EQ(log.airborne_source, AirborneSource::kThreshold);
  // sin^2(pi tau / T) > h for tau in (tau1, T - tau1), tau1 = T/pi asin(sqrt(h)).
  const double tau1 = kHopLength_s / pi * std::asin(std::sqrt(o.min_height_m));
  constexpr double kOneSample_s = 0.01;  // the flag changes on the 100 Hz samples
  EXPECT_NEAR(log.airborneSeconds(), kHopLength_s - 2.0 * tau1, kOneSample_s);

  log.p_W_m.resize(0, 3);
  detectAirborneByThreshold(log, o);
  EXPECT_EQ(log.airborne_source, AirborneSource::kNone);
  EXPECT_FALSE(log.warnings.empty());
}

TEST(FlightLogCsv, BadCanonicalFilesNameTheProblem) {
  CsvTable table;
  table.source = "bad.csv";
  table.names = {"t", "px"};
  table.columns = {{0, 1}, {0, 0}};
  table.line_numbers = {2, 3};
  try {
    flightLogFromCsvTable(table);
    ADD_FAILURE();
  } catch (const CsvError& e) {
    EXPECT_EQ(e.file(), "bad.csv");
    EXPECT_EQ(e.column(), "column 'py'");
  }
  // A quaternion that is not unit (e.g. degrees or a wrong column order).
  FlightLog log = syntheticHop();
  log.q_WB_wxyz(5, 0) = 3.0;
  EXPECT_THROW(log.validate(), std::invalid_argument);
  const std::string text = [&] {
    log.q_WB_wxyz(5, 0) = 1.0;  // formatFlightLogCsv validates, so write a good one ...
    return formatFlightLogCsv(log);
  }();
  std::string broken = text;
  const std::size_t line7 = [&] {  // ... and damage qw of the 6th data row (file line 7)
    std::size_t pos = 0;
    for (int i = 0; i < 6; ++i) pos = broken.find('\n', pos) + 1;
    return pos;
  }();
  std::size_t comma = line7;
  for (int i = 0; i < 7; ++i) comma = broken.find(',', comma) + 1;
  broken.replace(comma, broken.find(',', comma) - comma, "3");
  std::istringstream in(broken);
  CsvReadOptions o;
  o.time_column = "t";
  const CsvTable damaged = parseCsvTable(in, "q.csv", o);
  try {
    flightLogFromCsvTable(damaged);
    ADD_FAILURE();
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 7u);
    EXPECT_NE(std::string(e.what()).find("norm"), std::string::npos);
  }
  // A table read without a time check still gets one from the canonical reader, naming the line.
  std::istringstream good(text);
  CsvTable unordered = parseCsvTable(good, "order.csv");
  unordered.columns[0][1] = unordered.columns[0][0];  // duplicate t in the second data row
  try {
    flightLogFromCsvTable(unordered);
    ADD_FAILURE();
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_EQ(e.column(), "column 't'");
  }
  // A log without rotor speeds cannot be written in the canonical schema.
  FlightLog partial = syntheticHop();
  partial.rotor_speed_radps.resize(0, 4);
  EXPECT_THROW(formatFlightLogCsv(partial), std::invalid_argument);
}

// ------------------------------------------------------------------ ULog flight signals

class SampleFlight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ulog_ = new ULogData(readULog(kSampleLog));
    log_ = new FlightLog(flightLogFromULog(*ulog_));
  }
  static void TearDownTestSuite() {
    delete log_;
    delete ulog_;
  }
  static ULogData* ulog_;
  static FlightLog* log_;
};
ULogData* SampleFlight::ulog_ = nullptr;
FlightLog* SampleFlight::log_ = nullptr;

TEST_F(SampleFlight, GridSignalsAndGaps) {
  const FlightLog& log = *log_;
  EXPECT_NO_THROW(log.validate());
  for (FlightSignal s : {FlightSignal::kPosition, FlightSignal::kVelocity, FlightSignal::kAttitude,
                         FlightSignal::kBodyRate, FlightSignal::kSpecificForce,
                         FlightSignal::kMotorCommand, FlightSignal::kBatteryVoltage,
                         FlightSignal::kAirborne})
    EXPECT_TRUE(log.has(s)) << flightSignalName(s);
  EXPECT_FALSE(log.has(FlightSignal::kRotorSpeed));  // no esc_status in this log
  EXPECT_EQ(log.motor_cmd_unit, MotorCommandUnit::kPwmMicroseconds);
  // Automatic grid: the fastest median rate, that of vehicle_angular_velocity's sample stamps.
  const double rate = (log.size() - 1) / log.durationSeconds();
  std::vector<double> stamps = ulog_->findTopic("vehicle_angular_velocity")->column("timestamp_sample");
  for (double& us : stamps) us *= 1e-6;
  EXPECT_NEAR(rate, 1.0 / medianSpacing(stamps), 0.5);
  EXPECT_GT(log.durationSeconds(), 6.3);
  // The logger lost ~0.16 s of every topic once (a dropout): reported per topic and masked.
  std::size_t with_gap = 0;
  for (const GapReport& g : log.gaps)
    if (g.signal == "vehicle_attitude" || g.signal == "sensor_combined") {
      ASSERT_EQ(g.gaps.size(), 1u) << g.signal;
      EXPECT_NEAR(g.gaps[0].duration_s, 0.161, 0.002);
      ++with_gap;
    }
  EXPECT_EQ(with_gap, 2u);
  const auto masked = static_cast<double>(log.in_gap.count());
  EXPECT_NEAR(masked / rate, 0.164, 0.01);  // the union of the topics' gaps, on the grid
}

TEST_F(SampleFlight, AirborneTimeAgreesWithTheCommanderMessages) {
  double takeoff = 0, landing = 0;
  for (const ULogLogMessage& m : ulog_->log_messages) {
    if (m.text.find("Takeoff detected") != std::string::npos) takeoff = m.timestamp_us * 1e-6;
    if (m.text.find("Landing detected") != std::string::npos) landing = m.timestamp_us * 1e-6;
  }
  ASSERT_GT(landing, takeoff);
  EXPECT_EQ(log_->airborne_source, AirborneSource::kLandDetector);
  // The commander reports what the land detector publishes, a few ms later; the flag is held on
  // a 2.5 ms grid. 20 ms covers both.
  constexpr double kLatency_s = 0.02;
  EXPECT_NEAR(log_->airborneSeconds(), landing - takeoff, kLatency_s);
}

TEST_F(SampleFlight, FramesAreConsistentWithPhysics) {
  const FlightLog& log = *log_;
  // On the ground (first second) the specific force points up in W with magnitude ~g.
  Vec3 f_W = Vec3::Zero();
  int n = 0;
  for (Eigen::Index i = 0; i < log.size() && log.t_s[i] - log.t_s[0] < 1.0; ++i, ++n)
    f_W += quat(log.q_WB_wxyz.row(i)) * Vec3(log.f_B_mps2.row(i).transpose());
  f_W /= n;
  constexpr double kImuBand_mps2 = 0.3;  // this IMU reads 9.62 at rest (calibration + tilt)
  EXPECT_NEAR(f_W.z(), kGravity, kImuBand_mps2);
  EXPECT_LT(f_W.head<2>().norm(), kImuBand_mps2);

  // The gyro agrees with the attitude's change: over 0.1 s windows the body rotation vector of
  // q(t)^-1 q(t+dt) over dt matches the mean body rate; leaving the rates in FRD (not FLU)
  // makes the disagreement at least twice as large.
  const Eigen::Index k = static_cast<Eigen::Index>(0.1 * (log.size() - 1) / log.durationSeconds());
  double err = 0.0, err_unconverted = 0.0;
  for (Eigen::Index i = 0; i + k < log.size(); i += k) {
    const Eigen::AngleAxisd aa(quat(log.q_WB_wxyz.row(i)).conjugate() * quat(log.q_WB_wxyz.row(i + k)));
    const Vec3 w_att = aa.axis() * aa.angle() / (log.t_s[i + k] - log.t_s[i]);
    const Vec3 w_gyro = log.w_B_radps.middleRows(i, k + 1).colwise().mean().transpose();
    err += (w_att - w_gyro).squaredNorm();
    err_unconverted += (w_att - frdFromBody(w_gyro)).squaredNorm();
  }
  EXPECT_LT(err, 0.25 * err_unconverted);  // squared: a factor 2 in RMS
}

TEST_F(SampleFlight, OptionsAreHonouredAndValidated) {
  ULogFlightLogOptions o;
  o.grid_rate_hz = 50.0;
  o.body_rate_source = BodyRateSource::kSensorCombined;
  const FlightLog log = flightLogFromULog(*ulog_, o);
  EXPECT_NEAR((log.size() - 1) / log.durationSeconds(), 50.0, 0.01);
  EXPECT_TRUE(log.has(FlightSignal::kBodyRate));
  o = {};
  o.gap_factor = 1.0;
  EXPECT_THROW(flightLogFromULog(*ulog_, o), std::invalid_argument);
  o = {};
  o.motor_output_channels = {0, 1, 2, 16};
  EXPECT_THROW(flightLogFromULog(*ulog_, o), std::invalid_argument);

  // Without a land detector the height/throttle threshold decides.
  ULogData no_land = *ulog_;
  std::erase_if(no_land.topics, [](const ULogTopic& t) { return t.name == "vehicle_land_detected"; });
  const FlightLog t = flightLogFromULog(no_land);
  EXPECT_EQ(t.airborne_source, AirborneSource::kThreshold);

  // Neither position nor attitude: a clear error naming the file.
  ULogData empty = *ulog_;
  empty.topics.clear();
  try {
    flightLogFromULog(empty);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cubeorange-mc-hop.ulg"), std::string::npos);
  }
}

TEST(UlogFlight, SitlLogHasRotorSpeedsAndNormalisedMotors) {
  const std::string sitl = kSharedPx4 + "sitl-x500-events.ulg";
  if (!std::filesystem::exists(sitl)) GTEST_SKIP() << "shared flight logs not present";
  const FlightLog log = readULogFlightLog(sitl);
  EXPECT_TRUE(log.has(FlightSignal::kRotorSpeed));
  EXPECT_EQ(log.motor_cmd_unit, MotorCommandUnit::kNormalized);
  EXPECT_LE(log.motor_cmd.maxCoeff(), 1.0);
  EXPECT_GE(log.motor_cmd.minCoeff(), 0.0);
  // The threshold rule (height + throttle) against the land detector: PX4 declares take-off
  // when the motors spool up, about 2 s before the altitude rises in this log, so the threshold
  // interval must lie inside the detector's and cover most of it.
  ULogData u = readULog(sitl);
  std::erase_if(u.topics, [](const ULogTopic& t) { return t.name == "vehicle_land_detected"; });
  const FlightLog thr = flightLogFromULog(u);
  ASSERT_EQ(thr.size(), log.size());
  EXPECT_EQ(thr.airborne_source, AirborneSource::kThreshold);
  EXPECT_EQ((thr.airborne && !log.airborne).count(), 0);
  EXPECT_GT(thr.airborneSeconds(), 0.6 * log.airborneSeconds());
}

}  // namespace
}  // namespace flemc
