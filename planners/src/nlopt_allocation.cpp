// nlopt time allocation: minimise J(T) + rho sum T + penalties over log T with L-BFGS.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <nlopt.hpp>

#include "flemc/planners/allocation_constraints.hpp"
#include "flemc/planners/stall_rule.hpp"
#include "flemc/planners/time_allocation.hpp"

namespace flemc {

namespace {

// Relative objective change at which L-BFGS stops.
constexpr double kNloptFtolRel = 1e-10;
// Relative step in log T at which L-BFGS stops.
constexpr double kNloptXtolRel = 1e-8;
// Objective returned (relative to the initial one) where a sample leaves the FL domain: far above
// any feasible value, so the line search backs off.
constexpr double kOutsideDomainObjective = 1e6;
// The penalty sees a row only where it breaks its bound, so only rows whose grid peak is this
// close to it (0 at hover, 1 on it) are refined to their exact peak (ipopt's smooth constraints
// keep kPeakRefineCloseness). With constant and waypoint yaw the result is the same to every
// digit on random walks of 10 and 100 segments (docs/performance.md). Not with follow_velocity:
// its body rate has narrow spikes between grid points, so rows far from their bound on the grid
// can break it; it keeps the default. What the grid still misses, the dense check after the
// solve finds and stretches like any overshoot.
constexpr double kNloptPeakRefineCloseness = 0.9;
// Upper bound of every duration relative to its initial value.
constexpr double kMaxDurationFactor = 50.0;

// The automatic budget (max_iterations = 0). A fixed count does not fit every size: 200
// evaluations converge a 10-segment walk but leave a 100-segment one 2-50 % above its optimum
// (follow_velocity yaw needed 3915 evaluations at N = 100). So L-BFGS runs until its best
// objective improves by less than kStallRelTol over kStallWindow evaluations (at N = 1000,
// constant yaw, 1217 evaluations, 0.7 % above the value after 3000), capped at
// kEvaluationsPerSegment per segment (at least kMinEvaluations) for a run that keeps creeping.
constexpr int kStallWindow = 100;
constexpr double kStallRelTol = 1e-3;
constexpr int kEvaluationsPerSegment = 20;
constexpr int kMinEvaluations = 400;

struct NloptContext {
  TrajectoryBuilder* builder = nullptr;
  AllocationConstraints* constraints = nullptr;
  const AllocationOptions* options = nullptr;
  double objective_scale = 1.0;  ///< J + rho sum T at the initial durations
  int evaluations = 0;
  std::vector<double> T;
  /// The best point evaluated inside the FL domain: L-BFGS can end on a trial point outside it
  /// (there it sees a flat objective and reports convergence), so the result is taken from here.
  std::vector<double> best_T;
  double best_f = std::numeric_limits<double>::infinity();
  Eigen::VectorXd dJ_dT, g, dP_dT;
  Eigen::Matrix3Xd dJ_dw;
  /// The automatic budget's stopping rule (null with a user's max_iterations).
  StallRule* stall = nullptr;
  nlopt::opt* opt = nullptr;
  bool stopped_by_stall = false;
};

/// J + rho sum T and its gradient w.r.t. T (T already in ctx.T, builder solved).
double costAndTime(NloptContext& ctx, Eigen::VectorXd* grad_T) {
  double total = 0.0;
  for (double t : ctx.T) total += t;
  if (grad_T != nullptr) {
    minDerivativeCostGradient(ctx.builder->positionProblem(), ctx.builder->positionSolution(), ctx.dJ_dT,
                              ctx.dJ_dw);
    *grad_T = ctx.dJ_dT.array() + ctx.options->rho;
  }
  return ctx.builder->cost() + ctx.options->rho * total;
}

double objective(const std::vector<double>& z, std::vector<double>& grad, void* data) {
  NloptContext& ctx = *static_cast<NloptContext*>(data);
  ++ctx.evaluations;
  const int n = static_cast<int>(z.size());
  for (int i = 0; i < n; ++i) ctx.T[i] = std::exp(z[i]);
  const bool want_grad = !grad.empty();
  if (ctx.builder->solve(ctx.T) != MinDerivativeStatus::kSuccess) {
    std::fill(grad.begin(), grad.end(), 0.0);
    return kOutsideDomainObjective * ctx.objective_scale;
  }
  Eigen::VectorXd grad_T;
  double f = costAndTime(ctx, want_grad ? &grad_T : nullptr);
  if (!ctx.constraints->peakValues(*ctx.builder, ctx.g)) {
    std::fill(grad.begin(), grad.end(), 0.0);
    return kOutsideDomainObjective * ctx.objective_scale;
  }
  // Quadratic penalty on the scaled violation of every peak row.
  const double w = ctx.options->penalty_weight * ctx.objective_scale;
  Eigen::VectorXd dP_dg = Eigen::VectorXd::Zero(ctx.g.size());
  for (Eigen::Index i = 0; i < ctx.g.size(); ++i) {
    const int r = static_cast<int>(i);
    const double viol = ctx.constraints->rowViolation(r, ctx.g[i]);
    if (viol > 0.0) {
      f += w * viol * viol;
      dP_dg[i] = 2.0 * w * viol * (ctx.constraints->row(r).is_max ? 1.0 : -1.0);
    }
  }
  if (want_grad) {
    // Only the violated rows have dP/dg != 0: their Jacobian rows are all the gradient needs.
    if (!ctx.constraints->peakJacobianTransposeTimes(*ctx.builder, dP_dg, ctx.dP_dT)) {
      std::fill(grad.begin(), grad.end(), 0.0);
      return kOutsideDomainObjective * ctx.objective_scale;
    }
    grad_T += ctx.dP_dT;
    for (int i = 0; i < n; ++i) grad[i] = grad_T[i] * ctx.T[i];  // d/dlogT = T d/dT
  }
  if (f < ctx.best_f) {
    ctx.best_f = f;
    ctx.best_T = ctx.T;
  }
  if (ctx.stall != nullptr && ctx.stall->stalled(ctx.best_f)) {
    ctx.stopped_by_stall = true;
    ctx.opt->force_stop();  // optimize() then throws nlopt::forced_stop; the result is best_T
  }
  return f;
}

}  // namespace

AllocationSummary allocateNlopt(TrajectoryBuilder& builder, const Vehicle& vehicle,
                                const DynamicLimits& limits, const AllocationOptions& options,
                                std::span<const double> initial_s) {
  const int n = builder.numSegments();
  AllocationConstraints constraints(vehicle, limits, builder.problem(), options.samples_per_segment);
  if (builder.problem().yaw_mode != YawMode::kFollowVelocity) {
    constraints.setPeakRefineCloseness(kNloptPeakRefineCloseness);
  }
  NloptContext ctx;
  ctx.builder = &builder;
  ctx.constraints = &constraints;
  ctx.options = &options;
  ctx.T.assign(initial_s.begin(), initial_s.end());
  builder.solve(ctx.T);
  ctx.objective_scale = std::max(costAndTime(ctx, nullptr), 1e-12);

  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(n));
  opt.set_min_objective(objective, &ctx);
  opt.set_lower_bounds(std::log(options.min_duration_s));
  std::vector<double> upper(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) upper[i] = std::log(kMaxDurationFactor * std::max(initial_s[i], options.min_duration_s));
  opt.set_upper_bounds(upper);
  opt.set_ftol_rel(kNloptFtolRel);
  opt.set_xtol_rel(kNloptXtolRel);
  const bool automatic = options.max_iterations == 0;
  StallRule stall(kStallWindow, kStallRelTol);
  const int budget =
      automatic ? std::max(kMinEvaluations, kEvaluationsPerSegment * n) : options.max_iterations;
  opt.set_maxeval(budget);
  ctx.opt = &opt;
  if (automatic) ctx.stall = &stall;
  std::vector<double> z(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) z[i] = std::log(std::max(initial_s[i], options.min_duration_s));
  AllocationSummary summary;
  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(z, f);
    summary.converged = r != nlopt::MAXEVAL_REACHED;
    summary.message = "nlopt L-BFGS: " + std::string(r == nlopt::MAXEVAL_REACHED
                                                         ? "evaluation limit (" + std::to_string(budget) +
                                                               ") reached before it converged"
                                                         : "converged");
  } catch (const nlopt::forced_stop&) {  // only the stall rule forces a stop
    char text[160];
    std::snprintf(text, sizeof(text),
                  "nlopt L-BFGS: stopped after %d evaluations, its best objective improving by less "
                  "than %g%% over the last %d",
                  ctx.evaluations, 100.0 * kStallRelTol, kStallWindow);
    summary.message = text;
  } catch (const nlopt::roundoff_limited&) {
    summary.message = "nlopt L-BFGS: converged (roundoff limited)";
  } catch (const std::exception& e) {
    summary.status = AllocationStatus::kSolverFailure;
    summary.message = std::string("nlopt failed: ") + e.what();
  }
  summary.iterations = ctx.evaluations;
  summary.durations_s.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) summary.durations_s[i] = std::exp(z[i]);
  if (ctx.stopped_by_stall) {
    summary.durations_s = ctx.best_T;  // a forced stop leaves z unspecified
  } else if (!ctx.best_T.empty() && ctx.best_f < f) {
    summary.durations_s = ctx.best_T;
    summary.message += " (at its best point inside the FL domain: it ended on a trial step outside)";
  }
  return summary;
}

}  // namespace flemc
