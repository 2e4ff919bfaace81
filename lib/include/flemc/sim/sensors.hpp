#pragma once
// Simulated sensors, each at its own rate with a latency: position (white noise), attitude
// (a random body-frame rotation), gyro (noise + constant bias), accelerometer (body-frame
// specific force + noise + constant bias), and, off by default, the rotor speeds (`rpm`, in
// rad/s as the log's columns, + noise). Each sensor draws from its own seeded stream.

#include <cstdint>
#include <string_view>

#include "flemc/control/controller.hpp"
#include "flemc/model/types.hpp"
#include "flemc/schema/rules.hpp"
#include "flemc/sim/random.hpp"
#include "flemc/sim/sensor_timing.hpp"
#include "flemc/sim/truth_model.hpp"

namespace flemc {

struct PositionSensorOptions {
  bool enabled = true;
  /// 250 Hz divides the default controller (500 Hz) and physics (1 kHz) rates: every sample is
  /// taken at a control instant. A rate that does not divide the controller rate delivers
  /// samples up to one control period old, which the controller cannot tell (no time stamp).
  double rate_hz = 250.0;       ///< [Hz]
  double latency_s = 0.0;       ///< delay from sampling to delivery [s]
  double noise_sigma_m = 0.0;   ///< white noise per W axis [m]

  template <class V>
  void visitTiming(V& v) {
    v.field("enabled", enabled, "false: the sensor never delivers a sample");
    v.field("rate", rate_hz, "sample rate [Hz], at most the physics rate", Positive{});
    v.field("latency", latency_s, "delay from sampling to delivery [s]", NonNegative{});
  }
  template <class V>
  void visit(V& v) {
    visitTiming(v);
    v.field("noise", noise_sigma_m, "white-noise standard deviation per world axis [m]",
            NonNegative{});
  }
};

struct AttitudeSensorOptions {
  bool enabled = true;
  double rate_hz = 500.0;
  double latency_s = 0.0;
  double noise_sigma_rad = 0.0;  ///< per body axis of the error rotation vector [rad]

  template <class V>
  void visitTiming(V& v) {
    v.field("enabled", enabled, "false: the sensor never delivers a sample");
    v.field("rate", rate_hz, "sample rate [Hz], at most the physics rate", Positive{});
    v.field("latency", latency_s, "delay from sampling to delivery [s]", NonNegative{});
  }
  template <class V>
  void visit(V& v) {
    visitTiming(v);
    v.field("noise", noise_sigma_rad,
            "standard deviation of the error rotation vector per body axis [rad]", NonNegative{});
  }
};

struct GyroOptions {
  bool enabled = true;
  double rate_hz = 1000.0;
  double latency_s = 0.0;
  double noise_sigma_rad_s = 0.0;       ///< white noise per body axis [rad/s]
  Vec3 bias_B_rad_s = Vec3::Zero();     ///< constant bias [rad/s]

  template <class V>
  void visitTiming(V& v) {
    v.field("enabled", enabled, "false: the sensor never delivers a sample");
    v.field("rate", rate_hz, "sample rate [Hz], at most the physics rate", Positive{});
    v.field("latency", latency_s, "delay from sampling to delivery [s]", NonNegative{});
  }
  template <class V>
  void visit(V& v) {
    visitTiming(v);
    v.field("noise", noise_sigma_rad_s, "white-noise standard deviation per body axis [rad/s]",
            NonNegative{});
    v.field("bias", bias_B_rad_s, "constant bias in the body frame [rad/s]");
  }
};

struct AccelerometerOptions {
  bool enabled = true;
  double rate_hz = 1000.0;
  double latency_s = 0.0;
  double noise_sigma_m_s2 = 0.0;        ///< white noise per body axis [m/s^2]
  Vec3 bias_B_m_s2 = Vec3::Zero();      ///< constant bias [m/s^2]

  template <class V>
  void visitTiming(V& v) {
    v.field("enabled", enabled, "false: the sensor never delivers a sample");
    v.field("rate", rate_hz, "sample rate [Hz], at most the physics rate", Positive{});
    v.field("latency", latency_s, "delay from sampling to delivery [s]", NonNegative{});
  }
  template <class V>
  void visit(V& v) {
    visitTiming(v);
    v.field("noise", noise_sigma_m_s2, "white-noise standard deviation per body axis [m/s^2]",
            NonNegative{});
    v.field("bias", bias_B_m_s2, "constant bias in the body frame [m/s^2]");
  }
};

/// Rotor speed sensing (ESC telemetry): off by default, as most vehicles fly without it.
struct RotorSpeedSensorOptions {
  bool enabled = false;
  double rate_hz = 500.0;
  double latency_s = 0.0;
  double noise_sigma_rad_s = 0.0;  ///< white noise per rotor [rad/s]

  template <class V>
  void visitTiming(V& v) {
    v.field("enabled", enabled, "false: the sensor never delivers a sample");
    v.field("rate", rate_hz, "sample rate [Hz], at most the physics rate", Positive{});
    v.field("latency", latency_s, "delay from sampling to delivery [s]", NonNegative{});
  }
  template <class V>
  void visit(V& v) {
    visitTiming(v);
    v.field("noise", noise_sigma_rad_s, "white-noise standard deviation per rotor [rad/s]",
            NonNegative{});
  }
};

/// Largest number of samples a sensor may hold in flight (latency queue).
inline constexpr int kSensorQueueCapacity = 256;

struct SensorOptions {
  PositionSensorOptions position;
  AttitudeSensorOptions attitude;
  GyroOptions gyro;
  AccelerometerOptions accelerometer;
  RotorSpeedSensorOptions rpm;

  template <class V>
  void visit(V& v) {
    v.field("position", position, "position in the world frame");
    v.field("attitude", attitude, "attitude quaternion");
    v.field("gyro", gyro, "body angular rate");
    v.field("accelerometer", accelerometer, "body-frame specific force");
    v.field("rpm", rpm, "rotor speeds [rad/s] (off by default)");
  }
  /// The field rules plus the timing rules of checkTiming; throws ConfigError naming the key
  /// (under "sensors").
  void validate(double physics_rate_hz, double controller_rate_hz) const;
  /// Cross-field timing rules: every enabled sensor's rate at most the physics rate, and no
  /// more than kSensorQueueCapacity - 2 samples in flight (rate * (latency + control period)).
  /// Keys are reported as "<prefix>.<sensor>.rate" / ".latency".
  void checkTiming(double physics_rate_hz, double controller_rate_hz, const CheckContext& c,
                   std::string_view prefix) const;
};

class SensorSuite {
 public:
  SensorSuite(const SensorOptions& options, std::uint64_t seed);
  /// Back to t = 0: empty queues, fresh noise streams from `seed`.
  void reset(std::uint64_t seed);
  /// Offers the truth at physics time t_s (call at t = 0 and after every physics step); each
  /// sensor that is due takes a sample and queues it for delivery at t_s + latency.
  void sample(double t_s, const TruthState& truth, const TruthModel& model,
              const Vec3& wind_W_m_s) {
    sample(t_s, truth, model.rotorWrench(truth.rotor_speed_rad_s), model, wind_W_m_s);
  }
  /// The same when the caller has the rotors' wrench at the truth's rotor speeds (the stepper
  /// returns it): the accelerometer reads its thrust.
  void sample(double t_s, const TruthState& truth, const RotorWrench& rotor_wrench,
              const TruthModel& model, const Vec3& wind_W_m_s);
  /// Every sample delivered by time t_s since the previous read; the newest per sensor.
  Measurements read(double t_s);
  /// Newest delivered gyro and accelerometer values (zero before the first), for logging.
  const Vec3& lastGyroB() const { return last_gyro_B_; }
  const Vec3& lastAccelB() const { return last_accel_B_; }

 private:
  SensorOptions options_;
  SampleClock position_clock_, attitude_clock_, gyro_clock_, accel_clock_, rpm_clock_;
  RandomSource position_rng_, attitude_rng_, gyro_rng_, accel_rng_, rpm_rng_;
  DelayQueue<Vec3, kSensorQueueCapacity> position_queue_;
  DelayQueue<Quat, kSensorQueueCapacity> attitude_queue_;
  DelayQueue<Vec3, kSensorQueueCapacity> gyro_queue_;
  DelayQueue<Vec3, kSensorQueueCapacity> accel_queue_;
  DelayQueue<Vec4, kSensorQueueCapacity> rpm_queue_;
  Vec3 last_gyro_B_ = Vec3::Zero();
  Vec3 last_accel_B_ = Vec3::Zero();
};

}  // namespace flemc
