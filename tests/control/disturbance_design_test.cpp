// The FL-EMC design from an identified disturbance model: the Kalman block's gains against the
// Kalman gain computed independently in physical units, the band, the per-group disturbance
// order, a white channel left to the bandwidth design.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "flemc/control/emc_channel.hpp"
#include "flemc/control/fl_emc_design.hpp"
#include "flemc/control/pole_placement.hpp"

namespace flemc {
namespace {

// The design solves the Riccati equation in normalised coordinates and maps the gain back; the
// reference below iterates it in physical units (entries spanning T^0..T^4): agreement to 1e-7
// relative is what the conditioning of the physical recursion allows.
constexpr double kGainTolerance = 1e-7;
constexpr double kStep_s = 0.005;  // 200 Hz, the identification experiment's controller rate
constexpr double kLag_s = 0.019;   // about the hummingbird's rotor lag

/// The brute-force Kalman predictor gain of (A, c = e_1, Q, r): the Riccati recursion from 0.
EmcVector referenceKalmanGain(const EmcMatrix& A, const EmcMatrix& Q, double r) {
  const int n = static_cast<int>(A.rows());
  EmcMatrix P = EmcMatrix::Zero(n, n);
  constexpr int kMaxSteps = 2000000;
  for (int k = 0; k < kMaxSteps; ++k) {
    const double s = P(0, 0) + r;
    const EmcVector APc = A * P.col(0);
    const EmcMatrix next = A * P * A.transpose() - APc * APc.transpose() / s + Q;
    const double change = (next - P).norm();
    P = next;
    if (change <= 1e-15 * P.norm()) break;
  }
  return A * P.col(0) / (P(0, 0) + r);
}

EmbeddedModelSpec positionSpec(bool lag) {
  EmbeddedModelSpec spec;
  spec.chain_order = kMaxChainOrder;
  spec.measured = MeasuredDerivatives::of(std::array{0, 2});
  spec.step_s = kStep_s;
  spec.actuator_time_constant_s = lag ? kLag_s : 0.0;
  return spec;
}

DisturbanceBlockNoise noise(double q_per_step, double r) {
  DisturbanceBlockNoise n;
  n.disturbance_variance = q_per_step;
  n.measurement_variance = r;
  n.min_bandwidth_hz = 0.3;
  n.max_bandwidth_hz = 40.0;
  return n;
}

std::array<double, kMaxEmcStates> uniform(double bandwidth_hz) {
  std::array<double, kMaxEmcStates> l{};
  l.fill(eigenvalueFromBandwidth(bandwidth_hz, kStep_s));
  return l;
}

TEST(KalmanBlock, GainEqualsTheKalmanGainOfThePhysicalBlock) {
  for (const bool lag : {false, true}) {
    const EmbeddedModelSpec spec = positionSpec(lag);
    const auto control = uniform(0.8);
    const auto predictor = uniform(5.0);
    const int N = kMaxChainOrder + (lag ? 1 : 0) + 1;
    const int c = kMaxChainOrder + (lag ? 1 : 0);
    const double q = 0.15 * kStep_s;  // the demo's specific-force intensity over one step
    const double r = 0.05 * 0.05;
    // Noise on d and, as a specific force does, on the acceleration (chain derivative 2).
    DisturbanceBlockNoise n = noise(q, r);
    const double q_acceleration = 3.0 * q;
    n.extra_noise_derivative = 2;
    n.extra_noise_variance = q_acceleration;
    // A band wide enough for the Kalman poles to stay put (under the 100 Hz Nyquist rate).
    n.min_bandwidth_hz = 0.01;
    n.max_bandwidth_hz = 95.0;
    const EmcChannelDesign design(spec, std::span(control.data(), c),
                                  std::span(predictor.data(), N), n);
    const EmcChannelDesign placed(spec, std::span(control.data(), c),
                                  std::span(predictor.data(), N));
    ASSERT_TRUE(design.kalmanBlock().used);
    ASSERT_EQ(design.kalmanBlock().clamped_poles, 0);
    ASSERT_TRUE(design.kalmanBlock().riccati_converged);
    const int begin = design.kalmanBlock().begin;
    ASSERT_EQ(begin, 2);  // the accelerometer's block: a, s, (q), d
    const int size = N - begin;
    const EmcMatrix A_b = design.model().A.block(begin, begin, size, size);
    EmcMatrix Q = EmcMatrix::Zero(size, size);
    Q(size - 1, size - 1) = q;
    Q(0, 0) = q_acceleration;
    const EmcVector expected = referenceKalmanGain(A_b, Q, r);
    const EmcGainMatrix L = design.predictorGain(1);
    for (int i = 0; i < size; ++i) {
      EXPECT_NEAR(L(begin + i, 1), expected(i), kGainTolerance * expected.norm()) << lag << i;
    }
    // The position block keeps its placed gain.
    const EmcGainMatrix L_placed = placed.predictorGain(1);
    EXPECT_LT((L.col(0) - L_placed.col(0)).norm(), 1e-12 * L_placed.col(0).norm());
    // With the lag, its own pole stays where the design puts it: exp(-T / tau).
    if (lag) {
      EmcRow c_b = EmcRow::Zero(size);
      c_b(0) = 1.0;
      const Eigen::EigenSolver<EmcMatrix> eig(A_b - L.col(1).segment(begin, size) * c_b, false);
      double nearest = 1.0;
      for (int k = 0; k < size; ++k) {
        nearest = std::min(nearest, std::abs(eig.eigenvalues()(k) - std::exp(-kStep_s / kLag_s)));
      }
      EXPECT_LT(nearest, 1e-8);
    }
  }
}

TEST(KalmanBlock, GapGainIsTheKalmanGainOfTheGapStepModel) {
  const EmbeddedModelSpec spec = positionSpec(false);
  const auto control = uniform(0.8);
  const auto predictor = uniform(5.0);
  const double q = 0.15 * kStep_s;
  const double r = 0.05 * 0.05;
  const EmcChannelDesign design(spec, std::span(control.data(), 4),
                                std::span(predictor.data(), 5), noise(q, r));
  const int begin = 2;
  const int size = 3;
  const EmcMatrix A_b = design.model().A.block(begin, begin, size, size);
  constexpr int kGap = 3;
  EmcMatrix A_gap = EmcMatrix::Identity(size, size);
  EmcMatrix Q_gap = EmcMatrix::Zero(size, size);
  EmcMatrix Q = EmcMatrix::Zero(size, size);
  Q(size - 1, size - 1) = q;
  for (int k = 0; k < kGap; ++k) {
    Q_gap = A_b * Q_gap * A_b.transpose() + Q;
    A_gap = A_gap * A_b;
  }
  const EmcVector expected = referenceKalmanGain(A_gap, Q_gap, r);
  // Applied after gap - 1 open steps: A_b^(gap-1) L_gap is the gap-step model's gain.
  EmcMatrix A_gap_minus_1 = EmcMatrix::Identity(size, size);
  for (int k = 0; k + 1 < kGap; ++k) A_gap_minus_1 = A_gap_minus_1 * A_b;
  const EmcVector applied =
      A_gap_minus_1 * design.predictorGain(kGap).col(1).segment(begin, size);
  EXPECT_LT((applied - expected).norm(), kGainTolerance * expected.norm());
}

TEST(KalmanBlock, PolesOutsideTheBandAreMovedOntoIt) {
  const EmbeddedModelSpec spec = positionSpec(false);
  const auto control = uniform(0.8);
  const auto predictor = uniform(5.0);
  // Little process noise: Kalman poles well below 20 Hz, the band's floor here.
  DisturbanceBlockNoise n = noise(1e-6, 0.05 * 0.05);
  n.min_bandwidth_hz = 20.0;
  n.max_bandwidth_hz = 40.0;
  const EmcChannelDesign design(spec, std::span(control.data(), 4),
                                std::span(predictor.data(), 5), n);
  const KalmanBlockReport& k = design.kalmanBlock();
  EXPECT_EQ(k.clamped_poles, 3);
  const EmcMatrix A_b = design.model().A.block(2, 2, 3, 3);
  EmcRow c_b = EmcRow::Zero(3);
  c_b(0) = 1.0;
  const Eigen::EigenSolver<EmcMatrix> eig(A_b - design.predictorGain(1).col(1).segment(2, 3) * c_b,
                                          false);
  const double edge = eigenvalueFromBandwidth(20.0, kStep_s);
  for (int i = 0; i < 3; ++i) {
    // Every pole on the band's edge (the moved poles' moduli), angles as the Kalman design's.
    EXPECT_NEAR(std::abs(eig.eigenvalues()(i)), edge, 1e-6);
    EXPECT_LT(bandwidthFromEigenvalue(std::abs(k.kalman_poles[i]), kStep_s), 20.0);
  }
}

IdentifiedDisturbance demoModel() {
  IdentifiedDisturbance m;
  m.source = "identification.yaml";
  m.channels[0] = {IdentifiedDisturbanceKind::kGaussMarkov, 0.15, 0.0156, 0.049, 1};
  m.channels[1] = {IdentifiedDisturbanceKind::kRandomWalk, 0.055, 0.0, 0.05, 2};
  m.channels[2] = {IdentifiedDisturbanceKind::kWhite, 0.0, 0.0, 0.05, 1};
  m.channels[5] = {IdentifiedDisturbanceKind::kGaussMarkov, 2.0, 0.05, 1.8, 1};
  return m;
}

TEST(FlEmcDisturbanceModel, GroupsTakeTheirChannelsAndAWhiteOneKeepsTheDefault) {
  FlEmcOptions options;
  options.disturbance_model.file = "identification.yaml";
  options.disturbance_model.identified = demoModel();
  const FlEmcDesign design(options, 1.0 / kStep_s, kLag_s);
  const FlEmcDesign standard(FlEmcOptions{}, 1.0 / kStep_s, kLag_s);
  // Horizontal: x and y share one design, the larger intensity (x) and the higher order (y's 2).
  const GroupDisturbanceDesign h =
      groupDisturbanceDesign(design.options(), ChannelGroup::kHorizontal, kStep_s);
  EXPECT_EQ(h.channel, 0);
  EXPECT_EQ(h.order, DisturbanceOrder::kRandomDrift);
  ASSERT_TRUE(h.kalman.has_value());
  // The identified intensity over one step on the acceleration; d's noise from the 5 Hz
  // predictor bandwidth through k = 4 - 2 + 2 integrators to the measured acceleration.
  EXPECT_EQ(h.kalman->extra_noise_derivative, 2);
  EXPECT_DOUBLE_EQ(h.kalman->extra_noise_variance, 0.15 * kStep_s);
  EXPECT_NEAR(h.kalman->disturbance_variance,
              std::pow(2.0 * std::numbers::pi * 5.0, 8) * h.kalman->measurement_variance *
                  kStep_s * kStep_s,
              1e-12 * h.kalman->disturbance_variance);
  // Accelerometer noise and gravity tilted by the attitude noise.
  const SensorNoiseStatement& s = options.disturbance_model.sensor_noise;
  EXPECT_DOUBLE_EQ(h.kalman->measurement_variance,
                   s.accelerometer_m_s2 * s.accelerometer_m_s2 +
                       std::pow(9.81 * s.attitude_rad, 2));
  EXPECT_EQ(design.group(ChannelGroup::kHorizontal).model().num_states, 4 + 1 + 2);
  EXPECT_TRUE(design.group(ChannelGroup::kHorizontal).kalmanBlock().used);
  // Vertical: white, the default gains exactly.
  const EmcChannelDesign& v = design.group(ChannelGroup::kVertical);
  const EmcChannelDesign& v0 = standard.group(ChannelGroup::kVertical);
  EXPECT_FALSE(v.kalmanBlock().used);
  EXPECT_EQ(v.model().num_states, v0.model().num_states);
  EXPECT_EQ((v.predictorGain(1) - v0.predictorGain(1)).norm(), 0.0);
  // Yaw: angular_acceleration_z, rate measured by the gyro.
  const GroupDisturbanceDesign y =
      groupDisturbanceDesign(design.options(), ChannelGroup::kYaw, kStep_s);
  EXPECT_EQ(y.channel, 5);
  ASSERT_TRUE(y.kalman.has_value());
  EXPECT_DOUBLE_EQ(y.kalman->measurement_variance, s.gyro_rad_s * s.gyro_rad_s);
  // The summary says where the gains came from.
  const std::string summary = describeDisturbanceDesign(design);
  EXPECT_NE(summary.find("horizontal: order 2 from specific_force_x, Kalman"), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("vertical: order 1, predictor from bandwidths (identified channel "
                         "white)"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("yaw: order 1 from angular_acceleration_z, Kalman"), std::string::npos)
      << summary;
  EXPECT_NE(describeDisturbanceDesign(standard).find("no disturbance_model"), std::string::npos);
}

TEST(FlEmcDisturbanceModel, WithoutIdentifiedNoiseTheKalmanPolesSitAtThePredictorBandwidth) {
  // The embedded d's noise is set for a Butterworth radius of 2 pi f_p (continuous relation);
  // with a negligible identified intensity the discrete Kalman poles must show it. At
  // 2 pi f_p T = 0.16 the discrete poles agree with it to 1e-4 (measured); 1 % allows for a
  // discretisation effect without hiding a wrong exponent (which is off by a factor > 2).
  constexpr double kButterworthTolerance = 0.01;
  FlEmcOptions options;
  options.disturbance_model.file = "identification.yaml";
  options.disturbance_model.identified = demoModel();
  options.disturbance_model.identified.channels[0].intensity = 1e-12;
  options.disturbance_model.identified.channels[1].kind = IdentifiedDisturbanceKind::kWhite;
  const FlEmcDesign design(options, 1.0 / kStep_s, kLag_s);
  const KalmanBlockReport& k = design.group(ChannelGroup::kHorizontal).kalmanBlock();
  ASSERT_TRUE(k.used);
  EXPECT_EQ(k.clamped_poles, 0);
  const double lag_eigenvalue = std::exp(-kStep_s / kLag_s);
  for (int i = 0; i < k.size; ++i) {
    if (std::abs(k.poles[i] - lag_eigenvalue) < 1e-6) continue;
    // |s| of the pole's continuous counterpart ln(lambda) / T, against 2 pi f_p.
    const double radius_hz = std::abs(std::log(k.poles[i])) / (2.0 * std::numbers::pi * kStep_s);
    EXPECT_NEAR(radius_hz, 5.0, kButterworthTolerance * 5.0) << i;
  }
}

TEST(FlEmcDisturbanceModel, AFileThatWasNotReadIsRefused) {
  FlEmcOptions options;
  options.disturbance_model.file = "identification.yaml";
  try {
    const FlEmcDesign design(options, 1.0 / kStep_s, kLag_s);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller.fl_emc.disturbance_model.file"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace flemc
