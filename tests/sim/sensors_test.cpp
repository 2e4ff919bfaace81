// Sensors: noise statistics match the settings, rates and latencies are honoured, seeding.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

#include "flemc/schema/error.hpp"
#include "flemc/sim/sensors.hpp"
#include "flemc/sim/truth_model.hpp"

namespace flemc {
namespace {

constexpr double kPhysicsRate_hz = 1000.0;
constexpr double kStep_s = 1.0 / kPhysicsRate_hz;

Vehicle testVehicle() {
  Vehicle v;
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.1).asDiagonal();
  return v;
}

/// Only the named sensor on, at the physics rate, no latency.
SensorOptions only(const std::function<void(SensorOptions&)>& configure) {
  SensorOptions o;
  o.position.enabled = o.attitude.enabled = o.gyro.enabled = o.accelerometer.enabled = false;
  o.rpm.enabled = false;
  configure(o);
  return o;
}

/// Sample mean and standard deviation of n vectors, per axis.
struct Moments {
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
  int n = 0;
  void add(const Vec3& x) { sum += x; sum2 += x.cwiseAbs2(); ++n; }
  Vec3 mean() const { return sum / n; }
  Vec3 stddev() const { return (sum2 / n - mean().cwiseAbs2()).cwiseSqrt(); }
};

/// Five standard errors of the mean and of the standard deviation of n Gaussian samples.
double meanTolerance(double sigma, int n) { return 5.0 * sigma / std::sqrt(n); }
double stddevTolerance(double sigma, int n) { return 5.0 * sigma / std::sqrt(2.0 * n); }

TruthState tiltedHoverState(const Vehicle& v) {
  TruthState x;
  x.body.p_W = Vec3(1.0, 2.0, 3.0);
  x.body.v_W = Vec3(0.5, -0.2, 0.1);
  x.body.q_WB = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized()));
  x.body.w_B = Vec3(0.1, -0.2, 0.3);
  x.rotor_speed_rad_s = Vec4::Constant(v.hoverRotorSpeed());
  return x;
}

constexpr int kSamples = 20000;

TEST(SimSensors, NoiseAndBiasStatisticsMatchTheSettings) {
  const Vehicle v = testVehicle();
  const TruthModel model(v);
  const TruthState x = tiltedHoverState(v);
  const Vec3 wind(1.0, -1.0, 0.0);
  const double sigma_p = 0.01, sigma_g = 0.005, sigma_a = 0.05;
  const Vec3 gyro_bias(0.01, -0.02, 0.03), accel_bias(0.1, -0.05, 0.2);
  SensorOptions o;
  o.position.rate_hz = o.attitude.rate_hz = o.gyro.rate_hz = o.accelerometer.rate_hz = kPhysicsRate_hz;
  o.position.noise_sigma_m = sigma_p;
  o.gyro.noise_sigma_rad_s = sigma_g;
  o.gyro.bias_B_rad_s = gyro_bias;
  o.accelerometer.noise_sigma_m_s2 = sigma_a;
  o.accelerometer.bias_B_m_s2 = accel_bias;
  o.validate(kPhysicsRate_hz, kPhysicsRate_hz);
  SensorSuite sensors(o, 2024);
  Moments pos, gyro, accel;
  for (int i = 0; i < kSamples; ++i) {
    const double t = i * kStep_s;
    sensors.sample(t, x, model, wind);
    const Measurements m = sensors.read(t);
    ASSERT_TRUE(m.has_position && m.has_gyro && m.has_accel && m.has_attitude);
    pos.add(m.p_W - x.body.p_W);
    gyro.add(m.gyro_B - x.body.w_B);
    accel.add(m.accel_B);
  }
  // The accelerometer's truth: independently, R^T (v_dot - g) from the model derivative.
  const RigidBodyDerivative d = model.derivative(
      x.body, model.rotorWrench(x.rotor_speed_rad_s), TruthEnvironment{wind, Vec3::Zero()});
  const Vec3 f_B = x.body.q_WB.toRotationMatrix().transpose() * (d.v_dot_W - gravityW());
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(pos.mean()[axis], 0.0, meanTolerance(sigma_p, kSamples));
    EXPECT_NEAR(pos.stddev()[axis], sigma_p, stddevTolerance(sigma_p, kSamples));
    EXPECT_NEAR(gyro.mean()[axis], gyro_bias[axis], meanTolerance(sigma_g, kSamples));
    EXPECT_NEAR(gyro.stddev()[axis], sigma_g, stddevTolerance(sigma_g, kSamples));
    EXPECT_NEAR(accel.mean()[axis], f_B[axis] + accel_bias[axis], meanTolerance(sigma_a, kSamples));
    EXPECT_NEAR(accel.stddev()[axis], sigma_a, stddevTolerance(sigma_a, kSamples));
  }
}

TEST(SimSensors, AttitudeErrorIsABodyRotationWithTheRequestedSigma) {
  const Vehicle v = testVehicle();
  const TruthModel model(v);
  const TruthState x = tiltedHoverState(v);
  const double sigma = 0.02;
  SensorSuite sensors(only([&](SensorOptions& o) {
                        o.attitude.enabled = true;
                        o.attitude.rate_hz = kPhysicsRate_hz;
                        o.attitude.noise_sigma_rad = sigma;
                      }),
                      11);
  Moments error;
  for (int i = 0; i < kSamples; ++i) {
    sensors.sample(i * kStep_s, x, model, Vec3::Zero());
    const Measurements m = sensors.read(i * kStep_s);
    ASSERT_TRUE(m.has_attitude);
    EXPECT_NEAR(m.q_WB.norm(), 1.0, 1e-12);
    const Eigen::AngleAxisd e(x.body.q_WB.conjugate() * m.q_WB);
    error.add(e.angle() * e.axis());
  }
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(error.mean()[axis], 0.0, meanTolerance(sigma, kSamples));
    EXPECT_NEAR(error.stddev()[axis], sigma, stddevTolerance(sigma, kSamples));
  }
}

/// Drives a position sensor with p_x = t and reads it every `read_every` physics steps for 1 s.
struct TimingRun {
  int delivered = 0;
  double max_age_error_s = 0.0;  ///< |measured age - expected age| over all deliveries
};
TimingRun runTiming(double rate_hz, double latency_s, int read_every, double expected_age_s) {
  const Vehicle v = testVehicle();
  const TruthModel model(v);
  SensorSuite sensors(only([&](SensorOptions& o) {
                        o.position.enabled = true;
                        o.position.rate_hz = rate_hz;
                        o.position.latency_s = latency_s;
                      }),
                      3);
  TimingRun run;
  TruthState x;
  const int steps = static_cast<int>(kPhysicsRate_hz);  // 1 s
  for (int i = 0; i < steps; ++i) {
    const double t = i * kStep_s;
    x.body.p_W.x() = t;
    sensors.sample(t, x, model, Vec3::Zero());
    if (i % read_every != 0) continue;
    const Measurements m = sensors.read(t);
    if (!m.has_position) continue;
    ++run.delivered;
    run.max_age_error_s = std::max(run.max_age_error_s, std::abs((t - m.p_W.x()) - expected_age_s));
  }
  return run;
}

TEST(SimSensors, RotorSpeedSensorIsOffByDefaultAndReadsTheTruthsRotors) {
  const Vehicle v = testVehicle();
  const TruthModel model(v);
  TruthState x = tiltedHoverState(v);
  x.rotor_speed_rad_s = Vec4(400.0, 410.0, 420.0, 430.0);
  SensorSuite off(SensorOptions{}, 1);
  off.sample(0.0, x, model, Vec3::Zero());
  EXPECT_FALSE(off.read(0.0).has_rotor_speed);

  const double sigma = 2.0;  // [rad/s]
  SensorSuite on(only([&](SensorOptions& o) {
                   o.rpm.enabled = true;
                   o.rpm.rate_hz = kPhysicsRate_hz;
                   o.rpm.noise_sigma_rad_s = sigma;
                 }),
                 1);
  Moments error;
  for (int k = 0; k < kSamples; ++k) {
    const double t = k * kStep_s;
    on.sample(t, x, model, Vec3::Zero());
    const Measurements m = on.read(t);
    ASSERT_TRUE(m.has_rotor_speed);
    const Vec4 e = m.rotor_speed_rad_s - x.rotor_speed_rad_s;
    error.add(e.head<3>());
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(error.mean()[i], 0.0, meanTolerance(sigma, kSamples));
    EXPECT_NEAR(error.stddev()[i], sigma, stddevTolerance(sigma, kSamples));
  }
}

TEST(SimSensors, RatesAreHonoured) {
  // Over [0, 1 s): one sample per 1/rate, each delivered once, whichever reads it.
  EXPECT_EQ(runTiming(200.0, 0.0, 2, 0.0).delivered, 200);
  EXPECT_EQ(runTiming(300.0, 0.0, 1, 0.0).delivered, 300);  // not a divisor of the physics rate
  EXPECT_EQ(runTiming(50.0, 0.0, 1, 0.0).delivered, 50);
  // A sensor faster than the reader: the reader gets the newest sample (age 0).
  const TimingRun fast = runTiming(1000.0, 0.0, 4, 0.0);
  EXPECT_EQ(fast.delivered, 250);
  EXPECT_LT(fast.max_age_error_s, 1e-12);
}

TEST(SimSensors, LatencyIsHonoured) {
  // Latency on the physics grid: every delivered sample is exactly that old.
  const TimingRun on_grid = runTiming(1000.0, 0.013, 1, 0.013);
  EXPECT_EQ(on_grid.delivered, 1000 - 13);
  EXPECT_LT(on_grid.max_age_error_s, 1e-12);
  // Off the grid (12.5 ms): a sample becomes visible at the first physics step after it is due.
  const TimingRun off_grid = runTiming(1000.0, 0.0125, 1, 0.013);
  EXPECT_LT(off_grid.max_age_error_s, 1e-12);
}

TEST(SimSensors, SameSeedIdenticalAndStreamsIndependent) {
  const Vehicle v = testVehicle();
  const TruthModel model(v);
  const TruthState x = tiltedHoverState(v);
  SensorOptions o;
  o.position.noise_sigma_m = 0.01;
  o.gyro.noise_sigma_rad_s = 0.01;
  SensorOptions louder_gyro = o;
  louder_gyro.gyro.noise_sigma_rad_s = 0.5;
  louder_gyro.gyro.rate_hz = 500.0;
  SensorSuite a(o, 77), b(o, 77), c(louder_gyro, 77);
  for (int i = 0; i < 2000; ++i) {
    const double t = i * kStep_s;
    for (SensorSuite* s : {&a, &b, &c}) s->sample(t, x, model, Vec3::Zero());
    const Measurements ma = a.read(t), mb = b.read(t), mc = c.read(t);
    ASSERT_EQ(ma.has_position, mb.has_position);
    ASSERT_EQ(ma.p_W, mb.p_W);
    ASSERT_EQ(ma.gyro_B, mb.gyro_B);
    ASSERT_EQ(ma.p_W, mc.p_W);  // another sensor's settings never change this one's noise
  }
  a.reset(77);
  SensorSuite fresh(o, 77);
  a.sample(0.0, x, model, Vec3::Zero());
  fresh.sample(0.0, x, model, Vec3::Zero());
  EXPECT_EQ(a.read(0.0).p_W, fresh.read(0.0).p_W);
}

TEST(SimSensors, RejectsBadTiming) {
  const auto message = [](const SensorOptions& o) -> std::string {
    try {
      o.validate(kPhysicsRate_hz, 500.0);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  SensorOptions o;
  o.gyro.rate_hz = 2000.0;
  EXPECT_NE(message(o).find("sensors.gyro.rate"), std::string::npos) << message(o);
  o = {};
  o.position.latency_s = -0.01;
  EXPECT_NE(message(o).find("sensors.position.latency"), std::string::npos) << message(o);
  o = {};
  o.accelerometer.latency_s = 1.0;  // 1000 samples in flight
  EXPECT_NE(message(o).find("sensors.accelerometer.latency"), std::string::npos) << message(o);
  o = {};
  o.attitude.noise_sigma_rad = -1.0;
  EXPECT_NE(message(o).find("sensors.attitude.noise"), std::string::npos) << message(o);
  o = {};
  EXPECT_EQ(message(o), "");
}

}  // namespace
}  // namespace flemc
