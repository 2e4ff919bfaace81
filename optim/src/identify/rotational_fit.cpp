#include "flemc/identify/rotational_fit.hpp"

#include "flemc/identify/gyro_bias.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <ceres/ceres.h>

namespace flemc {
namespace {

constexpr std::array<const char*, kNumRotationParams> kNames{
    "inertia_xx_kgm2", "inertia_yy_kgm2", "inertia_zz_kgm2", "moment_constant_m"};

/// The translational fit's per-rotor thrust map at one sample's battery voltage and airspeed:
/// thrust [N] of a normalised rotor input u = input / input_scale.
struct ThrustMap {
  const double* th = nullptr;
  double factor = 0.0;  ///< mass * battery scaling * axial-inflow loss
  double operator()(double u) const {
    return factor * (th[kThrustC0] + u * (th[kThrustC1] + u * (th[kThrustC2] + u * th[kThrustC3])));
  }
};

ThrustMap thrustMapAt(const IdentificationData& d, std::size_t i, const TranslationalFitResult& t,
                      double mass_kg) {
  const double* th = t.theta.data();
  const double V = d.has.battery ? d.battery_V[i] : t.constants.battery_ref_V;
  const Vec3 v_B = d.q_WB[i].toRotationMatrix().transpose() *
                   (d.v_W[i] - Vec3(th[kWindX], th[kWindY], th[kWindZ]));
  const double battery = 1.0 + th[kBatteryGain] * (V - t.constants.battery_ref_V);
  const double inflow = 1.0 - th[kAxialLoss] * std::abs(v_B.z());
  return ThrustMap{th, mass_kg * battery * inflow};
}

/// Per-rotor thrust [N] at every sample from the translational fit's map.
std::vector<Vec4> rotorThrusts(const IdentificationData& d, const TranslationalFitResult& t,
                               double mass_kg) {
  const std::vector<Vec4> x =
      laggedInputs(d, t.constants.input_scale, t.constants.lag_in_thrust_path ? t.theta[kMotorTau] : 0.0);
  std::vector<Vec4> out(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    const ThrustMap map = thrustMapAt(d, i, t, mass_kg);
    for (int r = 0; r < 4; ++r) out[i][r] = map(x[i][r]);
  }
  return out;
}

/// Three-point Gauss-Legendre on [0, 1]: exact for polynomials of degree 5.
constexpr std::array<double, 3> kNodes{0.5 - 0.5 * 0.7745966692414834, 0.5,
                                       0.5 + 0.5 * 0.7745966692414834};  // sqrt(3/5)
constexpr std::array<double, 3> kWeights{5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

/// Per-rotor thrust [N] averaged over [t_k, t_k+1] for every k < n - 1: the rotor speed starts
/// at the sample's speed and follows the command in the motor-lag fit's shape with the fitted
/// up/down lag, plus a linear share of what that misses at the next sample's speed (so the
/// path meets both); three-point Gauss-Legendre in time on each held piece of the command (a
/// whole step when linear), where the speed is smooth (exact for the thrust of a polynomial of
/// degree 5 in t; the kinks sit on the piece boundaries). Battery and airspeed at t_k.
std::vector<Vec4> intervalMeanRotorThrusts(const IdentificationData& d,
                                           const TranslationalFitResult& t, double mass_kg,
                                           const MotorLagFitResult& lag) {
  const int pieces = std::max(lag.command_holds_per_step, 1);
  std::vector<Vec4> out(d.size() > 0 ? d.size() - 1 : 0, Vec4::Zero());
  for (std::size_t k = 0; k + 1 < d.size(); ++k) {
    const double h = d.t_s[k + 1] - d.t_s[k];
    const ThrustMap map = thrustMapAt(d, k, t, mass_kg);
    for (int r = 0; r < 4; ++r) {
      double mean = 0.0;
      // The lag from speed k misses speed k+1 by what the command shape got wrong: spread the
      // miss linearly over the step, so the path meets both (smoothed) speeds.
      const double end_miss =
          d.rotor_input[k + 1][r] - laggedRotorStep(d.rotor_input[k][r], d.rotor_command[k][r], d.rotor_command[k + 1][r], h, lag).speed;
      for (int j = 0; j < pieces; ++j) {
        for (std::size_t q = 0; q < kNodes.size(); ++q) {
          const double s = (j + kNodes[q]) * h / pieces;
          const double speed = laggedRotorSpeed(d.rotor_input[k][r], d.rotor_command[k][r],
                                                d.rotor_command[k + 1][r], h, s, lag) + end_miss * s / h;
          mean += kWeights[q] / pieces * map(speed / t.constants.input_scale);  // normalised input
        }
      }
      out[k][r] = mean;
    }
  }
  return out;
}

/// Body rate [rad/s] (bias removed) at the Gauss nodes of [t_k, t_k+1], along the cubic of
/// bodyRateBetween. The gyroscopic term w x (J w) averaged over an interval from its two ends
/// (the trapezoid) is off by h^2/12 of its second derivative: at a 100 Hz log of 5 Hz attitude
/// chirps that moved J_zz by a tenth of a percent.
std::array<Vec3, 3> ratesAtNodes(const IdentificationData& d, std::size_t k, const Vec3& bias) {
  std::array<Vec3, 3> out;
  for (std::size_t q = 0; q < kNodes.size(); ++q) out[q] = bodyRateBetween(d, k, kNodes[q]) - bias;
  return out;
}

struct Geometry {
  std::array<Vec3, 4> p;
  std::array<double, 4> spin;
};

Geometry geometryOf(const Vehicle& v) {
  Geometry g;
  for (int i = 0; i < 4; ++i) {
    g.p[static_cast<std::size_t>(i)] = v.rotors[static_cast<std::size_t>(i)].position_B;
    g.spin[static_cast<std::size_t>(i)] = static_cast<double>(static_cast<int>(v.rotors[static_cast<std::size_t>(i)].spin));
  }
  return g;
}

template <class T>
Eigen::Matrix<T, 3, 1> bodyTorque(const Geometry& g, const Vec4& thrust, const T& kappa) {
  Eigen::Matrix<T, 3, 1> tau = Eigen::Matrix<T, 3, 1>::Zero();
  for (std::size_t i = 0; i < 4; ++i) {
    tau[0] += T(g.p[i].y() * thrust[static_cast<Eigen::Index>(i)]);
    tau[1] += T(-g.p[i].x() * thrust[static_cast<Eigen::Index>(i)]);
    tau[2] += -g.spin[i] * kappa * thrust[static_cast<Eigen::Index>(i)];
  }
  return tau;
}

struct AngularAccelerationResidual {
  const Geometry* g;
  Vec3 w, dw;
  Vec4 thrust;
  double inv_sigma;
  template <class T>
  bool operator()(const T* theta, T* r) const {
    const Eigen::Matrix<T, 3, 1> J(theta[kInertiaX], theta[kInertiaY], theta[kInertiaZ]);
    const Eigen::Matrix<T, 3, 1> tau = bodyTorque(*g, thrust, theta[kMomentConstant]);
    const Eigen::Matrix<T, 3, 1> Jw = J.cwiseProduct(w.cast<T>());
    const Eigen::Matrix<T, 3, 1> gyro = w.cast<T>().cross(Jw);
    for (int a = 0; a < 3; ++a) r[a] = ((tau[a] - gyro[a]) / J[a] - dw[a]) * inv_sigma;
    return true;
  }
};

/// The same balance averaged over one sample interval: (w1 - w0) / h against the
/// interval-mean torque, the gyroscopic term by the trapezoid rule.
struct IntervalResidual {
  const Geometry* g;
  std::array<Vec3, 3> w_nodes;  ///< body rate at the interval's Gauss nodes
  Vec3 dw_mean;
  Vec4 thrust_mean;
  double inv_sigma;
  template <class T>
  bool operator()(const T* theta, T* r) const {
    const Eigen::Matrix<T, 3, 1> J(theta[kInertiaX], theta[kInertiaY], theta[kInertiaZ]);
    const Eigen::Matrix<T, 3, 1> tau = bodyTorque(*g, thrust_mean, theta[kMomentConstant]);
    Eigen::Matrix<T, 3, 1> gyro = Eigen::Matrix<T, 3, 1>::Zero();
    for (std::size_t q = 0; q < kNodes.size(); ++q) {
      const Eigen::Matrix<T, 3, 1> w = w_nodes[q].cast<T>();
      gyro += T(kWeights[q]) * w.cross(J.cwiseProduct(w));
    }
    for (int a = 0; a < 3; ++a) r[a] = ((tau[a] - gyro[a]) / J[a] - dw_mean[a]) * inv_sigma;
    return true;
  }
};

}  // namespace

void RotationalFitOptions::validate() const {
  if (!(angular_acceleration_noise_radps2 > 0.0)) {
    throw std::invalid_argument("identify: angular_acceleration_noise must be > 0");
  }
  if (!(gyro_bias_window_s > 0.0)) throw std::invalid_argument("identify: gyro_bias_window_s must be > 0");
  if (max_iterations < 1) throw std::invalid_argument("identify: max_iterations must be >= 1");
  uncertainty.validate();
}

std::vector<Vec3> angularAcceleration(const IdentificationData& d) {
  if (d.has.angular_acceleration_B) return d.dw_B;
  std::vector<Vec3> out(d.size(), Vec3::Zero());
  for (std::size_t i = 1; i + 1 < d.size(); ++i) {
    out[i] = (d.w_B[i + 1] - d.w_B[i - 1]) / (d.t_s[i + 1] - d.t_s[i - 1]);
  }
  if (d.size() > 1) {
    out.front() = out[1];
    out.back() = out[d.size() - 2];
  }
  return out;
}

RotationalFitResult fitRotational(const IdentificationData& data, const TranslationalFitResult& thrust,
                                  const Vehicle& prior, double mass_kg,
                                  const RotationalFitOptions& o) {
  o.validate();
  if (!data.has.body_rate) throw std::invalid_argument("identify: rotational fit needs body rates");
  RotationalFitResult res;
  res.mass_kg = mass_kg;
  const Geometry g = geometryOf(prior);
  const std::vector<Vec4> T = rotorThrusts(data, thrust, mass_kg);
  const std::vector<Vec3> dw = angularAcceleration(data);

  if (o.gyro_bias && data.has.attitude) {
    const GyroBiasEstimate b = estimateGyroBias(data, o.gyro_bias_window_s);
    res.gyro_bias_fitted = b.fitted;
    res.gyro_bias_radps = b.bias_radps;
    res.gyro_bias_std_radps = b.std_radps;
  }

  auto& th = res.theta;
  th = {prior.inertia_kgm2(0, 0) * mass_kg / prior.mass_kg, prior.inertia_kgm2(1, 1) * mass_kg / prior.mass_kg,
        prior.inertia_kgm2(2, 2) * mass_kg / prior.mass_kg,
        prior.drag_torque_coefficient / prior.thrust_coefficient};
  if (o.prior_moment_constant_m) {
    th[kMomentConstant] = *o.prior_moment_constant_m;
  } else if (data.rotor_input_kind == RotorInputKind::kRotorSpeed && thrust.thrustCoefficientPerMass() > 0.0) {
    // Yaw torque is the prior's k_m Omega^2: kappa relative to the identified k_f.
    th[kMomentConstant] = prior.drag_torque_coefficient / (thrust.thrustCoefficientPerMass() * mass_kg);
  }
  res.fitted = {true, true, o.fit_inertia_z, o.fit_moment_constant};
  ceres::Problem problem;
  problem.AddParameterBlock(th.data(), kNumRotationParams);
  std::size_t count = 0;
  const double inv_sigma = 1.0 / o.angular_acceleration_noise_radps2;
  const bool intervals = o.rotor_lag && data.has.rotor_command &&
                         data.rotor_input_kind == RotorInputKind::kRotorSpeed &&
                         !data.has.angular_acceleration_B;
  if (intervals) {
    const std::vector<Vec4> T_mean = intervalMeanRotorThrusts(data, thrust, mass_kg, *o.rotor_lag);
    for (std::size_t k = 0; k + 1 < data.size(); ++k) {
      if (!data.airborne[k] || !data.airborne[k + 1]) continue;
      const double h = data.t_s[k + 1] - data.t_s[k];
      auto* cost = new ceres::AutoDiffCostFunction<IntervalResidual, 3, kNumRotationParams>(
          new IntervalResidual{&g, ratesAtNodes(data, k, res.gyro_bias_radps),
                               (data.w_B[k + 1] - data.w_B[k]) / h, T_mean[k], inv_sigma});
      problem.AddResidualBlock(cost, new ceres::HuberLoss(3.0), th.data());
      ++count;
    }
  } else {
    for (std::size_t i = 0; i < data.size(); ++i) {
      if (!data.airborne[i]) continue;
      auto* cost = new ceres::AutoDiffCostFunction<AngularAccelerationResidual, 3, kNumRotationParams>(
          new AngularAccelerationResidual{&g, data.w_B[i] - res.gyro_bias_radps, dw[i], T[i],
                                          inv_sigma});
      problem.AddResidualBlock(cost, new ceres::HuberLoss(3.0), th.data());
      ++count;
    }
  }
  if (count < 10) throw std::invalid_argument("identify: fewer than 10 airborne samples for the rotational fit");
  std::vector<int> constant;
  for (int i = 0; i < kNumRotationParams; ++i) {
    if (!res.fitted[static_cast<std::size_t>(i)]) constant.push_back(i);
  }
  if (!constant.empty()) problem.SetManifold(th.data(), new ceres::SubsetManifold(kNumRotationParams, constant));
  for (int i = 0; i < 3; ++i) problem.SetParameterLowerBound(th.data(), i, 1e-12);
  problem.SetParameterLowerBound(th.data(), kMomentConstant, 0.0);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  res.ceres_report = summary.BriefReport();
  if (!summary.IsSolutionUsable()) res.warnings.push_back("Ceres (rotational): " + summary.message);
  std::vector<std::string> names(kNames.begin(), kNames.end());
  std::vector<bool> fixed(kNumRotationParams);
  for (int i = 0; i < kNumRotationParams; ++i) fixed[static_cast<std::size_t>(i)] = !res.fitted[static_cast<std::size_t>(i)];
  res.uncertainty = analyseUncertainty(problem, th.data(), names, fixed, o.uncertainty);
  return res;
}

std::vector<Vec3> predictAngularAcceleration(const IdentificationData& data,
                                             const TranslationalFitResult& thrust,
                                             const Vehicle& prior, const RotationalFitResult& fit) {
  const Geometry g = geometryOf(prior);
  const std::vector<Vec4> T = rotorThrusts(data, thrust, fit.mass_kg);
  std::vector<Vec3> out(data.size());
  const Vec3 J(fit.theta[kInertiaX], fit.theta[kInertiaY], fit.theta[kInertiaZ]);
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Vec3 w = data.w_B[i] - fit.gyro_bias_radps;
    const Vec3 tau = bodyTorque(g, T[i], fit.theta[kMomentConstant]);
    out[i] = (tau - w.cross(J.cwiseProduct(w))).cwiseQuotient(J);
  }
  return out;
}

}  // namespace flemc
