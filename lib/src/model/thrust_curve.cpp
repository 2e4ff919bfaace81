#include "flemc/model/thrust_curve.hpp"

#include <algorithm>
#include <cmath>

namespace flemc {

double ThrustCurve::thrustN(double u) const {
  const auto& c = coefficients_N;
  return c[0] + u * (c[1] + u * (c[2] + u * c[3]));
}

double ThrustCurve::slopeN(double u) const {
  const auto& c = coefficients_N;
  return c[1] + u * (2.0 * c[2] + u * 3.0 * c[3]);
}

double ThrustCurve::leastSlopeN() const {
  // dT/du is a quadratic in u: its least value on the interval is at an end or at its vertex.
  double least = std::min(slopeN(command_min), slopeN(1.0));
  const double c2 = coefficients_N[2];
  const double c3 = coefficients_N[3];
  if (c3 != 0.0) {
    const double vertex = -c2 / (3.0 * c3);
    if (vertex > command_min && vertex < 1.0) least = std::min(least, slopeN(vertex));
  }
  return least;
}

double equivalentRotorSpeed(const ThrustCurve& curve, double reference_speed_rad_s, double u) {
  return reference_speed_rad_s * std::sqrt(std::max(0.0, curve.thrustN(u)) / curve.thrustN(1.0));
}

EquivalentRotorModel equivalentRotorModel(const ThrustCurve& curve, double reference_speed_rad_s) {
  EquivalentRotorModel m;
  m.thrust_coefficient = curve.thrustN(1.0) / (reference_speed_rad_s * reference_speed_rad_s);
  m.rotor_speed_min_rad_s = equivalentRotorSpeed(curve, reference_speed_rad_s, curve.command_min);
  m.rotor_speed_max_rad_s = reference_speed_rad_s;
  return m;
}

}  // namespace flemc
