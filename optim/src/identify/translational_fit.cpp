#include "flemc/identify/translational_fit.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>

#include <ceres/ceres.h>

namespace flemc {
namespace {

constexpr std::array<const char*, kNumTranslationParams> kNames{
    "thrust_c0_mps2", "thrust_c1_mps2", "thrust_c2_mps2", "thrust_c3_mps2",
    "battery_gain_per_V", "axial_thrust_loss_s_per_m", "drag_x_per_s", "drag_y_per_s",
    "drag_z_per_s", "accel_bias_x_mps2", "accel_bias_y_mps2", "accel_bias_z_mps2",
    "wind_x_mps", "wind_y_mps", "wind_z_mps", "motor_time_constant_s"};

/// Bounds that keep the fit physical [units of each parameter].
constexpr double kMaxDragPerS = 5.0;
constexpr double kMaxAxialLossSPerM = 0.2;
constexpr double kMaxBatteryGainPerV = 1.0;
constexpr double kMaxAccelBiasMps2 = 2.0;
constexpr double kMaxWindMps = 30.0;
/// A step longer than this multiple of the median step ends a fit segment.
constexpr double kSegmentGapFactor = 3.0;
/// Golden-section iterations for the motor time constant (range shrinks by 0.618 each).
/// Relative distance to a bound under which a parameter counts as sitting on it.
constexpr double kAtBoundTolerance = 1e-6;
constexpr int kTauSearchIterations = 11;
/// About this many samples are used per inner solve of the tau search.
constexpr std::size_t kTauSearchSamples = 1500;
/// Relative cost change that ends an inner solve of the tau search.
constexpr double kSearchFunctionTolerance = 1e-7;

/// Exact first-order lag over one step of length h for an input linear from u0 to u1.
template <class T>
T lagStep(const T& x0, double u0, double u1, double h, const T& tau) {
  using std::exp;
  const T e = exp(-h / tau);
  const double slope = (u1 - u0) / h;
  return u1 - slope * tau + (x0 - u0 + slope * tau) * e;
}

/// Robust loss applied per residual component: r -> r sqrt(rho(r^2) / r^2), so that a sum of
/// squares of the returned values equals the robust cost (Ceres applies its losses per block,
/// which for a whole window would down-weight the window instead of the outlier).
template <class T>
T robustify(const T& r, RobustLoss loss, double knee) {
  using std::log;
  using std::sqrt;
  const T s = r * r;
  const double k2 = knee * knee;
  switch (loss) {
    case RobustLoss::kHuber:
      if (s <= T(k2)) return r;
      return r * sqrt((2.0 * knee * sqrt(s) - k2) / s);
    case RobustLoss::kCauchy: {
      const T z = s / k2;
      if (z < T(1e-8)) return r * (1.0 - 0.25 * z);
      return r * sqrt(log(1.0 + z) / z);
    }
    case RobustLoss::kNone:
      break;
  }
  return r;
}

/// Per-sample arrays the fits read (shared, immutable during a solve).
struct Prepared {
  std::vector<Mat3> R;      ///< R_WB at samples
  std::vector<Mat3> R_mid;  ///< R_WB at step midpoints (slerp)
  std::vector<Vec4> u;      ///< normalised rotor input (command or speed)
  std::vector<Vec4> u_mid;  ///< normalised rotor input at step midpoints (see the constants)
  std::vector<double> V;    ///< battery voltage
  std::vector<double> h;    ///< step to the next sample [s]
  std::vector<Vec3> v;      ///< measured velocity
  std::vector<Vec3> f;      ///< measured specific force in the fit frame
  std::vector<std::array<std::size_t, 2>> segments;
  TranslationModelConstants c;
  SpecificForceSource source = SpecificForceSource::kBody;
  std::array<bool, 3> axes{true, true, true};
  RobustLoss loss = RobustLoss::kNone;
  double knee = 3.0;
  template <class T>
  T robust(const T& r) const { return robustify(r, loss, knee); }
};

Prepared prepare(const IdentificationData& d, const TranslationModelConstants& c,
                 SpecificForceSource source, const std::array<bool, 3>& axes) {
  Prepared p;
  const std::size_t n = d.size();
  p.c = c;
  p.source = source;
  p.axes = axes;
  p.R.resize(n);
  p.R_mid.resize(n);
  p.u.resize(n);
  p.V.resize(n);
  p.h.resize(n);
  p.v = d.v_W;
  p.f = source == SpecificForceSource::kWorld ? d.f_W : d.f_B;
  for (std::size_t i = 0; i < n; ++i) {
    p.R[i] = d.q_WB[i].toRotationMatrix();
    p.R_mid[i] = i + 1 < n ? d.q_WB[i].slerp(0.5, d.q_WB[i + 1]).toRotationMatrix() : p.R[i];
    p.u[i] = d.rotor_input[i] / c.input_scale;
    p.V[i] = d.has.battery ? d.battery_V[i] : c.battery_ref_V;
    p.h[i] = i + 1 < n ? d.t_s[i + 1] - d.t_s[i] : 0.0;
  }
  std::vector<double> steps(p.h.begin(), p.h.end() - (n > 0 ? 1 : 0));
  double median_h = 0.0;
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2),
                     steps.end());
    median_h = steps[steps.size() / 2];
  }
  IdentificationData mask_only;
  mask_only.airborne = d.airborne;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (p.h[i] > kSegmentGapFactor * median_h) mask_only.airborne[i] = 0;
  }
  mask_only.t_s = d.t_s;
  p.segments = airborneSegments(mask_only, 2);
  p.u_mid.assign(n, Vec4::Zero());
  const bool lagged_speeds = !c.lag_in_thrust_path && c.rotor_lag_tau_up_s > 0.0 &&
                             c.rotor_lag_tau_down_s > 0.0 && d.has.rotor_command;
  MotorLagFitResult lag;
  lag.tau_up_s = c.rotor_lag_tau_up_s;
  lag.tau_down_s = c.rotor_lag_tau_down_s;
  lag.command_holds_per_step = c.rotor_command_holds_per_step;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    for (int i = 0; i < 4; ++i) {
      p.u_mid[k][i] = lagged_speeds ? laggedRotorSpeed(d.rotor_input[k][i], d.rotor_command[k][i],
                                                       d.rotor_command[k + 1][i], p.h[k],
                                                       0.5 * p.h[k], lag) /
                                          c.input_scale
                                    : 0.5 * (p.u[k][i] + p.u[k + 1][i]);
    }
  }
  return p;
}

/// Equation error at one sample with fixed lagged inputs.
struct SpecificForceResidual {
  const Prepared* p;
  std::size_t i;
  Vec4 x;
  double inv_sigma;
  template <class T>
  bool operator()(const T* theta, T* r) const {
    const Vec3T<T> fB = specificForceB(theta, p->R[i], Vec3T<T>(p->v[i].template cast<T>()),
                                       Vec4T<T>(x.cast<T>()), p->V[i], p->c);
    const Vec3T<T> pred = (p->source == SpecificForceSource::kWorld
                               ? rotateToWorld(p->R[i], fB)
                               : fB) +
                          accelBias(theta);
    for (int a = 0; a < 3; ++a) r[a] = p->axes[a] ? p->robust(T((pred[a] - p->f[i][a]) * inv_sigma)) : T(0.0);
    return true;
  }
};

/// One multiple-shooting window [begin, end), integrated to `end` (continuity) when
/// `has_next`, warm-up of the lag states from `warm`.
struct WindowResidual {
  const Prepared* p;
  std::size_t warm, begin, end;
  bool has_next;
  bool lag;
  double inv_sigma_v, inv_sigma_f, inv_sigma_c;
  int numResiduals() const { return static_cast<int>(6 * (end - begin) + 3); }

  template <class T>
  Vec3T<T> accel(const T* theta, const Mat3& R, const Vec3T<T>& v, const Vec4T<T>& x,
                 double V) const {
    Vec3T<T> a = rotateToWorld(R, specificForceB(theta, R, v, x, V, p->c));
    a.z() -= kGravity;
    return a;
  }

  template <class T>
  bool operator()(const T* theta, const T* v_begin, const T* next, T* r) const {
    const T tau = theta[kMotorTau];
    Vec4T<T> x = p->u[warm].cast<T>();
    for (std::size_t k = warm; k < begin; ++k) {
      for (int i = 0; i < 4; ++i) {
        x[i] = lag ? lagStep(x[i], p->u[k][i], p->u[k + 1][i], p->h[k], tau) : T(p->u[k + 1][i]);
      }
    }
    if (!lag) x = p->u[begin].cast<T>();
    Vec3T<T> v(v_begin[0], v_begin[1], v_begin[2]);
    const std::size_t last = has_next ? end : end - 1;
    int out = 0;
    for (std::size_t k = begin;; ++k) {
      if (k < end) {
        const Vec3T<T> fB = specificForceB(theta, p->R[k], v, x, p->V[k], p->c);
        const Vec3T<T> pred = (p->source == SpecificForceSource::kWorld
                                   ? rotateToWorld(p->R[k], fB)
                                   : fB) +
                              accelBias(theta);
        for (int a = 0; a < 3; ++a) {
          r[out++] = p->axes[a] ? p->robust(T((v[a] - p->v[k][a]) * inv_sigma_v)) : T(0.0);
          r[out++] = p->axes[a] ? p->robust(T((pred[a] - p->f[k][a]) * inv_sigma_f)) : T(0.0);
        }
      }
      if (k == last) break;
      // RK4 on v; lag states exact at the stage times.
      const double h = p->h[k];
      Vec4T<T> x_mid, x_end;
      for (int i = 0; i < 4; ++i) {
        const double u_mid = 0.5 * (p->u[k][i] + p->u[k + 1][i]);  // command, lag in the path
        x_mid[i] = lag ? lagStep(x[i], p->u[k][i], u_mid, 0.5 * h, tau) : T(p->u_mid[k][i]);
        x_end[i] = lag ? lagStep(x[i], p->u[k][i], p->u[k + 1][i], h, tau) : T(p->u[k + 1][i]);
      }
      const double V_mid = 0.5 * (p->V[k] + p->V[k + 1]);
      const Vec3T<T> k1 = accel(theta, p->R[k], v, x, p->V[k]);
      const Vec3T<T> k2 = accel(theta, p->R_mid[k], Vec3T<T>(v + 0.5 * h * k1), x_mid, V_mid);
      const Vec3T<T> k3 = accel(theta, p->R_mid[k], Vec3T<T>(v + 0.5 * h * k2), x_mid, V_mid);
      const Vec3T<T> k4 = accel(theta, p->R[k + 1], Vec3T<T>(v + h * k3), x_end, p->V[k + 1]);
      v += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      x = x_end;
    }
    for (int a = 0; a < 3; ++a) r[out++] = has_next ?  p->axes[a] ? T((v[a] - next[a]) * inv_sigma_c) : T(0.0) : T(0.0);
    return true;
  }
};

void applyBounds(ceres::Problem& problem, double* theta, const std::array<bool, kNumTranslationParams>& fitted,
                 const TranslationalFitOptions& o) {
  auto bound = [&](int i, double lo, double hi) {
    if (!fitted[static_cast<std::size_t>(i)]) return;
    problem.SetParameterLowerBound(theta, i, lo);
    problem.SetParameterUpperBound(theta, i, hi);
  };
  for (int a = 0; a < 3; ++a) {
    bound(kDragX + a, 0.0, kMaxDragPerS);
    bound(kAccelBiasX + a, -kMaxAccelBiasMps2, kMaxAccelBiasMps2);
    bound(kWindX + a, -kMaxWindMps, kMaxWindMps);
  }
  bound(kAxialLoss, 0.0, kMaxAxialLossSPerM);
  bound(kBatteryGain, -kMaxBatteryGainPerV, kMaxBatteryGainPerV);
  bound(kMotorTau, o.motor_tau_min_s, o.motor_tau_max_s);
}

/// Clamps free parameters into the bounds of applyBounds().
void clampToBounds(std::array<double, kNumTranslationParams>& th,
                   const std::array<bool, kNumTranslationParams>& fitted,
                   const TranslationalFitOptions& o) {
  ceres::Problem probe;
  probe.AddParameterBlock(th.data(), kNumTranslationParams);
  applyBounds(probe, th.data(), fitted, o);
  for (int i = 0; i < kNumTranslationParams; ++i) {
    th[static_cast<std::size_t>(i)] =
        std::clamp(th[static_cast<std::size_t>(i)], probe.GetParameterLowerBound(th.data(), i),
                   probe.GetParameterUpperBound(th.data(), i));
  }
}

void setSubset(ceres::Problem& problem, double* theta,
               const std::array<bool, kNumTranslationParams>& free) {
  std::vector<int> constant;
  for (int i = 0; i < kNumTranslationParams; ++i) {
    if (!free[static_cast<std::size_t>(i)]) constant.push_back(i);
  }
  if (static_cast<int>(constant.size()) == kNumTranslationParams) {
    problem.SetParameterBlockConstant(theta);
  } else if (!constant.empty()) {
    problem.SetManifold(theta, new ceres::SubsetManifold(kNumTranslationParams, constant));
  }
}

ceres::Solver::Options solverOptions(int max_iterations) {
  ceres::Solver::Options s;
  s.linear_solver_type = ceres::DENSE_QR;
  s.max_num_iterations = max_iterations;
  s.function_tolerance = 1e-10;
  s.parameter_tolerance = 1e-10;
  s.num_threads = 1;
  return s;
}

std::vector<Vec4> laggedNormalised(const Prepared& p, double tau) {
  const std::size_t n = p.u.size();
  std::vector<Vec4> x(n);
  if (n == 0) return x;
  x[0] = p.u[0];
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (tau <= 0.0 || p.h[k] <= 0.0) {
      x[k + 1] = p.u[k + 1];
      continue;
    }
    for (int i = 0; i < 4; ++i) x[k + 1][i] = lagStep(x[k][i], p.u[k][i], p.u[k + 1][i], p.h[k], tau);
  }
  // Restart at segment starts (the lag state is unknown after a gap).
  for (const auto& s : p.segments) x[s[0]] = p.u[s[0]];
  return x;
}

/// One multiple-shooting window [begin, end) with its lag warm-up start; `has_next` when the
/// next window starts at `end` (a continuity defect ties them).
struct ShootingWindow {
  std::size_t warm, begin, end;
  bool has_next;
};

/// The log's airborne segments cut into windows of about o.window_s.
std::vector<ShootingWindow> shootingWindows(const Prepared& p, const std::vector<double>& t,
                                            const TranslationalFitOptions& o) {
  std::vector<std::array<std::size_t, 2>> windows;
  for (const auto& s : p.segments) {
    std::size_t b = s[0];
    while (b + 1 < s[1]) {
      std::size_t e = b;
      const double t_end = t[b] + o.window_s;
      while (e < s[1] && t[e] < t_end) ++e;
      if (s[1] - e < 2) e = s[1];  // do not leave a one-sample tail
      windows.push_back({b, e});
      b = e;
    }
  }
  std::vector<ShootingWindow> out;
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const std::size_t b = windows[w][0], e = windows[w][1];
    const bool has_next = w + 1 < windows.size() && windows[w + 1][0] == e;
    std::size_t warm = b;
    // Warm up inside the same segment only.
    std::size_t seg_begin = b;
    for (const auto& s : p.segments) {
      if (b >= s[0] && b < s[1]) seg_begin = s[0];
    }
    while (warm > seg_begin && t[b] - t[warm - 1] <= o.lag_warmup_s) --warm;
    out.push_back({warm, b, e, has_next});
  }
  return out;
}

struct EquationErrorOutcome {
  double cost = 0.0;
  int iterations = 0;
  std::string report;
};

/// Solves the equation-error problem for a fixed tau (theta updated in place).
EquationErrorOutcome solveEquationError(const Prepared& p, double tau, double* theta,
                                        const std::array<bool, kNumTranslationParams>& fitted,
                                        const TranslationalFitOptions& o, std::size_t stride,
                                        bool search) {
  // The search only ranks tau values: a looser tolerance suffices there.
  const std::vector<Vec4> x = laggedNormalised(p, p.c.lag_in_thrust_path ? tau : 0.0);
  ceres::Problem::Options popt;
  ceres::Problem problem(popt);
  problem.AddParameterBlock(theta, kNumTranslationParams);
  for (const auto& s : p.segments) {
    for (std::size_t i = s[0]; i < s[1]; i += stride) {
      auto* cost = new ceres::AutoDiffCostFunction<SpecificForceResidual, 3, kNumTranslationParams>(
          new SpecificForceResidual{&p, i, x[i], 1.0 / o.specific_force_noise_mps2});
      problem.AddResidualBlock(cost, nullptr, theta);
    }
  }
  std::array<bool, kNumTranslationParams> free = fitted;
  free[kMotorTau] = false;
  setSubset(problem, theta, free);
  // No bounds here: projected steps stall Levenberg-Marquardt on this nearly linear problem;
  // the result is clamped into the bounds before the bounded final stage.
  ceres::Solver::Options so = solverOptions(o.max_iterations);
  if (search) so.function_tolerance = kSearchFunctionTolerance;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  return {summary.final_cost, static_cast<int>(summary.iterations.size()), summary.BriefReport()};
}

constexpr int kNumPerFlight = static_cast<int>(kPerFlightTranslationParams.size());
/// A flight's block: its entries of the layout, then its thrust scale (kThrustScaleName).
constexpr int kThrustScaleEntry = kNumPerFlight;
constexpr int kFlightBlock = kNumPerFlight + 1;
/// A flight's thrust differs from flight 1's by less than this factor (a physical bound).
constexpr double kMaxFlightThrustScale = 2.0;

/// The full parameter vector of one flight: the shared block with the flight's own entries,
/// the thrust map scaled by the flight's thrust scale.
template <class T>
std::array<T, kNumTranslationParams> flightTheta(const T* shared, const T* flight) {
  std::array<T, kNumTranslationParams> th;
  for (int i = 0; i < kNumTranslationParams; ++i) th[static_cast<std::size_t>(i)] = shared[i];
  for (int j = 0; j < kNumPerFlight; ++j) {
    th[static_cast<std::size_t>(kPerFlightTranslationParams[static_cast<std::size_t>(j)])] = flight[j];
  }
  for (int k = kThrustC0; k <= kThrustC3; ++k) th[static_cast<std::size_t>(k)] *= flight[kThrustScaleEntry];
  return th;
}

/// A window of one flight in a joint fit: the flight's parameters from two blocks.
struct FlightWindowResidual {
  WindowResidual window;
  template <class T>
  bool operator()(const T* shared, const T* flight, const T* v_begin, const T* next, T* r) const {
    const auto th = flightTheta(shared, flight);
    return window(th.data(), v_begin, next, r);
  }
};

/// An equation-error sample of one flight in a joint fit.
struct FlightSpecificForceResidual {
  SpecificForceResidual sample;
  template <class T>
  bool operator()(const T* shared, const T* flight, T* r) const {
    const auto th = flightTheta(shared, flight);
    return sample(th.data(), r);
  }
};

}  // namespace

std::string_view translationParamName(int index) {
  return kNames.at(static_cast<std::size_t>(index));
}

void TranslationalFitOptions::validate() const {
  auto positive = [](double v, const char* what) {
    if (!(v > 0.0)) throw std::invalid_argument(std::string("identify: ") + what + " must be > 0");
  };
  positive(motor_tau_min_s, "motor_tau_min_s");
  if (!(motor_tau_max_s > motor_tau_min_s)) {
    throw std::invalid_argument("identify: motor_tau_max_s must be > motor_tau_min_s");
  }
  if (!(motor_tau_initial_s >= 0.0)) {
    throw std::invalid_argument("identify: motor_tau_initial_s must be >= 0");
  }
  positive(window_s, "window_s");
  if (!(lag_warmup_s >= 0.0)) throw std::invalid_argument("identify: lag_warmup_s must be >= 0");
  positive(velocity_noise_mps, "velocity_noise_mps");
  positive(specific_force_noise_mps2, "specific_force_noise_mps2");
  positive(continuity_noise_mps, "continuity_noise_mps");
  positive(loss_scale, "loss_scale");
  if (max_iterations < 1) throw std::invalid_argument("identify: max_iterations must be >= 1");
  if (std::none_of(thrust_terms.begin(), thrust_terms.end(), [](bool b) { return b; })) {
    throw std::invalid_argument("identify: thrust_terms must enable at least one coefficient");
  }
  if (std::none_of(specific_force_axes.begin(), specific_force_axes.end(), [](bool b) { return b; })) {
    throw std::invalid_argument("identify: specific_force_axes must enable at least one axis");
  }
  uncertainty.validate();
}

double TranslationalFitResult::thrustCoefficientPerMass() const {
  return theta[kThrustC2] / (constants.input_scale * constants.input_scale);
}

std::vector<Vec4> laggedInputs(const IdentificationData& data, double input_scale, double tau_s) {
  TranslationModelConstants c;
  c.input_scale = input_scale;
  const Prepared p = prepare(data, c, SpecificForceSource::kNone, {true, true, true});
  return laggedNormalised(p, tau_s);
}

TranslationalFitResult fitTranslational(const IdentificationData& data,
                                        const TranslationalFitOptions& o) {
  o.validate();
  TranslationalFitResult res;
  if (!data.has.attitude) throw std::invalid_argument("identify: translational fit needs attitude");
  if (!data.has.rotor_input) {
    throw std::invalid_argument("identify: translational fit needs rotor speeds or commands");
  }
  res.source = data.has.specific_force_B   ? SpecificForceSource::kBody
               : data.has.specific_force_W ? SpecificForceSource::kWorld
                                           : SpecificForceSource::kNone;
  if (res.source == SpecificForceSource::kNone) {
    throw std::invalid_argument(
        "identify: translational fit needs a specific-force signal (accelerometer, or an "
        "estimator's acceleration)");
  }
  const bool commands = data.rotor_input_kind == RotorInputKind::kNormalisedCommand;
  // Normalise the rotor input by its airborne mean so the coefficients are O(hover/4).
  double mean_input = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (!data.airborne[i]) continue;
    mean_input += data.rotor_input[i].mean();
    ++count;
  }
  if (count < 10) {
    throw std::invalid_argument("identify: fewer than 10 airborne samples (" +
                                std::to_string(count) + "); nothing to fit");
  }
  mean_input /= static_cast<double>(count);
  res.constants.input_scale = commands ? 1.0 : std::max(mean_input, 1e-9);
  res.constants.lag_in_thrust_path = commands;
  if (o.rotor_lag && !commands) {
    res.constants.rotor_lag_tau_up_s = o.rotor_lag->tau_up_s;
    res.constants.rotor_lag_tau_down_s = o.rotor_lag->tau_down_s;
    res.constants.rotor_command_holds_per_step = o.rotor_lag->command_holds_per_step;
  }
  if (data.has.battery) {
    double vsum = 0.0;
    for (std::size_t i = 0; i < data.size(); ++i) {
      if (data.airborne[i]) vsum += data.battery_V[i];
    }
    res.constants.battery_ref_V = vsum / static_cast<double>(count);
  }
  res.axes = o.specific_force_axes;
  Prepared p = prepare(data, res.constants, res.source, o.specific_force_axes);
  p.loss = o.loss;
  p.knee = o.loss_scale;
  if (p.segments.empty()) throw std::invalid_argument("identify: no airborne segment to fit");

  auto& fit = res.fitted;
  fit.fill(false);
  for (int k = 0; k < 4; ++k) fit[static_cast<std::size_t>(kThrustC0 + k)] = o.thrust_terms[static_cast<std::size_t>(k)];
  fit[kBatteryGain] = o.battery_scaling && data.has.battery;
  if (o.battery_scaling && !data.has.battery) res.warnings.push_back("battery_scaling requested but the log has no battery voltage; not fitted");
  fit[kAxialLoss] = o.axial_inflow_loss && data.has.velocity;
  const bool vel = data.has.velocity;
  for (int a = 0; a < 3; ++a) {
    fit[static_cast<std::size_t>(kDragX + a)] = o.drag[static_cast<std::size_t>(a)] && vel;
    fit[static_cast<std::size_t>(kAccelBiasX + a)] = o.accel_bias && o.specific_force_axes[static_cast<std::size_t>(a)];
    fit[static_cast<std::size_t>(kWindX + a)] = o.wind && vel;
  }
  if (!vel) res.warnings.push_back("the log has no velocity: drag, wind and output error are not fitted");
  fit[kMotorTau] = o.motor_lag && commands;

  // Initial guess: the highest enabled thrust term carries the mean thrust.
  auto& th = res.theta;
  th.fill(0.0);
  th[kMotorTau] = fit[kMotorTau] ? std::sqrt(o.motor_tau_min_s * o.motor_tau_max_s)
                                 : (commands ? o.motor_tau_initial_s : 0.0);
  double mean_fz = 0.0, mean_xk = 0.0;
  int top = 0;
  for (int k = 3; k >= 0; --k) {
    if (o.thrust_terms[static_cast<std::size_t>(k)]) { top = k; break; }
  }
  for (const auto& s : p.segments) {
    for (std::size_t i = s[0]; i < s[1]; ++i) {
      mean_fz += p.f[i].norm();
      for (int r = 0; r < 4; ++r) mean_xk += std::pow(p.u[i][r], top);
    }
  }
  th[static_cast<std::size_t>(kThrustC0 + top)] = mean_fz / std::max(mean_xk, 1e-12);

  // Stage 1: equation error, golden-section search over tau when the lag is fitted.
  EquationErrorOutcome eq;
  // The search runs on a thinned sample set (the lag filter still sees every sample).
  std::size_t airborne_samples = 0;
  for (const auto& s : p.segments) airborne_samples += s[1] - s[0];
  const std::size_t search_stride = std::max<std::size_t>(1, airborne_samples / kTauSearchSamples);
  if (fit[kMotorTau]) {
    const double gr = (std::sqrt(5.0) - 1.0) / 2.0;
    double a = std::log(o.motor_tau_min_s), b = std::log(o.motor_tau_max_s);
    auto evaluate = [&](double log_tau, std::array<double, kNumTranslationParams>& t) {
      return solveEquationError(p, std::exp(log_tau), t.data(), fit, o, search_stride, true);
    };
    double c1 = b - gr * (b - a), c2 = a + gr * (b - a);
    auto t1 = th, t2 = th;
    EquationErrorOutcome e1 = evaluate(c1, t1), e2 = evaluate(c2, t2);
    for (int it = 0; it < kTauSearchIterations; ++it) {
      if (e1.cost < e2.cost) {
        b = c2; c2 = c1; e2 = e1; t2 = t1;
        c1 = b - gr * (b - a);
        t1 = t2;
        e1 = evaluate(c1, t1);
      } else {
        a = c1; c1 = c2; e1 = e2; t1 = t2;
        c2 = a + gr * (b - a);
        t2 = t1;
        e2 = evaluate(c2, t2);
      }
    }
    th = e1.cost < e2.cost ? t1 : t2;
    th[kMotorTau] = std::exp(e1.cost < e2.cost ? c1 : c2);
    eq = e1.cost < e2.cost ? e1 : e2;  // stage 2 refines on all samples
  } else {
    eq = solveEquationError(p, th[kMotorTau], th.data(), fit, o, 1, false);
  }
  clampToBounds(th, fit, o);
  res.equation_error_cost = eq.cost;
  res.equation_error_iterations = eq.iterations;
  res.ceres_report = "equation error: " + eq.report;

  // Stage 2: output error by multiple shooting (or the equation-error problem again, with tau
  // fixed, when there is no velocity) - the final problem also gives the covariance.
  ceres::Problem problem;
  problem.AddParameterBlock(th.data(), kNumTranslationParams);
  std::vector<std::array<double, 3>> v0;
  std::array<double, 3> unused_next{0.0, 0.0, 0.0};  // continuity target of a last window
  const bool output_error = o.output_error && vel;
  if (output_error) {
    const std::vector<ShootingWindow> windows = shootingWindows(p, data.t_s, o);
    v0.resize(windows.size());
    problem.AddParameterBlock(unused_next.data(), 3);
    problem.SetParameterBlockConstant(unused_next.data());
    for (std::size_t w = 0; w < windows.size(); ++w) {
      const Vec3& v = p.v[windows[w].begin];
      v0[w] = {v.x(), v.y(), v.z()};
    }
    for (std::size_t w = 0; w < windows.size(); ++w) {
      const ShootingWindow& sw = windows[w];
      auto* functor = new WindowResidual{&p, sw.warm, sw.begin, sw.end, sw.has_next,
                                         p.c.lag_in_thrust_path && th[kMotorTau] > 0.0,
                                         1.0 / o.velocity_noise_mps, 1.0 / o.specific_force_noise_mps2,
                                         1.0 / o.continuity_noise_mps};
      auto* cost = new ceres::AutoDiffCostFunction<WindowResidual, ceres::DYNAMIC, kNumTranslationParams, 3, 3>(
          functor, functor->numResiduals());
      double* next = sw.has_next ? v0[w + 1].data() : unused_next.data();
      problem.AddResidualBlock(cost, nullptr, th.data(), v0[w].data(), next);
    }
    res.windows = static_cast<int>(windows.size());
  } else {
    const std::vector<Vec4> x = laggedNormalised(p, p.c.lag_in_thrust_path ? th[kMotorTau] : 0.0);
    for (const auto& s : p.segments) {
      for (std::size_t i = s[0]; i < s[1]; ++i) {
        auto* cost = new ceres::AutoDiffCostFunction<SpecificForceResidual, 3, kNumTranslationParams>(
            new SpecificForceResidual{&p, i, x[i], 1.0 / o.specific_force_noise_mps2});
        problem.AddResidualBlock(cost, nullptr, th.data());
      }
    }
    res.motor_tau_searched = fit[kMotorTau];
    fit[kMotorTau] = false;  // found by the search; its uncertainty needs the output-error stage
  }
  setSubset(problem, th.data(), fit);
  applyBounds(problem, th.data(), fit, o);
  ceres::Solver::Options sopt = solverOptions(o.max_iterations);
  sopt.linear_solver_type = output_error ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(sopt, &problem, &summary);
  res.output_error_used = output_error;
  res.output_error_cost = summary.final_cost;
  res.output_error_iterations = static_cast<int>(summary.iterations.size());
  res.converged = summary.termination_type == ceres::CONVERGENCE;
  res.ceres_report += std::string("\n") + (output_error ? "output error: " : "final: ") + summary.BriefReport();
  if (!summary.IsSolutionUsable()) res.warnings.push_back("Ceres: " + summary.message);

  std::vector<int> at_bound;
  {
    // A parameter on its bound is not an estimate: say so by name.
    ceres::Problem probe;
    probe.AddParameterBlock(th.data(), kNumTranslationParams);
    applyBounds(probe, th.data(), fit, o);
    for (int i = 0; i < kNumTranslationParams; ++i) {
      if (!fit[static_cast<std::size_t>(i)]) continue;
      for (const double b : {probe.GetParameterLowerBound(th.data(), i), probe.GetParameterUpperBound(th.data(), i)}) {
        if (std::isfinite(b) && b != 0.0 && std::abs(th[static_cast<std::size_t>(i)] - b) <= kAtBoundTolerance * std::abs(b)) {
          at_bound.push_back(i);
          res.warnings.push_back(std::string(kNames[static_cast<std::size_t>(i)]) + " is at its bound " +
                                 std::to_string(b) +
                                 ": the log does not support a value inside the bounds (unmodelled "
                                 "effects, e.g. turbulent wind, or no excitation); it is not an estimate");
        }
      }
    }
  }
  std::vector<std::string> names(kNames.begin(), kNames.end());
  std::vector<bool> fixed(kNumTranslationParams);
  for (int i = 0; i < kNumTranslationParams; ++i) fixed[static_cast<std::size_t>(i)] = !fit[static_cast<std::size_t>(i)];
  res.uncertainty = analyseUncertainty(problem, th.data(), names, fixed, o.uncertainty);
  for (int i : at_bound) {
    auto& p = res.uncertainty.parameters[static_cast<std::size_t>(i)];
    p.identifiable = false;
    p.correlated = false;
    p.note = "at its bound: not an estimate";
  }
  return res;
}

std::vector<Vec3> predictSpecificForce(const IdentificationData& data,
                                       const TranslationalFitResult& fit) {
  const Prepared p = prepare(data, fit.constants, fit.source, {true, true, true});
  const std::vector<Vec4> x = laggedNormalised(p, fit.constants.lag_in_thrust_path ? fit.theta[kMotorTau] : 0.0);
  std::vector<Vec3> out(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Vec3 fB = specificForceB(fit.theta.data(), p.R[i], p.v[i], x[i], p.V[i], p.c);
    out[i] = (fit.source == SpecificForceSource::kWorld ? Vec3(p.R[i] * fB) : fB) +
             accelBias(fit.theta.data());
  }
  return out;
}

std::vector<Vec3> measuredSpecificForce(const IdentificationData& data,
                                        const TranslationalFitResult& fit) {
  return fit.source == SpecificForceSource::kWorld ? data.f_W : data.f_B;
}

std::vector<Vec3> openLoopVelocityErrors(const IdentificationData& data,
                                         const TranslationalFitResult& fit, int steps) {
  std::vector<Vec3> errors;
  if (!data.has.velocity || steps < 1) return errors;
  const Prepared p = prepare(data, fit.constants, fit.source, {true, true, true});
  const std::vector<Vec4> x = laggedNormalised(p, fit.constants.lag_in_thrust_path ? fit.theta[kMotorTau] : 0.0);
  const double* th = fit.theta.data();
  auto accel = [&](const Mat3& R, const Vec3& v, const Vec4& xx, double V) {
    return Vec3(R * specificForceB(th, R, v, xx, V, p.c) + gravityW());
  };
  const std::size_t K = static_cast<std::size_t>(steps);
  for (const auto& s : p.segments) {
    for (std::size_t b = s[0]; b + K < s[1]; b += K) {
      Vec3 v = p.v[b];
      for (std::size_t k = b; k < b + K; ++k) {
        const double h = p.h[k];
        const Vec4 x_mid =
            fit.constants.lag_in_thrust_path ? Vec4(0.5 * (x[k] + x[k + 1])) : p.u_mid[k];
        const double V_mid = 0.5 * (p.V[k] + p.V[k + 1]);
        const Vec3 k1 = accel(p.R[k], v, x[k], p.V[k]);
        const Vec3 k2 = accel(p.R_mid[k], v + 0.5 * h * k1, x_mid, V_mid);
        const Vec3 k3 = accel(p.R_mid[k], v + 0.5 * h * k2, x_mid, V_mid);
        const Vec3 k4 = accel(p.R[k + 1], v + h * k3, x[k + 1], p.V[k + 1]);
        v += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      }
      errors.push_back(v - p.v[b + K]);
    }
  }
  return errors;
}

TranslationalFitResult hoverBaseline(const IdentificationData& fit_data, SpecificForceSource source) {
  TranslationalFitResult base;
  base.source = source;
  base.theta.fill(0.0);
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < fit_data.size(); ++i) {
    if (!fit_data.airborne[i]) continue;
    sum += (source == SpecificForceSource::kWorld ? fit_data.f_W[i] : fit_data.f_B[i]).norm();
    ++n;
  }
  base.theta[kThrustC0] = n > 0 ? sum / static_cast<double>(4 * n) : kGravity / 4.0;
  base.constants.lag_in_thrust_path = false;
  return base;
}

JointTranslationalFitResult fitTranslationalJoint(const std::vector<const IdentificationData*>& logs,
                                                  const TranslationalFitOptions& o,
                                                  const std::vector<TranslationalFitResult>* single) {
  o.validate();
  if (logs.empty()) throw std::invalid_argument("identify: a joint fit needs at least one log");
  if (single != nullptr && single->size() != logs.size()) {
    throw std::invalid_argument("identify: a joint fit needs one single-log fit per log");
  }
  JointTranslationalFitResult out;
  if (single != nullptr) {
    out.single = *single;
  } else {
    for (const IdentificationData* d : logs) out.single.push_back(fitTranslational(*d, o));
  }
  const TranslationalFitResult& first = out.single.front();
  const bool commands = logs.front()->rotor_input_kind == RotorInputKind::kNormalisedCommand;
  bool battery = true;
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const bool same_kind = (logs[l]->rotor_input_kind == RotorInputKind::kNormalisedCommand) == commands;
    if (!same_kind || out.single[l].source != first.source) {
      throw std::invalid_argument("identify: log " + std::to_string(l + 1) +
                                  " has another rotor-input kind or specific-force frame than log 1; "
                                  "a joint fit needs the same signals in every log");
    }
    battery = battery && logs[l]->has.battery;
  }
  // Common constants: pooled airborne means of the rotor input and of the battery voltage.
  TranslationModelConstants c = first.constants;
  double input_sum = 0.0, volt_sum = 0.0;
  std::size_t count = 0;
  for (const IdentificationData* d : logs) {
    for (std::size_t i = 0; i < d->size(); ++i) {
      if (!d->airborne[i]) continue;
      input_sum += d->rotor_input[i].mean();
      if (battery) volt_sum += d->battery_V[i];
      ++count;
    }
  }
  c.input_scale = commands ? 1.0 : std::max(input_sum / static_cast<double>(count), 1e-9);
  if (battery) c.battery_ref_V = volt_sum / static_cast<double>(count);

  // Which entries are free: shared ones where any single fit freed them, per flight as each
  // single fit did (the flight's own signals decide, e.g. battery voltage).
  std::array<bool, kNumTranslationParams> shared_free{};
  bool tau_searched = false;
  for (const auto& r : out.single) {
    for (int i = 0; i < kNumTranslationParams; ++i) shared_free[static_cast<std::size_t>(i)] = shared_free[static_cast<std::size_t>(i)] || r.fitted[static_cast<std::size_t>(i)];
    tau_searched = tau_searched || r.motor_tau_searched;
  }
  for (int j : kPerFlightTranslationParams) shared_free[static_cast<std::size_t>(j)] = false;
  const bool output_error = first.output_error_used;

  // Start: shared values the mean of the single fits (thrust coefficients re-normalised to the
  // common input scale: c_k multiplies (input / scale)^k), per-flight values each fit's own.
  std::array<double, kNumTranslationParams> th{};
  for (const auto& r : out.single) {
    const double ratio = c.input_scale / r.constants.input_scale;
    for (int i = 0; i < kNumTranslationParams; ++i) {
      const double scale = i <= kThrustC3 ? std::pow(ratio, i - kThrustC0) : 1.0;
      th[static_cast<std::size_t>(i)] += r.theta[static_cast<std::size_t>(i)] * scale / static_cast<double>(logs.size());
    }
  }
  std::vector<std::array<double, kFlightBlock>> flight(logs.size());
  std::vector<std::array<bool, kFlightBlock>> flight_free(logs.size());
  for (std::size_t l = 0; l < logs.size(); ++l) {
    // Thrust relative to flight 1 where the battery is fitted (flight 1 fixes the map's scale).
    flight[l][kThrustScaleEntry] = 1.0;
    flight_free[l][kThrustScaleEntry] = l > 0 && o.battery_scaling && out.single[l].fitted[kBatteryGain];
    for (int j = 0; j < kNumPerFlight; ++j) {
      const auto k = static_cast<std::size_t>(kPerFlightTranslationParams[static_cast<std::size_t>(j)]);
      flight[l][static_cast<std::size_t>(j)] = out.single[l].theta[k];
      flight_free[l][static_cast<std::size_t>(j)] = out.single[l].fitted[k];
    }
  }

  std::vector<Prepared> prepared;
  prepared.reserve(logs.size());
  for (const IdentificationData* d : logs) {
    prepared.push_back(prepare(*d, c, first.source, o.specific_force_axes));
    prepared.back().loss = o.loss;
    prepared.back().knee = o.loss_scale;
  }
  ceres::Problem problem;
  problem.AddParameterBlock(th.data(), kNumTranslationParams);
  for (auto& f : flight) problem.AddParameterBlock(f.data(), kFlightBlock);
  std::vector<std::vector<std::array<double, 3>>> v0(logs.size());
  std::array<double, 3> unused_next{0.0, 0.0, 0.0};
  int windows = 0;
  if (output_error) {
    problem.AddParameterBlock(unused_next.data(), 3);
    problem.SetParameterBlockConstant(unused_next.data());
  }
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const Prepared& p = prepared[l];
    if (output_error) {
      const std::vector<ShootingWindow> ws = shootingWindows(p, logs[l]->t_s, o);
      v0[l].resize(ws.size());
      for (std::size_t w = 0; w < ws.size(); ++w) {
        const Vec3& v = p.v[ws[w].begin];
        v0[l][w] = {v.x(), v.y(), v.z()};
      }
      for (std::size_t w = 0; w < ws.size(); ++w) {
        const ShootingWindow& sw = ws[w];
        auto* functor = new FlightWindowResidual{
            WindowResidual{&p, sw.warm, sw.begin, sw.end, sw.has_next, p.c.lag_in_thrust_path && th[kMotorTau] > 0.0,
                           1.0 / o.velocity_noise_mps, 1.0 / o.specific_force_noise_mps2,
                           1.0 / o.continuity_noise_mps}};
        auto* cost = new ceres::AutoDiffCostFunction<FlightWindowResidual, ceres::DYNAMIC, kNumTranslationParams,
                                                     kFlightBlock, 3, 3>(functor, functor->window.numResiduals());
        double* next = sw.has_next ? v0[l][w + 1].data() : unused_next.data();
        problem.AddResidualBlock(cost, nullptr, th.data(), flight[l].data(), v0[l][w].data(), next);
      }
      windows += static_cast<int>(ws.size());
    } else {
      const std::vector<Vec4> x = laggedNormalised(p, p.c.lag_in_thrust_path ? th[kMotorTau] : 0.0);
      for (const auto& seg : p.segments) {
        for (std::size_t i = seg[0]; i < seg[1]; ++i) {
          auto* cost = new ceres::AutoDiffCostFunction<FlightSpecificForceResidual, 3, kNumTranslationParams,
                                                       kFlightBlock>(new FlightSpecificForceResidual{
              SpecificForceResidual{&p, i, x[i], 1.0 / o.specific_force_noise_mps2}});
          problem.AddResidualBlock(cost, nullptr, th.data(), flight[l].data());
        }
      }
    }
  }
  if (!output_error) shared_free[kMotorTau] = false;  // searched per log; no joint search
  setSubset(problem, th.data(), shared_free);
  applyBounds(problem, th.data(), shared_free, o);
  for (std::size_t l = 0; l < logs.size(); ++l) {
    std::vector<int> constant;
    for (int j = 0; j < kFlightBlock; ++j) {
      if (!flight_free[l][static_cast<std::size_t>(j)]) constant.push_back(j);
    }
    if (static_cast<int>(constant.size()) == kFlightBlock) {
      problem.SetParameterBlockConstant(flight[l].data());
    } else if (!constant.empty()) {
      problem.SetManifold(flight[l].data(), new ceres::SubsetManifold(kFlightBlock, constant));
    }
    if (flight_free[l][kThrustScaleEntry]) {
      problem.SetParameterLowerBound(flight[l].data(), kThrustScaleEntry, 1.0 / kMaxFlightThrustScale);
      problem.SetParameterUpperBound(flight[l].data(), kThrustScaleEntry, kMaxFlightThrustScale);
    }
    // The bounds of the single fit, entry by entry.
    std::array<double, kNumTranslationParams> probe_theta{};
    ceres::Problem probe;
    probe.AddParameterBlock(probe_theta.data(), kNumTranslationParams);
    std::array<bool, kNumTranslationParams> all{};
    all.fill(true);
    applyBounds(probe, probe_theta.data(), all, o);
    for (int j = 0; j < kNumPerFlight; ++j) {
      if (!flight_free[l][static_cast<std::size_t>(j)]) continue;
      const int k = kPerFlightTranslationParams[static_cast<std::size_t>(j)];
      problem.SetParameterLowerBound(flight[l].data(), j, probe.GetParameterLowerBound(probe_theta.data(), k));
      problem.SetParameterUpperBound(flight[l].data(), j, probe.GetParameterUpperBound(probe_theta.data(), k));
    }
  }
  ceres::Solver::Options sopt = solverOptions(o.max_iterations);
  sopt.linear_solver_type = output_error ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(sopt, &problem, &summary);

  TranslationalFitResult& shared = out.shared;
  shared.constants = c;
  shared.source = first.source;
  shared.axes = o.specific_force_axes;
  shared.output_error_used = output_error;
  shared.output_error_cost = summary.final_cost;
  shared.output_error_iterations = static_cast<int>(summary.iterations.size());
  shared.converged = summary.termination_type == ceres::CONVERGENCE;
  shared.windows = windows;
  shared.motor_tau_searched = tau_searched && !output_error;
  shared.ceres_report = std::string("joint ") + (output_error ? "output error: " : "equation error: ") + summary.BriefReport();
  if (!summary.IsSolutionUsable()) shared.warnings.push_back("Ceres: " + summary.message);
  shared.fitted = shared_free;
  std::vector<std::string> names(kNames.begin(), kNames.end());
  std::vector<bool> fixed(kNumTranslationParams);
  for (int i = 0; i < kNumTranslationParams; ++i) fixed[static_cast<std::size_t>(i)] = !shared_free[static_cast<std::size_t>(i)];
  // Shared block: the per-flight blocks are marginalised.
  shared.uncertainty = analyseUncertainty(problem, th.data(), names, fixed, o.uncertainty);
  shared.theta = flightTheta(th.data(), flight.front().data());
  for (std::size_t l = 0; l < logs.size(); ++l) {
    TranslationalFitResult r = shared;
    r.theta = flightTheta(th.data(), flight[l].data());
    r.fitted.fill(false);
    std::vector<std::string> flight_names;
    std::vector<bool> flight_fixed;
    for (int j = 0; j < kNumPerFlight; ++j) {
      const auto k = static_cast<std::size_t>(kPerFlightTranslationParams[static_cast<std::size_t>(j)]);
      r.fitted[k] = flight_free[l][static_cast<std::size_t>(j)];
      flight_names.push_back(kNames[k]);
      flight_fixed.push_back(!flight_free[l][static_cast<std::size_t>(j)]);
    }
    flight_names.emplace_back(kThrustScaleName);
    flight_fixed.push_back(!flight_free[l][kThrustScaleEntry]);
    if (std::all_of(flight_fixed.begin(), flight_fixed.end(), [](bool b) { return b; })) {
      for (int j = 0; j < kFlightBlock; ++j) {
        ParameterEstimate e;
        e.name = flight_names[static_cast<std::size_t>(j)];
        e.value = flight[l][static_cast<std::size_t>(j)];
        e.fixed = true;
        r.uncertainty.parameters.push_back(e);
      }
    } else {
      r.uncertainty = analyseUncertainty(problem, flight[l].data(), flight_names, flight_fixed, o.uncertainty);
    }
    r.warnings = out.single[l].warnings;
    out.flights.push_back(std::move(r));
  }
  return out;
}

}  // namespace flemc
