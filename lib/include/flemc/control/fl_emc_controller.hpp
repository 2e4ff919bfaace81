#pragma once
// The FL-EMC controller (DESIGN.md "EMC in one page", report eq. fl_final): four EMC channels
// (x, y, z: chains of 4; yaw: a chain of 2) whose commands v are mapped through the decoupling
// matrix to the extended input, the dynamic extension (zeta, chi) integrated here, torques
// tau = J^ u, and the mixer.
//
// One update(), at control step i with the newest samples:
//   1. hold the newest attitude (theta^ = XYZ angles of the measured quaternion), gyro and
//      accelerometer samples;
//   2. per channel w = u_ref - K (x^ - x_ref) - d^ with x_ref, u_ref from the flat outputs
//      (r..jerk and snap; psi, psi_rate and psi_acc);
//   3. v_r = w_r - h_r, v_psi = w_psi - h_psi when cancel_known_terms (h from theta^, the gyro and
//      the controller's zeta, chi), else v = w; [u1_ddot, u_x, u_y] = B_r(theta^, zeta)^-1 v_r,
//      u_z = v_psi + t_theta c_psi u_x - t_theta s_psi u_y (E's last row);
//   4. zeta, chi advance by the exact double integral of u1_ddot, clamped to the thrust range
//      (anti-windup: chi stops pushing past a bound); thrust = m^ * mean zeta over the step;
//   5. mix [thrust, J^ u] to rotor speeds; the command actually realised (after the mixer and the
//      clamp) drives the predictors, so saturation does not wind up the disturbance estimates;
//   6. every predictor advances one step, corrected by the outputs that have a fresh sample.
// Sensor latency (options.measurement_latency): the channels' predictors run in the past by the
// delays (emc_channel.hpp). A derived output (acceleration R f_B + g, jerk, heading rate
// b_psi w_B) describes step i - d, d its delay: each of its parts is taken from a short
// per-step history at the step where it described i - d (a sensor of delay d_s: d - d_s steps
// ago; the controller's own zeta, chi: d steps ago). The decoupling matrix and the known terms
// use the attitude rotated on to this step by the newest body rate.
// Outside D (theta^ at +-pi/2, non-finite numbers) the last valid command is held and flagged.
// update() allocates nothing.

#include <array>
#include <bit>
#include <string_view>

#include "flemc/control/controller.hpp"
#include "flemc/control/emc_channel.hpp"
#include "flemc/control/fl_emc_design.hpp"
#include "flemc/control/mixer.hpp"
#include "flemc/model/extended_model.hpp"
#include "flemc/model/flat_map.hpp"
#include "flemc/model/rotations.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc {

/// Everything the controller knows about one step, beyond ControllerTelemetry.
struct FlEmcTelemetry {
  ControllerTelemetry base;
  Vec3 position_estimate_W = Vec3::Zero();  ///< r^ [m]
  Vec3 velocity_estimate_W = Vec3::Zero();  ///< v^ [m/s]
  double psi_estimate = 0.0;                ///< psi^ [rad]
  double zeta = 0.0;                        ///< dynamic-extension state [m/s^2]
  double chi = 0.0;                         ///< [m/s^3]
  bool thrust_clamped = false;              ///< zeta reached its range this step
  MixerResult mixer;                        ///< the last mix
};

class FlEmcController final : public Controller {
 public:
  /// `vehicle` is the controller's model of the vehicle (mass, inertia, rotors, limits).
  /// Throws ConfigError / std::invalid_argument for bad options, rate or vehicle.
  FlEmcController(const FlEmcOptions& options, const Vehicle& vehicle, double control_rate_hz);

  std::string_view name() const override { return "fl_emc"; }
  void reset(const FlatReference& reference) override;
  RotorSpeeds update(const Measurements& measurements, const FlatReference& reference) override;
  ControllerTelemetry telemetry() const override { return telemetry_.base; }

  const FlEmcTelemetry& detailedTelemetry() const { return telemetry_; }
  const FlEmcDesign& design() const { return design_; }

 private:
  enum Channel { kX = 0, kY = 1, kZ = 2, kPsi = 3, kNumChannels = 4 };
  /// Which sensors delivered a usable (finite) sample this step.
  struct Fresh {
    bool position = false;
    bool attitude = false;
    bool gyro = false;
    bool accel = false;
  };
  const EmcChannelDesign& channelDesign(int channel) const;
  Fresh holdMeasurements(const Measurements& m);
  void seed(const Measurements& m, const Fresh& fresh, const FlatReference& reference);
  RotorSpeeds holdLastCommand();

  /// One control instant: the dynamic extension (zeta, chi at t_i and the thrust / m^ held over
  /// the step before it) and the sensor samples held then.
  struct StepSample {
    double zeta = kGravity;
    double zeta_held = kGravity;
    double chi = 0.0;
    Mat3 R_WB = Mat3::Identity();
    Vec3 gyro_B = Vec3::Zero();
    Vec3 accel_B = Vec3::Zero();
    bool gyro_fresh = false;   ///< the gyro sample arrived at this step
    bool accel_fresh = false;  ///< the accelerometer sample arrived at this step
  };
  /// The sample `steps_ago` control steps before the newest (clamped to the history).
  const StepSample& stepAgo(int steps_ago) const;

  FlEmcDesign design_;
  Vehicle vehicle_;
  ExtendedModel model_;
  FlatMap flat_map_;
  Mixer mixer_;
  double zeta_min_;  ///< [m/s^2]
  double zeta_max_;  ///< [m/s^2]

  std::array<EmcChannel, kNumChannels> channels_;
  bool seeded_ = false;
  double zeta_ = kGravity;
  double chi_ = 0.0;
  double zeta_held_ = kGravity;  ///< thrust / m^ the rotors were commanded over the last step
  Mat3 R_WB_ = Mat3::Identity();
  HeadingTrigResult attitude_;  ///< psi and the Euler sines and cosines of R_WB_
  Vec3 gyro_B_ = Vec3::Zero();
  Vec3 accel_B_ = Vec3::Zero();
  bool have_attitude_ = false;
  bool have_gyro_ = false;
  bool have_accel_ = false;
  RotorSpeeds last_command_ = RotorSpeeds::Zero();
  FlEmcTelemetry telemetry_;
  /// The last kMaxCompensatedDelay + 1 steps, in a ring whose size is a power of two (the index
  /// arithmetic is a mask, not a division, on every look-up).
  static constexpr int kHistorySize =
      static_cast<int>(std::bit_ceil(static_cast<unsigned>(kMaxCompensatedDelay + 1)));
  std::array<StepSample, kHistorySize> history_{};
  int history_newest_ = 0;
};

}  // namespace flemc
