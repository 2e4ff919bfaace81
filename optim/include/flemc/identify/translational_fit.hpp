#pragma once
// Fits the translational model (translational_model.hpp) to a flight log: thrust map, battery
// scaling, axial-inflow thrust loss, rotor drag, accelerometer bias, constant wind, motor lag.
//
// Stage 1, equation error: specific force measured (accelerometer in B, or an estimator's
// acceleration in W) against the model evaluated on measured velocity and lag-filtered rotor
// inputs; the motor time constant is found by a golden-section search around inner Ceres solves.
// Stage 2, output error by multiple shooting: the log is cut into windows; in each the velocity
// (and the lag states) are integrated with RK4 from a free initial velocity, the predicted
// velocity and specific force are compared with the measured ones, and continuity defects tie
// consecutive windows. Robust loss, parameter bounds, uncertainty from ceres::Covariance.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "flemc/identify/identification_data.hpp"
#include "flemc/identify/motor_lag_fit.hpp"
#include "flemc/identify/parameter_uncertainty.hpp"
#include "flemc/identify/translational_model.hpp"

namespace flemc {

enum class RobustLoss { kNone, kHuber, kCauchy };

/// Which frame the specific-force measurement is in.
enum class SpecificForceSource { kBody, kWorld, kNone };

struct TranslationalFitOptions {
  /// Thrust polynomial coefficients c0..c3 that are fitted (others held at 0). For rotor speeds
  /// the physical map is k_f Omega^2: only c2.
  std::array<bool, 4> thrust_terms{false, false, true, false};
  bool battery_scaling = false;     ///< fit k_V (needs battery voltage)
  bool axial_inflow_loss = false;   ///< fit k_a
  std::array<bool, 3> drag{true, true, true};  ///< fit D_xx, D_yy, D_zz
  bool accel_bias = true;           ///< fit the accelerometer bias (needs body-frame specific force)
  bool wind = false;                ///< fit a constant wind (needs velocity and enough heading change)
  bool motor_lag = true;            ///< fit tau in the thrust path (rotor commands only)
  double motor_tau_min_s = 0.005;   ///< search range for tau [s]
  double motor_tau_max_s = 0.2;
  double motor_tau_initial_s = 0.03;  ///< used when lag is not fitted but still applied (0 = none)
  /// Axes used in the residuals, in the measurement frame for specific force and in W for
  /// velocity (e.g. only z when the log lacks part of the attitude).
  std::array<bool, 3> specific_force_axes{true, true, true};
  bool output_error = true;         ///< run stage 2 (needs velocity)
  double window_s = 1.0;            ///< multiple-shooting window length [s]
  double lag_warmup_s = 0.3;        ///< lag states integrated this long before each window [s]
  double velocity_noise_mps = 0.02;  ///< residual scale of velocity [m/s]
  double specific_force_noise_mps2 = 0.1;  ///< residual scale of specific force [m/s^2]
  double continuity_noise_mps = 0.002;     ///< scale of window-continuity defects [m/s]
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 3.0;          ///< robust-loss knee in units of the residual scale
  int max_iterations = 50;
  /// The rotor lag fitted from commanded vs measured rotor speeds: rotor speeds between
  /// samples follow it (TranslationModelConstants::rotor_lag_tau_up_s).
  std::optional<MotorLagFitResult> rotor_lag;
  UncertaintyOptions uncertainty;
  void validate() const;
};

/// Everything the translational fit returns.
struct TranslationalFitResult {
  std::array<double, kNumTranslationParams> theta{};  ///< fitted parameters (layout order)
  std::array<bool, kNumTranslationParams> fitted{};   ///< which entries were free
  TranslationModelConstants constants;
  SpecificForceSource source = SpecificForceSource::kBody;
  std::array<bool, 3> axes{true, true, true};  ///< residual axes the fit used
  UncertaintySummary uncertainty;
  double equation_error_cost = 0.0;
  double output_error_cost = 0.0;
  int equation_error_iterations = 0;
  int output_error_iterations = 0;
  int windows = 0;
  bool motor_tau_searched = false;  ///< tau came from the equation-error search (no std dev)
  bool output_error_used = false;
  bool converged = false;
  std::string ceres_report;  ///< Ceres BriefReport of the last stage
  std::vector<std::string> warnings;
  /// k_f / m [1/(kg (rad/s)^2) * N] when the rotor input is rotor speed (c2 / input_scale^2).
  double thrustCoefficientPerMass() const;
};

/// Entries of the parameter layout that each flight of a joint fit has on its own: battery
/// gain, accelerometer bias and wind change from flight to flight; the others are the vehicle's.
inline constexpr std::array<int, 7> kPerFlightTranslationParams{kBatteryGain, kAccelBiasX, kAccelBiasY,
                                                               kAccelBiasZ,  kWindX,      kWindY,
                                                               kWindZ};

/// Besides those, each flight after the first has a thrust scale where the battery gain is
/// fitted: its thrust map is the shared one times this (flight 1's is 1).
inline constexpr const char* kThrustScaleName = "thrust_scale";

/// A joint fit of several logs of one vehicle.
struct JointTranslationalFitResult {
  /// The vehicle's parameters: `theta` holds them (per-flight entries at flight 1's values) and
  /// `uncertainty` their standard deviations, with the per-flight entries marked fixed.
  TranslationalFitResult shared;
  /// Per flight: the full parameter vector (shared values, the thrust map times the flight's
  /// thrust scale, and the flight's own terms); its `uncertainty` covers only the flight's own
  /// entries and its thrust scale (named kThrustScaleName).
  std::vector<TranslationalFitResult> flights;
  /// Each log fitted on its own with the same options (the joint fit starts from them).
  std::vector<TranslationalFitResult> single;
};

/// Fits `logs` (each as fitTranslational expects, all with the same rotor-input kind and
/// specific-force frame) jointly: shared thrust map, axial loss, drag and motor lag; per flight
/// the entries of kPerFlightTranslationParams that `options` fits and the thrust scale. The rotor input is normalised
/// by the pooled airborne mean and the battery gain referred to the pooled mean voltage, so the
/// shared thrust map means the same in every flight. Residual blocks are added flight after
/// flight, each in time order. `single`, when given, holds fitTranslational of each log with
/// the same options (else they are computed).
JointTranslationalFitResult fitTranslationalJoint(const std::vector<const IdentificationData*>& logs,
                                                  const TranslationalFitOptions& options,
                                                  const std::vector<TranslationalFitResult>* single = nullptr);

/// Lag-filtered normalised rotor inputs x_i (exact first-order response to a piecewise-linear
/// input); tau <= 0 returns the inputs unfiltered. Restarted at every airborne segment start.
std::vector<Vec4> laggedInputs(const IdentificationData& data, double input_scale, double tau_s);

/// Fits on the airborne samples of `data` (which must have attitude, rotor inputs and a
/// specific-force measurement; velocity for drag, wind and output error).
TranslationalFitResult fitTranslational(const IdentificationData& data,
                                        const TranslationalFitOptions& options);

/// Model specific force at every sample, in the frame of the result's measurement (B or W),
/// including the accelerometer bias when the frame is B. Uses measured velocity.
std::vector<Vec3> predictSpecificForce(const IdentificationData& data,
                                       const TranslationalFitResult& fit);

/// Measured specific force in the frame the fit used.
std::vector<Vec3> measuredSpecificForce(const IdentificationData& data,
                                        const TranslationalFitResult& fit);

/// k-step open-loop velocity prediction from measured velocity at each start sample, with the
/// fitted model (RK4 on the sample grid); returns the error v_pred - v_meas at the horizon for
/// every start where the horizon stays inside one airborne segment.
std::vector<Vec3> openLoopVelocityErrors(const IdentificationData& data,
                                         const TranslationalFitResult& fit, int steps);

/// The naive hover-thrust baseline: f_B = [0, 0, hover] with hover the mean measured body-z
/// specific force, no drag, no lag. Returned as a fit result so the same predictors apply.
TranslationalFitResult hoverBaseline(const IdentificationData& fit_data,
                                     SpecificForceSource source);

}  // namespace flemc
