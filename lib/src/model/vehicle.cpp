#include "flemc/model/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace flemc {

Mat4 Vehicle::allocationMatrix() const {
  Mat4 M;
  for (int i = 0; i < kNumRotors; ++i) {
    const Vec3& p = rotors[i].position_B;
    const double spin = static_cast<double>(static_cast<int>(rotors[i].spin));
    // Thrust k_f Omega^2 along +z_B at p gives torque p x (k_f e3) = k_f [p_y, -p_x, 0];
    // the rotor's drag reaction about z_B opposes its spin.
    M(0, i) = thrust_coefficient;
    M(1, i) = thrust_coefficient * p.y();
    M(2, i) = -thrust_coefficient * p.x();
    M(3, i) = -spin * drag_torque_coefficient;
  }
  return M;
}

double Vehicle::hoverRotorSpeed() const {
  return std::sqrt(mass_kg * kGravity / (kNumRotors * thrust_coefficient));
}

double Vehicle::zetaMin() const {
  return kNumRotors * thrust_coefficient * rotor_speed_min_rad_s * rotor_speed_min_rad_s / mass_kg;
}

double Vehicle::zetaMax() const {
  return kNumRotors * thrust_coefficient * rotor_speed_max_rad_s * rotor_speed_max_rad_s / mass_kg;
}

Vec3 Vehicle::torqueLimits() const {
  // Torque is linear in Omega_i^2 over a box, so its extreme lies at a corner: each rotor at
  // whichever bound pushes the axis further. Report the smaller of the two directions.
  const Mat4 M = allocationMatrix();
  const double w2_min = rotor_speed_min_rad_s * rotor_speed_min_rad_s;
  const double w2_max = rotor_speed_max_rad_s * rotor_speed_max_rad_s;
  Vec3 limits;
  for (int axis = 0; axis < 3; ++axis) {
    double up = 0.0;
    double down = 0.0;
    for (int i = 0; i < kNumRotors; ++i) {
      const double a = M(axis + 1, i);
      up += std::max(a * w2_min, a * w2_max);
      down += std::min(a * w2_min, a * w2_max);
    }
    limits[axis] = std::min(up, -down);
  }
  return limits;
}

std::array<Rotor, kNumRotors> makeRotorLayout(RotorLayout layout, double arm_length_m) {
  using std::numbers::pi;
  // Angles of rotors 1..4 from +x_B, counter-clockwise seen from above (y left).
  const std::array<double, kNumRotors> x_angles{-pi / 4, 3 * pi / 4, pi / 4, -3 * pi / 4};
  const std::array<double, kNumRotors> plus_angles{-pi / 2, pi / 2, 0.0, pi};
  const auto& angles = layout == RotorLayout::kX ? x_angles : plus_angles;
  std::array<Rotor, kNumRotors> rotors{};
  for (int i = 0; i < kNumRotors; ++i) {
    rotors[i].position_B = arm_length_m * Vec3(std::cos(angles[i]), std::sin(angles[i]), 0.0);
    rotors[i].spin = i < 2 ? SpinDirection::kCounterClockwise : SpinDirection::kClockwise;
  }
  return rotors;
}

}  // namespace flemc
