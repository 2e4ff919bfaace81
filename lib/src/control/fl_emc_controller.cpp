#include "flemc/control/fl_emc_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "flemc/control/stated_latency.hpp"
#include "flemc/model/normal_form.hpp"
#include "flemc/model/normal_form_math.hpp"
#include "flemc/model/rotations.hpp"

namespace flemc {
namespace {

constexpr int kPositionChainOrder = 4;
constexpr int kYawChainOrder = 2;

/// Solves E(theta, zeta) u_bar = v with v = w - h (cancel) or w. B_r = R [[0,0,zeta],[0,-zeta,0],
/// [1,0,0]] has the columns (c0, c1, c2) = (R e3, -zeta R e2, zeta R e1), so R^T v_r =
/// (c2 . v_r / zeta, -c1 . v_r / zeta, c0 . v_r) and [zeta u_y, -zeta u_x, u1''] = R^T v_r:
/// u_x = c1 . v_r / zeta^2, u_y = c2 . v_r / zeta^2 (one division, not four on the update's
/// critical path).
ExtendedInput decouple(const NormalFormTerms& nf, double zeta, const Vec4& w, bool cancel) {
  const Vec3 v_r = w.head<3>() - (cancel ? nf.h_r : Vec3::Zero());
  const double v_psi = w[3] - (cancel ? nf.h_psi : 0.0);
  const double inv_zeta2 = 1.0 / (zeta * zeta);
  ExtendedInput u;
  u.u1_ddot = nf.B_r.col(0).dot(v_r);
  u.u_B = Vec3(nf.B_r.col(1).dot(v_r) * inv_zeta2, nf.B_r.col(2).dot(v_r) * inv_zeta2, 0.0);
  u.u_B.z() = v_psi - nf.b_psi(0) * u.u_B.x() - nf.b_psi(1) * u.u_B.y();
  return u;
}

/// The attitude now from a sample age_s old: the predictors compensate the latency of what
/// they estimate, but the decoupling matrix and the known terms need this step's attitude, so
/// the held sample is rotated on by the newest body rate over its age (exact for a constant
/// rate). The heading with the sines and cosines of the three angles.
HeadingTrigResult attitudeNow(const Mat3& R_WB_sample, const HeadingTrigResult& sample,
                              const Vec3& w_B, double age_s) {
  if (!((w_B * age_s).norm() > 0.0)) return sample;
  return headingTrigFromRotation(attitudeAfter(R_WB_sample, w_B, age_s));
}

/// Quaternions shorter than this are not attitudes (a sensor glitch), not normalised.
constexpr double kMinQuaternionNorm = 1e-6;

}  // namespace

FlEmcController::FlEmcController(const FlEmcOptions& options, const Vehicle& vehicle,
                                 double control_rate_hz)
    : design_(options, control_rate_hz, vehicleRotorTimeConstant(vehicle)),
      vehicle_(vehicle),
      model_(vehicle.inertia_kgm2),
      flat_map_(vehicle.mass_kg, vehicle.inertia_kgm2),
      mixer_(vehicle, options.mixer_priority),
      zeta_min_(std::max(vehicle.zetaMin(), options.min_thrust_to_weight * kGravity)),
      zeta_max_(options.max_thrust_fraction * vehicle.zetaMax()) {
  if (!(zeta_min_ < zeta_max_)) {
    throw std::invalid_argument(
        "FL-EMC: vehicle '" + vehicle.name + "' has no thrust range: max_thrust_fraction * " +
        "zeta_max = " + std::to_string(zeta_max_) + " m/s^2 is not above the lowest thrust " +
        std::to_string(zeta_min_) + " m/s^2");
  }
}

const EmcChannelDesign& FlEmcController::channelDesign(int channel) const {
  switch (channel) {
    case kX:
    case kY:
      return design_.group(ChannelGroup::kHorizontal);
    case kZ:
      return design_.group(ChannelGroup::kVertical);
    default:
      return design_.group(ChannelGroup::kYaw);
  }
}

void FlEmcController::reset(const FlatReference& reference) {
  const FlatOutputs y = reference.sample(0.0);
  const FlatMapResult start = flat_map_.evaluate(y);
  seeded_ = false;
  have_attitude_ = have_gyro_ = have_accel_ = false;
  zeta_ = kGravity;
  chi_ = 0.0;
  Vec3 euler_xyz = Vec3::Zero();
  gyro_B_.setZero();
  accel_B_.setZero();
  if (start.status == DomainStatus::kInside) {
    zeta_ = start.x.zeta;
    chi_ = start.x.chi;
    euler_xyz = start.x.euler_xyz;
    gyro_B_ = start.x.w_B;
    accel_B_ = Vec3(0.0, 0.0, start.x.zeta);
  }
  zeta_ = std::clamp(zeta_, zeta_min_, zeta_max_);
  zeta_held_ = zeta_;
  attitude_ = {euler_xyz.z(), eulerXyzTrig(euler_xyz), false};
  R_WB_ = rotationFromEulerXyz(euler_xyz);
  history_.fill(StepSample{zeta_, zeta_held_, chi_, R_WB_, gyro_B_, accel_B_, false, false});
  history_newest_ = 0;
  // Until the first valid step, the command that flies the reference's start.
  const MixerResult hover =
      mixer_.mix(vehicle_.mass_kg * zeta_,
                 start.status == DomainStatus::kInside ? start.torque_B_Nm : Vec3::Zero());
  last_command_ = hover.rotor_speeds_rad_s;
  telemetry_ = {};
  for (int c = 0; c < kNumChannels; ++c) {
    channels_[c].reset(channelDesign(c), EmcVector::Zero(channelDesign(c).model().num_states));
  }
}

FlEmcController::Fresh FlEmcController::holdMeasurements(const Measurements& m) {
  Fresh fresh;
  fresh.position = m.has_position && m.p_W.allFinite();
  if (m.has_attitude && m.q_WB.coeffs().allFinite() && m.q_WB.norm() > kMinQuaternionNorm) {
    R_WB_ = m.q_WB.normalized().toRotationMatrix();
    attitude_ = headingTrigFromRotation(R_WB_);
    have_attitude_ = fresh.attitude = true;
  }
  if (m.has_gyro && m.gyro_B.allFinite()) {
    gyro_B_ = m.gyro_B;
    have_gyro_ = fresh.gyro = true;
  }
  if (m.has_accel && m.accel_B.allFinite()) {
    accel_B_ = m.accel_B;
    have_accel_ = fresh.accel = true;
  }
  return fresh;
}

void FlEmcController::seed(const Measurements& m, const Fresh& fresh,
                           const FlatReference& reference) {
  const bool accel_set =
      design_.options().position_measurements != PositionMeasurementSet::kPosition;
  const Vec3 a_measured_W = R_WB_ * (accel_B_ + Vec3(0.0, 0.0, zeta_ - zeta_held_)) + gravityW();
  // With latency a channel's predictor state describes the step D earlier: its reference part
  // is taken from there (the samples in hand are about that old too).
  const auto referenceFor = [&](int channel) {
    const int delay = channelDesign(channel).model().spec.maxDelay();
    return reference.sample(m.t_s - delay * design_.step_s());
  };
  const FlatOutputs y = referenceFor(kX);
  for (int axis = 0; axis < 3; ++axis) {
    EmcVector x0 = EmcVector::Zero(channelDesign(axis).model().num_states);
    x0.head(kPositionChainOrder) << y.r_W[axis], y.v_W[axis], y.a_W[axis], y.jerk_W[axis];
    if (fresh.position) x0(0) = m.p_W[axis];
    if (accel_set && fresh.accel && have_attitude_) x0(2) = a_measured_W[axis];
    // The rotors are assumed to be doing what the reference asks.
    if (channelDesign(axis).model().lag_states > 0) x0(kPositionChainOrder) = y.snap_W[axis];
    channels_[axis].reset(channelDesign(axis), x0);
  }
  const FlatOutputs y_psi = referenceFor(kPsi);
  EmcVector x0 = EmcVector::Zero(channelDesign(kPsi).model().num_states);
  x0.head(kYawChainOrder) << y_psi.psi, y_psi.psi_rate;
  if (have_attitude_) x0(0) = y_psi.psi + remainderTwoPi(attitude_.psi - y_psi.psi);
  if (channelDesign(kPsi).model().lag_states > 0) x0(kYawChainOrder) = y_psi.psi_acc;
  channels_[kPsi].reset(channelDesign(kPsi), x0);
  seeded_ = true;
}

const FlEmcController::StepSample& FlEmcController::stepAgo(int steps_ago) const {
  const int k = std::clamp(steps_ago, 0, kMaxCompensatedDelay);
  return history_[(history_newest_ - k + kHistorySize) & (kHistorySize - 1)];
}

RotorSpeeds FlEmcController::holdLastCommand() {
  telemetry_.base.outside_domain = true;
  return last_command_;
}

// Flattened: the helpers above (decouple, attitudeNow, ...) inline into one body the compiler
// schedules as a whole.
[[gnu::flatten]] RotorSpeeds FlEmcController::update(const Measurements& m,
                                                     const FlatReference& reference) {
  const Fresh fresh = holdMeasurements(m);
  const FlatOutputs y = reference.sample(m.t_s);
  const bool reference_finite = y.r_W.allFinite() && y.v_W.allFinite() && y.a_W.allFinite() &&
                                y.jerk_W.allFinite() && y.snap_W.allFinite() &&
                                std::isfinite(y.psi) && std::isfinite(y.psi_rate) &&
                                std::isfinite(y.psi_acc);
  if (!reference_finite) return holdLastCommand();
  if (!seeded_) seed(m, fresh, reference);

  // The sines and cosines of the attitude come with it (read off R, headingTrigFromRotation).
  AttitudeRateState x;
  x.trig = have_attitude_ ? attitudeNow(R_WB_, attitude_, gyro_B_,
                                        design_.delays().yaw[0] * design_.step_s())
                                .trig
                          : attitude_.trig;
  x.w_B = gyro_B_;
  // The decoupling divides the horizontal commands by zeta. The controller's own zeta is the
  // thrust it commands over its model mass; the truth's is that times k_f / m of the truth, so a
  // light truth would be over-steered by m^ / m. With an accelerometer the truth's zeta is
  // measured: the specific force along z_B, scaled from the thrust held when it was sampled
  // to the thrust now.
  x.zeta = have_accel_ && zeta_held_ > 0.0
               ? std::max(zeta_min_, accel_B_.z() * zeta_ / zeta_held_)
               : zeta_;
  x.chi = chi_;
  const EulerXyzTrigT<double>& trig = x.trig;
  const NormalFormResult normal_form = normalForm(model_, x);
  if (normal_form.status != DomainStatus::kInside) return holdLastCommand();
  const NormalFormTerms& nf = normal_form.terms;
  const bool cancel = design_.options().cancel_known_terms;
  const double T = design_.step_s();

  // 2. Control law per channel.
  // The feed-forward is the reference's mean over the step, its value at mid-step (to O(T^2)):
  // the embedded model's chain driven by it reproduces the reference's jerk exactly for a
  // linear snap.
  const FlatOutputs y_mid = reference.sample(m.t_s + 0.5 * T);
  // With the rotor lag in the embedded models, the lag state's reference is the chain input at
  // t_i and the command leads it by the lag: u_ref = q_ref + tau dq_ref/dt (the rate over the
  // step, from the reference at t_i and t_i + T).
  const double tau = design_.rotorTimeConstant();
  const bool lag = tau > 0.0;
  const FlatOutputs y_next = lag ? reference.sample(m.t_s + T) : y_mid;
  const auto leadOverStep = [&](double now, double mid, double next) {
    return lag ? mid + tau * (next - now) / T : mid;
  };
  Vec4 w;
  for (int axis = 0; axis < 3; ++axis) {
    EmcVector x_ref(kPositionChainOrder + (lag ? 1 : 0));
    x_ref.head<kPositionChainOrder>() << y.r_W[axis], y.v_W[axis], y.a_W[axis], y.jerk_W[axis];
    if (lag) x_ref(kPositionChainOrder) = y.snap_W[axis];
    w[axis] = channels_[axis].control(
        channelDesign(axis), x_ref,
        leadOverStep(y.snap_W[axis], y_mid.snap_W[axis], y_next.snap_W[axis]));
  }
  EmcVector psi_ref(kYawChainOrder + (lag ? 1 : 0));
  psi_ref.head<kYawChainOrder>() << y.psi, y.psi_rate;
  if (lag) psi_ref(kYawChainOrder) = y.psi_acc;
  w[kPsi] = channels_[kPsi].control(channelDesign(kPsi), psi_ref,
                                    leadOverStep(y.psi_acc, y_mid.psi_acc, y_next.psi_acc));

  // 3. Through the decoupling matrix, evaluated at the predicted mid-step state: the rotors
  // hold u_bar over the step while B_r(x(t)) and h(x(t)) move, and the mean of
  // B_r u_bar + h over the step is its mid-step value to O(T^2). One explicit predictor pass
  // (start-of-step u_bar, then the mid-step terms) is enough for that order.
  ExtendedInput u_bar = decouple(nf, x.zeta, w, cancel);
  const NormalFormTerms* mid_terms = &nf;  // the start's terms if the mid-step leaves D
  NormalFormResult at_mid;
  {
    AttitudeRateState x_mid = x;
    const Vec3 euler_step = 0.5 * T * (eulerXyzRateMatrix(trig) * x.w_B);
    x_mid.trig = eulerXyzTrigAfterStep(trig, euler_step);
    x_mid.w_B += 0.5 * T * (u_bar.u_B - nf.h_g);
    x_mid.zeta += 0.5 * T * x.chi + T * T / 8.0 * u_bar.u1_ddot;
    x_mid.chi += 0.5 * T * u_bar.u1_ddot;
    at_mid = normalForm(model_, x_mid);
    if (at_mid.status == DomainStatus::kInside) {
      mid_terms = &at_mid.terms;
      u_bar = decouple(at_mid.terms, x_mid.zeta, w, cancel);
    }
  }
  const double u1_ddot = u_bar.u1_ddot;
  const Vec3 u_B = u_bar.u_B;

  // 4. Dynamic extension with the thrust clamp (anti-windup).
  double zeta_next = zeta_ + T * chi_ + 0.5 * T * T * u1_ddot;
  double chi_next = chi_ + T * u1_ddot;
  bool clamped = false;
  if (zeta_next > zeta_max_) {
    zeta_next = zeta_max_;
    chi_next = std::min(chi_next, 0.0);
    clamped = true;
  } else if (zeta_next < zeta_min_) {
    zeta_next = zeta_min_;
    chi_next = std::max(chi_next, 0.0);
    clamped = true;
  }
  // Rotor speeds are held over the step: command the mean of zeta(t) over it.
  const double zeta_mean =
      clamped ? 0.5 * (zeta_ + zeta_next) : zeta_ + 0.5 * T * chi_ + T * T / 6.0 * u1_ddot;

  // 5. Torque and mixer.
  const Vec3 torque_B = model_.inertiaOperator() * u_B;  // the model's J is the vehicle's
  const MixerResult mix = mixer_.mix(vehicle_.mass_kg * zeta_mean, torque_B);
  if (!mix.rotor_speeds_rad_s.allFinite()) return holdLastCommand();
  // The mixer may move the thrust (outside the rotors' range, or to make room for roll/pitch
  // torque): zeta stops where it was realised and chi stops pushing past it, like the clamp.
  if (mix.thrust_clamped) {
    const double zeta_realised = mix.thrust_N / vehicle_.mass_kg;
    chi_next = zeta_realised < zeta_mean ? std::min(chi_next, 0.0) : std::max(chi_next, 0.0);
    zeta_next = zeta_realised;
    clamped = true;
  }
  const double u1_ddot_realised = clamped ? (chi_next - chi_) / T : u1_ddot;

  Vec4 w_realised = w;
  if (mix.saturated() || clamped) {
    const Vec3 u_realised = model_.inertiaInverseOperator() * mix.torque_B_Nm;
    const NormalFormTerms& nf_mid = *mid_terms;
    w_realised.head<3>() = nf_mid.B_r * Vec3(u1_ddot_realised, u_realised.x(), u_realised.y()) +
                           (cancel ? nf_mid.h_r : Vec3::Zero());
    w_realised[kPsi] = nf_mid.b_psi.dot(u_realised) + (cancel ? nf_mid.h_psi : 0.0);
  }

  // 6. Predictors. Outputs by chain derivative: position, -, acceleration, jerk. The
  // accelerometer read the thrust held over the previous step (zeta_held_), the chain's
  // acceleration at t_i has zeta(t_i): the known difference is added to the specific force. Jerk
  // takes that corrected specific force along z_B for zeta (the controller's zeta without an
  // accelerometer) and the controller's chi.
  // With latency, an output of delay d describes step i - d: each part from the history at the
  // step where it described i - d (all from this step without latency).
  {
    history_newest_ = (history_newest_ + 1) & (kHistorySize - 1);
    history_[history_newest_] = StepSample{zeta_,  zeta_held_,  chi_,      R_WB_,
                                           gyro_B_, accel_B_, fresh.gyro, fresh.accel};
  }
  const OutputDelays& d = design_.delays();
  const auto partOf = [&](int output_delay, int sensor_delay) -> const StepSample& {
    return stepAgo(output_delay - sensor_delay);
  };
  const int d_a = d.position[2], d_s = d.position[3];
  const StepSample& own_a = stepAgo(d_a);
  const Vec3 f_B =
      have_accel_ ? Vec3(partOf(d_a, d.accelerometer_sensor).accel_B +
                         Vec3(0.0, 0.0, own_a.zeta - own_a.zeta_held))
                  : Vec3(0.0, 0.0, own_a.zeta);
  const Vec3 a_measured_W = partOf(d_a, d.attitude_sensor).R_WB * f_B + gravityW();
  const StepSample& own_s = stepAgo(d_s);
  const double zeta_for_jerk =
      have_accel_ ? partOf(d_s, d.accelerometer_sensor).accel_B.z() + own_s.zeta - own_s.zeta_held
                  : own_s.zeta;
  const Vec3& w_for_jerk = partOf(d_s, d.gyro_sensor).gyro_B;
  const Vec3 s_measured_W = partOf(d_s, d.attitude_sensor).R_WB *
                            Vec3(w_for_jerk.y() * zeta_for_jerk, -w_for_jerk.x() * zeta_for_jerk,
                                 own_s.chi);
  for (int axis = 0; axis < 3; ++axis) {
    const std::array<double, kPositionChainOrder> value{m.p_W[axis], 0.0, a_measured_W[axis],
                                                        s_measured_W[axis]};
    // A derived output is new when its main sensor's sample was new at the step it comes from.
    const std::array<bool, kPositionChainOrder> is_fresh{
        fresh.position, false,
        partOf(d_a, d.accelerometer_sensor).accel_fresh && have_attitude_,
        partOf(d_s, d.gyro_sensor).gyro_fresh && have_attitude_};
    const EmbeddedModel& model = channelDesign(axis).model();
    EmcOutputVector y_out(model.num_outputs);
    FreshSamples fresh_out{};
    for (int j = 0; j < model.num_outputs; ++j) {
      y_out(j) = value[model.spec.measured.index[j]];
      fresh_out[j] = is_fresh[model.spec.measured.index[j]];
    }
    channels_[axis].predict(channelDesign(axis), w_realised[axis], y_out, fresh_out);
  }
  {
    const EmbeddedModel& model = channelDesign(kPsi).model();
    const double psi_hat = channels_[kPsi].state()(0);
    // eta = b_psi(theta) w_B at step i - d_eta (b_psi from that step's attitude).
    const int d_eta = d.yaw[1];
    const EulerXyzTrigT<double> trig_eta =
        d_eta == d.attitude_sensor
            ? attitude_.trig
            : headingTrigFromRotation(partOf(d_eta, d.attitude_sensor).R_WB).trig;
    const double eta_measured =
        d_eta == 0 ? nf.b_psi.dot(gyro_B_)
                   : headingRateRow(trig_eta).dot(partOf(d_eta, d.gyro_sensor).gyro_B);
    const std::array<double, kYawChainOrder> value{
        psi_hat + remainderTwoPi(attitude_.psi - psi_hat), eta_measured};
    const std::array<bool, kYawChainOrder> is_fresh{
        fresh.attitude, partOf(d_eta, d.gyro_sensor).gyro_fresh && have_attitude_};
    EmcOutputVector y_out(model.num_outputs);
    FreshSamples fresh_out{};
    for (int j = 0; j < model.num_outputs; ++j) {
      y_out(j) = value[model.spec.measured.index[j]];
      fresh_out[j] = is_fresh[model.spec.measured.index[j]];
    }
    channels_[kPsi].predict(channelDesign(kPsi), w_realised[kPsi], y_out, fresh_out);
  }

  zeta_ = zeta_next;
  chi_ = chi_next;
  zeta_held_ = mix.thrust_N / vehicle_.mass_kg;
  last_command_ = mix.rotor_speeds_rad_s;

  telemetry_.base.outside_domain = false;
  telemetry_.base.saturated = mix.saturated() || clamped;
  for (int axis = 0; axis < 3; ++axis) {
    telemetry_.base.disturbance_W[axis] = channels_[axis].disturbance(channelDesign(axis));
    telemetry_.position_estimate_W[axis] = channels_[axis].state()(0);
    telemetry_.velocity_estimate_W[axis] = channels_[axis].state()(1);
  }
  telemetry_.base.disturbance_psi = channels_[kPsi].disturbance(channelDesign(kPsi));
  telemetry_.psi_estimate = channels_[kPsi].state()(0);
  telemetry_.zeta = zeta_;
  telemetry_.chi = chi_;
  telemetry_.thrust_clamped = clamped;
  telemetry_.mixer = mix;
  return last_command_;
}

}  // namespace flemc
