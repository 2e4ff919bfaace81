#pragma once
// A second-order low-pass filter on N channels that also gives the derivative of its output:
//   y'' = w_n^2 (u - y) - 2 zeta w_n y',   H(s) = w_n^2 / (s^2 + 2 zeta w_n s + w_n^2),
// discretised exactly for an input held over each step (zero-order hold). The state is [y, y'],
// so y' is the derivative of the filtered signal itself: filtering a gyro gives the filtered
// angular acceleration without a separate finite difference. INDI filters the measurements and
// the actuator signal with the same filter (the same phase lag on both sides of the increment).
// Fixed-size, allocation-free.

#include <Eigen/Core>

namespace flemc {

/// Damping of the Butterworth second-order section [-].
inline constexpr double kButterworthDamping = 0.70710678118654752;

/// The discrete update [y, y'](k+1) = A [y, y'](k) + B u(k) of one channel.
struct LowPassCoefficients {
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  Eigen::Vector2d B = Eigen::Vector2d::Zero();

  /// Cut-off (natural) frequency [Hz] > 0, damping in (0, 1), step [s] > 0; throws
  /// std::invalid_argument otherwise.
  static LowPassCoefficients design(double cutoff_hz, double damping, double step_s);
};

template <int N>
class LowPassFilter {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;

  /// y = value, y' = derivative (a steady state when derivative is zero).
  void reset(const Vector& value, const Vector& derivative = Vector::Zero()) {
    y_ = value;
    y_dot_ = derivative;
  }
  /// One step with the input u held since the previous step.
  void update(const LowPassCoefficients& c, const Vector& u) {
    const Vector y = c.A(0, 0) * y_ + c.A(0, 1) * y_dot_ + c.B(0) * u;
    y_dot_ = c.A(1, 0) * y_ + c.A(1, 1) * y_dot_ + c.B(1) * u;
    y_ = y;
  }
  const Vector& value() const { return y_; }
  const Vector& derivative() const { return y_dot_; }

 private:
  Vector y_ = Vector::Zero();
  Vector y_dot_ = Vector::Zero();
};

}  // namespace flemc
