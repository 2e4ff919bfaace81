// The gyro bias from attitude increments against a coning motion integrated independently
// (RK4 on the quaternion at 20 kHz): no bias where there is none, the bias where there is one;
// and the SO(3) pieces against finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "flemc/identify/gyro_bias.hpp"

namespace flemc {
namespace {

Vec3 logOf(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

TEST(GyroBias, RightJacobianMatchesFiniteDifferences) {
  constexpr double kStep = 1e-6;
  // Central differences of a smooth map: error ~ step^2, round-off ~ 1e-16 / step.
  constexpr double kTolerance = 1e-8;
  for (const Vec3& phi : {Vec3(0.3, -1.1, 0.7), Vec3(1e-8, 2e-8, -1e-8), Vec3(0.0, 0.0, 2.5)}) {
    const Mat3 J = rightJacobianSO3(phi);
    for (int i = 0; i < 3; ++i) {
      const Vec3 d = kStep * Vec3::Unit(i);
      const Vec3 column = (logOf(rotationOf(phi).transpose() * rotationOf(phi + d)) -
                           logOf(rotationOf(phi).transpose() * rotationOf(phi - d))) /
                          (2.0 * kStep);
      EXPECT_LT((column - J.col(i)).norm(), kTolerance) << "phi " << phi.transpose() << " column " << i;
    }
    EXPECT_LT((rotationOf(phi) - Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix()).norm(),
              phi.norm() < 1e-6 ? 1e-15 : 1e-14);
  }
}

/// 20 s of coning (roll and pitch rates in quadrature, 3 rad/s at 4 Hz, plus a slow yaw),
/// logged at 200 Hz with the gyro reading rate + bias.
IdentificationData coningFlight(const Vec3& bias) {
  constexpr int kLogRateHz = 200, kInternalPerLog = 100;
  constexpr double kDuration = 20.0;
  auto rate = [](double t) {
    const double w = 2.0 * M_PI * 4.0;
    return Vec3(3.0 * std::cos(w * t), 3.0 * std::sin(w * t), 0.4 * std::sin(2.0 * M_PI * 0.3 * t));
  };
  auto dq = [&](const Quat& q, double t) {
    const Vec3 w = rate(t);
    const Quat p = q * Quat(0.0, w.x(), w.y(), w.z());
    return Eigen::Vector4d(0.5 * p.w(), 0.5 * p.x(), 0.5 * p.y(), 0.5 * p.z());
  };
  const int n = static_cast<int>(kDuration * kLogRateHz);
  IdentificationData d;
  d.resize(static_cast<std::size_t>(n));
  d.has.attitude = d.has.body_rate = true;
  Quat q = Quat::Identity();
  const double h = 1.0 / (kLogRateHz * kInternalPerLog);
  for (int k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / kLogRateHz;
    const auto i = static_cast<std::size_t>(k);
    d.t_s[i] = t;
    d.q_WB[i] = q;
    d.w_B[i] = rate(t) + bias;
    d.airborne[i] = 1;
    for (int j = 0; j < kInternalPerLog; ++j) {
      const double s = t + j * h;
      auto add = [](const Quat& a, const Eigen::Vector4d& v, double c) {
        return Quat(a.w() + c * v[0], a.x() + c * v[1], a.y() + c * v[2], a.z() + c * v[3]);
      };
      const Eigen::Vector4d k1 = dq(q, s);
      const Eigen::Vector4d k2 = dq(add(q, k1, 0.5 * h), s + 0.5 * h);
      const Eigen::Vector4d k3 = dq(add(q, k2, 0.5 * h), s + 0.5 * h);
      const Eigen::Vector4d k4 = dq(add(q, k3, h), s + h);
      q = add(q, k1 + 2.0 * k2 + 2.0 * k3 + k4, h / 6.0).normalized();
    }
  }
  return d;
}

/// The rates summed over each window against the attitude increment: the first-order estimate
/// the preintegration replaces, to show the motion tells the two apart.
Vec3 summedRateBias(const IdentificationData& d, double window_s) {
  Vec3 sum = Vec3::Zero();
  double time = 0.0;
  std::size_t b = 0;
  while (b + 1 < d.size()) {
    std::size_t e = b;
    Vec3 integral = Vec3::Zero();
    while (e + 1 < d.size() && d.t_s[e] - d.t_s[b] < window_s) {
      integral += 0.5 * (d.w_B[e] + d.w_B[e + 1]) * (d.t_s[e + 1] - d.t_s[e]);
      ++e;
    }
    sum += integral - logOf((d.q_WB[b].conjugate() * d.q_WB[e]).toRotationMatrix());
    time += d.t_s[e] - d.t_s[b];
    b = e;
  }
  return sum / time;
}

constexpr double kWindowS = 0.2;
/// What the second-order interval rotation leaves at 200 Hz of 4 Hz coning [rad/s]: a
/// thousandth of the summed rates' error.
constexpr double kBiasToleranceRadps = 2e-5;

TEST(GyroBias, ConingWithoutBiasGivesNone) {
  const IdentificationData d = coningFlight(Vec3::Zero());
  // Coning drifts the attitude about z by a^2 / (2 Omega) = 0.18 rad/s; the summed rates see it
  // as yaw bias.
  EXPECT_GT(summedRateBias(d, kWindowS).norm(), 0.01);
  const GyroBiasEstimate b = estimateGyroBias(d, kWindowS);
  ASSERT_TRUE(b.fitted);
  EXPECT_GT(b.windows, 90u);
  EXPECT_LT(b.bias_radps.norm(), kBiasToleranceRadps) << b.bias_radps.transpose();
}

TEST(GyroBias, ConingWithABiasRecoversIt) {
  const Vec3 truth(0.01, -0.02, 0.03);
  const GyroBiasEstimate b = estimateGyroBias(coningFlight(truth), kWindowS);
  ASSERT_TRUE(b.fitted);
  EXPECT_LT((b.bias_radps - truth).norm(), kBiasToleranceRadps) << b.bias_radps.transpose();
}

TEST(GyroBias, TooShortALogIsNotFitted) {
  IdentificationData d = coningFlight(Vec3::Zero());
  d = d.slice(0, 60);  // 0.3 s: one window and a half
  EXPECT_FALSE(estimateGyroBias(d, kWindowS).fitted);
  d.has.attitude = false;
  EXPECT_FALSE(estimateGyroBias(coningFlight(Vec3::Zero()).slice(0, 0), kWindowS).fitted);
}

}  // namespace
}  // namespace flemc
