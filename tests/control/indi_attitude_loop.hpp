#pragma once
// The INDI attitude loop of indi_controller.hpp linearised about hover, one tilt axis, at the
// controller rate: the truth's rotors (first-order lag, exact zero-order hold with the rigid
// body), the controller's rotor model, the torque increment (the gyro and the mean rotor
// torque over the last step through the same filter), attitude feedback on a sample that is
// `attitude_latency_s` old (the gyro is not delayed, as in the campaign), and the thrust
// increment's path from the measured tilt back into the desired one: a residual along the
// filtered thrust axis of `tilt_feedback` times the thrust per mass (the W-frame disturbance
// of a truth whose thrust per mass is 1 + tilt_feedback times the model's) pulls b3_d by
// -tilt_feedback LPF(tilt) and, through the slower disturbance filter's derivative, the
// body-rate reference by -tilt_feedback d/dt LPF_slow(LPF(tilt)). With the thrust
// effectiveness measured, that residual is in kappa and tilt_feedback is 0.
// All accelerations per unit of the controller's inertia; the truth's torque effectiveness
// (k_f / J, truth over model) multiplies the rotors' output.
#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <complex>

#include "flemc/control/low_pass_filter.hpp"

namespace flemc::testing {

struct IndiAttitudeLoop {
  double step_s = 1.0 / 500.0;
  double kR_per_s2 = 400.0;
  double kOmega_per_s = 80.0;
  double filter_cutoff_hz = 20.0;
  double disturbance_feed_forward_hz = 5.0;  ///< 0 = off
  double model_lag_s = 0.072;                ///< the controller's rotor time constant
  double truth_lag_s = 0.072;
  double torque_effectiveness = 1.0;         ///< truth (k_f / J) over the model's
  double tilt_feedback = 0.0;                ///< see the file comment
  double attitude_latency_s = 0.0;

  /// The one-step transition matrix of the loop's state.
  Eigen::MatrixXd transition() const {
    // State: tilt, rate, rotor output (truth); modelled rotor output, command of the last step;
    // gyro filter [y, y'], rotor-torque filter, tilt filter, slow filter; delayed tilt samples.
    enum : int { kTilt, kRate, kRotor, kModel, kCommand, kGyro, kTorque = kGyro + 2,
                 kTiltFilter = kTorque + 2, kSlow = kTiltFilter + 2, kHistory = kSlow + 2 };
    const double delay_steps = attitude_latency_s / step_s;
    const int whole = static_cast<int>(std::floor(delay_steps + kRoundOff));
    const double fraction = std::max(0.0, delay_steps - whole);
    const int history = whole + 1;
    const int n = kHistory + history;
    using Row = Eigen::RowVectorXd;
    const auto unit = [n](int i) { Row r = Row::Zero(n); r(i) = 1.0; return r; };
    const auto tiltAgo = [&](int k) { return k == 0 ? unit(kTilt) : unit(kHistory + k - 1); };

    // Truth over one held step: tilt' = rate, rate' = eff rotor, rotor' = (u - rotor) / tau.
    Eigen::Matrix4d c = Eigen::Matrix4d::Zero();
    c(kTilt, kRate) = 1.0;
    c(kRate, kRotor) = torque_effectiveness;
    c(kRotor, kRotor) = -1.0 / truth_lag_s;
    c(kRotor, 3) = 1.0 / truth_lag_s;
    const Eigen::Matrix4d zoh = (c * step_s).exp();
    const double model_decay = std::exp(-step_s / model_lag_s);
    const LowPassCoefficients lpf =
        LowPassCoefficients::design(filter_cutoff_hz, kButterworthDamping, step_s);
    const LowPassCoefficients slow =
        disturbance_feed_forward_hz > 0.0
            ? LowPassCoefficients::design(disturbance_feed_forward_hz, kButterworthDamping, step_s)
            : LowPassCoefficients{};
    const auto filtered = [n](const LowPassCoefficients& f, int at, const Row& input,
                              int derivative) {
      Row r = Row::Zero(n);
      r(at) += f.A(derivative, 0);
      r(at + 1) += f.A(derivative, 1);
      return Row(r + f.B(derivative) * input);
    };

    const Row model = model_decay * unit(kModel) + (1.0 - model_decay) * unit(kCommand);
    const Row measured_tilt = (1.0 - fraction) * tiltAgo(whole) + fraction * tiltAgo(whole + 1);
    const Row torque_in = 0.5 * (model + unit(kModel));
    const Row tilt_filtered = filtered(lpf, kTiltFilter, measured_tilt, 0);
    const Row slow_rate = disturbance_feed_forward_hz > 0.0
                              ? filtered(slow, kSlow, tilt_filtered, 1)
                              : Row(Row::Zero(n));
    const Row desired_tilt = -tilt_feedback * tilt_filtered;
    const Row rate_reference = -tilt_feedback * slow_rate;
    const Row alpha =
        kR_per_s2 * (desired_tilt - measured_tilt) + kOmega_per_s * (rate_reference - unit(kRate));
    const Row command = filtered(lpf, kTorque, torque_in, 0) + alpha -
                        filtered(lpf, kGyro, unit(kRate), 1);

    Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < 3; ++i) {
      phi.row(i).head(3) = zoh.row(i).head(3);
      phi.row(i) += zoh(i, 3) * command;
    }
    phi.row(kModel) = model;
    phi.row(kCommand) = command;
    for (int d = 0; d < 2; ++d) {
      phi.row(kGyro + d) = filtered(lpf, kGyro, unit(kRate), d);
      phi.row(kTorque + d) = filtered(lpf, kTorque, torque_in, d);
      phi.row(kTiltFilter + d) = filtered(lpf, kTiltFilter, measured_tilt, d);
      if (disturbance_feed_forward_hz > 0.0) {
        phi.row(kSlow + d) = filtered(slow, kSlow, tilt_filtered, d);
      }
    }
    phi(kHistory, kTilt) = 1.0;
    for (int k = 1; k < history; ++k) phi(kHistory + k, kHistory + k - 1) = 1.0;
    return phi;
  }

  /// The largest eigenvalue modulus of transition(): < 1 is stable.
  double spectralRadius() const {
    const Eigen::VectorXcd lambda = Eigen::ComplexEigenSolver<Eigen::MatrixXd>(transition())
                                        .eigenvalues();
    return lambda.cwiseAbs().maxCoeff();
  }

  /// The damping ratio of the least-damped oscillatory mode (the continuous equivalent
  /// s = ln(lambda) / T of each eigenvalue with a positive imaginary part).
  double leastDamping() const {
    const Eigen::VectorXcd lambda = Eigen::ComplexEigenSolver<Eigen::MatrixXd>(transition())
                                        .eigenvalues();
    double least = 1.0;
    for (const std::complex<double>& l : lambda) {
      if (std::abs(l) < kNegligibleEigenvalue) continue;
      const std::complex<double> s = std::log(l) / step_s;
      if (s.imag() > kNegligibleEigenvalue) least = std::min(least, -s.real() / std::abs(s));
    }
    return least;
  }

 private:
  /// A latency that is a whole number of steps up to floating-point round-off.
  static constexpr double kRoundOff = 1e-9;
  /// Eigenvalues below this modulus (the pure delays' zeros) have no continuous equivalent.
  static constexpr double kNegligibleEigenvalue = 1e-9;
};

}  // namespace flemc::testing
