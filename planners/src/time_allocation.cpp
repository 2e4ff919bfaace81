#include "flemc/planners/time_allocation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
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

std::vector<double> heuristicDurations(TrajectoryBuilder& builder, const DynamicLimits& limits) {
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

/// Rounds of the heuristic's final stretch, and the margin each round adds to the worst ratio.
constexpr int kFeasibleStretchRounds = 20;
constexpr double kFeasibleStretchMargin = 1e-3;
/// Stretch when a sample left the FL domain (no ratio to a limit exists there).
constexpr double kOutsideDomainStretch = 1.5;

/// Stretches all durations uniformly until the dense check passes: every limit eases as time
/// stretches by k (speed and body rates as 1/k, accelerations, tilt and torques as 1/k^2 near
/// rest boundaries), so k = the worst value / limit ratio (plus a margin) is always enough for
/// one round's violations. Gives up (the caller reports the violation) after a few rounds, e.g.
/// when fixed boundary derivatives do not scale with time.
void stretchUntilFeasible(TrajectoryBuilder& builder, const Vehicle& vehicle,
                          const DynamicLimits& limits, int check_samples, std::vector<double>& T) {
  for (int round = 0; round < kFeasibleStretchRounds; ++round) {
    if (builder.solve(T) != MinDerivativeStatus::kSuccess) return;
    const FeasibilityReport report =
        checkFeasibility(builder.trajectory(), vehicle, limits, check_samples);
    if (report.feasible) return;
    double k = report.inside_domain ? 1.0 : kOutsideDomainStretch;
    for (const LimitCheck& c : report.checks) {
      if (!c.satisfied) k = std::max(k, 1.0 - c.margin);
    }
    k *= 1.0 + kFeasibleStretchMargin;
    for (double& t : T) t *= k;
  }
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
  if (max_iterations < 1) fail("time_allocation.max_iterations must be >= 1");
  if (samples_per_segment < 2) fail("time_allocation.samples_per_segment must be >= 2");
  if (check_factor < 1) fail("time_allocation.check_factor must be >= 1");
  if (!(std::isfinite(penalty_weight) && penalty_weight > 0.0)) fail("penalty_weight must be > 0");
  if (!(std::isfinite(min_duration_s) && min_duration_s > 0.0)) fail("min_duration_s must be > 0");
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
  AllocationSummary summary;
  switch (options.method) {
    case AllocationMethod::kFixed:
      summary.durations_s.assign(fixed_durations_s.begin(), fixed_durations_s.end());
      summary.message = "fixed durations";
      break;
    case AllocationMethod::kHeuristic:
      summary.durations_s = heuristicDurations(builder, limits);
      stretchUntilFeasible(builder, vehicle, limits,
                           options.samples_per_segment * options.check_factor,
                           summary.durations_s);
      summary.message = "trapezoidal estimate, uniformly scaled to the velocity/acceleration "
                        "limits, then stretched until every limit holds on the dense check";
      break;
    case AllocationMethod::kNlopt:
      summary = allocateNlopt(builder, vehicle, limits, options, heuristicDurations(builder, limits));
      break;
    case AllocationMethod::kIpopt:
      summary = allocateIpopt(builder, vehicle, limits, options, heuristicDurations(builder, limits));
      break;
  }
  if (builder.solve(summary.durations_s) != MinDerivativeStatus::kSuccess) {
    summary.status = AllocationStatus::kSolverFailure;
    summary.message = "the minimum-derivative system is not positive definite at these durations";
  }
  summary.cost = builder.cost();
  summary.total_time_s = 0.0;
  for (double t : summary.durations_s) summary.total_time_s += t;
  summary.feasibility = checkFeasibility(builder.trajectory(), vehicle, limits,
                                         options.samples_per_segment * options.check_factor);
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
