#pragma once
// The geometric tracking controller on SE(3) of Lee, Leok and McClamroch (2010, "Geometric
// tracking control of a quadrotor UAV on SE(3)"), the baseline FL-EMC is compared against:
// same sensors, same mixer, same scenarios.
//
// Lee et al. write it for an inertial frame with e3 pointing down (thrust -f R e3, gravity
// +m g e3). In flemc's z-up world (thrust +f R e3, gravity m g_W = -m g e3) the same law reads
//   A      = -k_x e_x - k_v e_v - k_i e_i + a_ref - g_W      (desired thrust acceleration, W)
//   f      = m A . R e3,            b3_d = A / |A|,
//   b2_d   = b3_d x b1_c / |b3_d x b1_c|,  b1_d = b2_d x b3_d,  R_d = [b1_d b2_d b3_d],
//   e_R    = 1/2 (R_d^T R - R^T R_d)^v,    e_W = w - R^T R_d w_d,
//   tau    = J (-k_R e_R - k_W e_W) + w x J w - J (S(w) R^T R_d w_d - R^T R_d w_d_dot),
// with e_x = p^ - r, e_v = v^ - v_ref, e_i = integral of e_x (clamped). The attitude part is
// frame-independent. Gains are per unit mass and per unit inertia (accelerations), so they carry
// over between vehicles: Lee's k_x equals m k_x here, and Lee's scalar k_R corresponds to J k_R.
// The heading: R_d keeps the reference's report-XYZ psi about b3_d (Se3Heading::kEulerXyz, the
// default), or Lee's projection of b1_c, the reference's body x axis; w_d, w_d_dot are the flatness
// feed-forward: the flat map's body rate and angular acceleration (u_B - J^-1 (w x J w)) at the
// reference. Velocity comes from a small predictor (velocity_estimator.hpp: chain p, v driven by
// the accelerometer-derived or commanded acceleration, plus a random-walk bias, corrected by
// position). A stated sensor latency (measurement_latency) is compensated: the predictor runs in
// the past and R is the attitude sample turned on by the body rate (stated_latency.hpp); every
// use of R above is that attitude. update() allocates nothing.

#include <array>
#include <string_view>

#include "flemc/control/controller.hpp"
#include "flemc/control/held_measurements.hpp"
#include "flemc/control/mixer.hpp"
#include "flemc/control/stated_latency.hpp"
#include "flemc/control/velocity_estimator.hpp"
#include "flemc/model/flat_map.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

/// Where the SE(3) velocity estimator takes its acceleration input from.
enum class AccelerationSource {
  kAccelerometer,  ///< a_W = R f_B + g_W (the commanded acceleration until a sample arrives)
  kCommanded,      ///< f / m R e3 + g_W from the last command
};

template <>
struct EnumNames<AccelerationSource> {
  static constexpr std::array<std::pair<AccelerationSource, std::string_view>, 2> kNames{
      {{AccelerationSource::kAccelerometer, "accelerometer"},
       {AccelerationSource::kCommanded, "commanded"}}};
};

/// How the SE(3) controller turns the reference heading into R_d around the desired thrust
/// direction b3_d.
enum class Se3Heading {
  /// R_d = Rx(phi_d) Ry(theta_d) Rz(psi_ref): the report-XYZ heading psi that the reference
  /// gives and the metrics measure (flemc's default).
  kEulerXyz,
  /// Lee et al.'s construction: b2_d = b3_d x b1_c normalised, b1_c the reference's body x axis.
  /// Tracks a slightly different heading whenever b3_d leaves the reference's thrust direction.
  kProjectedBodyX,
};

template <>
struct EnumNames<Se3Heading> {
  static constexpr std::array<std::pair<Se3Heading, std::string_view>, 2> kNames{
      {{Se3Heading::kEulerXyz, "euler_xyz"}, {Se3Heading::kProjectedBodyX, "projected_body_x"}}};
};

/// The `controller.se3` config section. Defaults fly the hummingbird at 500 Hz: position loop at
/// 5 rad/s with damping 0.9 and an integral term (mass errors and wind otherwise leave an
/// offset), attitude loop at 20 rad/s with damping 0.9, inside the rotor lag. Picked by hand on
/// the scenarios FL-EMC's defaults were picked on: stiffer position gains track an aggressive
/// figure-eight better but flip the vehicle on a 1 m initial error (the rotors saturate).
struct Se3Options {
  double kx_per_s2 = 25.0;              ///< position gain k_x / m [1/s^2]
  double kv_per_s = 9.0;                ///< velocity gain k_v / m [1/s]
  double kR_per_s2 = 400.0;             ///< attitude gain J^-1 k_R [1/s^2]
  double kOmega_per_s = 36.0;           ///< body-rate gain J^-1 k_Omega [1/s]
  double ki_per_s3 = 20.0;              ///< position integral gain k_i / m [1/s^3]; 0 = off
  double integral_limit_m_s2 = 2.0;     ///< |k_i e_i| is clamped to this [m/s^2]
  double estimator_bandwidth_hz = 5.0;  ///< poles of the position/velocity/bias predictor [Hz]
  AccelerationSource estimator_input = AccelerationSource::kAccelerometer;
  Se3Heading heading = Se3Heading::kEulerXyz;
  /// Thrust range, as for FL-EMC: [min_thrust_to_weight m g, max_thrust_fraction f_max]. The
  /// mixer keeps thrust before roll/pitch, so the headroom below f_max is roll/pitch authority.
  double min_thrust_to_weight = 0.2;
  double max_thrust_fraction = 0.9;
  /// The position and attitude latency the controller compensates (stated_latency.hpp).
  StatedLatency measurement_latency;

  template <class V>
  void visit(V& v) {
    v.field("kx", kx_per_s2, "position gain per unit mass [1/s^2] (Lee's k_x / m)", Positive{});
    v.field("kv", kv_per_s, "velocity gain per unit mass [1/s] (Lee's k_v / m)", Positive{});
    v.field("kR", kR_per_s2, "attitude gain per unit inertia [1/s^2] (Lee's J^-1 k_R)", Positive{});
    v.field("kOmega", kOmega_per_s, "body-rate gain per unit inertia [1/s] (Lee's J^-1 k_Omega)",
            Positive{});
    v.field("ki", ki_per_s3, "position integral gain per unit mass [1/s^3]; 0 = off",
            NonNegative{});
    v.field("integral_limit", integral_limit_m_s2,
            "largest acceleration the integral term may add [m/s^2]", NonNegative{});
    v.field("estimator_bandwidth", estimator_bandwidth_hz,
            "bandwidth of the position/velocity estimator's poles [Hz]", Positive{});
    v.field("estimator_input", estimator_input, "acceleration driving the velocity estimator");
    v.field("heading", heading, "how the reference heading sets the desired attitude");
    v.field("min_thrust_to_weight", min_thrust_to_weight,
            "lowest collective thrust, as a fraction of the weight", InRange{0.0, 1.0});
    v.field("max_thrust_fraction", max_thrust_fraction,
            "highest collective thrust, as a fraction of the rotors' maximum", InRange{0.1, 1.0});
    v.field("measurement_latency", measurement_latency,
            "sensor latency the controller compensates (the estimator runs in the past and "
            "predicts forward; the attitude turns on by the body rate)");
  }
  /// Field rules; throws ConfigError naming the key under `path`.
  void validate(const std::string& path = "controller.se3") const;
  /// Field rules and the latencies within what the estimator compensates at `control_rate_hz`.
  void validate(double control_rate_hz, const std::string& path = "controller.se3") const;

  bool operator==(const Se3Options&) const = default;
};

class Se3Controller final : public Controller {
 public:
  /// `vehicle` is the controller's model (mass, inertia, rotors). Throws ConfigError /
  /// std::invalid_argument for bad options, rate or vehicle.
  Se3Controller(const Se3Options& options, const Vehicle& vehicle, double control_rate_hz);

  std::string_view name() const override { return "se3"; }
  void reset(const FlatReference& reference) override;
  RotorSpeeds update(const Measurements& measurements, const FlatReference& reference) override;
  ControllerTelemetry telemetry() const override { return telemetry_; }

  /// The attitude error e_R of the last step (for tests and logs).
  const Vec3& attitudeError() const { return e_R_; }
  const Vec3& positionEstimate() const { return p_hat_W_; }
  const Vec3& velocityEstimate() const { return v_hat_W_; }

 private:
  Se3Options options_;
  Vehicle vehicle_;
  double step_s_;
  FlatMap flat_map_;
  Mixer mixer_;
  VelocityEstimator estimator_;

  bool seeded_ = false;
  HeldMeasurements held_;  ///< the latest valid attitude, gyro and accelerometer samples
  Vec3 integral_W_ = Vec3::Zero();       ///< e_i [m s]
  Vec3 commanded_acc_W_ = Vec3::Zero();  ///< f / m R e3 + g_W of the last command
  Vec3 last_b3_d_ = Vec3::UnitZ();
  Vec3 last_b2_d_ = Vec3::UnitY();
  Vec3 p_hat_W_ = Vec3::Zero();
  Vec3 v_hat_W_ = Vec3::Zero();
  Vec3 e_R_ = Vec3::Zero();
  RotorSpeeds last_command_ = RotorSpeeds::Zero();
  ControllerTelemetry telemetry_;
};

}  // namespace flemc
