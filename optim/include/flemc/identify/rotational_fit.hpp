#pragma once
// Rotational identification: inertia diagonal and the drag-torque ratio k_m/k_f from
//   J dw_B/dt + w_B x (J w_B) = tau_B,   tau_B = sum_i [p_yi T_i, -p_xi T_i, -s_i kappa T_i]
// with rotor thrusts T_i = m * (per-rotor thrust map of the translational fit) [N], rotor hub
// positions p_i and spins s_i from the vehicle, and kappa = k_m / k_f [m]. Equation error on
// angular acceleration (logged, or central differences of the gyro), Ceres, covariance.
// With commanded rotor speeds and a fitted motor lag, the equation error is taken over each
// sample interval instead: the gyro increment (w_k+1 - w_k) / h against the torque averaged over
// the interval, the rotor speeds following the command (in the shape the motor-lag fit chose:
// held, held in pieces, or linear) with the lag inside it and meeting the next sample's speed;
// the gyroscopic term at three Gauss nodes of a cubic through the neighbouring rates. A central
// difference averages the angular acceleration over two samples while the torque at the sample
// does not: on a 200 Hz log of a fast attitude loop that bias puts J ~0.4 % high, many sigmas.
// The gyro bias comes from attitude increments, the gyro preintegrated on SO(3) against the
// logged attitude (gyro_bias.hpp).
// When the torque scale is unknown (no mass), J is identified per unit mass (J/m, m^2).

#include <array>
#include <optional>
#include <vector>

#include "flemc/identify/identification_data.hpp"
#include "flemc/identify/motor_lag_fit.hpp"
#include "flemc/identify/parameter_uncertainty.hpp"
#include "flemc/identify/translational_fit.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc {

enum RotationParam : int { kInertiaX = 0, kInertiaY, kInertiaZ, kMomentConstant, kNumRotationParams };

struct RotationalFitOptions {
  /// Fit kappa = k_m / k_f; else it is held at prior_moment_constant_m, or without that at the
  /// prior's absolute k_m over the identified k_f.
  bool fit_moment_constant = false;
  /// The prior's kappa when the prior gave the ratio (`moment_constant`) [m]: then the prior's
  /// k_f error does not land in J_zz through an absolute k_m held fixed.
  std::optional<double> prior_moment_constant_m;
  bool fit_inertia_z = true;
  bool gyro_bias = true;
  double angular_acceleration_noise_radps2 = 1.0;  ///< residual scale [rad/s^2]
  double gyro_bias_window_s = 0.2;                 ///< attitude-increment window [s]
  /// The fitted rotor lag: when set and the data holds rotor commands beside rotor speeds, the
  /// fit uses gyro increments over each interval against the interval-averaged torque.
  std::optional<MotorLagFitResult> rotor_lag;
  int max_iterations = 50;
  UncertaintyOptions uncertainty;
  void validate() const;
};

struct RotationalFitResult {
  std::array<double, kNumRotationParams> theta{};  ///< J_xx, J_yy, J_zz [kg m^2], kappa [m]
  std::array<bool, kNumRotationParams> fitted{};
  Vec3 gyro_bias_radps = Vec3::Zero();
  bool gyro_bias_fitted = false;
  Vec3 gyro_bias_std_radps = Vec3::Zero();
  double mass_kg = 1.0;       ///< torque scale used
  UncertaintySummary uncertainty;
  std::string ceres_report;
  std::vector<std::string> warnings;
};

/// Angular acceleration per sample: logged when present, else central differences of the gyro.
std::vector<Vec3> angularAcceleration(const IdentificationData& data);

/// Fits on the airborne samples. `thrust` gives the per-rotor thrust map; `prior` the geometry,
/// the initial inertia and kappa; mass_kg the torque scale.
RotationalFitResult fitRotational(const IdentificationData& data,
                                  const TranslationalFitResult& thrust, const Vehicle& prior,
                                  double mass_kg, const RotationalFitOptions& options);

/// Predicted angular acceleration per sample with the fitted model.
std::vector<Vec3> predictAngularAcceleration(const IdentificationData& data,
                                             const TranslationalFitResult& thrust,
                                             const Vehicle& prior, const RotationalFitResult& fit);

}  // namespace flemc
