#pragma once
// Rotor speeds for the torque regressors: a Rauch-Tung-Striebel smoother per rotor that fuses
// the measured speeds with the fitted lag driven by the logged commands.
//   x_k+1 = f_k(x_k) + w_k  (the lag over one log step in the fitted command shape),
//   y_k   = x_k + v_k       (the measured speed).
// Neither source alone is right: the measured speeds carry their noise into the regressor
// (errors in variables bias the inertia up), and the lag simulated from the commands alone
// carries the error of the command shape (a controller faster than the log changes its command
// between the rows; the fit can only interpolate), which at 200 Hz commands logged at 100 Hz put
// J_zz 0.24 % low at 3 sigma. The variances come from the log itself: the one-step prediction
// errors e_k = y_k+1 - f_k(y_k) have variance Q + R (1 + a^2) and lag-one covariance -a R, with
// a = df/dx (the decay over a step).

#include <vector>

#include "flemc/identify/identification_data.hpp"
#include "flemc/identify/motor_lag_fit.hpp"

namespace flemc {

struct RotorSpeedNoise {
  double measurement_var = 0.0;  ///< R [(rad/s)^2]
  double process_var = 0.0;      ///< Q per log step [(rad/s)^2]
  std::size_t steps = 0;         ///< one-step prediction errors they come from
};

/// R and Q from the one-step prediction errors on the airborne segments (pooled over rotors);
/// each is clamped at zero.
RotorSpeedNoise estimateRotorSpeedNoise(const IdentificationData& data, const MotorLagFitResult& lag);

/// Smoothed rotor speeds [rad/s] on the airborne segments; elsewhere the measured ones. Needs
/// data.has.rotor_command; without it returns data.rotor_input.
std::vector<Vec4> smoothRotorSpeeds(const IdentificationData& data, const MotorLagFitResult& lag,
                                    const RotorSpeedNoise& noise);

}  // namespace flemc
