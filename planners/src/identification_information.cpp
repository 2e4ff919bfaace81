#include "flemc/planners/identification_information.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "flemc/model/flat_map.hpp"
#include "flemc/planners/forward_dual.hpp"

namespace flemc {

namespace {

using P = IdentificationParameter;
constexpr int idx(P p) { return static_cast<int>(p); }

// Prior standard deviations: what is known before the flight, loosely. They only set how
// much a parameter the manoeuvre barely reaches counts (the criterion stays finite).
/// Gain, inertia, k_m, motor lag: a preset of the vehicle class is right within about 50 %.
constexpr double kPriorRelativeSigma = 0.5;
/// Rotor drag of small multirotors is 0.1 - 0.5 1/s.
constexpr double kPriorDragSigma_per_s = 0.5;
/// A calm to moderate day.
constexpr double kPriorWindSigma_m_s = 2.0;
/// An uncalibrated MEMS accelerometer's bias.
constexpr double kPriorBiasSigma_m_s2 = 0.5;
/// Motor time constant used for the prior when the vehicle states none (a small motor's).
constexpr double kFallbackMotorTimeConstant_s = 0.02;

using TimeDual = ForwardDual<1>;

TimeDual jet(double value, double rate) {
  TimeDual d(value);
  d.d[0] = rate;
  return d;
}

/// Rows 0-2 of the allocation matrix per unit k_f and row 3 per unit k_m.
struct AllocationParts {
  Eigen::Matrix<double, 3, 4> per_kf;
  Eigen::Matrix<double, 1, 4> per_km;
};

AllocationParts allocationParts(const Vehicle& vehicle) {
  const Mat4 M = vehicle.allocationMatrix();
  return {M.topRows<3>() / vehicle.thrust_coefficient, M.bottomRows<1>() / vehicle.drag_torque_coefficient};
}

Mat3 withDiagonal(Mat3 m, const Vec3& diagonal) {
  m.diagonal() = diagonal;
  return m;
}

}  // namespace

std::string_view identificationParameterName(int parameter) {
  static constexpr std::array<std::string_view, kNumIdentificationParameters> kNames{
      "thrust_gain_per_kg", "drag_x_per_s",    "drag_y_per_s",    "drag_z_per_s",
      "wind_x_mps",         "wind_y_mps",      "wind_z_mps",      "accel_bias_x_mps2",
      "accel_bias_y_mps2",  "accel_bias_z_mps2", "inertia_xx_kgm2", "inertia_yy_kgm2",
      "inertia_zz_kgm2",    "moment_coefficient", "motor_time_constant_s"};
  return kNames.at(static_cast<std::size_t>(parameter));
}

IdentificationVector nominalIdentificationParameters(const Vehicle& vehicle) {
  IdentificationVector theta = IdentificationVector::Zero();
  theta[idx(P::kThrustGain)] = vehicle.thrust_coefficient / vehicle.mass_kg;
  theta.segment<3>(idx(P::kDragX)) = vehicle.rotor_drag_per_s.diagonal();
  theta.segment<3>(idx(P::kInertiaXx)) = vehicle.inertia_kgm2.diagonal();
  theta[idx(P::kMomentCoefficient)] = vehicle.drag_torque_coefficient;
  theta[idx(P::kMotorTimeConstant)] =
      0.5 * (vehicle.motor_time_constant_up_s + vehicle.motor_time_constant_down_s);
  return theta;
}

IdentificationVector identificationPriorSigma(const Vehicle& vehicle) {
  const IdentificationVector nominal = nominalIdentificationParameters(vehicle);
  IdentificationVector sigma;
  sigma[idx(P::kThrustGain)] = kPriorRelativeSigma * nominal[idx(P::kThrustGain)];
  sigma.segment<3>(idx(P::kDragX)).setConstant(kPriorDragSigma_per_s);
  sigma.segment<3>(idx(P::kWindX)).setConstant(kPriorWindSigma_m_s);
  sigma.segment<3>(idx(P::kBiasX)).setConstant(kPriorBiasSigma_m_s2);
  sigma.segment<3>(idx(P::kInertiaXx)) = kPriorRelativeSigma * nominal.segment<3>(idx(P::kInertiaXx));
  sigma[idx(P::kMomentCoefficient)] = kPriorRelativeSigma * nominal[idx(P::kMomentCoefficient)];
  const double tau = nominal[idx(P::kMotorTimeConstant)];
  sigma[idx(P::kMotorTimeConstant)] = kPriorRelativeSigma * (tau > 0.0 ? tau : kFallbackMotorTimeConstant_s);
  return sigma;
}

IdentificationPoint identificationPoint(const PlannedTrajectory& trajectory, const Vehicle& vehicle,
                                        double t_s) {
  if (trajectory.yawMode() == YawMode::kFollowVelocity) {
    throw std::invalid_argument("identification information: yaw must be a polynomial (constant or waypoints mode)");
  }
  const double t = std::clamp(t_s, 0.0, trajectory.duration_s());
  const FlatMap flat_map(vehicle.mass_kg, vehicle.inertia_kgm2);
  const FlatMapResult check = flat_map.evaluate(trajectory.sample(t));
  if (check.status != DomainStatus::kInside) {
    throw std::runtime_error("identification information: outside the FL domain at t = " + std::to_string(t) +
                             " s: " + describe(check.status));
  }
  // Derivatives 0..5 of position and 0..3 of psi: the flat map's inputs and their rates.
  Eigen::Matrix<double, 3, 6> r;
  trajectory.position().evaluateDerivatives(t, r);
  Eigen::Matrix<double, 1, 4> psi;
  trajectory.yawPolynomial().evaluateDerivatives(t, psi);
  FlatOutputsT<TimeDual> y;
  for (int i = 0; i < 3; ++i) {
    y.r_W[i] = jet(r(i, 0), r(i, 1));
    y.v_W[i] = jet(r(i, 1), r(i, 2));
    y.a_W[i] = jet(r(i, 2), r(i, 3));
    y.jerk_W[i] = jet(r(i, 3), r(i, 4));
    y.snap_W[i] = jet(r(i, 4), r(i, 5));
  }
  y.psi = jet(psi[0], psi[1]);
  y.psi_rate = jet(psi[1], psi[2]);
  y.psi_acc = jet(psi[2], psi[3]);
  const Mat3 J = vehicle.inertia_kgm2;
  const Mat3 J_inv = J.inverse();
  const FlatMapPartsT<TimeDual> parts =
      flatMapMath<TimeDual>(y, TimeDual(vehicle.mass_kg), J.cast<TimeDual>(), J_inv.cast<TimeDual>());
  Vec4 wrench, wrench_rate;
  wrench[0] = parts.thrust_N.v;
  wrench_rate[0] = parts.thrust_N.d[0];
  for (int i = 0; i < 3; ++i) {
    wrench[1 + i] = parts.torque_B_Nm[i].v;
    wrench_rate[1 + i] = parts.torque_B_Nm[i].d[0];
  }
  const Mat4 M_inv = vehicle.allocationMatrix().inverse();
  IdentificationPoint point;
  point.rotor_speed_sq = M_inv * wrench;
  point.rotor_speed_sq_rate = M_inv * wrench_rate;
  point.v_W = r.col(1);
  for (int i = 0; i < 3; ++i) {
    point.w_B[i] = parts.w_B[i].v;
    for (int j = 0; j < 3; ++j) point.R_WB(i, j) = parts.R_WB(i, j).v;
  }
  return point;
}

IdentificationOutputs predictIdentificationOutputs(const PlannedTrajectory& trajectory,
                                                   const Vehicle& vehicle,
                                                   const IdentificationVector& theta, double t_s) {
  const IdentificationVector nominal = nominalIdentificationParameters(vehicle);
  const IdentificationPoint now = identificationPoint(trajectory, vehicle, t_s);
  const double delay_s = theta[idx(P::kMotorTimeConstant)] - nominal[idx(P::kMotorTimeConstant)];
  const Vec4 omega_sq = identificationPoint(trajectory, vehicle, t_s - delay_s).rotor_speed_sq;
  const AllocationParts a = allocationParts(vehicle);
  const double gain = theta[idx(P::kThrustGain)];
  const Mat3 D = withDiagonal(vehicle.rotor_drag_per_s, theta.segment<3>(idx(P::kDragX)));
  const Mat3 J = withDiagonal(vehicle.inertia_kgm2, theta.segment<3>(idx(P::kInertiaXx)));
  const Vec3 wind_W = theta.segment<3>(idx(P::kWindX));
  IdentificationOutputs y;
  y.head<3>() = Vec3(0.0, 0.0, gain * a.per_kf.row(0).dot(omega_sq)) -
                D * (now.R_WB.transpose() * (now.v_W - wind_W)) + theta.segment<3>(idx(P::kBiasX));
  Vec3 torque_B;
  torque_B.head<2>() = vehicle.mass_kg * gain * a.per_kf.bottomRows<2>() * omega_sq;
  torque_B[2] = theta[idx(P::kMomentCoefficient)] * a.per_km.dot(omega_sq);
  y.tail<3>() = J.inverse() * (torque_B - now.w_B.cross(J * now.w_B));
  return y;
}

IdentificationSensitivity identificationSensitivity(const IdentificationPoint& point,
                                                    const Vehicle& vehicle) {
  const IdentificationVector nominal = nominalIdentificationParameters(vehicle);
  const AllocationParts a = allocationParts(vehicle);
  const double gain = nominal[idx(P::kThrustGain)];
  const Mat3 J = vehicle.inertia_kgm2;
  const Mat3 J_inv = J.inverse();
  const Vec4& omega_sq = point.rotor_speed_sq;
  const Vec3 v_B = point.R_WB.transpose() * point.v_W;  // the nominal wind is zero
  Vec3 torque_B;
  torque_B.head<2>() = vehicle.mass_kg * gain * a.per_kf.bottomRows<2>() * omega_sq;
  torque_B[2] = nominal[idx(P::kMomentCoefficient)] * a.per_km.dot(omega_sq);
  const Vec3 wdot_B = J_inv * (torque_B - point.w_B.cross(J * point.w_B));

  IdentificationSensitivity S = IdentificationSensitivity::Zero();
  auto force = [&](P p) { return S.block<3, 1>(0, idx(p)); };
  auto angular = [&](P p) { return S.block<3, 1>(3, idx(p)); };
  force(P::kThrustGain)[2] = a.per_kf.row(0).dot(omega_sq);
  angular(P::kThrustGain) = J_inv * Vec3(vehicle.mass_kg * a.per_kf.row(1).dot(omega_sq),
                                          vehicle.mass_kg * a.per_kf.row(2).dot(omega_sq), 0.0);
  for (int i = 0; i < 3; ++i) {
    S(i, idx(P::kDragX) + i) = -v_B[i];
    const Vec3 e = Vec3::Unit(i);
    // d/dJ_ii of J^-1 (tau - w x J w) = -J^-1 (E_ii wdot + w x E_ii w)
    S.block<3, 1>(3, idx(P::kInertiaXx) + i) =
        -J_inv * (e * wdot_B[i] + point.w_B.cross(e * point.w_B[i]));
  }
  S.block<3, 3>(0, idx(P::kWindX)) = vehicle.rotor_drag_per_s * point.R_WB.transpose();
  S.block<3, 3>(0, idx(P::kBiasX)).setIdentity();
  angular(P::kMomentCoefficient) = J_inv.col(2) * a.per_km.dot(omega_sq);
  // Motor lag: the rotor speeds delayed by d tau: dy/dtau = -(dy/dOmega^2) dOmega^2/dt.
  Eigen::Matrix<double, kNumIdentificationOutputs, 4> dy_domega_sq = Eigen::Matrix<double, 6, 4>::Zero();
  dy_domega_sq.row(2) = gain * a.per_kf.row(0);
  Eigen::Matrix<double, 3, 4> dtorque;
  dtorque.topRows<2>() = vehicle.mass_kg * gain * a.per_kf.bottomRows<2>();
  dtorque.row(2) = nominal[idx(P::kMomentCoefficient)] * a.per_km;
  dy_domega_sq.bottomRows<3>() = J_inv * dtorque;
  S.col(idx(P::kMotorTimeConstant)) = -dy_domega_sq * point.rotor_speed_sq_rate;
  return S;
}

std::vector<double> informationSampleTimes(double duration_s, double rate_hz) {
  const int n = std::max(1, static_cast<int>(std::round(duration_s * rate_hz)));
  std::vector<double> times(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) times[static_cast<std::size_t>(k)] = (k + 0.5) * duration_s / n;
  return times;
}

IdentificationMatrix fisherInformation(const PlannedTrajectory& trajectory, const Vehicle& vehicle,
                                       const InformationOptions& options) {
  if (!(options.rate_hz > 0.0) || !(options.specific_force_noise_m_s2 > 0.0) ||
      !(options.angular_acceleration_noise_rad_s2 > 0.0)) {
    throw std::invalid_argument("identification information: rate and noise levels must be positive");
  }
  IdentificationOutputs weight;
  weight.head<3>().setConstant(1.0 / (options.specific_force_noise_m_s2 * options.specific_force_noise_m_s2));
  weight.tail<3>().setConstant(
      1.0 / (options.angular_acceleration_noise_rad_s2 * options.angular_acceleration_noise_rad_s2));
  IdentificationMatrix F = IdentificationMatrix::Zero();
  for (double t : informationSampleTimes(trajectory.duration_s(), options.rate_hz)) {
    const IdentificationSensitivity S = identificationSensitivity(identificationPoint(trajectory, vehicle, t), vehicle);
    F.noalias() += S.transpose() * weight.asDiagonal() * S;
  }
  return F;
}

namespace {
/// I + P^1/2 F P^1/2.
IdentificationMatrix normalisedInformation(const IdentificationMatrix& F, const IdentificationVector& prior_sigma) {
  return IdentificationMatrix::Identity() + prior_sigma.asDiagonal() * F * prior_sigma.asDiagonal();
}
}  // namespace

double informationGain(const IdentificationMatrix& information, const IdentificationVector& prior_sigma) {
  const Eigen::LLT<IdentificationMatrix> llt(normalisedInformation(information, prior_sigma));
  if (llt.info() != Eigen::Success) throw std::runtime_error("identification information is not positive definite");
  return 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
}

IdentificationVector posteriorSigma(const IdentificationMatrix& information,
                                    const IdentificationVector& prior_sigma) {
  const IdentificationMatrix inverse = normalisedInformation(information, prior_sigma).inverse();
  return (prior_sigma.array() * inverse.diagonal().array().sqrt()).matrix();
}

}  // namespace flemc
