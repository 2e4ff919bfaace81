#include "flemc/planners/time_allocation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "flemc/model/flat_map.hpp"

namespace flemc {

namespace {

// The heuristic's uniform time scale is settled when it changes the durations by less than this.
constexpr double kHeuristicScaleTol = 1e-3;
constexpr int kHeuristicMaxRounds = 8;
// Points per segment on which the heuristic measures |v| and |a|.
constexpr int kHeuristicSamplesPerSegment = 32;

std::string format(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", x);
  return text;
}

}  // namespace

std::vector<double> heuristicEstimate(TrajectoryBuilder& builder, const DynamicLimits& limits) {
  std::vector<double> T = trapezoidalDurations(builder.problem().waypoints_W, limits);
  for (int round = 0; round < kHeuristicMaxRounds; ++round) {
    if (builder.solve(T) != MinDerivativeStatus::kSuccess) break;
    const PiecewisePolynomial<3>& p = builder.positionSolution().polynomial;
    double v = 0.0, a = 0.0;
    for (int s = 0; s < p.numSegments(); ++s) {
      for (int i = 0; i <= kHeuristicSamplesPerSegment; ++i) {
        const double tau = p.duration(s) * i / kHeuristicSamplesPerSegment;
        v = std::max(v, p.evaluateLocal(s, tau, 1).norm());
        a = std::max(a, p.evaluateLocal(s, tau, 2).norm());
      }
    }
    // Scaling all durations by s scales v by 1/s and a by 1/s^2 (exactly at rest boundaries).
    const double scale = std::max(v / limits.max_velocity_m_s, std::sqrt(a / limits.max_acceleration_m_s2));
    if (!(scale > 0.0) || std::abs(scale - 1.0) < kHeuristicScaleTol) break;
    for (double& t : T) t *= scale;
  }
  return T;
}

namespace {

/// Rounds of the stretch, and the margin each round adds to the worst ratio.
constexpr int kStretchRounds = 40;
constexpr double kFeasibleStretchMargin = 1e-3;
/// Stretch when a sample left the FL domain (no ratio to a limit exists there).
constexpr double kOutsideDomainStretch = 1.5;
/// The stretch a round scores for a segment outside the FL domain: worse than any limit breach.
constexpr double kOutsideDomainScore = 1e3;

/// The most time (share of the total) the dense-check repair may add to an optimiser's result:
/// its overshoots between grid points cost a few 1e-4 (measured on random walks of 10-1000
/// segments); far more means the optimiser ended away from a feasible optimum, which is reported.
constexpr double kMaxRepairStretch = 0.05;

/// The largest stretch a segment still needs (1 when the check passes).
double largestStretch(const FeasibilityReport& report) {
  double worst = 1.0;
  for (std::size_t s = 0; s < report.segment_stretch.size(); ++s) {
    worst = std::max(worst, report.segment_inside_domain[s] ? report.segment_stretch[s]
                                                            : kOutsideDomainScore);
  }
  return worst;
}

/// nlopt starts from the made-feasible heuristic when the plain one needs more than this
/// stretch somewhere: a 50x yaw-rate overshoot of a follow_velocity turn costs more penalty
/// than a trial step out of the FL domain, so L-BFGS walked out of the domain and stopped there.
constexpr double kNloptFarFromFeasibleStretch = 2.0;

/// What the repair of the dense check did.
struct StretchOutcome {
  bool feasible = false;
  int segments_stretched = 0;  ///< segments whose duration grew
  double added_time_s = 0.0;   ///< total duration added
};

/// Stretches durations until the dense check passes, where the limits are broken: each segment
/// that breaks a limit (or leaves the FL domain), with its neighbours up to `reach` segments away,
/// by the stretch the dense check estimates for it (plus a margin). A slow corner or a yaw turn then costs time
/// where it is, not on the whole plan (a uniform stretch made a follow_velocity walk 16x longer
/// than needed). Stretching one segment alone can make it faster (the smooth solve moves speed
/// into it from its short neighbours), so a round that does not lower the largest stretch is
/// undone and the reach doubles; once it spans the plan the stretch is uniform, where every limit
/// eases (speed and body rates as 1/k, accelerations, tilt and torques as 1/k^2 near rest
/// boundaries). Gives up (the caller reports the violation) after its rounds, e.g. when fixed
/// boundary derivatives do not scale with time. `first_reach` >= the segment count starts
/// uniform.
StretchOutcome stretchFrom(TrajectoryBuilder& builder, const Vehicle& vehicle,
                           const DynamicLimits& limits, int check_samples, int first_reach,
                           std::vector<double>& T) {
  const std::vector<double> initial = T;
  const int n = static_cast<int>(T.size());
  const auto finish = [&](bool feasible) {
    StretchOutcome out;
    out.feasible = feasible;
    for (std::size_t i = 0; i < T.size(); ++i) {
      out.added_time_s += T[i] - initial[i];
      if (T[i] > initial[i]) ++out.segments_stretched;
    }
    return out;
  };
  if (builder.solve(T) != MinDerivativeStatus::kSuccess) return finish(false);
  FeasibilityReport accepted = checkFeasibility(builder.trajectory(), vehicle, limits, check_samples);
  std::vector<double> candidate(T.size());
  int reach = first_reach;
  for (int round = 0; round < kStretchRounds && !accepted.feasible; ++round) {
    const bool uniform = reach >= n;
    std::vector<double> factor(T.size(), 1.0);
    for (int s = 0; s < n; ++s) {
      double f = 1.0;
      if (!accepted.segment_inside_domain[s]) {
        f = kOutsideDomainStretch;
      } else if (accepted.segment_stretch[s] > 1.0) {
        f = accepted.segment_stretch[s] * (1.0 + kFeasibleStretchMargin);
      }
      if (f == 1.0) continue;
      const int from = uniform ? 0 : std::max(0, s - reach);
      const int to = uniform ? n - 1 : std::min(n - 1, s + reach);
      for (int i = from; i <= to; ++i) factor[i] = std::max(factor[i], f);
    }
    if (uniform) {  // one factor, the largest, for every segment
      const double k = *std::max_element(factor.begin(), factor.end());
      std::fill(factor.begin(), factor.end(), k);
    }
    for (int i = 0; i < n; ++i) candidate[i] = T[i] * factor[i];
    if (builder.solve(candidate) != MinDerivativeStatus::kSuccess) {
      if (uniform) break;
      reach = std::max(1, 2 * reach);
      continue;
    }
    FeasibilityReport report = checkFeasibility(builder.trajectory(), vehicle, limits, check_samples);
    // A uniform stretch always eases the limits: it is kept even when the sampled worst stretch
    // moved the wrong way (it only can through sampling), so the loop cannot stall there.
    if (uniform || report.feasible || largestStretch(report) < largestStretch(accepted)) {
      T = candidate;
      accepted = std::move(report);
    } else {
      reach = std::max(1, 2 * reach);
    }
  }
  return finish(accepted.feasible);
}

/// The local stretch and the uniform one from the same durations; keeps the shorter feasible
/// plan (neither always wins: follow_velocity yaw blends with speed, so slowing a segment can
/// sharpen its turn, and the local stretch then chases it), else the local attempt.
StretchOutcome stretchUntilFeasible(TrajectoryBuilder& builder, const Vehicle& vehicle,
                                    const DynamicLimits& limits, int check_samples,
                                    std::vector<double>& T) {
  std::vector<double> uniform_T = T;
  const StretchOutcome local = stretchFrom(builder, vehicle, limits, check_samples, 0, T);
  if (local.segments_stretched == 0) return local;
  const StretchOutcome uniform = stretchFrom(builder, vehicle, limits, check_samples,
                                             static_cast<int>(T.size()), uniform_T);
  if (uniform.feasible && (!local.feasible || uniform.added_time_s < local.added_time_s)) {
    T = std::move(uniform_T);
    return uniform;
  }
  return local;
}

}  // namespace

const char* methodName(AllocationMethod method) {
  switch (method) {
    case AllocationMethod::kFixed: return "fixed";
    case AllocationMethod::kHeuristic: return "heuristic";
    case AllocationMethod::kNlopt: return "nlopt";
    case AllocationMethod::kIpopt: return "ipopt";
  }
  return "?";
}

void AllocationOptions::validate() const {
  const auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (!(std::isfinite(rho) && rho >= 0.0)) fail("time_allocation.rho must be finite and >= 0");
  if (objective == AllocationObjective::kCostAndTime && method == AllocationMethod::kIpopt && rho == 0.0) {
    // J alone has no minimum at finite durations (it decreases as T grows).
    fail("time_allocation.rho must be > 0 with objective cost_and_time");
  }
  if (method == AllocationMethod::kNlopt && rho <= 0.0) {
    fail("time_allocation.rho must be > 0 for nlopt (J alone is minimised by T -> infinity)");
  }
  if (max_iterations < 0) fail("time_allocation.max_iterations must be >= 0 (0: automatic)");
  if (samples_per_segment < 2) fail("time_allocation.samples_per_segment must be >= 2");
  if (check_factor < 1) fail("time_allocation.check_factor must be >= 1");
  if (!(std::isfinite(penalty_weight) && penalty_weight > 0.0)) fail("penalty_weight must be > 0");
  if (!(std::isfinite(min_duration_s) && min_duration_s > 0.0)) fail("min_duration_s must be > 0");
  if (jacobian_band_segments < 1) fail("jacobian_band_segments must be >= 1");
}

void checkBoundaryLimits(const PlanProblem& problem, const Vehicle& vehicle, const DynamicLimits& limits) {
  const FlatMap flat_map(vehicle.mass_kg, vehicle.inertia_kgm2);
  const auto check = [&](const std::string& where, const Vec3& v, const Vec3& a, const Vec3& jerk) {
    const auto fail = [&](const std::string& what) {
      throw std::invalid_argument(where + ": " + what + ": no trajectory can meet the limits");
    };
    if (v.norm() > limits.max_velocity_m_s) {
      fail("speed " + format(v.norm()) + " m/s exceeds limits.max_velocity = " +
           format(limits.max_velocity_m_s) + " m/s");
    }
    if (a.norm() > limits.max_acceleration_m_s2) {
      fail("acceleration " + format(a.norm()) + " m/s^2 exceeds limits.max_acceleration = " +
           format(limits.max_acceleration_m_s2) + " m/s^2");
    }
    FlatOutputs y;
    y.v_W = v;
    y.a_W = a;
    y.jerk_W = jerk;
    const FlatMapResult r = flat_map.evaluate(y);
    if (r.status != DomainStatus::kInside) fail(std::string("outside the FL domain (") + describe(r.status) + ")");
    if (r.x.zeta < limits.min_zeta_m_s2 || r.x.zeta > limits.max_zeta_m_s2) {
      fail("thrust zeta = " + format(r.x.zeta) + " m/s^2 outside the vehicle's range [" +
           format(limits.min_zeta_m_s2) + ", " + format(limits.max_zeta_m_s2) + "]");
    }
    const double tilt = std::acos(std::clamp(r.cos_tilt, -1.0, 1.0));
    if (tilt > limits.max_tilt_rad) {
      fail("tilt " + format(tilt) + " rad exceeds limits.max_tilt = " + format(limits.max_tilt_rad) + " rad");
    }
    if (r.x.w_B.head<2>().norm() > limits.max_body_rate_xy_rad_s) {
      fail("body rate |w_xy| = " + format(r.x.w_B.head<2>().norm()) + " rad/s exceeds limits.max_body_rate_xy");
    }
  };
  const auto column = [](const Eigen::Matrix3Xd& m, int c) -> Vec3 {
    return c < m.cols() ? Vec3(m.col(c)) : Vec3::Zero();
  };
  check("start", column(problem.start_derivatives_W, 0), column(problem.start_derivatives_W, 1),
        column(problem.start_derivatives_W, 2));
  check("end", column(problem.end_derivatives_W, 0), column(problem.end_derivatives_W, 1),
        column(problem.end_derivatives_W, 2));
  for (const FixedDerivative<3>& c : problem.fixed) {
    const std::string where = "waypoint " + std::to_string(c.waypoint);
    if (c.order == 1 && c.value.norm() > limits.max_velocity_m_s) {
      throw std::invalid_argument(where + ": fixed speed " + format(c.value.norm()) +
                                  " m/s exceeds limits.max_velocity: no trajectory can meet the limits");
    }
    if (c.order == 2 && c.value.norm() > limits.max_acceleration_m_s2) {
      throw std::invalid_argument(where + ": fixed acceleration " + format(c.value.norm()) +
                                  " m/s^2 exceeds limits.max_acceleration: no trajectory can meet the limits");
    }
  }
}

std::vector<double> trapezoidalDurations(const Eigen::Matrix3Xd& waypoints_W, const DynamicLimits& limits) {
  const double v = limits.max_velocity_m_s, a = limits.max_acceleration_m_s2;
  std::vector<double> T(static_cast<std::size_t>(waypoints_W.cols() - 1));
  for (std::size_t i = 0; i < T.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    const double d = (waypoints_W.col(c + 1) - waypoints_W.col(c)).norm();
    // Accelerate at a to v, cruise, brake at a; a triangle when the segment is too short.
    T[i] = d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
  }
  return T;
}

AllocationSummary allocateTimes(TrajectoryBuilder& builder, const Vehicle& vehicle,
                                const DynamicLimits& limits, const AllocationOptions& options,
                                std::span<const double> fixed_durations_s) {
  options.validate();
  limits.validate();
  checkBoundaryLimits(builder.problem(), vehicle, limits);
  const auto start = std::chrono::steady_clock::now();
  const int check_samples = options.samples_per_segment * options.check_factor;
  AllocationSummary summary;
  switch (options.method) {
    case AllocationMethod::kFixed:
      summary.durations_s.assign(fixed_durations_s.begin(), fixed_durations_s.end());
      summary.message = "fixed durations";
      break;
    case AllocationMethod::kHeuristic:
      summary.durations_s = heuristicEstimate(builder, limits);
      summary.message = "trapezoidal estimate, uniformly scaled to the velocity/acceleration limits";
      break;
    case AllocationMethod::kNlopt:
    case AllocationMethod::kIpopt: {
      // The optimisers start from the heuristic estimate, or where it leaves the FL domain (a
      // follow_velocity turn), from the estimate made feasible; nlopt also where the estimate is
      // far from feasible (its penalty there outweighs leaving the domain). Not always from the
      // feasible one: a start far inside every limit selects few of ipopt's rows, and it then
      // shrinks durations into limits it does not see; it ends slower or fails from there.
      std::vector<double> start = heuristicEstimate(builder, limits);
      const bool nlopt = options.method == AllocationMethod::kNlopt;
      bool made_feasible = builder.solve(start) != MinDerivativeStatus::kSuccess;
      if (!made_feasible) {
        const FeasibilityReport at_start =
            checkFeasibility(builder.trajectory(), vehicle, limits, check_samples);
        made_feasible = !at_start.inside_domain ||
                        (nlopt && largestStretch(at_start) > kNloptFarFromFeasibleStretch);
      }
      if (made_feasible) {
        stretchUntilFeasible(builder, vehicle, limits, check_samples, start);
      }
      summary = options.method == AllocationMethod::kNlopt
                    ? allocateNlopt(builder, vehicle, limits, options, start)
                    : allocateIpopt(builder, vehicle, limits, options, start);
      break;
    }
  }
  // The optimisers see the limits on a grid of samples_per_segment points (nlopt as penalties):
  // a peak between grid points, or a penalty's small overshoot, can break a limit on the denser
  // check. The heuristic scaled only speed and acceleration. The segments that break a limit are
  // stretched until the dense check holds, so that a success always means a feasible plan; the
  // message says what it cost. An optimiser's result that would need more than
  // kMaxRepairStretch of extra time is not repaired but reported (its answer is not near a
  // feasible optimum). Fixed durations are the user's.
  if (options.method != AllocationMethod::kFixed && summary.status == AllocationStatus::kSuccess) {
    std::vector<double> repaired = summary.durations_s;
    const StretchOutcome repair =
        stretchUntilFeasible(builder, vehicle, limits, check_samples, repaired);
    double total = 0.0;
    for (double t : summary.durations_s) total += t;
    const bool optimiser = options.method != AllocationMethod::kHeuristic;
    if (repair.feasible && repair.segments_stretched > 0 &&
        (!optimiser || repair.added_time_s <= kMaxRepairStretch * total)) {
      summary.durations_s = std::move(repaired);
      summary.message += "; stretched " + std::to_string(repair.segments_stretched) + " of " +
                         std::to_string(summary.durations_s.size()) +
                         " segments until every limit holds on the dense check (+" +
                         format(repair.added_time_s) + " s, " +
                         format(100.0 * repair.added_time_s / total) + "%)";
    } else if (repair.feasible && repair.segments_stretched > 0) {
      summary.message += "; the dense check needs " + format(repair.added_time_s) +
                         " s more (" + format(100.0 * repair.added_time_s / total) +
                         "%), above the " + format(100.0 * kMaxRepairStretch) +
                         "% a repair may add to an optimiser's result";
    }
  }
  if (builder.solve(summary.durations_s) != MinDerivativeStatus::kSuccess) {
    summary.status = AllocationStatus::kSolverFailure;
    summary.message = "the minimum-derivative system is not positive definite at these durations";
  }
  summary.cost = builder.cost();
  summary.total_time_s = 0.0;
  for (double t : summary.durations_s) summary.total_time_s += t;
  summary.feasibility = checkFeasibility(builder.trajectory(), vehicle, limits, check_samples);
  if (summary.status == AllocationStatus::kSuccess && !summary.feasibility.feasible) {
    summary.status = AllocationStatus::kLimitsViolated;
    summary.message += (summary.message.empty() ? "" : "; ") +
                       std::string("limits violated: ") + summary.feasibility.violations();
  }
  summary.solve_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace flemc
