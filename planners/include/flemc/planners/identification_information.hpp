#pragma once
// Fisher information of the identification fit along a planned trajectory. The vehicle is the
// nominal model; the trajectory's feed-forward (the flat map) gives the attitude, velocity, body
// rates and the rotor speeds at every sample. The fit's measurements are the body specific force
// (accelerometer) and the angular acceleration (gyro increments):
//
//   f_B     = [0, 0, (k_f/m) sum Omega_i^2] - D (R^T (v_W - w_W)) + b
//   wdot_B  = J^-1 (tau(Omega^2) - w_B x J w_B),   tau = [k_f A_xy Omega^2; k_m A_z Omega^2]
//
// with the rotor speeds those of the feed-forward delayed by the motor-lag error (a first-order
// lag of time constant tau acts on content well below 1 / tau as a delay tau; the nominal lag is
// part of the feed-forward). The parameters are those `flemc identify` fits: the thrust gain
// k_f/m, the rotor drag diag(D), the wind w_W, the accelerometer bias b, diag(J), k_m and the
// motor time constant. The sensitivities dy/dtheta at the nominal values are analytic (the rotor
// speeds' time derivative by a dual number through the flat map); the information is
// F = sum_t S^T W S with W the inverse noise variances, and the design criterion is
// log det(I + P^1/2 F P^1/2) with P the prior covariance below: the information gained over a
// loose prior (finite even for a parameter the manoeuvre cannot reach, e.g. the wind when the
// nominal drag is zero).

#include <array>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "flemc/model/vehicle.hpp"
#include "flemc/planners/trajectory.hpp"

namespace flemc {

enum class IdentificationParameter {
  kThrustGain,  ///< k_f / m [N/(kg (rad/s)^2)]
  kDragX, kDragY, kDragZ,  ///< diag(D) [1/s]
  kWindX, kWindY, kWindZ,  ///< w_W [m/s]
  kBiasX, kBiasY, kBiasZ,  ///< accelerometer bias [m/s^2]
  kInertiaXx, kInertiaYy, kInertiaZz,  ///< diag(J) [kg m^2]
  kMomentCoefficient,  ///< k_m [N m/(rad/s)^2]
  kMotorTimeConstant,  ///< tau [s]
};
inline constexpr int kNumIdentificationParameters = 15;
/// Measurements per sample: specific force (3) and angular acceleration (3).
inline constexpr int kNumIdentificationOutputs = 6;

using IdentificationVector = Eigen::Matrix<double, kNumIdentificationParameters, 1>;
using IdentificationMatrix =
    Eigen::Matrix<double, kNumIdentificationParameters, kNumIdentificationParameters>;
using IdentificationOutputs = Eigen::Matrix<double, kNumIdentificationOutputs, 1>;
using IdentificationSensitivity =
    Eigen::Matrix<double, kNumIdentificationOutputs, kNumIdentificationParameters>;

/// Names as in identification.yaml where one exists (e.g. "drag_x_per_s").
std::string_view identificationParameterName(int parameter);

/// The parameter vector of the nominal model: the vehicle's values, zero wind and bias, tau the
/// mean of the up and down time constants.
IdentificationVector nominalIdentificationParameters(const Vehicle& vehicle);
/// Prior standard deviations (the loose knowledge before the flight; see the .cpp).
IdentificationVector identificationPriorSigma(const Vehicle& vehicle);

/// The nominal state at one sample of a trajectory, through the flat map.
struct IdentificationPoint {
  Mat3 R_WB = Mat3::Identity();
  Vec3 v_W = Vec3::Zero();
  Vec3 w_B = Vec3::Zero();
  Vec4 rotor_speed_sq = Vec4::Zero();       ///< Omega_i^2 of the feed-forward [(rad/s)^2]
  Vec4 rotor_speed_sq_rate = Vec4::Zero();  ///< d/dt Omega_i^2 [(rad/s)^2/s]
};

/// Throws std::runtime_error when t is outside the FL domain. The rotor speeds^2 are those the
/// feed-forward needs, inside the rotor range or not (excitation_design.hpp checks the range).
IdentificationPoint identificationPoint(const PlannedTrajectory& trajectory, const Vehicle& vehicle,
                                        double t_s);

/// The predicted measurements at t for parameters theta (the motor time constant acts as the
/// delay theta_tau - nominal_tau of the feed-forward rotor speeds). What the sensitivities are
/// the derivative of.
IdentificationOutputs predictIdentificationOutputs(const PlannedTrajectory& trajectory,
                                                   const Vehicle& vehicle,
                                                   const IdentificationVector& theta, double t_s);

/// dy/dtheta at the nominal parameters.
IdentificationSensitivity identificationSensitivity(const IdentificationPoint& point,
                                                    const Vehicle& vehicle);

struct InformationOptions {
  double rate_hz = 100.0;                  ///< samples of the sum per second
  double specific_force_noise_m_s2 = 0.05;
  double angular_acceleration_noise_rad_s2 = 1.0;
};

/// The centres of round(duration * rate) equal intervals: the sum avoids the end points, where
/// the reference's derivatives of the highest orders jump (it holds the end values outside).
std::vector<double> informationSampleTimes(double duration_s, double rate_hz);

/// F = sum over informationSampleTimes of S^T W S.
IdentificationMatrix fisherInformation(const PlannedTrajectory& trajectory, const Vehicle& vehicle,
                                       const InformationOptions& options);

/// log det(I + P^1/2 F P^1/2) [nats], P = diag(prior_sigma^2).
double informationGain(const IdentificationMatrix& information, const IdentificationVector& prior_sigma);
/// sqrt(diag((F + P^-1)^-1)): the standard deviation a fit would report, prior included.
IdentificationVector posteriorSigma(const IdentificationMatrix& information,
                                    const IdentificationVector& prior_sigma);

}  // namespace flemc
