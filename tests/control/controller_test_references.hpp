#pragma once
// Smooth references with analytic derivatives up to snap for the controller tests:
// r_k(t) = centre_k + amplitude_k sin(omega_k t + phase_k), psi(t) = psi0 + A sin(omega t).
#include <array>
#include <cmath>
#include <numbers>

#include "flemc/control/controller.hpp"

namespace flemc::testing {

struct SineAxis {
  double centre = 0.0;
  double amplitude = 0.0;
  double omega_rad_s = 0.0;
  double phase_rad = 0.0;
  /// n-th time derivative at t.
  double derivative(int n, double t) const {
    const double value = amplitude * std::pow(omega_rad_s, n) *
                         std::sin(omega_rad_s * t + phase_rad + n * std::numbers::pi / 2.0);
    return n == 0 ? centre + value : value;
  }
};

class SineReference final : public FlatReference {
 public:
  SineReference(std::array<SineAxis, 3> position, SineAxis heading, double duration_s)
      : position_(position), heading_(heading), duration_s_(duration_s) {}
  FlatOutputs sample(double t) const override {
    FlatOutputs y;
    for (int k = 0; k < 3; ++k) {
      y.r_W[k] = position_[k].derivative(0, t);
      y.v_W[k] = position_[k].derivative(1, t);
      y.a_W[k] = position_[k].derivative(2, t);
      y.jerk_W[k] = position_[k].derivative(3, t);
      y.snap_W[k] = position_[k].derivative(4, t);
    }
    y.psi = heading_.derivative(0, t);
    y.psi_rate = heading_.derivative(1, t);
    y.psi_acc = heading_.derivative(2, t);
    return y;
  }
  double duration_s() const override { return duration_s_; }

 private:
  std::array<SineAxis, 3> position_;
  SineAxis heading_;
  double duration_s_;
};

/// A gentle figure-eight at 1 m height: 1 m x 0.5 m, one lap in ~6.3 s, heading swinging 0.5 rad.
inline SineReference gentleFigureEight(double duration_s) {
  return SineReference(
      {SineAxis{0.0, 1.0, 1.0, 0.0}, SineAxis{0.0, 0.5, 2.0, 0.0}, SineAxis{1.0, 0.2, 1.0, 0.5}},
      SineAxis{0.3, 0.5, 0.8, 0.0}, duration_s);
}

/// An aggressive figure-eight: 2.5 m x 0.8 m at 1.2 rad/s (peak speed ~3.4 m/s, peak
/// horizontal acceleration ~5.6 m/s^2, tilt up to ~30 deg), heading swinging 1 rad.
inline SineReference aggressiveFigureEight(double duration_s) {
  return SineReference(
      {SineAxis{0.0, 2.5, 1.2, 0.0}, SineAxis{0.0, 0.8, 2.4, 0.0}, SineAxis{1.5, 0.3, 1.2, 0.5}},
      SineAxis{0.0, 1.0, 0.6, 0.0}, duration_s);
}

}  // namespace flemc::testing
