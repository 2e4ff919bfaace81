#include "flemc/identify/rotational_fit.hpp"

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

/// Per-rotor thrust [N] averaged over [t_k, t_k+1] for every k < n - 1: the rotor speed starts
/// at the sample's speed and follows the command in the motor-lag fit's shape with the fitted
/// up/down lag, as simulateRotorSpeeds() integrates it; three-point Gauss-Legendre in time on
/// each held piece of the command (a whole step when linear), where the speed is smooth (exact
/// for the thrust of a polynomial of degree 5 in t; the kinks sit on the piece boundaries).
/// Battery and airspeed at t_k.
std::vector<Vec4> intervalMeanRotorThrusts(const IdentificationData& d,
                                           const TranslationalFitResult& t, double mass_kg,
                                           const MotorLagFitResult& lag) {
  static const std::array<double, 3> kNodes{0.5 - 0.5 * 0.7745966692414834, 0.5,
                                            0.5 + 0.5 * 0.7745966692414834};  // sqrt(3/5)
  static const std::array<double, 3> kWeights{5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  const int pieces = std::max(lag.command_holds_per_step, 1);
  std::vector<Vec4> out(d.size() > 0 ? d.size() - 1 : 0, Vec4::Zero());
  for (std::size_t k = 0; k + 1 < d.size(); ++k) {
    const double h = d.t_s[k + 1] - d.t_s[k];
    const ThrustMap map = thrustMapAt(d, k, t, mass_kg);
    for (int r = 0; r < 4; ++r) {
      double mean = 0.0;
      for (int j = 0; j < pieces; ++j) {
        for (std::size_t q = 0; q < kNodes.size(); ++q) {
          const double s = (j + kNodes[q]) * h / pieces;
          const double speed = laggedRotorSpeed(d.rotor_input[k][r], d.rotor_command[k][r],
                                                d.rotor_command[k + 1][r], h, s, lag);
          mean += kWeights[q] / pieces * map(speed / t.constants.input_scale);  // normalised input
        }
      }
      out[k][r] = mean;
    }
  }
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
  Vec3 w0, w1, dw_mean;
  Vec4 thrust_mean;
  double inv_sigma;
  template <class T>
  bool operator()(const T* theta, T* r) const {
    const Eigen::Matrix<T, 3, 1> J(theta[kInertiaX], theta[kInertiaY], theta[kInertiaZ]);
    const Eigen::Matrix<T, 3, 1> tau = bodyTorque(*g, thrust_mean, theta[kMomentConstant]);
    const Eigen::Matrix<T, 3, 1> gyro =
        T(0.5) * (w0.cast<T>().cross(J.cwiseProduct(w0.cast<T>())) +
                  w1.cast<T>().cross(J.cwiseProduct(w1.cast<T>())));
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

  // Gyro bias from attitude increments: log(R_k^T R_k+N) = sum (w - b) h to first order.
  if (o.gyro_bias && data.has.attitude) {
    Vec3 sum = Vec3::Zero();
    double time = 0.0;
    std::vector<Vec3> per_window;
    const auto segments = airborneSegments(data, 3);
    for (const auto& s : segments) {
      std::size_t b = s[0];
      while (b + 1 < s[1]) {
        std::size_t e = b;
        Vec3 integral = Vec3::Zero();
        while (e + 1 < s[1] && data.t_s[e] - data.t_s[b] < o.gyro_bias_window_s) {
          integral += 0.5 * (data.w_B[e] + data.w_B[e + 1]) * (data.t_s[e + 1] - data.t_s[e]);
          ++e;
        }
        const double span = data.t_s[e] - data.t_s[b];
        if (span <= 0.0) break;
        const Eigen::AngleAxisd delta(data.q_WB[b].conjugate() * data.q_WB[e]);
        const Vec3 measured = delta.angle() * delta.axis();
        sum += integral - measured;
        time += span;
        per_window.push_back((integral - measured) / span);
        b = e;
      }
    }
    if (time > 0.0 && per_window.size() > 2) {
      res.gyro_bias_radps = sum / time;
      Vec3 var = Vec3::Zero();
      for (const Vec3& w : per_window) var += (w - res.gyro_bias_radps).cwiseAbs2();
      const double n = static_cast<double>(per_window.size());
      res.gyro_bias_std_radps = (var / (n - 1.0) / n).cwiseSqrt();
      res.gyro_bias_fitted = true;
    }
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
          new IntervalResidual{&g, data.w_B[k] - res.gyro_bias_radps,
                               data.w_B[k + 1] - res.gyro_bias_radps,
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
