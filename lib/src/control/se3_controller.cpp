#include "flemc/control/se3_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "flemc/control/desired_attitude.hpp"
#include "flemc/model/rotations.hpp"
#include "flemc/schema/validator.hpp"

namespace flemc {
namespace {

/// Below this norm a desired thrust direction or heading cross product is degenerate (free
/// fall, heading along the thrust): the previous direction is kept [m/s^2 and unitless].
constexpr double kMinDirectionNorm = 1e-9;


Se3Options validated(const Se3Options& options, double control_rate_hz) {
  if (!(control_rate_hz > 0.0) || !std::isfinite(control_rate_hz)) {
    throw std::invalid_argument("SE(3) controller: controller rate must be positive, got " +
                                std::to_string(control_rate_hz) + " Hz");
  }
  options.validate(control_rate_hz);
  return options;
}

Vec3 vee(const Mat3& S) { return Vec3(S(2, 1), S(0, 2), S(1, 0)); }

}  // namespace

void Se3Options::validate(const std::string& path) const { validateConfigStruct(*this, path); }

void Se3Options::validate(double control_rate_hz, const std::string& path) const {
  validate(path);
  measurement_latency.validate(control_rate_hz, path + ".measurement_latency");
}

Se3Controller::Se3Controller(const Se3Options& options, const Vehicle& vehicle,
                             double control_rate_hz)
    : options_(validated(options, control_rate_hz)),
      vehicle_(vehicle),
      step_s_(1.0 / control_rate_hz),
      flat_map_(vehicle.mass_kg, vehicle.inertia_kgm2),
      mixer_(vehicle, MixerPriority::kThrustFirst),
      estimator_(options.estimator_bandwidth_hz, 1.0 / control_rate_hz,
                 latencySteps(options.measurement_latency.position_s, 1.0 / control_rate_hz)) {}

void Se3Controller::reset(const FlatReference& reference) {
  const FlatOutputs y = reference.sample(0.0);
  const FlatMapResult start = flat_map_.evaluate(y);
  seeded_ = false;
  integral_W_.setZero();
  held_.reset(y, start);
  commanded_acc_W_ = y.a_W;
  last_b3_d_ = held_.R_WB.col(2);
  last_b2_d_ = held_.R_WB.col(1);
  e_R_.setZero();
  const MixerResult hover = mixer_.mix(
      start.status == DomainStatus::kInside ? start.thrust_N : vehicle_.mass_kg * kGravity,
      start.status == DomainStatus::kInside ? start.torque_B_Nm : Vec3::Zero());
  last_command_ = hover.rotor_speeds_rad_s;
  telemetry_ = {};
  estimator_.reset(Vec3::Zero(), Vec3::Zero());
}

RotorSpeeds Se3Controller::update(const Measurements& m, const FlatReference& reference) {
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
  p_hat_W_ = estimator_.position();
  v_hat_W_ = estimator_.velocity();
  // The attitude now, from the sample its stated latency old.
  const Mat3 R_WB =
      attitudeAfter(held_.R_WB, held_.gyro_B, options_.measurement_latency.attitude_s);

  // Flatness feed-forward at the reference (heading, body rate, angular acceleration).
  const FlatMapResult ff = flat_map_.evaluate(y);
  Vec3 w_d_B = Vec3::Zero();
  Vec3 w_d_dot_B = Vec3::Zero();
  if (ff.status == DomainStatus::kInside) {
    w_d_B = ff.x.w_B;
    w_d_dot_B = ff.u_bar.u_B - flat_map_.model().gyroscopicTerm(ff.x.w_B);
  }

  // Translational law.
  const Vec3 e_x = p_hat_W_ - y.r_W;
  const Vec3 e_v = v_hat_W_ - y.v_W;
  Vec3 integral_acc = Vec3::Zero();
  if (options_.ki_per_s3 > 0.0) {
    integral_W_ += step_s_ * e_x;
    const double limit = options_.integral_limit_m_s2 / options_.ki_per_s3;  // [m s]
    if (integral_W_.norm() > limit) integral_W_ *= limit / integral_W_.norm();
    integral_acc = options_.ki_per_s3 * integral_W_;
  }
  const Vec3 A_W =
      -options_.kx_per_s2 * e_x - options_.kv_per_s * e_v - integral_acc + y.a_W - gravityW();
  const double thrust_N = std::clamp(vehicle_.mass_kg * A_W.dot(R_WB.col(2)),
                                     options_.min_thrust_to_weight * vehicle_.mass_kg * kGravity,
                                     options_.max_thrust_fraction * mixer_.thrustMax_N());
  const double A_norm = A_W.norm();
  const Vec3 b3_d = A_norm > kMinDirectionNorm ? Vec3(A_W / A_norm) : last_b3_d_;
  last_b3_d_ = b3_d;
  Mat3 R_d;
  if (options_.heading == Se3Heading::kEulerXyz) {
    // R_d = Rx(phi_d) Ry(theta_d) Rz(psi_ref) with R_d e3 = b3_d (the flat map took sin and cos
    // of this psi already).
    R_d = desiredAttitudeEulerXyz(b3_d, ff.status == DomainStatus::kInside ? ff.trig.s_psi
                                                                            : std::sin(y.psi),
                                  ff.status == DomainStatus::kInside ? ff.trig.c_psi
                                                                     : std::cos(y.psi));
  } else {
    // The reference's body x axis.
    const Vec3 b1_c = ff.status == DomainStatus::kInside
                          ? Vec3(rotationFromEulerXyzTrig(ff.trig).col(0))
                          : Vec3(std::cos(y.psi), std::sin(y.psi), 0.0);
    const Vec3 c = b3_d.cross(b1_c);
    const Vec3 b2_d = c.norm() > kMinDirectionNorm ? Vec3(c.normalized()) : last_b2_d_;
    R_d.col(0) = b2_d.cross(b3_d);
    R_d.col(1) = b2_d;
    R_d.col(2) = b3_d;
    last_b2_d_ = b2_d;
  }

  // Rotational law.
  const Mat3 R_t_R_d = R_WB.transpose() * R_d;
  e_R_ = 0.5 * vee(R_t_R_d.transpose() - R_t_R_d);
  const Vec3 w_d_in_B = R_t_R_d * w_d_B;
  const Vec3 e_w = held_.gyro_B - w_d_in_B;
  const Mat3& J = vehicle_.inertia_kgm2;
  const Vec3 torque_B = J * (-options_.kR_per_s2 * e_R_ - options_.kOmega_per_s * e_w) +
                        held_.gyro_B.cross(J * held_.gyro_B) -
                        J * (held_.gyro_B.cross(w_d_in_B) - R_t_R_d * w_d_dot_B);

  const MixerResult mix = mixer_.mix(thrust_N, torque_B);
  if (!mix.rotor_speeds_rad_s.allFinite()) {
    telemetry_.outside_domain = true;
    return last_command_;
  }
  commanded_acc_W_ = mix.thrust_N / vehicle_.mass_kg * R_WB.col(2) + gravityW();

  const bool accelerometer =
      options_.estimator_input == AccelerationSource::kAccelerometer && held_.have_accel;
  const Vec3 a_in_W = accelerometer ? Vec3(R_WB * held_.accel_B + gravityW()) : commanded_acc_W_;
  estimator_.predict(a_in_W, m.p_W, fresh_position);

  last_command_ = mix.rotor_speeds_rad_s;
  telemetry_.saturated = mix.saturated();
  telemetry_.outside_domain = false;
  return last_command_;
}

}  // namespace flemc
