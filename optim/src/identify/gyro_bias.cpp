#include "flemc/identify/gyro_bias.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "flemc/model/rotations.hpp"

namespace flemc {
namespace {

/// Below this rotation angle [rad] the series of exp and J_r replace their closed forms,
/// whose (1 - cos)/theta^2 terms lose every digit to cancellation near zero.
constexpr double kSmallAngleRad = 1e-6;

/// Gauss-Newton passes: the bias enters the preintegration nonlinearly only through b h
/// (micro-radians per sample), so the second pass changes the estimate by round-off.
constexpr int kPasses = 2;

Vec3 rotationVector(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// One window's preintegrated increment with the gyro corrected by `bias`.
struct Increment {
  Mat3 P = Mat3::Identity();  ///< rotation from the window's first body frame to its last
  Mat3 A = Mat3::Zero();      ///< d log(P) / d(-bias), first order
};

/// dq/dt = q (0, w) / 2 as a 4-vector (w, x, y, z).
Eigen::Vector4d quaternionRate(const Eigen::Vector4d& q, const Vec3& w) {
  const Quat p = Quat(q[0], q[1], q[2], q[3]) * Quat(0.0, w.x(), w.y(), w.z());
  return 0.5 * Eigen::Vector4d(p.w(), p.x(), p.y(), p.z());
}

/// The rotation over [t_i, t_i+1] from the rates: one classical RK4 step on the quaternion
/// along bodyRateBetween (fourth order; the rates at the ends alone, with the second-order
/// coning term, left 4.5e-4 rad/s of bias on 4 Hz coning logged at 200 Hz).
Mat3 intervalRotation(const IdentificationData& d, std::size_t i, const Vec3& bias) {
  const double h = d.t_s[i + 1] - d.t_s[i];
  const Vec3 w0 = bodyRateBetween(d, i, 0.0) - bias;
  const Vec3 wm = bodyRateBetween(d, i, 0.5) - bias;
  const Vec3 w1 = bodyRateBetween(d, i, 1.0) - bias;
  const Eigen::Vector4d q0(1.0, 0.0, 0.0, 0.0);
  const Eigen::Vector4d k1 = quaternionRate(q0, w0);
  const Eigen::Vector4d k2 = quaternionRate(q0 + 0.5 * h * k1, wm);
  const Eigen::Vector4d k3 = quaternionRate(q0 + 0.5 * h * k2, wm);
  const Eigen::Vector4d k4 = quaternionRate(q0 + h * k3, w1);
  const Eigen::Vector4d q = q0 + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  return Quat(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

Increment preintegrate(const IdentificationData& d, std::size_t b, std::size_t e, const Vec3& bias) {
  Increment inc;
  for (std::size_t i = b; i < e; ++i) {
    const double h = d.t_s[i + 1] - d.t_s[i];
    const Mat3 dR = intervalRotation(d, i, bias);
    inc.A = dR.transpose() * inc.A + rightJacobianSO3(rotationVector(dR)) * h;
    inc.P = inc.P * dR;
  }
  return inc;
}

}  // namespace

Vec3 bodyRateBetween(const IdentificationData& d, std::size_t k, double fraction) {
  const bool cubic = k >= 1 && k + 2 < d.size() && d.airborne[k - 1] && d.airborne[k] && d.airborne[k + 1] &&
                     d.airborne[k + 2];
  if (!cubic) return (1.0 - fraction) * d.w_B[k] + fraction * d.w_B[k + 1];
  const double t = d.t_s[k] + fraction * (d.t_s[k + 1] - d.t_s[k]);
  Vec3 w = Vec3::Zero();
  for (std::size_t i = k - 1; i <= k + 2; ++i) {
    double basis = 1.0;
    for (std::size_t j = k - 1; j <= k + 2; ++j) {
      if (j != i) basis *= (t - d.t_s[j]) / (d.t_s[i] - d.t_s[j]);
    }
    w += basis * d.w_B[i];
  }
  return w;
}

Mat3 rotationOf(const Vec3& phi) {
  const double theta = phi.norm();
  if (theta < kSmallAngleRad) return Mat3::Identity() + skew(phi) + 0.5 * skew(phi) * skew(phi);
  return Eigen::AngleAxisd(theta, phi / theta).toRotationMatrix();
}

Mat3 rightJacobianSO3(const Vec3& phi) {
  const double theta = phi.norm();
  const Mat3 K = skew(phi);
  if (theta < kSmallAngleRad) return Mat3::Identity() - 0.5 * K + K * K / 6.0;
  const double t2 = theta * theta;
  return Mat3::Identity() - (1.0 - std::cos(theta)) / t2 * K + (theta - std::sin(theta)) / (t2 * theta) * K * K;
}

GyroBiasEstimate estimateGyroBias(const IdentificationData& d, double window_s) {
  GyroBiasEstimate out;
  if (!d.has.body_rate || !d.has.attitude) return out;
  std::vector<std::array<std::size_t, 2>> windows;
  for (const auto& s : airborneSegments(d, 3)) {
    std::size_t b = s[0];
    while (b + 1 < s[1]) {
      std::size_t e = b;
      while (e + 1 < s[1] && d.t_s[e] - d.t_s[b] < window_s) ++e;
      if (e == b || d.t_s[e] <= d.t_s[b]) break;
      windows.push_back({b, e});
      b = e;
    }
  }
  if (windows.size() < 3) return out;
  Vec3 bias = Vec3::Zero();
  std::vector<Vec3> per_window(windows.size());
  for (int pass = 0; pass < kPasses; ++pass) {
    Mat3 normal = Mat3::Zero();
    Vec3 rhs = Vec3::Zero();
    for (std::size_t k = 0; k < windows.size(); ++k) {
      const auto [b, e] = windows[k];
      const Increment inc = preintegrate(d, b, e, bias);
      const Mat3 R_b = d.q_WB[b].normalized().toRotationMatrix();
      const Mat3 R_e = d.q_WB[e].normalized().toRotationMatrix();
      // log(P^T R_b^T R_e) = -A db: the bias still in the corrected rates.
      const Vec3 r = rotationVector(inc.P.transpose() * R_b.transpose() * R_e);
      normal += inc.A.transpose() * inc.A;
      rhs -= inc.A.transpose() * r;
      per_window[k] = bias - inc.A.partialPivLu().solve(r);
    }
    bias += normal.ldlt().solve(rhs);
  }
  out.fitted = true;
  out.bias_radps = bias;
  out.windows = windows.size();
  Vec3 var = Vec3::Zero();
  for (const Vec3& w : per_window) var += (w - bias).cwiseAbs2();
  const double n = static_cast<double>(per_window.size());
  out.std_radps = (var / (n - 1.0) / n).cwiseSqrt();
  return out;
}

}  // namespace flemc
