#include "flemc/campaign/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "flemc/logs/csv_table.hpp"
#include "flemc/schema/rules.hpp"
#include "flemc/sim/run_statistics.hpp"
#include "flemc/sim/scenario_reference.hpp"
#include "flemc/sim/simulation_log.hpp"
#include "flemc/tune/process_group.hpp"
#include "flemc/tune/thread_pool.hpp"

namespace flemc {
namespace {

/// Runs per batch and rank between progress reports (a few seconds of work on two cores).
constexpr std::size_t kRunsPerBatch = 64;

static_assert(std::is_trivially_copyable_v<CampaignRun>, "runs are gathered from the ranks as bytes");

/// Per controller columns of runs.csv, after <controller>_.
constexpr const char* kFlightColumns[] = {"rms_position_m", "max_position_m", "rms_yaw_rad",
                                          "max_tilt_rad",   "saturation",     "diverged",
                                          "diverged_at_s",  "cause"};
constexpr int kLastCause = static_cast<int>(DivergenceCause::kNonFiniteCommand);

CampaignFlight flightOf(const SimulationResult& r) {
  CampaignFlight f;
  f.rms_position_error_m = r.metrics.rms_position_error_m;
  f.max_position_error_m = r.metrics.max_position_error_m;
  f.rms_yaw_error_rad = r.metrics.rms_yaw_error_rad;
  f.max_tilt_rad = r.metrics.max_tilt_rad;
  f.saturation_fraction = r.metrics.saturation_fraction;
  f.diverged = r.metrics.diverged;
  f.diverged_at_s = r.metrics.diverged ? r.metrics.diverged_at_s : 0.0;
  f.cause = r.cause;
  return f;
}

std::string controllerName(ControllerKind kind) { return std::string(enumName(kind)); }

}  // namespace

CampaignRun flyCampaignRun(const CampaignConfig& campaign, const Scenario& base,
                           const std::vector<ControllerKind>& controllers,
                           const Vehicle& vehicle, const FlatReference& reference,
                           const CampaignControllerFactory& make_controller, std::uint64_t run,
                           std::vector<SimulationLog>* logs,
                           std::vector<SimulationResult>* results) {
  if (controllers.size() > static_cast<std::size_t>(kMaxCampaignControllers))
    throw std::invalid_argument("campaign: at most three controllers");
  CampaignRun out;
  out.run = run;
  out.seed = campaignRunSeed(campaign.seed, run);
  const Scenario scenario = campaign.uncertainty.draw(base, campaign.seed, run, &out.drawn);
  const ScenarioReference flown(scenario, reference);  // the draw may replace the reference
  try {
    ClosedLoopSimulator simulator(vehicle, scenario);
    if (logs) logs->assign(controllers.size(), SimulationLog{});
    if (results) results->assign(controllers.size(), SimulationResult{});
    for (std::size_t c = 0; c < controllers.size(); ++c) {
      const std::unique_ptr<Controller> controller = make_controller(controllers[c], scenario);
      SimulationLog* log = logs ? &(*logs)[c] : nullptr;
      if (log) log->reserve(simulator.logRowCount(flown.get()));
      const SimulationResult r = simulator.run(*controller, flown.get(), log);
      out.flights[c] = flightOf(r);
      if (results) (*results)[c] = r;
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("campaign run " + std::to_string(run) + " (seed " +
                                std::to_string(out.seed) + "): " + e.what());
  }
  return out;
}

CampaignResult runCampaign(const CampaignConfig& campaign, const Scenario& base,
                           const std::vector<ControllerKind>& controllers,
                           const Vehicle& vehicle, const FlatReference& reference,
                           const CampaignControllerFactory& make_controller,
                           const CampaignHooks& hooks, std::vector<CampaignRun> done,
                           ProcessGroup* group) {
  ProcessGroup& ranks = group != nullptr ? *group : ProcessGroup::serial();
  CampaignResult result;
  result.controllers = controllers;
  const auto total = static_cast<std::size_t>(campaign.runs);
  if (ranks.isRoot()) {
    result.runs = std::move(done);
    if (result.runs.size() > total) result.runs.resize(total);
  }
  std::vector<std::size_t> first_run{result.runs.size()};
  ranks.broadcast(first_run);
  std::size_t first = first_run.front();
  ThreadPool pool(static_cast<std::size_t>(campaign.threads));
  const std::size_t batch = kRunsPerBatch * static_cast<std::size_t>(ranks.size());
  while (first < total) {
    // Rank 0 alone sees the signal; all ranks stop at the same batch.
    const bool stop = ranks.broadcastCode(ranks.isRoot() && hooks.stop_requested &&
                                          hooks.stop_requested()) != 0;
    if (stop) return result;
    const std::size_t count = std::min(batch, total - first);
    std::vector<CampaignRun> runs = ranks.computeIndexed<CampaignRun>(
        count, [&](IndexRange mine, std::span<CampaignRun> out) {
          pool.parallelFor(mine.size(), [&](std::size_t k) {
            out[k] = flyCampaignRun(campaign, base, controllers, vehicle, reference,
                                    make_controller, first + mine.begin + k);
          });
        });
    first += count;
    if (!ranks.isRoot()) continue;
    result.runs.insert(result.runs.end(), runs.begin(), runs.end());
    if (hooks.progress) hooks.progress(first, total);
    if (hooks.after_batch && first < total) hooks.after_batch(result);
  }
  result.complete = true;
  return result;
}

std::vector<CampaignControllerSummary> summarizeCampaign(const CampaignResult& result,
                                                         int worst_cases) {
  std::vector<CampaignControllerSummary> out;
  const std::size_t n = result.runs.size();
  for (std::size_t c = 0; c < result.controllers.size(); ++c) {
    CampaignControllerSummary s;
    s.controller = result.controllers[c];
    s.runs = static_cast<long long>(n);
    std::vector<double> held;
    held.reserve(n);
    // The error a run ranks by: a diverged run above every held one, an earlier divergence
    // above a later one.
    std::vector<double> severity(n);
    double largest_held = 0.0;
    for (const CampaignRun& r : result.runs) {
      const CampaignFlight& f = r.flights[c];
      if (!f.diverged) largest_held = std::max(largest_held, f.rms_position_error_m);
    }
    for (std::size_t k = 0; k < n; ++k) {
      const CampaignFlight& f = result.runs[k].flights[c];
      if (f.diverged) {
        ++s.diverged;
        severity[k] = largest_held + 1.0 + 1.0 / (1.0 + f.diverged_at_s);
      } else {
        held.push_back(f.rms_position_error_m);
        severity[k] = f.rms_position_error_m;
      }
    }
    const ShareInterval share = wilsonInterval(s.diverged, s.runs);
    s.failure_share = share.share;
    s.failure_share_lower = share.lower;
    s.failure_share_upper = share.upper;
    if (!held.empty()) {
      std::sort(held.begin(), held.end());
      double sum = 0.0;
      for (double v : held) sum += v;
      s.rms_mean_m = sum / static_cast<double>(held.size());
      s.rms_p50_m = sortedQuantile(held, 0.5);
      s.rms_p90_m = sortedQuantile(held, 0.9);
      s.rms_p99_m = sortedQuantile(held, 0.99);
      s.rms_p999_m = sortedQuantile(held, 0.999);
      s.rms_max_m = held.back();
    }
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = k;
    const std::size_t worst = std::min(n, static_cast<std::size_t>(std::max(worst_cases, 0)));
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(worst),
                      order.end(), [&](std::size_t a, std::size_t b) {
                        return severity[a] != severity[b] ? severity[a] > severity[b] : a < b;
                      });
    for (std::size_t k = 0; k < worst; ++k) s.worst_runs.push_back(result.runs[order[k]].run);
    std::vector<double> parameter(n);
    for (int p = 0; p < kNumDrawnParameters; ++p) {
      for (std::size_t k = 0; k < n; ++k) parameter[k] = result.runs[k].drawn[p];
      s.sensitivity[p] = spearmanCorrelation(parameter, severity);
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::string campaignRunsCsv(const CampaignResult& result) {
  std::vector<std::string> names{"run"};
  for (std::string_view p : ScenarioDistribution::kParameterNames) names.emplace_back(p);
  for (ControllerKind kind : result.controllers)
    for (const char* column : kFlightColumns) names.push_back(controllerName(kind) + "_" + column);
  const std::size_t n = result.runs.size();
  std::vector<std::vector<double>> columns(names.size(), std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const CampaignRun& r = result.runs[k];
    std::size_t col = 0;
    columns[col++][k] = static_cast<double>(r.run);
    for (double v : r.drawn) columns[col++][k] = v;
    for (std::size_t c = 0; c < result.controllers.size(); ++c) {
      const CampaignFlight& f = r.flights[c];
      columns[col++][k] = f.rms_position_error_m;
      columns[col++][k] = f.max_position_error_m;
      columns[col++][k] = f.rms_yaw_error_rad;
      columns[col++][k] = f.max_tilt_rad;
      columns[col++][k] = f.saturation_fraction;
      columns[col++][k] = f.diverged ? 1.0 : 0.0;
      columns[col++][k] = f.diverged_at_s;
      columns[col++][k] = static_cast<double>(static_cast<int>(f.cause));
    }
  }
  return formatCsvTable(names, columns);
}

std::vector<CampaignRun> parseCampaignRunsCsv(const std::string& text,
                                              const std::vector<ControllerKind>& controllers,
                                              std::uint64_t campaign_seed,
                                              const std::string& source) {
  CampaignResult empty{controllers, {}, false};
  std::istringstream expected_in(campaignRunsCsv(empty));
  std::string expected_header;
  std::getline(expected_in, expected_header);
  std::istringstream in(text);
  std::string header;
  std::getline(in, header);
  if (header != expected_header)
    throw std::invalid_argument(source + ": not the runs.csv of this campaign's controllers "
                                "(header differs)");
  std::vector<CampaignRun> runs;
  if (in.peek() == std::char_traits<char>::eof()) return runs;
  std::istringstream whole(text);
  CsvReadOptions options;
  options.min_rows = 1;
  const CsvTable table = parseCsvTable(whole, source, options);
  const std::size_t n = table.column("run").size();
  runs.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    CampaignRun& r = runs[k];
    if (table.column("run")[k] != static_cast<double>(k))
      throw std::invalid_argument(source + ": row " + std::to_string(k + 2) +
                                  " is not run " + std::to_string(k));
    r.run = k;
    r.seed = campaignRunSeed(campaign_seed, k);
    for (int p = 0; p < kNumDrawnParameters; ++p)
      r.drawn[p] = table.column(std::string(ScenarioDistribution::kParameterNames[p]))[k];
    for (std::size_t c = 0; c < controllers.size(); ++c) {
      const std::string prefix = controllerName(controllers[c]) + "_";
      const auto at = [&](const char* column) { return table.column(prefix + column)[k]; };
      CampaignFlight& f = r.flights[c];
      f.rms_position_error_m = at("rms_position_m");
      f.max_position_error_m = at("max_position_m");
      f.rms_yaw_error_rad = at("rms_yaw_rad");
      f.max_tilt_rad = at("max_tilt_rad");
      f.saturation_fraction = at("saturation");
      f.diverged = at("diverged") != 0.0;
      f.diverged_at_s = at("diverged_at_s");
      const double cause = at("cause");
      if (!(cause >= 0.0 && cause <= kLastCause && cause == std::floor(cause)))
        throw std::invalid_argument(source + ": row " + std::to_string(k + 2) + ": " + prefix +
                                    "cause is not a divergence cause code");
      f.cause = static_cast<DivergenceCause>(static_cast<int>(cause));
    }
  }
  return runs;
}

std::string campaignSummaryYaml(const CampaignResult& result,
                                const std::vector<CampaignControllerSummary>& summaries,
                                const CampaignConfig& campaign) {
  std::ostringstream y;
  const auto num = [](double v) { return formatConfigNumber(v); };
  y << "# flemc campaign summary: RMS position error over the runs that held [m]; failure share\n"
       "# with its 95 % Wilson interval; the worst runs (diverged first) with the seed and the\n"
       "# command that reproduces each; sensitivity: Spearman rank correlation of each drawn\n"
       "# quantity with the error (diverged runs rank highest).\n";
  y << "status: " << (result.complete ? "finished" : "partial") << "  # partial: interrupted, "
       "or a checkpoint of a running campaign (flemc campaign CONFIG --resume DIR continues)\n";
  y << "runs: " << result.runs.size() << "\n";
  y << "runs_planned: " << campaign.runs << "\n";
  y << "reproduce: \"flemc campaign config.yaml --run K -o DIR\"  # K: a run below\n";
  y << "seed: " << campaign.seed << "\n";
  y << "controllers:\n";
  for (const CampaignControllerSummary& s : summaries) {
    y << "  " << controllerName(s.controller) << ":\n";
    y << "    diverged: " << s.diverged << "\n";
    y << "    failure_share: " << num(s.failure_share) << "\n";
    y << "    failure_share_95: [" << num(s.failure_share_lower) << ", "
      << num(s.failure_share_upper) << "]\n";
    y << "    rms_position_m: {mean: " << num(s.rms_mean_m) << ", p50: " << num(s.rms_p50_m)
      << ", p90: " << num(s.rms_p90_m) << ", p99: " << num(s.rms_p99_m)
      << ", p99.9: " << num(s.rms_p999_m) << ", max: " << num(s.rms_max_m) << "}\n";
    y << "    worst_runs:\n";
    const std::size_t c = static_cast<std::size_t>(
        std::find(result.controllers.begin(), result.controllers.end(), s.controller) -
        result.controllers.begin());
    for (std::uint64_t run : s.worst_runs) {
      const CampaignFlight& f = result.runs[run].flights[c];
      y << "      - {run: " << run << ", seed: " << result.runs[run].seed
        << ", rms_position_m: " << num(f.rms_position_error_m)
        << ", diverged: " << (f.diverged ? "true" : "false");
      if (f.diverged) y << ", diverged_at_s: " << num(f.diverged_at_s) << ", cause: \""
                        << describe(f.cause) << "\"";
      y << "}\n";
    }
    y << "    sensitivity:\n";
    for (int p = 0; p < kNumDrawnParameters; ++p)
      y << "      " << ScenarioDistribution::kParameterNames[p] << ": " << num(s.sensitivity[p])
        << "\n";
  }
  return y.str();
}

std::string campaignSummaryTable(const std::vector<CampaignControllerSummary>& summaries) {
  std::ostringstream t;
  char line[256];
  std::snprintf(line, sizeof line, "%-8s %8s %9s %17s %9s %9s %9s %9s %9s  %s\n", "ctrl",
                "runs", "diverged", "failure 95% CI", "mean [mm]", "p50 [mm]", "p90 [mm]",
                "p99 [mm]", "max [mm]", "drives the error most");
  t << line;
  for (const CampaignControllerSummary& s : summaries) {
    int top = 0;
    for (int p = 1; p < kNumDrawnParameters; ++p)
      if (std::abs(s.sensitivity[p]) > std::abs(s.sensitivity[top])) top = p;
    char ci[64];
    std::snprintf(ci, sizeof ci, "%.3g-%.3g %%", 100.0 * s.failure_share_lower,
                  100.0 * s.failure_share_upper);
    std::snprintf(line, sizeof line, "%-8s %8lld %9lld %17s %9.3g %9.3g %9.3g %9.3g %9.3g  %s (%+.2f)\n",
                  controllerName(s.controller).c_str(), s.runs, s.diverged, ci,
                  1e3 * s.rms_mean_m, 1e3 * s.rms_p50_m, 1e3 * s.rms_p90_m, 1e3 * s.rms_p99_m,
                  1e3 * s.rms_max_m,
                  s.sensitivity[top] == 0.0
                      ? "nothing varied"
                      : std::string(ScenarioDistribution::kParameterNames[top]).c_str(),
                  s.sensitivity[top]);
    t << line;
  }
  return t.str();
}

}  // namespace flemc
