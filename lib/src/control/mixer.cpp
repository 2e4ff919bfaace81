#include "flemc/control/mixer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace flemc {
namespace {

/// M (rows equilibrated) is treated as singular when its smallest full-pivoting LU pivot is below
/// this fraction of the largest: far below any real rotor layout, far above round-off.
constexpr double kSingularPivotRatio = 1e-12;

/// Largest s in [0, 1] with lo <= base + s dir <= hi entrywise; base is inside the box.
/// Branch-free: near hover the signs of dir flip with the sensor noise, and a branch on them
/// would be mispredicted about half the time. An entry that does not move (dir = 0) sets no limit.
double largestFeasibleScale(const Vec4& base, const Vec4& dir, double lo, double hi) {
  const Eigen::Array4d d = dir.array();
  const Eigen::Array4d room = (d > 0.0).select(hi - base.array(), lo - base.array());
  // room / d < 1 exactly when room < d (d > 0) or room > d (d < 0); an entry with room / d >= 1
  // cannot lower s below 1 (its rounded quotient is >= 1 too). Unsaturated, the usual case, then
  // costs no division.
  const auto limiting = ((d > 0.0) && (room < d)) || ((d < 0.0) && (room > d));
  if (!limiting.any()) return 1.0;
  const Eigen::Array4d limit = (d != 0.0).select(room / d, Eigen::Array4d::Ones());
  return std::max(std::min(1.0, limit.minCoeff()), 0.0);
}

}  // namespace

Mixer::Mixer(const Vehicle& vehicle, MixerPriority priority)
    : priority_(priority),
      allocation_(vehicle.allocationMatrix()),
      w2_min_(vehicle.rotor_speed_min_rad_s * vehicle.rotor_speed_min_rad_s),
      w2_max_(vehicle.rotor_speed_max_rad_s * vehicle.rotor_speed_max_rad_s) {
  // Row-equilibrate before judging the pivots: thrust and torque rows differ by orders of
  // magnitude (k_f vs k_f * arm vs k_m).
  Mat4 equilibrated = allocation_;
  for (int r = 0; r < 4; ++r) {
    const double row_max = equilibrated.row(r).cwiseAbs().maxCoeff();
    if (!(row_max > 0.0)) throw std::invalid_argument("mixer: allocation matrix has a zero row");
    equilibrated.row(r) /= row_max;
  }
  const Eigen::FullPivLU<Mat4> lu(equilibrated);
  if (lu.rank() < 4 || std::abs(lu.matrixLU()(3, 3)) < kSingularPivotRatio * lu.maxPivot()) {
    throw std::invalid_argument(
        "mixer: allocation matrix of vehicle '" + vehicle.name +
        "' is singular (rotor positions or spin directions do not span thrust and torques)");
  }
  allocation_inverse_ = allocation_.inverse();
  // Thrust alone: Omega^2 = T c with c = M^-1 e_1; the box bounds T.
  const Vec4 c = allocation_inverse_.col(0);
  thrust_min_N_ = 0.0;
  thrust_max_N_ = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kNumRotors; ++i) {
    if (c[i] > 0.0) {
      thrust_min_N_ = std::max(thrust_min_N_, w2_min_ / c[i]);
      thrust_max_N_ = std::min(thrust_max_N_, w2_max_ / c[i]);
    } else {
      throw std::invalid_argument("mixer: vehicle '" + vehicle.name +
                                  "' needs a rotor to slow down to add collective thrust");
    }
  }
}

MixerResult Mixer::mixThrustFirst(double thrust_N, const Vec4& roll_pitch) const {
  MixerResult result;
  const double thrust = std::clamp(thrust_N, thrust_min_N_, thrust_max_N_);
  result.thrust_clamped = thrust != thrust_N;
  const Vec4 base = allocation_inverse_.col(0) * thrust;
  result.roll_pitch_scale = largestFeasibleScale(base, roll_pitch, w2_min_, w2_max_);
  result.thrust_N = thrust;
  return result;
}

MixerResult Mixer::mixAttitudeFirst(double thrust_N, const Vec4& roll_pitch) const {
  MixerResult result;
  const Vec4 c = allocation_inverse_.col(0);  // > 0 entrywise (constructor)
  // Thrusts that keep rotor i in its box with roll/pitch scale s:
  //   (w2_min - s r_i) / c_i <= T <= (w2_max - s r_i) / c_i.
  // The interval is non-empty while every lower bound stays below every upper bound: for rotors
  // i, j, s (a_j - a_i) <= w2_max / c_j - w2_min / c_i with a = r / c. The right side is >= 0
  // (the thrust range is not empty), so each pair with a_j > a_i caps s.
  const Eigen::Array4d a = roll_pitch.array() / c.array();
  const Eigen::Array4d lowest = w2_min_ / c.array();
  const Eigen::Array4d highest = w2_max_ / c.array();
  double scale = 1.0;
  for (int i = 0; i < kNumRotors; ++i) {
    for (int j = 0; j < kNumRotors; ++j) {
      const double slope = a[j] - a[i];
      if (slope > 0.0) scale = std::min(scale, (highest[j] - lowest[i]) / slope);
    }
  }
  result.roll_pitch_scale = std::max(scale, 0.0);
  const double thrust_low = (lowest - result.roll_pitch_scale * a).maxCoeff();
  const double thrust_high = (highest - result.roll_pitch_scale * a).minCoeff();
  // Round-off may cross the two by an ulp at the largest scale: their mean is then the thrust.
  result.thrust_N = thrust_low <= thrust_high ? std::clamp(thrust_N, thrust_low, thrust_high)
                                              : 0.5 * (thrust_low + thrust_high);
  result.thrust_clamped = result.thrust_N != thrust_N;
  return result;
}

MixerResult Mixer::mix(double thrust_N, const Vec3& torque_B_Nm) const {
  const Vec4 roll_pitch =
      allocation_inverse_.col(1) * torque_B_Nm.x() + allocation_inverse_.col(2) * torque_B_Nm.y();
  const Vec4 yaw = allocation_inverse_.col(3) * torque_B_Nm.z();
  MixerResult result = priority_ == MixerPriority::kAttitudeFirst
                           ? mixAttitudeFirst(thrust_N, roll_pitch)
                           : mixThrustFirst(thrust_N, roll_pitch);
  const Vec4 with_roll_pitch =
      allocation_inverse_.col(0) * result.thrust_N + result.roll_pitch_scale * roll_pitch;
  result.yaw_scale = largestFeasibleScale(with_roll_pitch, yaw, w2_min_, w2_max_);
  // Round-off may step a bound by an ulp; the clamp keeps sqrt defined.
  const Vec4 w2 = (with_roll_pitch + result.yaw_scale * yaw).cwiseMax(w2_min_).cwiseMin(w2_max_);

  result.rotor_speeds_rad_s = w2.cwiseSqrt();
  const Vec4 wrench = allocation_ * w2;
  result.thrust_N = wrench[0];
  result.torque_B_Nm = wrench.tail<3>();
  return result;
}

}  // namespace flemc
