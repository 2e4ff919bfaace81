#include "flemc/control/low_pass_filter.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace flemc {

LowPassCoefficients LowPassCoefficients::design(double cutoff_hz, double damping, double step_s) {
  if (!(cutoff_hz > 0.0) || !std::isfinite(cutoff_hz)) {
    throw std::invalid_argument("low-pass filter: cut-off must be positive, got " +
                                std::to_string(cutoff_hz) + " Hz");
  }
  if (!(damping > 0.0 && damping < 1.0)) {
    throw std::invalid_argument("low-pass filter: damping must be in (0, 1), got " +
                                std::to_string(damping));
  }
  if (!(step_s > 0.0) || !std::isfinite(step_s)) {
    throw std::invalid_argument("low-pass filter: step must be positive, got " +
                                std::to_string(step_s) + " s");
  }
  // exp(A T) of A = [[0, 1], [-w_n^2, -2 sigma]], sigma = zeta w_n, in closed form (underdamped:
  // eigenvalues -sigma +- i w_d).
  const double w_n = 2.0 * std::numbers::pi * cutoff_hz;
  const double sigma = damping * w_n;
  const double w_d = w_n * std::sqrt(1.0 - damping * damping);
  const double decay = std::exp(-sigma * step_s);
  const double c = std::cos(w_d * step_s);
  const double s = std::sin(w_d * step_s);
  LowPassCoefficients out;
  out.A << decay * (c + sigma / w_d * s), decay * s / w_d,  //
      -decay * w_n * w_n / w_d * s, decay * (c - sigma / w_d * s);
  // A constant input u is a steady state at [u, 0]: B = (I - A_d) e1 (A is invertible).
  out.B = (Eigen::Matrix2d::Identity() - out.A).col(0);
  return out;
}

}  // namespace flemc
