#pragma once
// An analytic figure-eight (a Lissajous 1:2 curve) at constant height and heading:
//   x(t) = c_x + a_x sin(w t),   y(t) = c_y + a_y sin(2 w t),   z(t) = c_z,   psi(t) = psi_0,
// with w = 2 pi / period. Every derivative is exact (x^(n) = a_x w^n sin(w t + n pi/2)), so the
// reference is snap-continuous and the flat map is exact. It starts in motion (speed
// w sqrt(a_x^2 + 4 a_y^2) at t = 0); the simulator starts the truth on the reference.

#include <cmath>
#include <numbers>

#include "flemc/control/controller.hpp"

namespace flemc {

class FigureEightReference final : public FlatReference {
 public:
  /// amplitude_m = [a_x, a_y]; period_s > 0.
  FigureEightReference(const Vec3& center_W_m, const Eigen::Vector2d& amplitude_m,
                       double period_s, double psi_rad, double duration_s)
      : center_(center_W_m),
        amplitude_(amplitude_m),
        omega_(2.0 * std::numbers::pi / period_s),
        psi_(psi_rad),
        duration_s_(duration_s) {}

  FlatOutputs sample(double t_s) const override {
    FlatOutputs y;
    const double sx = std::sin(omega_ * t_s), cx = std::cos(omega_ * t_s);
    const double sy = std::sin(2.0 * omega_ * t_s), cy = std::cos(2.0 * omega_ * t_s);
    const double wx = omega_, wy = 2.0 * omega_;
    const double ax = amplitude_.x(), ay = amplitude_.y();
    // d^n/dt^n sin(w t) = w^n sin(w t + n pi/2): sin, cos, -sin, -cos, sin.
    y.r_W = center_ + Vec3(ax * sx, ay * sy, 0.0);
    y.v_W = Vec3(ax * wx * cx, ay * wy * cy, 0.0);
    y.a_W = Vec3(-ax * wx * wx * sx, -ay * wy * wy * sy, 0.0);
    y.jerk_W = Vec3(-ax * wx * wx * wx * cx, -ay * wy * wy * wy * cy, 0.0);
    y.snap_W = Vec3(ax * wx * wx * wx * wx * sx, ay * wy * wy * wy * wy * sy, 0.0);
    y.psi = psi_;
    return y;
  }
  double duration_s() const override { return duration_s_; }

  /// Largest speed along the curve [m/s]: |v|^2 = w^2 (a_x^2 cos^2(w t) + 4 a_y^2 cos^2(2 w t))
  /// peaks where both cosines are +-1, at the crossing point (t = 0): w sqrt(a_x^2 + 4 a_y^2).
  double peakSpeed_m_s() const {
    return omega_ * std::hypot(amplitude_.x(), 2.0 * amplitude_.y());
  }

 private:
  Vec3 center_;
  Eigen::Vector2d amplitude_;
  double omega_;
  double psi_;
  double duration_s_;
};

}  // namespace flemc
