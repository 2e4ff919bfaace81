#pragma once
// Seeded random samples inside the FL domain D for the core tests.

#include <random>

#include "flemc/model/extended_model.hpp"
#include "flemc/model/types.hpp"

namespace flemc::test {

/// Largest |phi|, |theta| sampled [rad]: 1.5 rad has cos = 0.07 (tan = 14), deep into the
/// aggressive part of D while keeping the sample away from the singular boundary itself.
inline constexpr double kMaxSampleTilt_rad = 1.5;

class FlSampler {
 public:
  explicit FlSampler(unsigned seed) : rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  Vec3 uniformVec3(double half_range) {
    return {uniform(-half_range, half_range), uniform(-half_range, half_range),
            uniform(-half_range, half_range)};
  }

  /// A state inside D with magnitudes of an aggressive flight (body rates up to 6 rad/s).
  ExtendedState state() {
    ExtendedState x;
    x.r_W = uniformVec3(10.0);
    x.v_W = uniformVec3(5.0);
    x.euler_xyz = Vec3(uniform(-kMaxSampleTilt_rad, kMaxSampleTilt_rad),
                       uniform(-kMaxSampleTilt_rad, kMaxSampleTilt_rad), uniform(-3.1, 3.1));
    x.w_B = uniformVec3(6.0);
    x.zeta = uniform(1.0, 30.0);
    x.chi = uniform(-40.0, 40.0);
    return x;
  }

  ExtendedInput input() {
    ExtendedInput u;
    u.u1_ddot = uniform(-200.0, 200.0);
    u.u_B = uniformVec3(60.0);
    return u;
  }

  /// A symmetric positive-definite inertia with products of inertia (not diagonal, so that
  /// every entry of J and J^-1 matters), of a small quadrotor's size [kg m^2].
  Mat3 inertia() {
    Mat3 A;
    for (int i = 0; i < 9; ++i) {
      A(i) = uniform(-0.05, 0.05);
    }
    return A * A.transpose() + Vec3(0.007, 0.008, 0.012).asDiagonal().toDenseMatrix();
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace flemc::test
