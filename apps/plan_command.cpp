// flemc plan CONFIG -o DIR: plan the config's `plan:` section for its vehicle and write
// trajectory.csv, trajectory.yaml, crazyswarm.csv (degree <= 7) and summary.yaml into DIR
// (all or nothing: see flemc/logs/output_folder.hpp). In mode excitation the trajectory is the
// identification manoeuvre of planners/excitation_design.hpp, with excitation.yaml beside.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "commands.hpp"
#include "figures/figures.hpp"
#include "figures/plot_option.hpp"
#include "flemc/config/config.hpp"
#include "flemc/logs/output_folder.hpp"
#include "flemc/planners/excitation_design.hpp"
#include "flemc/planners/excitation_export.hpp"
#include "flemc/planners/plan_request.hpp"
#include "flemc/planners/trajectory_export.hpp"

namespace flemc::cli {

namespace {

struct PlanOptions {
  std::string config_file;
  std::string output_dir;
  bool plot = false;
  bool allow_infeasible = false;  ///< write a trajectory that breaks a limit (exit 0, a warning)
};

/// Mode excitation: design, check, write the usual files and excitation.yaml.
void runExcitationPlan(const PlanOptions& options, const Config& config, OutputFolder& out) {
  const PlanConfig& plan = config.plan;
  const PlanLimitsConfig& l = plan.limits;
  PlanRequest request;
  request.limits = DynamicLimits::forVehicle(config.vehicle, l.max_velocity_m_s, l.max_acceleration_m_s2,
                                             l.max_tilt_rad, l.max_body_rate_xy_rad_s, l.max_body_rate_z_rad_s);
  request.problem.position_order = plan.order.position;
  request.problem.yaw_order = plan.order.yaw;
  request.allocation.method = AllocationMethod::kFixed;
  request.sample_rate_hz = plan.sample_rate_hz;
  const double rows = std::floor(plan.excitation.duration_s * plan.sample_rate_hz) + 2.0;
  if (!(rows <= plan.max_samples)) {
    throw CommandError(kExitUsageError, options.config_file + ": plan: trajectory.csv would hold about " +
                                            std::to_string(static_cast<long long>(rows)) +
                                            " samples, more than plan.max_samples " +
                                            std::to_string(plan.max_samples));
  }
  std::optional<ExcitationDesign> designed;
  try {
    designed = designExcitation(plan.excitation, plan.order, request.limits, config.vehicle);
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsageError, options.config_file + ": plan: " + e.what());
  } catch (const ExcitationInfeasible& e) {
    throw CommandError(kExitRuntimeFailure, std::string("plan: excitation: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw CommandError(kExitRuntimeFailure, std::string("plan: excitation: ") + e.what());
  }
  const ExcitationDesign& d = *designed;
  const PiecewisePolynomial<3>& position = d.trajectory.position();
  AllocationSummary a;
  a.message = "excitation design";
  a.durations_s.assign(position.durations().begin(), position.durations().end());
  a.total_time_s = position.totalDuration();
  a.cost = position.cost(plan.order.position);
  a.iterations = d.evaluations;
  a.solve_time_ms = d.solve_time_ms;
  a.feasibility = d.feasibility;
  const PlanResult result{d.trajectory, a};
  PlanFiles files;
  try {
    files = renderPlanFiles(result, request, config.vehicle);
  } catch (const std::runtime_error& e) {
    throw CommandError(kExitRuntimeFailure, std::string("plan: ") + e.what());
  }
  files.files.emplace_back("excitation.yaml", renderExcitationYaml(d));
  writeFilesAtomically(out.staging(), files);
  std::cout << "designed an excitation of " << a.total_time_s << " s: " << d.scale * 100.0
            << " % of the requested amplitudes (limiting: " << d.limiting << "), information gain "
            << d.gain << " nats (flat-spectrum start " << d.initial_gain << "), " << d.evaluations
            << " designs in " << d.solve_time_ms << " ms";
  for (const auto& f : files.files) std::cout << "\n  " << options.output_dir << "/" << f.first;
  std::cout << "\n";
  figures::plotAndPublish(out, options.plot, figures::writePlanFigures);
}

void runPlan(const PlanOptions& options) {
  const Config config = loadConfigFile(options.config_file);
  OutputFolder out(options.output_dir, "plan");  // locked before the work, published at the end
  if (config.plan.mode == PlanMode::kExcitation) {
    runExcitationPlan(options, config, out);
    return;
  }
  PlanRequest request;
  std::optional<PlanResult> planned;
  try {
    request = planRequestFromConfig(config.plan, config.vehicle);
    planned = planTrajectory(request, config.vehicle);
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsageError, options.config_file + ": " + e.what());
  }
  const PlanResult& result = *planned;
  const AllocationSummary& a = result.allocation;
  if (a.status == AllocationStatus::kSolverFailure) {
    throw CommandError(kExitRuntimeFailure, "plan: time allocation failed: " + a.message);
  }
  // trajectory.csv is bounded before a sample is made: its rows are known from the duration.
  const double rows = std::floor(a.total_time_s * request.sample_rate_hz) + 2.0;
  if (!(rows <= config.plan.max_samples)) {
    throw CommandError(kExitUsageError,
                       options.config_file + ": plan: trajectory.csv would hold about " +
                           std::to_string(static_cast<long long>(rows)) + " samples (" +
                           std::to_string(a.total_time_s) + " s at " +
                           std::to_string(request.sample_rate_hz) +
                           " Hz), more than plan.max_samples " +
                           std::to_string(config.plan.max_samples) +
                           ": lower plan.sample_rate_hz or raise plan.max_samples");
  }
  // A trajectory that breaks a limit is a failure whatever made it, unless the user asked for
  // a quick unchecked guess.
  if (!a.feasibility.feasible && !options.allow_infeasible) {
    throw CommandError(kExitRuntimeFailure,
                       "plan: the " + std::string(methodName(request.allocation.method)) +
                           " trajectory violates the limits: " + a.feasibility.violations() +
                           (request.allocation.method == AllocationMethod::kIpopt
                                ? std::string()
                                : std::string("; time_allocation.method: ipopt enforces them, "
                                              "or --allow-infeasible writes it anyway")));
  }
  PlanFiles files;
  try {
    files = renderPlanFiles(result, request, config.vehicle);
  } catch (const std::runtime_error& e) {
    throw CommandError(kExitRuntimeFailure, std::string("plan: ") + e.what());
  }
  writeFilesAtomically(out.staging(), files);
  std::cout << "planned " << a.durations_s.size() << " segments, " << a.total_time_s << " s ("
            << methodName(request.allocation.method) << ", " << a.solve_time_ms << " ms)";
  for (const auto& f : files.files) std::cout << "\n  " << options.output_dir << "/" << f.first;
  std::cout << "\n";
  if (!a.feasibility.feasible) {
    std::cerr << "flemc: warning: the trajectory violates limits: " << a.feasibility.violations() << "\n";
  }
  if (!a.converged) {
    std::cerr << "flemc: warning: the time allocation did not converge: " << a.message << "\n";
  }
  figures::plotAndPublish(out, options.plot, figures::writePlanFigures);
}

}  // namespace

void registerPlanCommand(CLI::App& app) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand("plan", "Plan a snap-continuous trajectory through waypoints");
  sub->add_option("CONFIG", options->config_file, "config file with vehicle: and plan: sections")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", options->output_dir, "output folder (created if missing)")
      ->required()
      ->type_name("DIR");
  figures::addPlotFlag(*sub, options->plot);
  sub->add_flag("--allow-infeasible", options->allow_infeasible,
                "Write a trajectory that breaks a limit (a quick unchecked guess, e.g. from the "
                "heuristic allocation) with a warning instead of failing with exit 1");
  sub->callback([options] { runPlan(*options); });
}

}  // namespace flemc::cli
