#include "flemc/sim/sensors.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "flemc/model/rotations.hpp"
#include "flemc/schema/validator.hpp"

namespace flemc {
namespace {

/// Relative slack when comparing a sensor rate with the physics rate (round-off in config values).
constexpr double kRateTolerance = 1e-12;

struct TimingView {
  std::string_view key;
  bool enabled;
  double rate_hz;
  double latency_s;
};

/// sigma * N(0, I); a noise-free sensor draws nothing (cheap, and still deterministic).
Vec3 whiteNoise(double sigma, RandomSource& rng) {
  return sigma > 0.0 ? Vec3(sigma * rng.normal3()) : Vec3::Zero();
}

}  // namespace

void SensorOptions::validate(double physics_rate_hz, double controller_rate_hz) const {
  validateConfigStruct(*this, "sensors");
  checkTiming(physics_rate_hz, controller_rate_hz, CheckContext("", nullptr), "sensors");
}

void SensorOptions::checkTiming(double physics_rate_hz, double controller_rate_hz,
                                const CheckContext& c, std::string_view prefix) const {
  const std::array<TimingView, 5> sensors{{
      {"position", position.enabled, position.rate_hz, position.latency_s},
      {"attitude", attitude.enabled, attitude.rate_hz, attitude.latency_s},
      {"gyro", gyro.enabled, gyro.rate_hz, gyro.latency_s},
      {"accelerometer", accelerometer.enabled, accelerometer.rate_hz, accelerometer.latency_s},
      {"rpm", rpm.enabled, rpm.rate_hz, rpm.latency_s},
  }};
  for (const TimingView& s : sensors) {
    if (!s.enabled) continue;
    const std::string key = joinKeyPath(prefix, s.key);
    c.require(s.rate_hz <= physics_rate_hz * (1.0 + kRateTolerance), joinKeyPath(key, "rate"),
              "must not exceed the physics rate (" + formatConfigNumber(physics_rate_hz) +
                  " Hz), got " + formatConfigNumber(s.rate_hz));
    const double in_flight = s.rate_hz * (s.latency_s + 1.0 / controller_rate_hz) + 2.0;
    c.require(in_flight < kSensorQueueCapacity, joinKeyPath(key, "latency"),
              "rate * (latency + control period) must stay below " +
                  std::to_string(kSensorQueueCapacity - 2) + " samples in flight");
  }
}

SensorSuite::SensorSuite(const SensorOptions& options, std::uint64_t seed)
    : options_(options),
      position_clock_(options.position.rate_hz),
      attitude_clock_(options.attitude.rate_hz),
      gyro_clock_(options.gyro.rate_hz),
      accel_clock_(options.accelerometer.rate_hz),
      rpm_clock_(options.rpm.rate_hz) {
  reset(seed);
}

void SensorSuite::reset(std::uint64_t seed) {
  position_rng_.reseed(deriveSeed(seed, RandomStream::kPositionSensor));
  attitude_rng_.reseed(deriveSeed(seed, RandomStream::kAttitudeSensor));
  gyro_rng_.reseed(deriveSeed(seed, RandomStream::kGyro));
  accel_rng_.reseed(deriveSeed(seed, RandomStream::kAccelerometer));
  rpm_rng_.reseed(deriveSeed(seed, RandomStream::kRotorSpeedSensor));
  for (SampleClock* clock :
       {&position_clock_, &attitude_clock_, &gyro_clock_, &accel_clock_, &rpm_clock_})
    clock->reset();
  position_queue_.clear();
  attitude_queue_.clear();
  gyro_queue_.clear();
  accel_queue_.clear();
  rpm_queue_.clear();
  last_gyro_B_.setZero();
  last_accel_B_.setZero();
}

// Flattened: the noise draws inline.
[[gnu::flatten]] void SensorSuite::sample(double t_s, const TruthState& truth,
                                          const RotorWrench& rotor_wrench, const TruthModel& model,
                                          const Vec3& wind_W_m_s) {
  const RigidBodyState& body = truth.body;
  if (options_.position.enabled && position_clock_.due(t_s)) {
    position_queue_.push(t_s + options_.position.latency_s,
                         body.p_W + whiteNoise(options_.position.noise_sigma_m, position_rng_));
  }
  if (options_.attitude.enabled && attitude_clock_.due(t_s)) {
    const double sigma = options_.attitude.noise_sigma_rad;
    const Quat measured =
        sigma > 0.0 ? Quat((body.q_WB * quaternionFromRotationVector(
                                            whiteNoise(sigma, attitude_rng_))).normalized())
                    : body.q_WB;
    attitude_queue_.push(t_s + options_.attitude.latency_s, measured);
  }
  if (options_.gyro.enabled && gyro_clock_.due(t_s)) {
    gyro_queue_.push(t_s + options_.gyro.latency_s,
                     body.w_B + options_.gyro.bias_B_rad_s +
                         whiteNoise(options_.gyro.noise_sigma_rad_s, gyro_rng_));
  }
  if (options_.accelerometer.enabled && accel_clock_.due(t_s)) {
    const Vec3 f_B = model.specificForceB(body, rotor_wrench.thrust_N, wind_W_m_s);
    accel_queue_.push(t_s + options_.accelerometer.latency_s,
                      f_B + options_.accelerometer.bias_B_m_s2 +
                          whiteNoise(options_.accelerometer.noise_sigma_m_s2, accel_rng_));
  }
  if (options_.rpm.enabled && rpm_clock_.due(t_s)) {
    Vec4 noise = Vec4::Zero();
    if (options_.rpm.noise_sigma_rad_s > 0.0) {
      for (int i = 0; i < kNumRotors; ++i) {
        noise[i] = options_.rpm.noise_sigma_rad_s * rpm_rng_.normal();
      }
    }
    rpm_queue_.push(t_s + options_.rpm.latency_s, truth.rotor_speed_rad_s + noise);
  }
}

Measurements SensorSuite::read(double t_s) {
  Measurements m;
  m.t_s = t_s;
  m.has_position = position_queue_.popAvailable(t_s, &m.p_W);
  m.has_attitude = attitude_queue_.popAvailable(t_s, &m.q_WB);
  m.has_gyro = gyro_queue_.popAvailable(t_s, &m.gyro_B);
  m.has_accel = accel_queue_.popAvailable(t_s, &m.accel_B);
  m.has_rotor_speed = rpm_queue_.popAvailable(t_s, &m.rotor_speed_rad_s);
  if (m.has_gyro) last_gyro_B_ = m.gyro_B;
  if (m.has_accel) last_accel_B_ = m.accel_B;
  return m;
}

}  // namespace flemc
