#pragma once
// Motor time constants from commanded and measured rotor speeds (canonical logs): each rotor
// follows dOmega/dt = (Omega_cmd - Omega) / tau with tau_up while speeding up and tau_down while
// slowing down. Output error: the lag is simulated from the commands over windows (exact response
// to a command held, or linear, over each step) and compared with the measured speeds; Ceres, covariance
// from ceres::Covariance. (Regressing Omega_k+1 on a noisy Omega_k would bias tau low.)

#include <string>
#include <vector>

#include "flemc/identify/identification_data.hpp"
#include "flemc/identify/parameter_uncertainty.hpp"

namespace flemc {

struct MotorLagFitOptions {
  double rotor_speed_noise_rad_s = 5.0;  ///< residual scale of a rotor speed sample [rad/s]
  double tau_min_s = 1e-3;
  double tau_max_s = 1.0;
  /// Steps where |command - speed| is below this are skipped (they carry no lag information
  /// and are dominated by noise) [rad/s].
  double min_error_rad_s = 1.0;
  /// Shapes of the command between two logged samples that the fit tries, keeping the one with
  /// the smallest cost (the log does not say how often its controller updates). n >= 1: held in
  /// n equal pieces whose values are linear between the two logged commands (n = 1: held over
  /// the step, a controller at the log rate as `flemc simulate` writes; n = 2: a controller
  /// twice as fast as the log, of which every other command is logged); 0: linear (a
  /// controller much faster than the log). Holding a command that in truth changed inside the
  /// step delays the model by up to half a step, which the lag absorbs: on a 400 Hz controller
  /// logged at 200 Hz, n = 1 put tau 3-4 % low at 60-76 sigma and the inertia 0.8 % high.
  /// Held shapes in increasing piece counts; the search along them stops at the first whose
  /// cost rises.
  std::vector<int> command_shapes{1, 2, 3, 4, 5, 0};
  UncertaintyOptions uncertainty;
  void validate() const;
};

struct MotorLagFitResult {
  double tau_up_s = 0.0;
  double tau_down_s = 0.0;
  UncertaintySummary uncertainty;  ///< parameters motor_time_constant_up_s, _down_s
  /// The command shape used (one of MotorLagFitOptions::command_shapes): pieces held per
  /// sample step, 0 linear.
  int command_holds_per_step = 1;
  double cost = 0.0;  ///< final Ceres cost with that shape
  std::size_t samples_up = 0;
  std::size_t samples_down = 0;
  std::string ceres_report;
};

/// Needs data.has.rotor_command (commands beside measured speeds in rotor_input).
MotorLagFitResult fitMotorLag(const IdentificationData& data, const MotorLagFitOptions& options);

}  // namespace flemc

namespace flemc {

/// Rotor speed s seconds into a sample step [0, h] that started at speed0, the command going
/// from command0 to command1 over the step in the fitted shape (lag.command_holds_per_step):
/// held pieces, each the exact first-order response c_j + (x - c_j) e^(-dt / tau) with the up
/// or down lag by the direction at the piece's start; or linear, the exact response
/// x(s) = c(s) - slope tau + (x0 - c0 + slope tau) e^(-s / tau) with the lag of the step start.
double laggedRotorSpeed(double speed0, double command0, double command1, double h, double s,
                        const MotorLagFitResult& lag);

/// The speed at the end of a whole step (laggedRotorSpeed at s = h) and its derivative with
/// respect to speed0 (the decay over the step, with the up/down choices the value makes).
struct LaggedStep {
  double speed = 0.0;
  double slope = 0.0;
};
LaggedStep laggedRotorStep(double speed0, double command0, double command1, double h,
                           const MotorLagFitResult& lag);

/// Rotor speeds simulated from the commands with the fitted lag (restarted from the measured
/// speed at every airborne segment start): a noise-free stand-in for the measured speeds where
/// they serve as regressors (measurement noise in a regressor biases a least-squares fit).
std::vector<Vec4> simulateRotorSpeeds(const IdentificationData& data, const MotorLagFitResult& lag);

}  // namespace flemc
