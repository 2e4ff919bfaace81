// nlopt time allocation: minimise J(T) + rho sum T + penalties over log T with L-BFGS.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <nlopt.hpp>

#include "flemc/planners/allocation_constraints.hpp"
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
// Upper bound of every duration relative to its initial value.
constexpr double kMaxDurationFactor = 50.0;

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
  return f;
}

}  // namespace

AllocationSummary allocateNlopt(TrajectoryBuilder& builder, const Vehicle& vehicle,
                                const DynamicLimits& limits, const AllocationOptions& options,
                                std::span<const double> initial_s) {
  const int n = builder.numSegments();
  AllocationConstraints constraints(vehicle, limits, builder.problem(), options.samples_per_segment);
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
  opt.set_maxeval(options.max_iterations);
  std::vector<double> z(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) z[i] = std::log(std::max(initial_s[i], options.min_duration_s));
  AllocationSummary summary;
  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(z, f);
    summary.message = "nlopt L-BFGS: " + std::string(r == nlopt::MAXEVAL_REACHED ? "evaluation limit reached"
                                                                                 : "converged");
  } catch (const nlopt::roundoff_limited&) {
    summary.message = "nlopt L-BFGS: converged (roundoff limited)";
  } catch (const std::exception& e) {
    summary.status = AllocationStatus::kSolverFailure;
    summary.message = std::string("nlopt failed: ") + e.what();
  }
  summary.iterations = ctx.evaluations;
  summary.durations_s.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) summary.durations_s[i] = std::exp(z[i]);
  if (!ctx.best_T.empty() && ctx.best_f < f) {
    summary.durations_s = ctx.best_T;
    summary.message += " (at its best point inside the FL domain: it ended on a trial step outside)";
  }
  return summary;
}

}  // namespace flemc
