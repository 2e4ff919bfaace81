#pragma once
// Incremental nonlinear dynamic inversion (INDI) with differential-flatness feed-forward: the
// robust anchor beside FL-EMC and SE(3), after Smeur, de Croon and Chu (JGCD 2018, cascaded
// INDI for gust rejection) and Tal and Karaman (IEEE TCST 2021, INDI with differential
// flatness). docs/controllers.md says which part follows which paper and where flemc differs.
//
// Instead of inverting a model of what acts on the vehicle, INDI measures it and changes the
// current command by what is missing. With LPF the filter of low_pass_filter.hpp (the same on
// every measurement and on the actuator signal, so both carry the same lag) and z-up W:
//   outer loop:  a_c   = a_ref + k_x (r_ref - p^) + k_v (v_ref - v^)
//                t_c   = kappa t_f + (a_c - a_f)                 (thrust vector / m, in W)
//                a_f   = LPF(R f_B) + g_W  (accelerometer),  t_f = LPF(T(Omega)/m R e3)
//                kappa = (a_f - g_W) . t_f / |t_f|^2              (thrust effectiveness)
//                T     = m t_c . R e3 / kappa (clamped),  b3_d = t_c / |t_c|,  R_d from b3_d, psi_ref
//   inner loop:  alpha = k_R e_R + k_W (R^T R_d w_ref - w) + R^T R_d w_ref_dot
//                        - w x (R^T R_d w_ref)                      (body angular acceleration)
//                tau   = tau_f + J (alpha - w_dot_f)
//                w_dot_f = d/dt LPF(gyro),  tau_f = LPF(tau(Omega))
// e_R = 2 sgn(q_w) q_vec of the error quaternion q = R^T R_d (the rotation vector to first
// order, the shorter way round); w_ref and w_ref_dot are the flat map's body rate and angular
// acceleration (from jerk and snap) at the reference flown against the measured disturbance:
// a_ref - d_s and jerk_ref - d_s', d_s the disturbance through a slower filter (R_d follows
// t_c, which contains -d, so the reference's own rates would leave the turning of -d to the
// attitude feedback). a_f - t_f - g_W is what the model misses, cancelled with the filter's
// lag: its part along the thrust axis is a thrust-effectiveness error (mass, k_f), measured as
// kappa, which turns with the vehicle and divides the thrust; the part across it,
// a_f - kappa t_f - g_W, is a force (wind, drag) the thrust vector leans against and the
// feed-forward flies against (one W-frame vector would feed a lighter truth's excess thrust
// back from every tilt into b3_d and w_ref: an attitude limit cycle on slow rotors, see
// docs/controllers.md); likewise tau_f - J w_dot_f for
// torques (the gyroscopic term included, so it is not modelled). Omega are the rotor speeds,
// modelled from the commands through the rotor lag (rotor_speed_model.hpp), or, with
// measured_rotor_speeds, measured (Measurements::has_rotor_speed: the model restarts from each
// sample and advances between samples); the actuator side of the torque increment is the mean over
// the last step of the rotors' torque, the interval whose rate change the gyro measured. Either
// increment can be switched off (for comparisons): the outer loop then uses t_c = a_c - g_W,
// the inner one tau = J alpha + w x J w (plain NDI).
// p^, v^ come from velocity_estimator.hpp driven by the accelerometer. A stated sensor latency
// (measurement_latency) is compensated as in SE(3): the estimator runs in the past, R is the
// attitude sample turned on by the body rate (stated_latency.hpp). update() allocates nothing.
// Telemetry's disturbance fields stay zero (INDI's estimate is a specific force, see
// disturbanceEstimate()).

#include <string>
#include <string_view>

#include "flemc/control/controller.hpp"
#include "flemc/control/held_measurements.hpp"
#include "flemc/control/low_pass_filter.hpp"
#include "flemc/control/mixer.hpp"
#include "flemc/control/rotor_speed_model.hpp"
#include "flemc/control/stated_latency.hpp"
#include "flemc/control/velocity_estimator.hpp"
#include "flemc/model/flat_map.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

/// The `controller.indi` config section. Gains are per unit mass and inertia (accelerations):
/// with both increments the loops see (after the filter's and the rotors' lag) double
/// integrators, so k_x, k_v place the position poles (w = 4 rad/s, damping 1) and k_R, k_W the
/// attitude poles (w = 20 rad/s, damping 2). The 20 Hz filter sits above the attitude loop; the
/// 2 Hz estimator keeps position noise out of the attitude command. First picked by hand at
/// 500 Hz on the demo config's two scenarios (position w = 6 rad/s, attitude damping 1), then
/// moved for the vehicles with little torque authority (the iris: pitch 60 rad/s^2 at hover):
/// a start that saturates the rotors (full wind, a mass error, an unstated latency at t = 0)
/// made the faster position loop ask for more tilt than the rotors could give, and the lower
/// rate damping never left saturation. With these values INDI diverges in no cell where SE(3)
/// holds, on the robustness grid and on its held-out second grid (experiments/robustness);
/// they fly every preset (tests/sim/indi_closed_loop_test.cpp).
struct IndiOptions {
  double kx_per_s2 = 16.0;        ///< position gain [1/s^2]
  double kv_per_s = 8.0;          ///< velocity gain [1/s]
  double kR_per_s2 = 400.0;       ///< attitude gain [1/s^2]
  double kOmega_per_s = 80.0;     ///< body-rate gain [1/s]
  double filter_cutoff_hz = 20.0; ///< cut-off of the second-order Butterworth filter [Hz]
  bool thrust_increment = true;   ///< the outer loop's accelerometer increment
  bool torque_increment = true;   ///< the inner loop's angular-acceleration increment
  double estimator_bandwidth_hz = 2.0;  ///< poles of the position/velocity estimator [Hz]
  /// Cut-off of the slower filter on the measured disturbance whose value and rate enter the
  /// flatness feed-forward [Hz]; 0 = the reference's own feed-forward.
  double disturbance_feed_forward_hz = 5.0;
  RotorLagModel rotor_model = RotorLagModel::kLinear;
  /// Take the rotor speeds from the rotor-speed sensor when its samples arrive. Off by default:
  /// measured speeds carry the rotors' own nonlinearity (the asymmetric lag's rectification of a
  /// varying command), which the increments then cannot see (docs/controllers.md).
  bool measured_rotor_speeds = false;
  double min_thrust_to_weight = 0.2;
  double max_thrust_fraction = 0.9;
  /// The position and attitude latency the controller compensates (stated_latency.hpp).
  StatedLatency measurement_latency;

  template <class V>
  void visit(V& v) {
    v.field("kx", kx_per_s2, "position gain per unit mass [1/s^2]", Positive{});
    v.field("kv", kv_per_s, "velocity gain per unit mass [1/s]", Positive{});
    v.field("kR", kR_per_s2, "attitude gain per unit inertia [1/s^2]", Positive{});
    v.field("kOmega", kOmega_per_s, "body-rate gain per unit inertia [1/s]", Positive{});
    v.field("filter_cutoff", filter_cutoff_hz,
            "cut-off of the low-pass filter on accelerometer, differentiated gyro and rotor "
            "thrust/torque [Hz]; below half the controller rate",
            Positive{});
    v.field("thrust_increment", thrust_increment,
            "correct the thrust vector by the accelerometer (false: model inversion only)");
    v.field("torque_increment", torque_increment,
            "correct the torque by the measured angular acceleration (false: NDI only)");
    v.field("estimator_bandwidth", estimator_bandwidth_hz,
            "bandwidth of the position/velocity estimator's poles [Hz]", Positive{});
    v.field("disturbance_feed_forward", disturbance_feed_forward_hz,
            "cut-off of the slower filter on the measured disturbance that the flatness "
            "feed-forward flies against [Hz]; 0 = off, else below half the controller rate",
            NonNegative{});
    v.field("rotor_model", rotor_model,
            "rotor lag behind the actuator side of the increments: linear (the mean time "
            "constant) or asymmetric (up and down, as the truth)");
    v.field("measured_rotor_speeds", measured_rotor_speeds,
            "take the rotor speeds from the rotor-speed sensor (sensors.rpm) when it delivers; "
            "false: the model alone");
    v.field("min_thrust_to_weight", min_thrust_to_weight,
            "lowest collective thrust, as a fraction of the weight", InRange{0.0, 1.0});
    v.field("max_thrust_fraction", max_thrust_fraction,
            "highest collective thrust, as a fraction of the rotors' maximum", InRange{0.1, 1.0});
    v.field("measurement_latency", measurement_latency,
            "sensor latency the controller compensates (the estimator runs in the past and "
            "predicts forward; the attitude turns on by the body rate)");
  }
  /// Field rules; throws ConfigError naming the key under `path`.
  void validate(const std::string& path = "controller.indi") const;
  /// Field rules, the filter below the Nyquist frequency of `control_rate_hz` and the
  /// latencies within what the estimator compensates.
  void validate(double control_rate_hz, const std::string& path = "controller.indi") const;

  bool operator==(const IndiOptions&) const = default;
};

class IndiController final : public Controller {
 public:
  /// `vehicle` is the controller's model (mass, inertia, rotors, rotor lag). Throws ConfigError
  /// for bad options, std::invalid_argument for a bad rate or vehicle.
  IndiController(const IndiOptions& options, const Vehicle& vehicle, double control_rate_hz);

  std::string_view name() const override { return "indi"; }
  void reset(const FlatReference& reference) override;
  RotorSpeeds update(const Measurements& measurements, const FlatReference& reference) override;
  ControllerTelemetry telemetry() const override { return telemetry_; }

  /// a_f - kappa t_f - g_W of the last step: the filtered specific force the model misses
  /// across the thrust axis, in W [m/s^2] (zero without the thrust increment).
  const Vec3& disturbanceEstimate() const { return disturbance_W_; }
  /// The measured thrust effectiveness of the last step: the filtered specific force along the
  /// filtered thrust axis over the modelled thrust per mass (1 without the thrust increment).
  double thrustEffectiveness() const { return thrust_effectiveness_; }
  /// The last commanded acceleration a_c [m/s^2], thrust vector per unit mass t_c [m/s^2] and
  /// body angular acceleration alpha [rad/s^2] (for tests and logs).
  const Vec3& accelerationCommand() const { return a_c_W_; }
  const Vec3& thrustVectorCommand() const { return t_c_W_; }
  const Vec3& angularAccelerationCommand() const { return alpha_c_B_; }
  const Vec3& attitudeError() const { return e_R_; }

 private:
  IndiOptions options_;
  Vehicle vehicle_;
  Mat4 allocation_;
  FlatMap flat_map_;
  Mixer mixer_;
  LowPassCoefficients filter_;
  LowPassCoefficients slow_filter_;
  RotorSpeedModel rotors_;
  VelocityEstimator estimator_;

  LowPassFilter<3> specific_force_W_;  ///< LPF(R f_B)
  LowPassFilter<3> thrust_vector_W_;   ///< LPF(T(Omega) / m R e3)
  LowPassFilter<3> gyro_B_filter_;     ///< LPF(gyro), its derivative w_dot_f
  LowPassFilter<3> torque_B_;          ///< LPF(tau(Omega))
  LowPassFilter<3> slow_disturbance_W_;  ///< the disturbance through the slower filter

  bool seeded_ = false;
  bool stepped_ = false;  ///< a command has been applied since reset (the rotor model advances)
  HeldMeasurements held_;  ///< the latest valid attitude, gyro and accelerometer samples
  Vec3 last_torque_B_ = Vec3::Zero();  ///< tau(Omega) at the previous step
  Vec3 last_b3_d_ = Vec3::UnitZ();
  Vec3 disturbance_W_ = Vec3::Zero();
  double thrust_effectiveness_ = 1.0;  ///< realised / modelled thrust per mass, measured
  Vec3 a_c_W_ = Vec3::Zero();
  Vec3 t_c_W_ = Vec3::Zero();
  Vec3 alpha_c_B_ = Vec3::Zero();
  Vec3 e_R_ = Vec3::Zero();
  Vec3 commanded_acc_W_ = Vec3::Zero();
  RotorSpeeds last_command_ = RotorSpeeds::Zero();
  ControllerTelemetry telemetry_;
};

}  // namespace flemc
