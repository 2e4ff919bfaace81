#include "flemc/planners/yaw.hpp"

#include <cmath>
#include <stdexcept>

namespace flemc {

double wrapAngle(double angle_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle_rad, kTwoPi);  // (-2pi, 2pi)
  if (a > std::numbers::pi) a -= kTwoPi;
  if (a <= -std::numbers::pi) a += kTwoPi;
  return a;
}

std::vector<double> unwrapShortWay(std::span<const double> angles_rad) {
  std::vector<double> out(angles_rad.begin(), angles_rad.end());
  for (std::size_t i = 1; i < out.size(); ++i) {
    out[i] = out[i - 1] + wrapAngle(angles_rad[i] - angles_rad[i - 1]);
  }
  return out;
}

std::vector<double> chordHeadings(const Eigen::Matrix3Xd& waypoints_W, double default_heading_rad) {
  const int n = static_cast<int>(waypoints_W.cols()) - 1;  // segments
  // Direction of each horizontal chord (NaN when vertical).
  std::vector<double> chord(static_cast<std::size_t>(std::max(n, 0)), std::nan(""));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d d = (waypoints_W.col(i + 1) - waypoints_W.col(i)).head<2>();
    if (d.norm() > kMinHeadingChordM) chord[i] = std::atan2(d.y(), d.x());
  }
  // Vertical chords inherit the previous direction, then leading ones the first known.
  double last = std::nan("");
  for (double& c : chord) {
    if (std::isnan(c)) c = last;
    last = c;
  }
  double first = default_heading_rad;
  for (double c : chord) {
    if (!std::isnan(c)) {
      first = c;
      break;
    }
  }
  for (double& c : chord) {
    if (std::isnan(c)) c = first;
  }
  std::vector<double> heading(static_cast<std::size_t>(n + 1), default_heading_rad);
  for (int i = 0; i <= n; ++i) {
    if (n == 0) break;
    if (i == 0) {
      heading[i] = chord[0];
    } else if (i == n) {
      heading[i] = chord[n - 1];
    } else {
      // Bisector of the arriving and leaving chords (the short way between them).
      heading[i] = chord[i - 1] + 0.5 * wrapAngle(chord[i] - chord[i - 1]);
    }
  }
  return unwrapShortWay(heading);
}

void FollowVelocityOptions::validate() const {
  if (!(std::isfinite(blend_start_speed_m_s) && blend_start_speed_m_s >= 0.0)) {
    throw std::invalid_argument("follow_velocity blend_start_speed must be finite and >= 0");
  }
  if (!(std::isfinite(full_follow_speed_m_s) && full_follow_speed_m_s > blend_start_speed_m_s)) {
    throw std::invalid_argument(
        "follow_velocity full_follow_speed must be finite and above blend_start_speed");
  }
}

}  // namespace flemc
