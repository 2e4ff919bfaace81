#include "flemc/planners/excitation_design.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

#include "flemc/model/flat_map.hpp"
#include "flemc/planners/min_derivative.hpp"

namespace flemc {

namespace {

/// Lowest channel weight the search tries: e^-3 = 5 % of the requested amplitude.
constexpr double kMinLogWeight = -3.0;
/// Spectral slopes the search tries: amplitude ~ f^-slope from rising (-1) to acceleration-flat (2).
constexpr double kMinSlope = -1.0;
constexpr double kMaxSlope = 2.0;
/// First compass steps; each halves when a pass improves nothing, down to 1/16 of the first.
constexpr double kLogWeightStep = 1.0;
constexpr double kSlopeStep = 0.5;
constexpr double kSmallestStepFraction = 1.0 / 16.0;
/// Uniform spectral slopes tried as starts besides the flat spectrum: amplitude ~ 1/f (velocity
/// flat) and 1/f^2 (acceleration flat).
constexpr std::array<double, 2> kStartSlopes{1.0, 2.0};
/// Scale bisection: from this smallest scale (below it nothing is excited) to 1, this many halvings
/// of the log range (relative precision ~ ln(1e4) / 2^14 = 6e-4).
constexpr double kSmallestScale = 1e-4;
constexpr int kScaleBisections = 14;
/// The final dense check shrinks the scale by this factor per failed try, at most this often.
constexpr double kFinalShrink = 0.99;
constexpr int kFinalShrinkTries = 100;
/// Grid points per period of max_frequency when measuring a multisine's peak.
constexpr int kPeakSamplesPerPeriod = 32;

/// Smooth step 0 -> 1 on [0, 1] with derivatives 1..4 zero at both ends (degree 9).
double smoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * x * x * (126.0 + x * (-420.0 + x * (540.0 + x * (-315.0 + x * 70.0))));
}

/// The rotor-speed range, which the plan's per-axis zeta and torque limits do not cover in
/// combination: the worst relative margin of Omega_i^2 against [min^2, max^2] over the samples.
struct RotorCheck {
  double margin = std::numeric_limits<double>::infinity();
  double t_s = 0.0;
};

RotorCheck checkRotorSpeeds(const PlannedTrajectory& trajectory, const Vehicle& vehicle, double rotor_margin,
                            int samples_per_segment) {
  const FlatMap flat_map(vehicle.mass_kg, vehicle.inertia_kgm2);
  const Mat4 M_inv = vehicle.allocationMatrix().inverse();
  const double min_sq = vehicle.rotor_speed_min_rad_s * vehicle.rotor_speed_min_rad_s;
  const double max_sq = vehicle.rotor_speed_max_rad_s * vehicle.rotor_speed_max_rad_s;
  const double lo = min_sq + rotor_margin * (max_sq - min_sq);
  const double hi = max_sq - rotor_margin * (max_sq - min_sq);
  const PiecewisePolynomial<3>& p = trajectory.position();
  RotorCheck out;
  for (int s = 0; s < p.numSegments(); ++s) {
    for (int i = 0; i < samples_per_segment; ++i) {
      const double t = p.startTime(s) + p.duration(s) * i / samples_per_segment;
      const FlatMapResult r = flat_map.evaluate(trajectory.sample(t));
      if (r.status != DomainStatus::kInside) return {-1.0, t};
      Vec4 wrench;
      wrench << r.thrust_N, r.torque_B_Nm;
      const Vec4 omega_sq = M_inv * wrench;
      const double margin = std::min((omega_sq.minCoeff() - lo), (hi - omega_sq.maxCoeff())) / hi;
      if (margin < out.margin) out = {margin, t};
    }
  }
  return out;
}

/// The check of a design: the plan limits and the rotor-speed range.
struct DesignCheck {
  FeasibilityReport limits;
  RotorCheck rotors;
  bool feasible() const { return limits.feasible && rotors.margin >= -kFeasibilityRelTol; }
};

DesignCheck checkDesign(const PlannedTrajectory& t, const Vehicle& vehicle, const DynamicLimits& limits,
                        double rotor_margin, int samples_per_segment) {
  return {checkFeasibility(t, vehicle, limits, samples_per_segment),
          checkRotorSpeeds(t, vehicle, rotor_margin, samples_per_segment)};
}

struct Channels {
  std::array<std::vector<double>, kExcitationChannels> frequencies_hz;
  std::array<double, kExcitationChannels> requested{};  ///< amplitude [m or rad]
};

Channels assignHarmonics(const PlanExcitationConfig& c) {
  Channels ch;
  ch.requested = {c.amplitude_m[0], c.amplitude_m[1], c.amplitude_m[2], c.yaw_amplitude_rad};
  std::vector<int> active;
  for (int i = 0; i < kExcitationChannels; ++i) {
    if (ch.requested[static_cast<std::size_t>(i)] > 0.0) active.push_back(i);
  }
  const int first = static_cast<int>(std::ceil(c.min_frequency_hz * c.duration_s - kExcitationHarmonicSlack));
  const int last = static_cast<int>(std::floor(c.max_frequency_hz * c.duration_s + kExcitationHarmonicSlack));
  for (int k = first, n = 0; k <= last; ++k, ++n) {
    const int channel = active[static_cast<std::size_t>(n) % active.size()];
    ch.frequencies_hz[static_cast<std::size_t>(channel)].push_back(k / c.duration_s);
  }
  return ch;
}

struct Evaluator {
  const PlanExcitationConfig& config;
  const PlanOrderConfig& order;
  const DynamicLimits& limits;
  const Vehicle& vehicle;
  Channels channels;
  std::vector<double> durations_s;
  InformationOptions information;
  IdentificationVector prior_sigma;
  int evaluations = 0;

  Multisine signal(int c, double log_weight, double slope) const {
    Multisine m;
    m.frequencies_hz = channels.frequencies_hz[static_cast<std::size_t>(c)];
    const double requested = channels.requested[static_cast<std::size_t>(c)];
    if (m.frequencies_hz.empty() || requested <= 0.0) return m;
    for (double f : m.frequencies_hz) m.amplitudes.push_back(std::pow(f / m.frequencies_hz.front(), -slope));
    m.phases_rad = schroederPhases(m.amplitudes);
    const int samples = static_cast<int>(std::ceil(config.duration_s * config.max_frequency_hz * kPeakSamplesPerPeriod));
    const double factor = requested * std::exp(log_weight) / m.peak(config.duration_s, samples);
    for (double& a : m.amplitudes) a *= factor;
    return m;
  }

  /// The unit-scale deviation from the hover point, as polynomials through the knots.
  std::pair<PiecewisePolynomial<3>, PiecewisePolynomial<1>> deviation(
      const std::array<Multisine, kExcitationChannels>& m) const {
    const int n = static_cast<int>(durations_s.size());
    MinDerivativeProblem<3> position;
    MinDerivativeProblem<1> yaw;
    position.order = order.position;
    yaw.order = order.yaw;
    position.waypoints.resize(3, n + 1);
    yaw.waypoints.resize(1, n + 1);
    position.durations_s = Eigen::Map<const Eigen::VectorXd>(durations_s.data(), n);
    yaw.durations_s = position.durations_s;
    for (int i = 0; i <= n; ++i) {
      const double t = i == n ? config.duration_s : i * durations_s[0];
      const double w = excitationTaper(t, config.duration_s, config.ramp_s);
      for (int a = 0; a < 3; ++a) position.waypoints(a, i) = w * m[static_cast<std::size_t>(a)].evaluate(t);
      yaw.waypoints(0, i) = w * m[3].evaluate(t);
    }
    MinDerivativeWorkspace workspace;
    MinDerivativeSolution<3> p;
    MinDerivativeSolution<1> y;
    solveMinDerivative(position, workspace, p);
    solveMinDerivative(yaw, workspace, y);
    if (p.status != MinDerivativeStatus::kSuccess || y.status != MinDerivativeStatus::kSuccess) {
      throw std::runtime_error("excitation: the minimum-derivative fit through the knots failed");
    }
    return {p.polynomial, y.polynomial};
  }

  PlannedTrajectory scaled(const std::pair<PiecewisePolynomial<3>, PiecewisePolynomial<1>>& dev, double s) const {
    PiecewisePolynomial<3> p = dev.first;
    PiecewisePolynomial<1> y = dev.second;
    for (int i = 0; i < p.numSegments(); ++i) {
      p.coefficients(i) *= s;
      p.coefficients(i).col(0) += config.center_m;
      y.coefficients(i) *= s;
      y.coefficients(i)(0, 0) += config.yaw_rad;
    }
    return PlannedTrajectory(std::move(p), YawMode::kWaypoints, std::move(y));
  }

  bool feasible(const PlannedTrajectory& t, int samples) const {
    return checkDesign(t, vehicle, limits, config.rotor_margin, samples).feasible();
  }

  /// Largest scale in [kSmallestScale, 1] whose search check holds (0 when none does).
  double largestScale(const std::pair<PiecewisePolynomial<3>, PiecewisePolynomial<1>>& dev) const {
    if (feasible(scaled(dev, 1.0), kExcitationSearchSamplesPerKnot)) return 1.0;
    double lo = std::log(kSmallestScale), hi = 0.0;
    if (!feasible(scaled(dev, kSmallestScale), kExcitationSearchSamplesPerKnot)) return 0.0;
    for (int i = 0; i < kScaleBisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      (feasible(scaled(dev, std::exp(mid)), kExcitationSearchSamplesPerKnot) ? lo : hi) = mid;
    }
    return std::exp(lo);
  }

  struct Score {
    double gain = -std::numeric_limits<double>::infinity();
    double scale = 0.0;
  };

  std::array<Multisine, kExcitationChannels> signals(const std::array<double, kExcitationChannels>& g,
                                                     const std::array<double, kExcitationChannels>& p) const {
    std::array<Multisine, kExcitationChannels> m;
    for (int c = 0; c < kExcitationChannels; ++c) {
      m[static_cast<std::size_t>(c)] = signal(c, g[static_cast<std::size_t>(c)], p[static_cast<std::size_t>(c)]);
    }
    return m;
  }

  Score score(const std::array<double, kExcitationChannels>& g, const std::array<double, kExcitationChannels>& p) {
    ++evaluations;
    const auto dev = deviation(signals(g, p));
    Score s;
    s.scale = largestScale(dev);
    if (s.scale <= 0.0) return s;
    s.gain = informationGain(fisherInformation(scaled(dev, s.scale), vehicle, information), prior_sigma);
    return s;
  }
};

std::string limitingName(const DesignCheck& check) {
  const LimitCheck* tightest = nullptr;
  for (const LimitCheck& c : check.limits.checks) {
    if (tightest == nullptr || c.margin < tightest->margin) tightest = &c;
  }
  if (tightest == nullptr || check.rotors.margin < tightest->margin) return "rotor_speed";
  return tightest->name;
}

/// A fraction as a percentage with three significant digits.
std::string percent(double fraction) {
  std::ostringstream out;
  out << std::setprecision(3) << fraction * 100.0;
  return out.str();
}

std::string violations(const DesignCheck& check) {
  std::string out = check.limits.violations();
  if (check.rotors.margin < -kFeasibilityRelTol) {
    out += (out.empty() ? "" : "; ") + std::string("rotor_speed outside the rotor range less rotor_margin at t = ") +
           std::to_string(check.rotors.t_s) + " s";
  }
  return out;
}

}  // namespace

double excitationTaper(double t_s, double duration_s, double ramp_s) {
  return smoothStep(t_s / ramp_s) * smoothStep((duration_s - t_s) / ramp_s);
}

ExcitationDesign designExcitation(const PlanExcitationConfig& config, const PlanOrderConfig& order,
                                  const DynamicLimits& limits, const Vehicle& vehicle) {
  const auto start = std::chrono::steady_clock::now();
  limits.validate();
  Evaluator ev{config, order, limits, vehicle, assignHarmonics(config), {}, {}, identificationPriorSigma(vehicle)};
  const int knots = static_cast<int>(std::ceil(config.duration_s / config.knot_interval_s - kExcitationHarmonicSlack));
  ev.durations_s.assign(static_cast<std::size_t>(knots), config.duration_s / knots);
  ev.information.rate_hz = config.information_rate_hz;
  ev.information.specific_force_noise_m_s2 = config.specific_force_noise_m_s2;
  ev.information.angular_acceleration_noise_rad_s2 = config.angular_acceleration_noise_rad_s2;

  std::array<double, kExcitationChannels> g{}, p{};
  Evaluator::Score best = ev.score(g, p);
  if (best.scale < config.min_amplitude_fraction) {
    // Name the limit that binds: the check at the smallest scale it refused.
    const auto dev = ev.deviation(ev.signals(g, p));
    const double refused = std::max(best.scale, kSmallestScale) * 2.0;
    const DesignCheck r =
        checkDesign(ev.scaled(dev, std::min(refused, 1.0)), vehicle, limits, config.rotor_margin,
                    kExcitationSearchSamplesPerKnot);
    throw ExcitationInfeasible(
        "the limits leave " + percent(best.scale) +
        " % of the requested excitation amplitudes, below min_amplitude_fraction " +
        percent(config.min_amplitude_fraction) + " % (limiting: " + limitingName(r) +
        (r.feasible() ? std::string() : ": " + violations(r)) +
        "); raise the limits, lower max_frequency or the amplitudes, or lengthen the ramps");
  }
  const double initial_gain = best.gain;
  // The compass search is local: start it from the best of a few spectral shapes (the same
  // slope on every channel), so that a band wider than the limits can use is not stuck with
  // its top harmonics at full amplitude.
  if (config.max_iterations > 0) {
    for (double slope : kStartSlopes) {
      std::array<double, kExcitationChannels> trial_p;
      trial_p.fill(slope);
      const Evaluator::Score s = ev.score(g, trial_p);
      if (s.gain > best.gain) {
        best = s;
        p = trial_p;
      }
    }
  }
  double step_g = kLogWeightStep, step_p = kSlopeStep;
  for (int pass = 0; pass < config.max_iterations && step_g >= kLogWeightStep * kSmallestStepFraction; ++pass) {
    bool improved = false;
    for (int c = 0; c < kExcitationChannels; ++c) {
      if (ev.channels.frequencies_hz[static_cast<std::size_t>(c)].empty() ||
          ev.channels.requested[static_cast<std::size_t>(c)] <= 0.0) {
        continue;
      }
      for (int which = 0; which < 2; ++which) {
        std::array<double, kExcitationChannels>& x = which == 0 ? g : p;
        const double step = which == 0 ? step_g : step_p;
        const double lo = which == 0 ? kMinLogWeight : kMinSlope;
        const double hi = which == 0 ? 0.0 : kMaxSlope;
        for (double dir : {1.0, -1.0}) {
          const double old = x[static_cast<std::size_t>(c)];
          const double trial = std::clamp(old + dir * step, lo, hi);
          if (trial == old) continue;
          x[static_cast<std::size_t>(c)] = trial;
          const Evaluator::Score s = ev.score(g, p);
          if (s.gain > best.gain) {
            best = s;
            improved = true;
            break;
          }
          x[static_cast<std::size_t>(c)] = old;
        }
      }
    }
    if (!improved) {
      step_g *= 0.5;
      step_p *= 0.5;
    }
  }

  const auto dev = ev.deviation(ev.signals(g, p));
  double scale = best.scale;
  PlannedTrajectory trajectory = ev.scaled(dev, scale);
  DesignCheck report;
  for (int i = 0; i < kFinalShrinkTries; ++i) {
    trajectory = ev.scaled(dev, scale);
    report = checkDesign(trajectory, vehicle, limits, config.rotor_margin, kExcitationFinalSamplesPerKnot);
    if (report.feasible()) break;
    scale *= kFinalShrink;
  }
  if (!report.feasible()) {
    throw ExcitationInfeasible("the designed excitation breaks the limits on the dense check: " + violations(report));
  }
  ExcitationDesign d{std::move(trajectory), ev.signals(g, p), g, p, scale, std::string(), initial_gain, 0.0,
                     ev.evaluations, report.limits, report.rotors.margin, ev.prior_sigma, IdentificationVector::Zero(), 0.0};
  for (Multisine& m : d.channels) {
    for (double& a : m.amplitudes) a *= d.scale;
  }
  d.limiting = d.scale >= 1.0 ? std::string("amplitude") : limitingName(report);
  const IdentificationMatrix F = fisherInformation(d.trajectory, vehicle, ev.information);
  d.gain = informationGain(F, ev.prior_sigma);
  d.posterior_sigma = posteriorSigma(F, ev.prior_sigma);
  d.solve_time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return d;
}

}  // namespace flemc
