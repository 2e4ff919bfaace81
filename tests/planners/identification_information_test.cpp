#include "flemc/planners/identification_information.hpp"

#include <cmath>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "flemc/planners/trajectory_builder.hpp"
#include "support/test_vehicles.hpp"

namespace flemc {
namespace {

/// A nominal model with every parameter non-zero (drag on every axis, so the wind enters).
Vehicle nominalVehicle() {
  Vehicle v = testing::quadX();
  v.rotor_drag_per_s = Vec3(0.3, 0.35, 0.1).asDiagonal();
  v.inertia_kgm2 = Vec3(0.007, 0.0075, 0.012).asDiagonal();
  return v;
}

/// A 6 s flight with tilt, body rates and yaw motion everywhere (waypoints yaw: psi is a polynomial).
PlannedTrajectory flight() {
  PlanProblem p;
  p.waypoints_W.resize(3, 4);
  p.waypoints_W << 0.0, 1.5, 2.0, 0.5,
                   0.0, 0.5, 2.0, 2.5,
                   1.0, 1.4, 1.1, 1.0;
  p.yaw_mode = YawMode::kWaypoints;
  p.yaw_waypoints_rad = {0.0, 0.8, -0.4, 0.3};
  TrajectoryBuilder b(p);
  const std::vector<double> T{2.0, 1.8, 2.2};
  EXPECT_EQ(b.solve(T), MinDerivativeStatus::kSuccess);
  return b.trajectory();
}

/// Central differences of the predicted outputs, one parameter at a time. Steps: 1e-3 of the
/// prior sigma (the parameters' natural scale). The outputs are linear in all but J (through
/// J^-1: relative step 5e-4, truncation (5e-4)^2 / 6 = 4e-8 of the column) and the motor lag
/// (a delay of h = 1e-5 s: truncation h^2 omega^2 / 6 ~ 2e-8 for content up to 5 Hz); round-off
/// 1e-16 |y| / step stays below 1e-8 of every column.
IdentificationSensitivity finiteDifferenceSensitivity(const PlannedTrajectory& t, const Vehicle& v, double t_s) {
  const IdentificationVector theta = nominalIdentificationParameters(v);
  const IdentificationVector sigma = identificationPriorSigma(v);
  constexpr double kStepOfSigma = 1e-3;
  IdentificationSensitivity S;
  for (int i = 0; i < kNumIdentificationParameters; ++i) {
    const double h = kStepOfSigma * sigma[i];
    IdentificationVector plus = theta, minus = theta;
    plus[i] += h;
    minus[i] -= h;
    S.col(i) = (predictIdentificationOutputs(t, v, plus, t_s) - predictIdentificationOutputs(t, v, minus, t_s)) / (2.0 * h);
  }
  return S;
}

TEST(IdentificationInformation, SensitivityMatchesFiniteDifferencesOfThePredictedOutputs) {
  const Vehicle v = nominalVehicle();
  const PlannedTrajectory t = flight();
  // The motor-lag column is the time derivative of the rotor speeds (a dual number through the
  // flat map) against a difference of the flat map at shifted times: independent computations.
  // 1e-6 of each column's largest entry: the differences' error estimate above with margin.
  constexpr double kRelTol = 1e-6;
  for (double t_s : {0.7, 2.5, 3.9, 5.3}) {
    const IdentificationSensitivity analytic = identificationSensitivity(identificationPoint(t, v, t_s), v);
    const IdentificationSensitivity fd = finiteDifferenceSensitivity(t, v, t_s);
    for (int i = 0; i < kNumIdentificationParameters; ++i) {
      const double scale = fd.col(i).cwiseAbs().maxCoeff();
      ASSERT_GT(scale, 0.0) << identificationParameterName(i) << " has no effect at t = " << t_s;
      EXPECT_LE((analytic.col(i) - fd.col(i)).cwiseAbs().maxCoeff(), kRelTol * scale)
          << identificationParameterName(i) << " at t = " << t_s << "\nanalytic " << analytic.col(i).transpose()
          << "\nfd       " << fd.col(i).transpose();
    }
  }
}

TEST(IdentificationInformation, FisherInformationIsTheSumOverFiniteDifferenceRegressors) {
  const Vehicle v = nominalVehicle();
  const PlannedTrajectory t = flight();
  InformationOptions o;
  o.rate_hz = 5.0;
  o.specific_force_noise_m_s2 = 0.05;
  o.angular_acceleration_noise_rad_s2 = 0.8;
  const IdentificationMatrix F = fisherInformation(t, v, o);
  IdentificationMatrix F_fd = IdentificationMatrix::Zero();
  for (double t_s : informationSampleTimes(t.duration_s(), o.rate_hz)) {
    const IdentificationSensitivity S = finiteDifferenceSensitivity(t, v, t_s);
    for (int r = 0; r < kNumIdentificationOutputs; ++r) {
      const double sigma = r < 3 ? o.specific_force_noise_m_s2 : o.angular_acceleration_noise_rad_s2;
      F_fd += S.row(r).transpose() * S.row(r) / (sigma * sigma);
    }
  }
  // Entry (i, j) relative to sqrt(F_ii F_jj): the columns agree to 1e-6, so products to ~2e-6.
  for (int i = 0; i < kNumIdentificationParameters; ++i) {
    for (int j = 0; j < kNumIdentificationParameters; ++j) {
      EXPECT_NEAR(F(i, j), F_fd(i, j), 1e-5 * std::sqrt(F_fd(i, i) * F_fd(j, j)))
          << identificationParameterName(i) << ", " << identificationParameterName(j);
    }
  }
}

TEST(IdentificationInformation, GainAndSigmaMatchADenseDeterminantAndInverse) {
  const Vehicle v = nominalVehicle();
  InformationOptions o;
  o.rate_hz = 20.0;
  const IdentificationMatrix F = fisherInformation(flight(), v, o);
  const IdentificationVector sigma = identificationPriorSigma(v);
  // log det(F + P^-1) - log det(P^-1) by LU on the unnormalised matrix.
  const IdentificationMatrix precision = F + sigma.array().square().inverse().matrix().asDiagonal().toDenseMatrix();
  const double log_det = std::log(precision.partialPivLu().determinant()) + 2.0 * sigma.array().log().sum();
  EXPECT_NEAR(informationGain(F, sigma), log_det, 1e-8 * std::abs(log_det));
  const IdentificationVector posterior = posteriorSigma(F, sigma);
  const IdentificationMatrix covariance = precision.inverse();
  for (int i = 0; i < kNumIdentificationParameters; ++i) {
    EXPECT_NEAR(posterior[i], std::sqrt(covariance(i, i)), 1e-8 * posterior[i]) << identificationParameterName(i);
    EXPECT_LT(posterior[i], sigma[i]) << identificationParameterName(i) << ": the flight taught nothing";
  }
}

}  // namespace
}  // namespace flemc
