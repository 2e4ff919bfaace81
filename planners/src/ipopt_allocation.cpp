// ipopt time allocation: hard limit constraints at sample points, exact Jacobian, a dense
// limited-memory BFGS approximation of the Lagrangian's Hessian (ipopt's own as the fallback).
#include <algorithm>
#include <string>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <utility>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "flemc/planners/allocation_constraints.hpp"
#include "flemc/planners/feasibility.hpp"
#include "flemc/planners/limited_memory_bfgs.hpp"
#include "flemc/planners/stall_rule.hpp"
#include "flemc/planners/time_allocation.hpp"

namespace flemc {

namespace {

// Ipopt's convergence tolerance (optimality of sum T to ~1e-6 relative) and constraint violation
// tolerance (constraints are scaled by their limits, so 1e-9 is a relative violation well inside
// the check's 1e-6).
constexpr double kIpoptTol = 1e-6;
constexpr double kIpoptConstraintTol = 1e-9;
// Ipopt treats |bound| >= 1e19 as no bound.
constexpr double kIpoptInfinity = 2e19;
// Upper bound of every duration relative to its initial value.
constexpr double kMaxDurationFactor = 50.0;
// Ipopt's bounds are tightened by this (scaled units, i.e. relative to the limit): ipopt relaxes
// bounds internally by ~1e-8 and the peaks are located to ~1e-14 in value, so the final check
// (1e-6 relative) holds with room to spare.
constexpr double kBoundMargin = 1e-7;
// Rows enter ipopt's constraint set when their closeness to the bound (0 at hover, 1 on it) is
// at least this at the current durations; rows farther away cannot be active near there. After a
// solve every row is checked and, if one is violated, the set is re-selected and solved again.
constexpr double kSelectCloseness = 0.1;
constexpr int kMaxSelectionRounds = 4;
// MUMPS ICNTL(7) = 0: approximate minimum degree ordering.
constexpr int kMumpsAmdOrdering = 0;
// MUMPS workspace beyond its own estimate, in percent (Ipopt's default is 1000): the KKT system
// here is tiny and re-allocating (page faulting) 10x its size every factorisation cost more than
// the factorisation; Ipopt doubles it and refactorises if MUMPS ever reports it too small.
constexpr int kMumpsMemPercent = 50;
// The stopping rule, besides ipopt's own, of a solve that follows a failed one at re-selected rows:
// the best objective among the points that meet every row (and so could be the answer) improved
// by less than kIpoptStallRelTol over kIpoptStallWindow iterations.
constexpr int kIpoptStallWindow = 100;
constexpr double kIpoptStallRelTol = 1e-3;
// Initial barrier parameter of the rounds that restart from a previous optimum.
constexpr double kWarmMuInit = 1e-4;

/// Rows of `all` (values g) with closeness >= kSelectCloseness, merged into `set` (sorted), and
/// in every segment at least its closest row: without one a segment's duration has no lower
/// bound in the solve (a start slowed far inside every limit once gave an empty set, and ipopt
/// shrank every duration to its minimum).
std::vector<PeakRow> selectRows(const AllocationConstraints& all, const Eigen::VectorXd& g,
                                const std::vector<PeakRow>& set) {
  std::vector<int> closest(static_cast<std::size_t>(all.allRows().back().segment + 1), -1);
  for (int i = 0; i < all.numConstraints(); ++i) {
    int& c = closest[static_cast<std::size_t>(all.row(i).segment)];
    if (c < 0 || all.rowCloseness(i, g[i]) > all.rowCloseness(c, g[c])) c = i;
  }
  std::vector<PeakRow> out;
  std::size_t k = 0;
  for (int i = 0; i < all.numConstraints(); ++i) {
    const PeakRow& r = all.row(i);
    const bool in_set = k < set.size() && set[k].segment == r.segment && set[k].window == r.window &&
                        set[k].limit == r.limit && set[k].is_max == r.is_max;
    if (in_set) ++k;
    if (in_set || all.rowCloseness(i, g[i]) >= kSelectCloseness ||
        closest[static_cast<std::size_t>(r.segment)] == i) {
      out.push_back(r);
    }
  }
  return out;
}

/// The NLP's objective at `durations_s`: sum T, or J + rho sum T with `solved` solved there (not
/// read for the time objective).
double allocationObjective(const AllocationOptions& options, const TrajectoryBuilder& solved,
                           std::span<const double> durations_s) {
  double total = 0.0;
  for (double t : durations_s) total += t;
  return options.objective == AllocationObjective::kTime ? total : solved.cost() + options.rho * total;
}

class TimeAllocationNlp : public Ipopt::TNLP {
 public:
  /// `every_row` (all peak rows, of which `constraints` holds the selected ones) judges the
  /// points kept by bestFeasiblePoint().
  TimeAllocationNlp(TrajectoryBuilder& builder, AllocationConstraints& constraints,
                    AllocationConstraints& every_row, const AllocationOptions& options,
                    std::vector<double> initial)
      : builder_(builder),
        constraints_(constraints),
        every_row_(every_row),
        options_(options),
        x_(std::move(initial)),
        banded_(constraints.jacobianIsBanded()),
        bfgs_(banded_ ? 1 : static_cast<int>(x_.size())) {
    upper_.resize(x_.size());
    for (std::size_t i = 0; i < x_.size(); ++i) upper_[i] = kMaxDurationFactor * x_[i];
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Ipopt::Index>(x_.size());
    m = constraints_.numConstraints();
    // Long plans: each row keeps its segment's band of columns, and ipopt approximates the
    // Hessian itself (limited-memory: a dense N x N block would make each KKT solve O(N^3)).
    nnz_jac_g = banded_ ? constraints_.jacobianNonZeros() : n * m;
    nnz_h_lag = banded_ ? 0 : n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = options_.min_duration_s;
      x_u[i] = std::max(upper_[i], 2.0 * options_.min_duration_s);
    }
    for (Ipopt::Index i = 0; i < m; ++i) {
      const bool is_max = constraints_.row(i).is_max;
      const double bound = constraints_.rowBound(i);
      g_l[i] = is_max ? -kIpoptInfinity : bound + kBoundMargin;
      g_u[i] = is_max ? bound - kBoundMargin : kIpoptInfinity;
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    if (init_x) std::copy(x_.begin(), x_.begin() + n, x);
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& f) override {
    if (new_x) forgetPoint();
    // The time objective needs no solve.
    if (options_.objective != AllocationObjective::kTime && !solveAt(n, x)) return false;
    f = allocationObjective(options_, builder_, std::span<const double>(x, static_cast<std::size_t>(n)));
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad) override {
    if (!objectiveGradient(n, x, new_x)) return false;
    std::copy(grad_f_.data(), grad_f_.data() + n, grad);
    return true;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override {
    if (!evaluateConstraints(n, x, new_x)) return false;
    std::copy(g_.data(), g_.data() + m, g);
    return true;
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      Ipopt::Index k = 0;
      for (Ipopt::Index r = 0; r < m; ++r) {
        const auto [first, count] = banded_ ? constraints_.jacobianColumns(constraints_.row(r).segment)
                                            : std::pair<int, int>(0, n);
        for (Ipopt::Index c = first; c < first + count; ++c, ++k) {
          rows[k] = r;
          cols[k] = c;
        }
      }
      return true;
    }
    if (!evaluateJacobian(n, x, new_x)) return false;
    if (banded_) {
      std::copy(band_values_.begin(), band_values_.end(), values);
      return true;
    }
    Ipopt::Index k = 0;
    for (Ipopt::Index r = 0; r < m; ++r) {
      for (Ipopt::Index c = 0; c < n; ++c) values[k++] = dg_dT_(r, c);
    }
    return true;
  }

  /// The limited-memory BFGS approximation of the Lagrangian's Hessian (IpoptHessian::kDense),
  /// updated with the step from the previous point ipopt asked about and the change of the
  /// Lagrangian's gradient (both gradients with the current multipliers, N&W 18.13).
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    if (values == nullptr) {
      Ipopt::Index k = 0;
      for (Ipopt::Index r = 0; r < n; ++r) {
        for (Ipopt::Index c = 0; c <= r; ++c, ++k) {
          rows[k] = r;
          cols[k] = c;
        }
      }
      return true;
    }
    if (!evaluateJacobian(n, x, new_x) || !objectiveGradient(n, x, false)) return false;
    const Eigen::Map<const Eigen::VectorXd> x_now(x, n), lambda_now(lambda, m);
    if (has_previous_ && x_now != previous_x_) {
      const Eigen::VectorXd s = x_now - previous_x_;
      const Eigen::VectorXd y = obj_factor * (grad_f_ - previous_grad_f_) +
                                (dg_dT_ - previous_dg_dT_).transpose() * lambda_now;
      bfgs_.update(s, y);
    }
    has_previous_ = true;
    previous_x_ = x_now;
    previous_grad_f_ = grad_f_;
    previous_dg_dT_ = dg_dT_;
    const Eigen::MatrixXd& B = bfgs_.matrix();
    Ipopt::Index k = 0;
    for (Ipopt::Index r = 0; r < n; ++r) {
      for (Ipopt::Index c = 0; c <= r; ++c) values[k++] = B(r, c);
    }
    return true;
  }

  /// With stopOnStall(): stops ipopt once the fastest point meeting every row has stalled
  /// (kIpoptStallWindow, kIpoptStallRelTol). Long follow_velocity walks wander between
  /// near-equal feasible points up to the iteration limit; allocateIpopt then takes the best.
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !(stall_ && stall_->stalled(best_feasible_objective_));
  }
  void stopOnStall() { stall_.emplace(kIpoptStallWindow, kIpoptStallRelTol); }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
  }

  const std::vector<double>& solution() const { return x_; }

  /// The point with the lowest objective among those ipopt evaluated that meet every peak row,
  /// selected or not (empty if none did): where ipopt stops without converging (long
  /// follow_velocity plans wander between feasible points up to the iteration limit), this is a
  /// flyable answer.
  const std::vector<double>& bestFeasiblePoint() const { return best_feasible_x_; }
  double bestFeasibleObjective() const { return best_feasible_objective_; }
  /// The same among the points that meet ipopt's (selected) rows: where none met every row, the
  /// rows it broke were not selected, and a round re-selected there can see them.
  const std::vector<double>& bestSelectedFeasiblePoint() const { return best_selected_x_; }

 private:
  /// Ipopt says x is a new point (whichever callback it calls first there): nothing cached holds.
  void forgetPoint() { solved_ = evaluated_ = jacobian_evaluated_ = false; }
  /// Solves the fixed-time problem at x unless it is already solved there.
  bool solveAt(Ipopt::Index n, const Ipopt::Number* x) {
    if (solved_) return solve_ok_;
    solved_ = true;
    current_.assign(x, x + n);
    solve_ok_ = builder_.solve(current_) == MinDerivativeStatus::kSuccess;
    return solve_ok_;
  }
  /// The objective's gradient at x in grad_f_.
  bool objectiveGradient(Ipopt::Index n, const Ipopt::Number* x, bool new_x) {
    if (new_x) forgetPoint();
    grad_f_.resize(n);
    if (options_.objective == AllocationObjective::kTime) {
      grad_f_.setOnes();
      return true;
    }
    if (!solveAt(n, x)) return false;
    minDerivativeCostGradient(builder_.positionProblem(), builder_.positionSolution(), dJ_dT_, dJ_dw_);
    grad_f_ = dJ_dT_.array() + options_.rho;
    return true;
  }
  /// Constraint values at x (the peaks' locations are kept for the Jacobian).
  bool evaluateConstraints(Ipopt::Index n, const Ipopt::Number* x, bool new_x) {
    if (new_x) forgetPoint();
    if (evaluated_) return evaluate_ok_;
    evaluated_ = true;
    evaluate_ok_ = solveAt(n, x) && constraints_.peakValues(builder_, g_);
    if (evaluate_ok_) rememberIfBestFeasible();
    return evaluate_ok_;
  }
  /// Keeps the current point (solved, selected rows' values in g_) if it has the lowest
  /// objective so far and meets every row. The unselected rows are evaluated only for such a
  /// candidate: one pass over the grid, small beside an iteration's Jacobian and KKT solve.
  void rememberIfBestFeasible() {
    const double objective = allocationObjective(options_, builder_, current_);
    if (!(objective < best_selected_objective_ || objective < best_feasible_objective_) ||
        constraints_.violatesARow(g_)) {
      return;
    }
    if (objective < best_selected_objective_) {
      best_selected_objective_ = objective;
      best_selected_x_ = current_;
    }
    if (!(objective < best_feasible_objective_) || !every_row_.peakValues(builder_, every_row_g_) ||
        every_row_.violatesARow(every_row_g_)) {
      return;
    }
    best_feasible_objective_ = objective;
    best_feasible_x_ = current_;
  }
  /// The Jacobian at x, only at the points where ipopt asks for it (trial points of the line
  /// search that it rejects need only the values).
  bool evaluateJacobian(Ipopt::Index n, const Ipopt::Number* x, bool new_x) {
    if (!evaluateConstraints(n, x, new_x)) return false;
    if (jacobian_evaluated_) return jacobian_ok_;
    jacobian_evaluated_ = true;
    jacobian_ok_ = banded_ ? constraints_.peakJacobianBand(builder_, band_values_)
                           : constraints_.peakJacobian(builder_, dg_dT_);
    return jacobian_ok_;
  }

  TrajectoryBuilder& builder_;
  AllocationConstraints& constraints_;
  AllocationConstraints& every_row_;
  const AllocationOptions& options_;
  std::vector<double> x_, upper_, current_;
  bool banded_;  ///< the Jacobian as its band (constraints_.jacobianColumns); ipopt's own Hessian
  std::vector<double> band_values_;
  bool solved_ = false, solve_ok_ = false, evaluated_ = false, evaluate_ok_ = false;
  bool jacobian_evaluated_ = false, jacobian_ok_ = false;
  Eigen::VectorXd g_, every_row_g_, dJ_dT_, grad_f_;
  Eigen::MatrixXd dg_dT_;
  LimitedMemoryBfgs bfgs_;
  bool has_previous_ = false;
  Eigen::VectorXd previous_x_, previous_grad_f_;
  Eigen::MatrixXd previous_dg_dT_;
  Eigen::Matrix3Xd dJ_dw_;
  std::vector<double> best_feasible_x_, best_selected_x_;
  double best_feasible_objective_ = std::numeric_limits<double>::infinity();
  double best_selected_objective_ = std::numeric_limits<double>::infinity();
  std::optional<StallRule> stall_;
};

const char* ipoptStatusText(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "solve succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    // ipopt's local infeasibility: from where it ran it found no point meeting every limit,
    // which does not prove that none exists (a 100-segment walk whose last iterate held every
    // limit on the dense check ended here).
    case Ipopt::Infeasible_Problem_Detected:
      return "infeasible problem detected (ipopt converged to a point of local infeasibility; the limits may still be achievable from another start)";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction becomes too small";
    case Ipopt::Diverging_Iterates: return "diverging iterates";
    case Ipopt::Maximum_Iterations_Exceeded: return "maximum iterations exceeded";
    case Ipopt::Restoration_Failed: return "restoration failed";
    case Ipopt::Error_In_Step_Computation: return "error in step computation";
    case Ipopt::Invalid_Number_Detected: return "invalid number detected";
    default: return "failure";
  }
}

/// The NLP's objective at `durations_s` (leaves `builder` solved there).
double objectiveAt(TrajectoryBuilder& builder, const AllocationOptions& options,
                   const std::vector<double>& durations_s) {
  if (options.objective != AllocationObjective::kTime &&
      builder.solve(durations_s) != MinDerivativeStatus::kSuccess) {
    return std::numeric_limits<double>::infinity();
  }
  return allocationObjective(options, builder, durations_s);
}

/// Whether `durations_s` (non-empty) holds every row of `all` and every limit on the dense
/// check that allocateTimes makes: a point of an unconverged solve is an answer only then
/// (follow_velocity plans have body-rate spikes narrow enough to pass between the rows' grid
/// points). Leaves `builder` solved there.
bool isFlyable(TrajectoryBuilder& builder, AllocationConstraints& all, const Vehicle& vehicle,
               const DynamicLimits& limits, const AllocationOptions& options,
               const std::vector<double>& durations_s) {
  if (durations_s.empty() || builder.solve(durations_s) != MinDerivativeStatus::kSuccess) return false;
  Eigen::VectorXd g;
  if (!all.evaluate(builder, g, nullptr) || all.violatesARow(g)) return false;
  return checkFeasibility(builder.trajectory(), vehicle, limits,
                          options.samples_per_segment * options.check_factor)
      .feasible;
}

}  // namespace

AllocationSummary allocateIpopt(TrajectoryBuilder& builder, const Vehicle& vehicle,
                                const DynamicLimits& limits, const AllocationOptions& options,
                                std::span<const double> initial_s, IpoptHessian hessian) {
  AllocationConstraints constraints(vehicle, limits, builder.problem(), options.samples_per_segment);
  constraints.setJacobianBand(options.jacobian_band_segments);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication();
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetNumericValue("tol", kIpoptTol);
  app->Options()->SetNumericValue("constr_viol_tol", kIpoptConstraintTol);
  const bool banded = constraints.jacobianIsBanded();
  app->Options()->SetIntegerValue(
      "max_iter", options.max_iterations > 0 ? options.max_iterations
                  : banded                   ? kIpoptAutomaticIterationsBanded
                                             : kIpoptAutomaticIterations);
  // The barrier update: adaptive on short plans (their tests and benchmarks were settled with
  // it); monotone (Fiacco-McCormick) on long ones, where with ipopt's limited-memory Hessian
  // adaptive took 2-4x the iterations (100- and 300-segment walks, docs/benchmarks.md).
  app->Options()->SetStringValue("mu_strategy", banded ? "monotone" : "adaptive");
  // AMD ordering: cheapest for this arrowhead KKT (few variables, dense constraint columns).
  app->Options()->SetIntegerValue("mumps_pivot_order", kMumpsAmdOrdering);
  app->Options()->SetIntegerValue("mumps_mem_percent", kMumpsMemPercent);
  AllocationSummary summary;
  summary.durations_s.assign(initial_s.begin(), initial_s.end());
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    summary.status = AllocationStatus::kSolverFailure;
    summary.message = "ipopt failed to initialise";
    return summary;
  }
  AllocationConstraints all(vehicle, limits, builder.problem(), options.samples_per_segment);
  Eigen::VectorXd g;
  std::vector<PeakRow> rows;
  std::vector<double> x = summary.durations_s;
  // Long plans: the banded Jacobian and ipopt's limited-memory Hessian (see TimeAllocationNlp).
  if (banded) hessian = IpoptHessian::kLimitedMemory;
  builder.solve(x);
  if (!all.evaluate(builder, g, nullptr)) {
    summary.status = AllocationStatus::kSolverFailure;
    summary.message = "ipopt: the initial durations leave the FL domain";
    return summary;
  }
  bool reselected_after_failure = false;
  // The fastest point meeting every row that a failed solve with the dense Hessian evaluated:
  // its retry's answer is compared with it.
  std::vector<double> dense_best;
  double dense_best_objective = std::numeric_limits<double>::infinity();
  for (int round = 0; round < kMaxSelectionRounds; ++round) {
    rows = selectRows(all, g, rows);
    constraints.setRows(rows);
    // Later rounds start at the previous optimum: a small barrier keeps them near it.
    if (round == 1) app->Options()->SetNumericValue("mu_init", kWarmMuInit);
    app->Options()->SetStringValue("hessian_approximation",
                                   hessian == IpoptHessian::kDense ? "exact" : "limited-memory");
    Ipopt::SmartPtr<TimeAllocationNlp> nlp = new TimeAllocationNlp(builder, constraints, all, options, x);
    if (reselected_after_failure && options.max_iterations == 0) nlp->stopOnStall();
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
    if (Ipopt::IsValid(app->Statistics())) summary.iterations += app->Statistics()->IterationCount();
    const bool ok = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
    summary.message = std::string("ipopt: ") + ipoptStatusText(status) + " (" +
                      std::to_string(constraints.numConstraints()) + " of " +
                      std::to_string(all.numConstraints()) + " peak constraints)";
    x = nlp->solution();
    if (!ok && hessian == IpoptHessian::kLimitedMemory &&
        isFlyable(builder, all, vehicle, limits, options, nlp->bestFeasiblePoint())) {
      // Not converged, but it passed through points that meet every limit: the fastest of them
      // is a flyable plan if it passes the dense check too. Only with ipopt's own Hessian: a
      // failure with flemc's dense one is first solved again with ipopt's.
      x = nlp->bestFeasiblePoint();
      summary.converged = false;
      summary.message += "; the plan is the fastest point it evaluated that meets every peak "
                         "constraint and the dense check (objective " +
                         std::to_string(nlp->bestFeasibleObjective()) + "), not a proven optimum";
      break;
    }
    if (!ok && hessian == IpoptHessian::kLimitedMemory && round + 1 < kMaxSelectionRounds &&
        !nlp->bestSelectedFeasiblePoint().empty()) {
      // Its feasible points broke rows it was not given: select them there and solve again.
      x = nlp->bestSelectedFeasiblePoint();
      builder.solve(x);
      if (all.evaluate(builder, g, nullptr)) {
        summary.message += "; re-selecting its rows at the fastest point meeting them";
        reselected_after_failure = true;
        continue;
      }
    }
    if (!ok) {
      summary.status = AllocationStatus::kSolverFailure;
      if (hessian == IpoptHessian::kDense && nlp->bestFeasibleObjective() < dense_best_objective) {
        dense_best = nlp->bestFeasiblePoint();
        dense_best_objective = nlp->bestFeasibleObjective();
      }
      break;
    }
    builder.solve(x);
    if (!all.evaluate(builder, g, nullptr)) break;  // the final check reports it
    if (!all.violatesARow(g)) break;
  }
  summary.durations_s = x;
  if (summary.status == AllocationStatus::kSolverFailure && banded) {
    // Long follow_velocity walks end here (docs/benchmarks.md); nlopt ends feasible on them.
    summary.message += "; on plans of more than " + std::to_string(2 * constraints.jacobianBand() + 1) +
                       " segments time_allocation.method: nlopt may succeed where ipopt does not";
  }
  if (summary.status == AllocationStatus::kSolverFailure && hessian == IpoptHessian::kDense) {
    // ipopt's line search can reset its own limited-memory update, not ours: on the rare plans
    // where a solve fails with the dense one (seen on follow_velocity plans, whose peaks switch
    // non-smoothly) the whole allocation is solved again with ipopt's.
    AllocationSummary retry = allocateIpopt(builder, vehicle, limits, options, initial_s,
                                            IpoptHessian::kLimitedMemory);
    retry.iterations += summary.iterations;
    retry.message += "; retried with ipopt's limited-memory Hessian after: " + summary.message;
    const bool retry_unanswered = retry.status == AllocationStatus::kSolverFailure || !retry.converged;
    if (retry_unanswered && isFlyable(builder, all, vehicle, limits, options, dense_best) &&
        (retry.status == AllocationStatus::kSolverFailure ||
         dense_best_objective < objectiveAt(builder, options, retry.durations_s))) {
      // Neither solve converged, and the first one passed through a faster feasible point.
      retry.status = AllocationStatus::kSuccess;
      retry.converged = false;
      retry.durations_s = dense_best;
      retry.message += "; the plan is the fastest point the first solve evaluated that meets every "
                       "peak constraint and the dense check (objective " +
                       std::to_string(dense_best_objective) + "), not a proven optimum";
    }
    return retry;
  }
  return summary;
}

}  // namespace flemc
