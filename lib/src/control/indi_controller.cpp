#include "flemc/control/indi_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "flemc/control/desired_attitude.hpp"
#include "flemc/model/rotations.hpp"
#include "flemc/schema/error.hpp"
#include "flemc/schema/validator.hpp"

namespace flemc {
namespace {

/// Below this norm a desired thrust vector is degenerate (free fall): the previous direction is
/// kept [m/s^2].
constexpr double kMinThrustVectorNorm = 1e-9;
/// The filter's cut-off must stay below this fraction of the controller rate (Nyquist).
constexpr double kMaxCutoffToRate = 0.5;
/// The measured thrust effectiveness (realised over modelled thrust per mass) is kept within
/// these bounds [-]: the increment converges for effectiveness errors below a factor of two
/// (its loop gain is 1 - 1 / kappa), and mass and k_f errors of 30 % and 15 % stay inside.
constexpr double kMinThrustEffectiveness = 0.5;
constexpr double kMaxThrustEffectiveness = 2.0;
/// Below this modelled thrust per mass the effectiveness is not measured (the ratio would be
/// accelerometer noise over almost nothing): the previous value is kept [m/s^2].
constexpr double kMinThrustForEffectiveness_m_s2 = 0.1 * kGravity;

double validatedRate(double control_rate_hz) {
  if (!(control_rate_hz > 0.0) || !std::isfinite(control_rate_hz)) {
    throw std::invalid_argument("INDI controller: controller rate must be positive, got " +
                                std::to_string(control_rate_hz) + " Hz");
  }
  return control_rate_hz;
}

const IndiOptions& validated(const IndiOptions& options, double control_rate_hz) {
  options.validate(validatedRate(control_rate_hz));
  return options;
}

}  // namespace

void IndiOptions::validate(const std::string& path) const { validateConfigStruct(*this, path); }

void IndiOptions::validate(double control_rate_hz, const std::string& path) const {
  validate(path);
  const double nyquist_hz = kMaxCutoffToRate * control_rate_hz;
  const auto belowNyquist = [&](const char* key, double hz) {
    if (!(hz < nyquist_hz)) {
      throw ConfigError({}, path + "." + key,
                        "must be below half the controller rate (" +
                            formatConfigNumber(nyquist_hz) + " Hz), got " +
                            formatConfigNumber(hz));
    }
  };
  belowNyquist("filter_cutoff", filter_cutoff_hz);
  belowNyquist("disturbance_feed_forward", disturbance_feed_forward_hz);
  measurement_latency.validate(control_rate_hz, path + ".measurement_latency");
}

IndiController::IndiController(const IndiOptions& options, const Vehicle& vehicle,
                               double control_rate_hz)
    : options_(validated(options, control_rate_hz)),
      vehicle_(vehicle),
      allocation_(vehicle.allocationMatrix()),
      flat_map_(vehicle.mass_kg, vehicle.inertia_kgm2),
      mixer_(vehicle, MixerPriority::kThrustFirst),
      filter_(LowPassCoefficients::design(options.filter_cutoff_hz, kButterworthDamping,
                                          1.0 / control_rate_hz)),
      slow_filter_(options.disturbance_feed_forward_hz > 0.0
                       ? LowPassCoefficients::design(options.disturbance_feed_forward_hz,
                                                     kButterworthDamping, 1.0 / control_rate_hz)
                       : LowPassCoefficients{}),
      rotors_(vehicle, 1.0 / control_rate_hz, options.rotor_model),
      estimator_(options.estimator_bandwidth_hz, 1.0 / control_rate_hz,
                 latencySteps(options.measurement_latency.position_s, 1.0 / control_rate_hz)) {}

void IndiController::reset(const FlatReference& reference) {
  const FlatOutputs y = reference.sample(0.0);
  const FlatMapResult start = flat_map_.evaluate(y);
  const bool inside = start.status == DomainStatus::kInside;
  seeded_ = false;
  stepped_ = false;
  held_.reset(y, start);
  const Vec3 w_dot_B =
      inside ? Vec3(start.u_bar.u_B - flat_map_.model().gyroscopicTerm(start.x.w_B))
             : Vec3::Zero();
  const MixerResult hover = mixer_.mix(inside ? start.thrust_N : vehicle_.mass_kg * kGravity,
                                       inside ? start.torque_B_Nm : Vec3::Zero());
  last_command_ = hover.rotor_speeds_rad_s;
  rotors_.reset(last_command_);
  const Vec4 wrench = allocation_ * last_command_.cwiseAbs2();
  last_torque_B_ = wrench.tail<3>();
  // The filters start in the equilibrium of the reference at t = 0.
  specific_force_W_.reset(y.a_W - gravityW());
  thrust_vector_W_.reset(wrench[0] / vehicle_.mass_kg * held_.R_WB.col(2));
  gyro_B_filter_.reset(held_.gyro_B, w_dot_B);
  torque_B_.reset(last_torque_B_);
  slow_disturbance_W_.reset(Vec3::Zero());
  last_b3_d_ = held_.R_WB.col(2);
  disturbance_W_.setZero();
  thrust_effectiveness_ = 1.0;
  a_c_W_ = y.a_W;
  t_c_W_ = y.a_W - gravityW();
  alpha_c_B_ = w_dot_B;
  e_R_.setZero();
  commanded_acc_W_ = y.a_W;
  telemetry_ = {};
  estimator_.reset(y.r_W, y.v_W);
}

RotorSpeeds IndiController::update(const Measurements& m, const FlatReference& reference) {
  const bool fresh_position = held_.hold(m);
  const FlatOutputs y = reference.sample(m.t_s);
  if (!finiteReferenceSample(y)) {
    telemetry_.outside_domain = true;
    return last_command_;
  }
  if (!seeded_) {
    estimator_.reset(fresh_position ? m.p_W : y.r_W, y.v_W);
    seeded_ = true;
  }

  // The attitude now, from the sample its stated latency old.
  const Mat3 R_WB =
      attitudeAfter(held_.R_WB, held_.gyro_B, options_.measurement_latency.attitude_s);

  // The rotors now, and what they produce; the filters see measurements and actuators alike.
  if (stepped_) rotors_.advance(last_command_);
  if (options_.measured_rotor_speeds && m.has_rotor_speed && m.rotor_speed_rad_s.allFinite()) {
    rotors_.reset(m.rotor_speed_rad_s);
  }
  const Vec4 wrench = allocation_ * rotors_.speeds().cwiseAbs2();
  const Vec3 torque_B = wrench.tail<3>();
  const Vec3 specific_force_W =
      held_.have_accel ? Vec3(R_WB * held_.accel_B) : Vec3(commanded_acc_W_ - gravityW());
  specific_force_W_.update(filter_, specific_force_W);
  thrust_vector_W_.update(filter_, wrench[0] / vehicle_.mass_kg * R_WB.col(2));
  gyro_B_filter_.update(filter_, held_.gyro_B);
  torque_B_.update(filter_, 0.5 * (torque_B + last_torque_B_));
  last_torque_B_ = torque_B;

  const Vec3 p_hat_W = estimator_.position();
  const Vec3 v_hat_W = estimator_.velocity();

  // What the model misses, measured: the filtered specific force less the filtered thrust. Its
  // part along the (filtered) thrust axis is a thrust-effectiveness error (mass, k_f): it
  // scales the thrust and turns with the vehicle, so it is measured as the ratio kappa of
  // realised to modelled thrust and divides the thrust command; only the part across the axis is
  // a force on the vehicle (wind, drag) that the thrust vector must lean against. Kept in one
  // W-frame vector, a lighter truth's excess thrust would follow every tilt through the filter
  // and steer the thrust direction and the feed-forward against the vehicle's own attitude.
  if (options_.thrust_increment) {
    const Vec3& t_f_W = thrust_vector_W_.value();
    const double t_f_norm = t_f_W.norm();
    if (t_f_norm > kMinThrustForEffectiveness_m_s2) {
      thrust_effectiveness_ =
          std::clamp(specific_force_W_.value().dot(t_f_W) / (t_f_norm * t_f_norm),
                     kMinThrustEffectiveness, kMaxThrustEffectiveness);
    }
    disturbance_W_ = specific_force_W_.value() - thrust_effectiveness_ * t_f_W;
  }
  // Flatness feed-forward: body rate (jerk) and angular acceleration (snap) of the reference,
  // flown against the slowly filtered disturbance when that is on (its thrust vector is then
  // a_ref - g_W - d_s and turns with jerk_ref - d_s').
  FlatOutputs y_ff = y;
  if (options_.disturbance_feed_forward_hz > 0.0) {
    slow_disturbance_W_.update(slow_filter_, disturbance_W_);
    y_ff.a_W -= slow_disturbance_W_.value();
    y_ff.jerk_W -= slow_disturbance_W_.derivative();
  }
  const FlatMapResult ff = flat_map_.evaluate(y_ff);
  const bool ff_valid = ff.status == DomainStatus::kInside;
  const Vec3 w_ref_B = ff_valid ? ff.x.w_B : Vec3::Zero();
  const Vec3 w_ref_dot_B =
      ff_valid ? Vec3(ff.u_bar.u_B - flat_map_.model().gyroscopicTerm(ff.x.w_B)) : Vec3::Zero();

  // Outer loop: commanded acceleration, then the incremental thrust vector.
  a_c_W_ =
      y.a_W + options_.kx_per_s2 * (y.r_W - p_hat_W) + options_.kv_per_s * (y.v_W - v_hat_W);
  t_c_W_ = a_c_W_ - gravityW() - disturbance_W_;
  const double thrust_N = std::clamp(vehicle_.mass_kg * t_c_W_.dot(R_WB.col(2)) /
                                         thrust_effectiveness_,
                                     options_.min_thrust_to_weight * vehicle_.mass_kg * kGravity,
                                     options_.max_thrust_fraction * mixer_.thrustMax_N());
  const double t_norm = t_c_W_.norm();
  const Vec3 b3_d = t_norm > kMinThrustVectorNorm ? Vec3(t_c_W_ / t_norm) : last_b3_d_;
  last_b3_d_ = b3_d;
  const Mat3 R_d = desiredAttitudeEulerXyz(b3_d, ff_valid ? ff.trig.s_psi : std::sin(y.psi),
                                           ff_valid ? ff.trig.c_psi : std::cos(y.psi));

  // Inner loop: commanded angular acceleration, then the incremental torque.
  const Mat3 R_e = R_WB.transpose() * R_d;
  Quat q_e(R_e);
  if (q_e.w() < 0.0) q_e.coeffs() = -q_e.coeffs();
  e_R_ = 2.0 * q_e.vec();
  const Vec3 w_d_B = R_e * w_ref_B;
  alpha_c_B_ = options_.kR_per_s2 * e_R_ + options_.kOmega_per_s * (w_d_B - held_.gyro_B) +
               R_e * w_ref_dot_B - held_.gyro_B.cross(w_d_B);
  const Mat3& J = vehicle_.inertia_kgm2;
  const Vec3 torque_c_B =
      options_.torque_increment
          ? Vec3(torque_B_.value() + J * (alpha_c_B_ - gyro_B_filter_.derivative()))
          : Vec3(J * alpha_c_B_ + held_.gyro_B.cross(J * held_.gyro_B));

  const MixerResult mix = mixer_.mix(thrust_N, torque_c_B);
  if (!mix.rotor_speeds_rad_s.allFinite()) {
    telemetry_.outside_domain = true;
    return last_command_;
  }
  commanded_acc_W_ = mix.thrust_N / vehicle_.mass_kg * R_WB.col(2) + gravityW();
  estimator_.predict(held_.have_accel ? Vec3(specific_force_W + gravityW()) : commanded_acc_W_,
                     m.p_W, fresh_position);

  last_command_ = mix.rotor_speeds_rad_s;
  stepped_ = true;
  telemetry_.saturated = mix.saturated();
  telemetry_.outside_domain = false;
  return last_command_;
}

}  // namespace flemc
