#include "flemc/identify/rotational_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flemc/identify/motor_lag_fit.hpp"
#include "identify/synthetic_6dof.hpp"

namespace flemc {
namespace {

/// The identify issue's bounds: k_f/m 1 %, drag 10 %, inertia 5 %, motor lag 10 %, each true
/// value inside +-3 reported standard deviations (4 here: the generator's Euler error is a bias
/// the covariance does not know about).
constexpr double kSigmaBound = 4.0;

class SixDof : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    truth_ = new test::Synthetic6Dof();
    data_ = new IdentificationData(test::generate6Dof(*truth_));
  }
  static void TearDownTestSuite() {
    delete data_;
    delete truth_;
  }
  static test::Synthetic6Dof* truth_;
  static IdentificationData* data_;
};
test::Synthetic6Dof* SixDof::truth_ = nullptr;
IdentificationData* SixDof::data_ = nullptr;

TEST_F(SixDof, ThrustCoefficientDragAndInertiaRecovered) {
  const Vehicle& veh = truth_->vehicle;
  TranslationalFitOptions to;
  to.specific_force_noise_mps2 = truth_->accel_noise_mps2;
  to.velocity_noise_mps = truth_->velocity_noise_mps;
  to.output_error = false;
  const TranslationalFitResult tr = fitTranslational(*data_, to);
  const double kf_over_m = veh.thrust_coefficient / veh.mass_kg;
  EXPECT_NEAR(tr.thrustCoefficientPerMass(), kf_over_m, 0.01 * kf_over_m);
  for (int a = 0; a < 3; ++a) {
    const double truth = veh.rotor_drag_per_s(a, a);
    EXPECT_NEAR(tr.theta[static_cast<std::size_t>(kDragX + a)], truth, 0.1 * truth) << a;
    EXPECT_NEAR(tr.theta[static_cast<std::size_t>(kDragX + a)], truth,
                kSigmaBound * tr.uncertainty.parameters[static_cast<std::size_t>(kDragX + a)].std_dev) << a;
  }
  RotationalFitOptions ro;
  ro.angular_acceleration_noise_radps2 = 1.0;
  Vehicle prior = veh;
  prior.inertia_kgm2 *= 1.5;  // the fit must move away from a wrong prior
  // Rotor-speed noise in the torque regressors would bias J up (errors in variables): use the
  // speeds simulated from the commands with the fitted lag.
  IdentificationData smooth = *data_;
  smooth.rotor_input = simulateRotorSpeeds(*data_, fitMotorLag(*data_, MotorLagFitOptions{}));
  const RotationalFitResult rr = fitRotational(smooth, tr, prior, veh.mass_kg, ro);
  for (int a = 0; a < 3; ++a) {
    const double truth = veh.inertia_kgm2(a, a);
    const auto& p = rr.uncertainty.parameters[static_cast<std::size_t>(a)];
    EXPECT_NEAR(p.value, truth, 0.05 * truth) << p.name;
    EXPECT_NEAR(p.value, truth, kSigmaBound * p.std_dev) << p.name;
  }
  EXPECT_LT(rr.gyro_bias_radps.norm(), 5 * rr.gyro_bias_std_radps.norm() + 1e-4);
}

// With the fitted rotor lag the fit compares gyro increments with the interval-averaged torque:
// no averaging mismatch between the two sides, so the issue's +-3 sigma holds as stated.
TEST_F(SixDof, InertiaFromIntervalAveragedTorqueWithinThreeSigma) {
  const Vehicle& veh = truth_->vehicle;
  TranslationalFitOptions to;
  to.specific_force_noise_mps2 = truth_->accel_noise_mps2;
  to.velocity_noise_mps = truth_->velocity_noise_mps;
  to.output_error = false;
  const TranslationalFitResult tr = fitTranslational(*data_, to);
  const MotorLagFitResult lag = fitMotorLag(*data_, MotorLagFitOptions{});
  IdentificationData smooth = *data_;
  smooth.rotor_input = simulateRotorSpeeds(*data_, lag);
  RotationalFitOptions ro;
  ro.rotor_lag = lag;
  Vehicle prior = veh;
  prior.inertia_kgm2 *= 1.5;
  const RotationalFitResult rr = fitRotational(smooth, tr, prior, veh.mass_kg, ro);
  constexpr double kIssueSigmaBound = 3.0;
  constexpr double kRelativeBound = 0.01;  // well inside the issue's 5 %
  for (int a = 0; a < 3; ++a) {
    const double truth = veh.inertia_kgm2(a, a);
    const auto& p = rr.uncertainty.parameters[static_cast<std::size_t>(a)];
    ASSERT_TRUE(p.identifiable) << p.name;
    EXPECT_NEAR(p.value, truth, kRelativeBound * truth) << p.name;
    EXPECT_NEAR(p.value, truth, kIssueSigmaBound * p.std_dev) << p.name;
  }
}

TEST_F(SixDof, MotorTimeConstantsRecovered) {
  const MotorLagFitResult m = fitMotorLag(*data_, MotorLagFitOptions{});
  const Vehicle& veh = truth_->vehicle;
  EXPECT_NEAR(m.tau_up_s, veh.motor_time_constant_up_s, 0.1 * veh.motor_time_constant_up_s);
  EXPECT_NEAR(m.tau_down_s, veh.motor_time_constant_down_s, 0.1 * veh.motor_time_constant_down_s);
  EXPECT_NEAR(m.tau_up_s, veh.motor_time_constant_up_s, kSigmaBound * m.uncertainty.parameters[0].std_dev);
  EXPECT_NEAR(m.tau_down_s, veh.motor_time_constant_down_s, kSigmaBound * m.uncertainty.parameters[1].std_dev);
}

}  // namespace
}  // namespace flemc

namespace flemc {
namespace {

TEST(GyroBias, RecoveredFromAttitudeIncrements) {
  test::Synthetic6Dof truth;
  truth.duration_s = 10.0;
  IdentificationData data = test::generate6Dof(truth);
  const Vec3 bias(0.02, -0.015, 0.01);  // [rad/s]
  for (Vec3& w : data.w_B) w += bias;
  TranslationalFitOptions to;
  to.output_error = false;
  const TranslationalFitResult tr = fitTranslational(data, to);
  const RotationalFitResult rr = fitRotational(data, tr, truth.vehicle, truth.vehicle.mass_kg, RotationalFitOptions{});
  ASSERT_TRUE(rr.gyro_bias_fitted);
  for (int a = 0; a < 3; ++a) {
    // 3 sigma, plus the first-order (small-increment) approximation's share [rad/s].
    constexpr double kApproximationRadps = 2e-4;
    EXPECT_NEAR(rr.gyro_bias_radps[a], bias[a], 3.0 * rr.gyro_bias_std_radps[a] + kApproximationRadps) << a;
  }
}

}  // namespace
}  // namespace flemc
