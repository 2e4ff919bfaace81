#include "flemc/control/desired_attitude.hpp"

#include <algorithm>
#include <cmath>

#include "flemc/model/rotations.hpp"

namespace flemc {

Mat3 desiredAttitudeEulerXyz(const Vec3& b3_d, double s_psi, double c_psi) {
  const double c_theta_d = std::sqrt(b3_d.y() * b3_d.y() + b3_d.z() * b3_d.z());
  if (c_theta_d >= kEulerSingularCos) {
    EulerXyzTrigT<double> trig;
    trig.s_theta = b3_d.x();
    trig.c_theta = c_theta_d;
    trig.s_phi = -b3_d.y() / c_theta_d;
    trig.c_phi = b3_d.z() / c_theta_d;
    trig.s_psi = s_psi;
    trig.c_psi = c_psi;
    return rotationFromEulerXyzTrig(trig);
  }
  const double theta_d = std::asin(std::clamp(b3_d.x(), -1.0, 1.0));
  const double phi_d = std::atan2(-b3_d.y(), b3_d.z());
  return rotationFromEulerXyz(Vec3(phi_d, theta_d, std::atan2(s_psi, c_psi)));
}

}  // namespace flemc
