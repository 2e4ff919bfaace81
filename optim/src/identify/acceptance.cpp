#include "flemc/identify/acceptance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "flemc/config/vehicle.hpp"
#include "flemc/schema/rules.hpp"
#include "report_text.hpp"

namespace flemc {
namespace {

using identify_text::exactNumber;
using identify_text::figure;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Two input samples differ when they differ by more than this share of the input's range:
/// far above the rounding of interpolation, far below any real command step [-].
constexpr double kInputChangeRelTolerance = 1e-9;
/// Largest linear rotor drag accepted [1/s] (the translational fit's own bound).
constexpr double kMaxDragPerS = 5.0;
/// A principal moment may exceed the sum of the other two by this share (rounding) [-].
constexpr double kInertiaTriangleRelTolerance = 1e-9;

/// Median sample step over the airborne intervals [s].
double medianAirborneStep(const IdentificationData& d) {
  std::vector<double> steps;
  for (std::size_t i = 0; i + 1 < d.size(); ++i) {
    if (d.airborne[i]) steps.push_back(d.t_s[i + 1] - d.t_s[i]);
  }
  if (steps.empty()) return 0.0;
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

/// Verdict on one value against its bounds [lower, upper] (exclusive at a fit bound within
/// the margin), identifiability and relative uncertainty.
ParameterVerdict judge(const std::string& key, double value, double std_dev, bool identifiable,
                       const std::string& note, double lower, double upper, bool bounds_are_fit_bounds,
                       const AcceptanceOptions& o) {
  ParameterVerdict v{key, value, std_dev, std_dev, false, {}};
  if (!std::isfinite(value)) {
    v.reason = "not finite";
  } else if (!identifiable) {
    v.reason = note.empty() ? "not identifiable from this log" : note;
  } else if (bounds_are_fit_bounds && std::isfinite(upper) &&
             std::min(value - lower, upper - value) <= o.bound_margin * (upper - lower)) {
    v.reason = "at its fit bound (" + exactNumber(lower) + " or " + exactNumber(upper) + "): not an estimate";
  } else if (!(value > lower) || !(value < upper)) {
    v.reason = "outside its physical range (" + exactNumber(lower) + ", " + exactNumber(upper) + ")";
  } else if (std::isfinite(std_dev) && std_dev > o.max_relative_std_dev * std::abs(value)) {
    v.reason = "standard deviation " + figure(std_dev) + " exceeds " + figure(o.max_relative_std_dev) +
               " x the value";
  } else {
    v.accepted = true;
  }
  return v;
}

ParameterVerdict judgeEstimate(const std::string& key, const ParameterEstimate& p, double scale,
                               double lower, double upper, bool fit_bounds, const AcceptanceOptions& o) {
  // A value correlated with another keeps a meaningful marginal standard deviation: it is
  // judged on that, not refused for the correlation alone.
  const bool usable = p.identifiable || (p.correlated && std::isfinite(p.std_dev));
  ParameterVerdict v = judge(key, p.value * scale, p.honestStdDev() * scale, usable, p.note, lower, upper, fit_bounds, o);
  v.std_dev_naive = p.std_dev * scale;
  return v;
}

/// The per-rotor thrust polynomial of the normalised command [N] from `command_min` on: the fit's
/// per-mass coefficients times the mass (at the log's reference battery voltage, no inflow).
ThrustCurve thrustCurveOf(const TranslationalFitResult& t, double mass_kg, double command_min) {
  ThrustCurve curve;
  curve.command_min = command_min;
  for (int k = 0; k < kThrustCurveTerms; ++k) {
    const auto idx = static_cast<std::size_t>(kThrustC0 + k);
    curve.coefficients_N[static_cast<std::size_t>(k)] = t.fitted[idx] ? t.theta[idx] * mass_kg : 0.0;
  }
  return curve;
}

/// Step of the downward scan for where a curve stops being a rotor's [-]: below the resolution
/// of any command flemc reads as normalised (PWM 1 us is 1e-3, a 16-bit duty 1.5e-5).
constexpr double kCommandScanStep = 1e-6;

/// Where the identified curve starts: the fitted polynomial extended down from the least
/// command flown for as long as it stays a rotor's curve (thrust not negative, not falling as
/// the command rises), at most to 0. Stopping at the least command flown would make the lowest
/// flown thrust a hard floor (on the Crazyflie log, half the hover thrust) that the real
/// vehicle does not have; extending it further would use a polynomial where it turns down.
double lowestCommand(const TranslationalFitResult& t, double mass_kg, double lowest_flown) {
  const ThrustCurve curve = thrustCurveOf(t, mass_kg, 0.0);
  const double flown = std::clamp(lowest_flown, 0.0, std::nextafter(1.0, 0.0));
  double u = flown;
  while (u > 0.0) {
    const double below = std::max(0.0, u - kCommandScanStep);
    if (!(curve.thrustN(below) >= 0.0 && curve.slopeN(below) >= 0.0)) break;
    u = below;
  }
  return u;
}

/// The thrust curve of a command log, judged as one value: its thrust at full command [N].
/// The terms of a polynomial share one curve between them (a linear and a quadratic term are
/// strongly correlated over a hover-centred log), so each term's own uncertainty says little;
/// the thrust at full command carries their correlation. A curve that does not rise over the
/// flown commands, or pulls down at the lowest, is no rotor.
ParameterVerdict judgeThrustCurve(const IdentifiedParameters& in, const AcceptanceOptions& o) {
  const TranslationalFitResult& t = *in.translational;
  const ThrustCurve curve =
      thrustCurveOf(t, in.mass_kg, lowestCommand(t, in.mass_kg, in.lowest_airborne_command));
  const auto& ps = t.uncertainty.parameters;
  const Eigen::MatrixXd& rho = t.uncertainty.correlation;
  bool identifiable = false;
  bool any_fitted = false;
  std::string note;
  double variance = 0.0;
  double variance_naive = 0.0;
  for (int i = 0; i < kThrustCurveTerms; ++i) {
    const auto a = static_cast<std::size_t>(kThrustC0 + i);
    if (!t.fitted[a]) continue;
    if (!any_fitted) identifiable = true;
    any_fitted = true;
    const bool usable = ps[a].identifiable || (ps[a].correlated && std::isfinite(ps[a].std_dev));
    if (!usable) {
      identifiable = false;
      note = ps[a].name + ": " + ps[a].note;
    }
    for (int j = 0; j < kThrustCurveTerms; ++j) {
      const auto b = static_cast<std::size_t>(kThrustC0 + j);
      if (!t.fitted[b]) continue;
      const bool have_rho = rho.rows() > static_cast<Eigen::Index>(std::max(a, b));
      const double r = a == b ? 1.0 : (have_rho ? rho(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) : 0.0);
      variance += r * ps[a].honestStdDev() * ps[b].honestStdDev();
      variance_naive += r * ps[a].std_dev * ps[b].std_dev;
    }
  }
  if (!any_fitted) note = "no thrust term fitted";
  const double scale = in.mass_kg;
  ParameterVerdict verdict = judge("thrust_curve", curve.thrustN(1.0), std::sqrt(std::max(0.0, variance)) * scale,
                                   identifiable, note, 0.0, kInf, false, o);
  verdict.std_dev_naive = std::sqrt(std::max(0.0, variance_naive)) * scale;
  if (verdict.accepted && !(curve.thrustN(curve.command_min) >= 0.0 && curve.leastSlopeN() >= 0.0 &&
                            curve.thrustN(1.0) > curve.thrustN(curve.command_min))) {
    verdict.accepted = false;
    verdict.reason = "the fitted thrust does not rise with the command over [" +
                     figure(curve.command_min) + ", 1] (least slope " + figure(curve.leastSlopeN()) +
                     " N) or is negative at the lowest flown command (" +
                     figure(curve.thrustN(curve.command_min)) + " N): no rotor has this curve";
  }
  return verdict;
}

/// The principal-moment triangle J_i <= J_j + J_k of a diagonal inertia, and positivity.
bool physicalInertia(const Vec3& J) {
  for (int a = 0; a < 3; ++a) {
    if (!(J[a] > 0.0)) return false;
    const double others = J[(a + 1) % 3] + J[(a + 2) % 3];
    if (J[a] > others * (1.0 + kInertiaTriangleRelTolerance)) return false;
  }
  return true;
}

}  // namespace

void LogRequirements::validate() const {
  if (!(min_airborne_s >= 0.0)) throw std::invalid_argument("identify.min_airborne must be >= 0");
  if (!(min_input_rate_hz >= 0.0)) throw std::invalid_argument("identify.min_input_rate must be >= 0");
}

void AcceptanceOptions::validate() const {
  if (!(max_relative_std_dev > 0.0)) throw std::invalid_argument("acceptance: max_relative_std_dev must be > 0");
  if (!(bound_margin >= 0.0 && bound_margin < 0.5)) throw std::invalid_argument("acceptance: bound_margin must be in [0, 0.5)");
}

LogRates measureLogRates(const IdentificationData& d) {
  LogRates r;
  for (std::size_t i = 0; i + 1 < d.size(); ++i) {
    if (d.airborne[i]) r.airborne_s += d.t_s[i + 1] - d.t_s[i];
  }
  const double step = medianAirborneStep(d);
  r.sample_rate_hz = step > 0.0 ? 1.0 / step : 0.0;
  if (!d.has.rotor_input || r.airborne_s <= 0.0) return r;
  double range = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d.airborne[i]) range = std::max(range, d.rotor_input[i].cwiseAbs().maxCoeff());
  }
  const double tol = kInputChangeRelTolerance * std::max(range, 1.0);
  // Slopes of the intervals [i, i+1] that lie inside the airborne part.
  auto inside = [&](std::size_t i) { return i + 1 < d.size() && d.airborne[i] && d.airborne[i + 1]; };
  auto slope = [&](std::size_t i) -> Vec4 { return (d.rotor_input[i + 1] - d.rotor_input[i]) / (d.t_s[i + 1] - d.t_s[i]); };
  auto kinkAt = [&](std::size_t i) {  // the slope changes at sample i
    return i >= 1 && inside(i - 1) && inside(i) &&
           (slope(i) - slope(i - 1)).cwiseAbs().maxCoeff() * (d.t_s[i + 1] - d.t_s[i - 1]) > tol;
  };
  const double slope_tol = tol / step;  // [input unit / s]
  std::size_t changes = 0, kinks = 0;
  for (std::size_t i = 0; i + 1 < d.size(); ++i) {
    if (inside(i) && (d.rotor_input[i + 1] - d.rotor_input[i]).cwiseAbs().maxCoeff() > tol) ++changes;
  }
  for (std::size_t i = 1; i + 1 < d.size(); ++i) {
    if (!kinkAt(i)) continue;
    ++kinks;
    // A breakpoint of a slower signal between samples i and i+1 bends the interpolated input
    // at both; the chord between them has a slope between its neighbours' for every rotor.
    // Only an isolated pair merges: an input that updates every sample bends at every one.
    if (!kinkAt(i - 1) && kinkAt(i + 1) && !kinkAt(i + 2) && inside(i + 1)) {
      const Vec4 before = slope(i - 1), chord = slope(i), after = slope(i + 1);
      bool between = true;
      for (int k = 0; k < 4; ++k) {
        between = between && chord[k] >= std::min(before[k], after[k]) - slope_tol &&
                  chord[k] <= std::max(before[k], after[k]) + slope_tol;
      }
      if (between) ++i;
    }
  }
  r.input_rate_hz = static_cast<double>(std::min(changes, kinks)) / r.airborne_s;
  return r;
}

void requireAdequateLog(const IdentificationData& d, const LogRequirements& req, const std::string& source) {
  req.validate();
  const LogRates r = measureLogRates(d);
  std::vector<std::string> missing;
  if (r.airborne_s < req.min_airborne_s) {
    missing.push_back(figure(r.airborne_s) + " s airborne, the fit needs at least " +
                      figure(req.min_airborne_s) + " s (identify.min_airborne)");
  }
  if (d.has.rotor_input && r.input_rate_hz < req.min_input_rate_hz) {
    missing.push_back("rotor inputs change at " + figure(r.input_rate_hz) + " Hz (log rate " +
                      figure(r.sample_rate_hz) + " Hz), the fit needs at least " +
                      figure(req.min_input_rate_hz) + " Hz (identify.min_input_rate)");
  }
  if (missing.empty()) return;
  std::string msg = source + ": not enough to identify from: ";
  for (std::size_t i = 0; i < missing.size(); ++i) msg += (i ? "; " : "") + missing[i];
  msg += " [the log: " + figure(r.airborne_s) + " s airborne, sampled at " + figure(r.sample_rate_hz) + " Hz";
  if (d.has.rotor_input) msg += ", rotor inputs changing at " + figure(r.input_rate_hz) + " Hz";
  throw IdentificationRefused(msg + "]");
}

std::optional<double> momentConstantOf(const Vehicle& v) {
  static constexpr std::string_view kKey = "\nmoment_constant:";
  const std::string text = vehicleToYaml(v);
  const auto at = text.find(kKey);
  if (at == std::string::npos) return std::nullopt;
  return std::strtod(text.c_str() + at + kKey.size(), nullptr);
}

AssembledVehicle assembleVehicle(const IdentifiedParameters& in, const AcceptanceOptions& o) {
  o.validate();
  AssembledVehicle out;
  const Vehicle& prior = *in.prior;
  out.vehicle = prior;
  Vehicle& v = out.vehicle;
  const TranslationalFitResult& t = *in.translational;
  auto keep = [&](const ParameterVerdict& verdict) {
    out.verdicts.push_back(verdict);
    return verdict.accepted;
  };

  // Thrust coefficient: only a rotor-speed input gives k_f (commands give a map to thrust).
  bool kf_identified = false;
  if (in.rotor_speed_input && t.fitted[kThrustC2]) {
    const double scale = in.mass_kg / (t.constants.input_scale * t.constants.input_scale);
    if (keep(judgeEstimate("thrust_coefficient", t.uncertainty.parameters[kThrustC2], scale, 0.0, kInf, false, o))) {
      v.thrust_coefficient = t.thrustCoefficientPerMass() * in.mass_kg;
      v.thrust_curve.reset();  // measured speeds replace a prior's curve
      kf_identified = true;
    }
  }
  if (!kf_identified && !in.rotor_speed_input) {
    if (keep(judgeThrustCurve(in, o))) {
      v.thrust_curve = thrustCurveOf(t, in.mass_kg, lowestCommand(t, in.mass_kg, in.lowest_airborne_command));
      const EquivalentRotorModel eq = equivalentRotorModel(*v.thrust_curve, v.rotor_speed_max_rad_s);
      v.thrust_coefficient = eq.thrust_coefficient;
      v.rotor_speed_min_rad_s = eq.rotor_speed_min_rad_s;
      kf_identified = true;
    }
  }
  if (!kf_identified) out.from_prior.push_back("thrust_coefficient");

  const char* ax = "xyz";
  for (int a = 0; a < 3; ++a) {
    const auto idx = static_cast<std::size_t>(kDragX + a);
    const std::string key = std::string("rotor_drag_") + ax[a];
    if (t.fitted[idx] &&
        keep(judgeEstimate(key, t.uncertainty.parameters[idx], 1.0, 0.0, kMaxDragPerS, true, o))) {
      v.rotor_drag_per_s(a, a) = t.theta[idx];
    } else {
      out.from_prior.push_back(key);
    }
  }

  // A lag the inputs do not resolve: they change less often than once per lag.
  auto lagResolved = [&](ParameterVerdict& verdict) {
    if (verdict.accepted && !(in.input_rate_hz * verdict.value >= 1.0)) {
      verdict.accepted = false;
      verdict.reason = "the rotor inputs change at " + figure(in.input_rate_hz) + " Hz, less than once per " +
                       figure(verdict.value) + " s lag: the log does not resolve it";
    }
  };
  // Motor lag: up/down from commanded vs measured speeds, else one lag in the thrust path.
  bool lag_identified = false;
  if (in.motor_lag != nullptr) {
    const auto& ps = in.motor_lag->uncertainty.parameters;
    keep(judgeEstimate("motor_time_constant_up", ps.at(0), 1.0, in.motor_lag_min_s,
                                       in.motor_lag_max_s, true, o));
    keep(judgeEstimate("motor_time_constant_down", ps.at(1), 1.0, in.motor_lag_min_s,
                                         in.motor_lag_max_s, true, o));
    for (auto* verdict : {&out.verdicts[out.verdicts.size() - 2], &out.verdicts.back()}) lagResolved(*verdict);
    const bool up = out.verdicts[out.verdicts.size() - 2].accepted;
    const bool down = out.verdicts.back().accepted;
    if (up) v.motor_time_constant_up_s = in.motor_lag->tau_up_s;
    if (down) v.motor_time_constant_down_s = in.motor_lag->tau_down_s;
    if (!up) out.from_prior.push_back("motor_time_constant_up");
    if (!down) out.from_prior.push_back("motor_time_constant_down");
    lag_identified = true;
  } else if (t.fitted[kMotorTau] || t.motor_tau_searched) {
    const ParameterEstimate& p = t.uncertainty.parameters[kMotorTau];
    // The searched lag has no standard deviation (no output error): judged on its bounds.
    ParameterVerdict verdict = judge("motor_time_constant", t.theta[kMotorTau],
                                     t.motor_tau_searched ? kNaN : p.honestStdDev(),
                                     t.motor_tau_searched || p.identifiable, p.note,
                                     in.motor_tau_min_s, in.motor_tau_max_s, true, o);
    verdict.std_dev_naive = t.motor_tau_searched ? kNaN : p.std_dev;
    lagResolved(verdict);
    if (keep(verdict)) {
      v.motor_time_constant_up_s = t.theta[kMotorTau];
      v.motor_time_constant_down_s = t.theta[kMotorTau];
      lag_identified = true;
    }
  }
  if (in.motor_lag == nullptr && !lag_identified) {
    out.from_prior.push_back("motor_time_constant_up");
    out.from_prior.push_back("motor_time_constant_down");
  }

  // Inertia: each moment on its own, then the set against the triangle inequality (a failure
  // rejects the identified moments only; drag and the rest stand).
  bool km_ratio_identified = false;
  double kappa_m = 0.0;
  if (in.rotational != nullptr) {
    const RotationalFitResult& r = *in.rotational;
    const char* names[3] = {"inertia_xx", "inertia_yy", "inertia_zz"};
    Vec3 J = prior.inertia_kgm2.diagonal();
    std::array<bool, 3> took{};
    for (int a = 0; a < 3; ++a) {
      const auto ia = static_cast<std::size_t>(a);
      if (r.fitted[ia] && keep(judgeEstimate(names[a], r.uncertainty.parameters[ia], 1.0, 0.0, kInf, false, o))) {
        J[a] = r.theta[ia];
        took[ia] = true;
      }
    }
    if (!physicalInertia(J)) {
      for (auto& verdict : out.verdicts) {
        if (verdict.key.starts_with("inertia_") && verdict.accepted) {
          verdict.accepted = false;
          verdict.reason = "the identified moments [" + exactNumber(J[0]) + ", " +
                           exactNumber(J[1]) + ", " + exactNumber(J[2]) +
                           "] kg m^2 break J_i <= J_j + J_k";
        }
      }
      took.fill(false);
    }
    for (int a = 0; a < 3; ++a) {
      if (took[static_cast<std::size_t>(a)]) {
        v.inertia_kgm2(a, a) = J[a];
      } else {
        out.from_prior.push_back(names[a]);
      }
    }
    if (r.fitted[kMomentConstant] &&
        keep(judgeEstimate("moment_constant", r.uncertainty.parameters[kMomentConstant], 1.0, 0.0, kInf, false, o))) {
      km_ratio_identified = true;
      kappa_m = r.theta[kMomentConstant];
    }
  } else {
    for (const char* k : {"inertia_xx", "inertia_yy", "inertia_zz"}) out.from_prior.push_back(k);
  }

  // Yaw drag: an identified ratio, the prior's ratio on the identified k_f, or the prior's k_m.
  if (km_ratio_identified) {
    v.drag_torque_coefficient = kappa_m * v.thrust_coefficient;
  } else if (in.prior_moment_constant_m) {
    v.drag_torque_coefficient = *in.prior_moment_constant_m * v.thrust_coefficient;
    out.from_prior.push_back("moment_constant");
  } else {
    out.from_prior.push_back("drag_torque_coefficient");
  }
  return out;
}

}  // namespace flemc
