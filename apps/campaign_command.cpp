// flemc campaign CONFIG -o DIR: a Monte Carlo campaign, every controller flown on campaign.runs
// draws of campaign.uncertainty along the simulation section's reference. Writes DIR/runs.csv
// (one row per run), DIR/summary.yaml (failure shares, RMS quantiles, the worst runs with their
// seeds, which drawn quantity drives the error) and DIR/config.yaml (the resolved config that
// reproduces it); --plot adds the figures. --run K flies run K alone with its flight logs.
// Checkpoints publish the runs so far every campaign.checkpoint_every runs; SIGINT or SIGTERM
// stops after the current batch and publishes them; --resume DIR continues (or extends) it.
// Under mpirun every rank runs this alike (flemc/tune/process_group.hpp): the batches are split
// over the ranks; rank 0 alone reads the stored runs, writes files, prints and decides to stop.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.hpp"
#include "commands.hpp"
#include "figures/figures.hpp"
#include "figures/plot_option.hpp"
#include "flemc/campaign/campaign.hpp"
#include "flemc/config/config.hpp"
#include "flemc/logs/atomic_file.hpp"
#include "flemc/logs/output_folder.hpp"
#include "flemc/schema/config_diff.hpp"
#include "flemc/tune/interrupt.hpp"
#include "flemc/tune/process_group.hpp"
#include "flemc/tune/text_io.hpp"
#include "flemc/sim/simulation_log.hpp"
#include "flemc/sim/simulation_report.hpp"
#include "simulation_setup.hpp"

namespace flemc::cli {
namespace {

namespace fs = std::filesystem;

struct CampaignOptions {
  std::string config_file;
  std::string out_dir = "out/campaign";
  bool plot = false;
  std::string gains_file;
  std::int64_t run = -1;  ///< >= 0: fly this run alone
  std::string resume_dir;  ///< continue the campaign stored there
};

/// Least wall time between two progress lines [s].
constexpr double kProgressPeriod_s = 2.0;

/// The resolved config of the campaign, stored beside its results for --resume.
constexpr const char* kResolvedConfigFile = "config.yaml";

/// Keys that do not change what a run computes: more or fewer runs (run K depends only on the
/// seed and K), threads (bit-identical results), the summary's length, the checkpoint rate and
/// the sections a campaign does not read.
const std::vector<std::string>& keysResumeMayChange() {
  static const std::vector<std::string> keys{"campaign.runs", "campaign.threads",
                                             "campaign.worst_cases", "campaign.checkpoint_every",
                                             "tune", "identify", "analyze"};
  return keys;
}

/// The runs an earlier flight of this campaign stored in `dir`, after checking that it flew the
/// same campaign (--resume continues only that one).
std::vector<CampaignRun> storedRuns(const fs::path& dir, const std::string& shown_dir,
                                    const std::string& resolved_config, const Config& config) {
  const fs::path stored_config = dir / kResolvedConfigFile;
  if (!fs::exists(stored_config) || !fs::exists(dir / "runs.csv"))
    throw CommandError(kExitUsageError, "campaign: --resume " + shown_dir + ": no " +
                                            kResolvedConfigFile + " and runs.csv (not a folder "
                                            "written by flemc campaign -o)");
  const auto difference = firstConfigDifference(readWholeFile(stored_config), resolved_config,
                                                keysResumeMayChange());
  if (difference)
    throw CommandError(kExitUsageError,
                       "campaign: --resume " + shown_dir + ": the config differs from the stored "
                       "campaign at " + difference->key + " (stored " + difference->stored +
                           ", now " + difference->current +
                           "); a resumed campaign must fly what the stored one did: start a new "
                           "one with -o, or restore the key");
  try {
    return parseCampaignRunsCsv(readWholeFile(dir / "runs.csv"),
                                campaignControllers(config.campaign, config.simulation),
                                config.campaign.seed, (fs::path(shown_dir) / "runs.csv").string());
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsageError, std::string("campaign: --resume: ") + e.what());
  }
}

/// runs.csv and summary.yaml of the runs so far; returns the summaries.
std::vector<CampaignControllerSummary> writeCampaignFiles(const fs::path& dir,
                                                          const CampaignResult& result,
                                                          const CampaignConfig& campaign) {
  std::vector<CampaignControllerSummary> summaries =
      summarizeCampaign(result, campaign.worst_cases);
  writeFileAtomically(dir / "runs.csv", campaignRunsCsv(result));
  writeFileAtomically(dir / "summary.yaml", campaignSummaryYaml(result, summaries, campaign));
  return summaries;
}

/// Every run's scenario is the base one with draws on top: the draws' extremes (the longest
/// latency) must still make a scenario the simulator accepts, checked before the first run.
void checkDrawnExtremes(const Config& config, const Scenario& base) {
  Scenario extreme = base;
  const double latency = config.campaign.uncertainty.unstated_latency_s.maximum();
  extreme.sensors.position.latency_s += latency;
  extreme.sensors.attitude.latency_s += latency;
  try {
    extreme.validate();
  } catch (const std::exception& e) {
    throw CommandError(kExitUsageError,
                       "campaign.uncertainty.unstated_latency: its largest value (" +
                           std::to_string(latency) + " s) on scenario " + base.name +
                           " is refused: " + e.what());
  }
}

void runCampaignCommand(const CampaignOptions& options) {
  Config config = loadConfigFile(options.config_file);
  if (!options.gains_file.empty()) config.controller = loadControllerFile(options.gains_file);
  const fs::path config_dir = fs::absolute(options.config_file).parent_path();
  const std::unique_ptr<FlatReference> reference = makeSimulationReference(config, config_dir);
  const CampaignConfig& campaign = config.campaign;
  const Scenario& base = campaignBaseScenario(campaign, config.simulation);
  const std::vector<ControllerKind>& controllers = campaignControllers(campaign, config.simulation);
  checkDrawnExtremes(config, base);
  // Every run is bounded before the first starts: its control steps follow from the duration.
  std::size_t steps = 0;
  try {
    steps = ClosedLoopSimulator(config.vehicle, base).logRowCount(*reference);
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsageError, "campaign: scenario " + base.name + ": " + e.what());
  }
  if (steps > static_cast<std::size_t>(config.simulation.max_log_rows))
    throw CommandError(kExitUsageError,
                       options.config_file + ": campaign: scenario " + base.name + " would run " +
                           std::to_string(steps) + " control steps per run, more than "
                           "simulation.max_log_rows " +
                           std::to_string(config.simulation.max_log_rows) +
                           ": shorten the duration or raise simulation.max_log_rows");
  for (ControllerKind kind : controllers) {
    try {
      makeController(kind, config, base);
    } catch (const std::invalid_argument& e) {
      throw CommandError(kExitUsageError, std::string("campaign: ") + e.what());
    }
  }
  const CampaignControllerFactory factory = [&](ControllerKind kind, const Scenario& scenario) {
    return makeController(kind, config, scenario);
  };

  ProcessGroup& ranks = ProcessGroup::world();
  if (options.run >= 0) {
    if (ranks.distributed())
      throw CommandError(kExitUsageError, "campaign: --run K flies one run: start it without "
                                          "mpirun");
    if (options.run >= campaign.runs)
      throw CommandError(kExitUsageError, "campaign: --run " + std::to_string(options.run) +
                                              ": the campaign has runs 0.." +
                                              std::to_string(campaign.runs - 1));
    OutputFolder out(options.out_dir, "campaign");
    std::vector<SimulationLog> logs;
    std::vector<SimulationResult> results;
    CampaignRun run;
    try {
      run = flyCampaignRun(campaign, base, controllers, config.vehicle, *reference, factory,
                           static_cast<std::uint64_t>(options.run), &logs, &results);
    } catch (const std::invalid_argument& e) {
      throw CommandError(kExitUsageError, e.what());
    }
    // The layout of `flemc simulate` (and its figures), plus the run's row of runs.csv.
    const std::string scenario = "run_" + std::to_string(options.run);
    std::vector<SimulationRecord> records;
    for (std::size_t c = 0; c < controllers.size(); ++c) {
      const std::string name(enumName(controllers[c]));
      writeSimulationLogCsv(logs[c], out.staging() / scenario / name / "log.csv");
      records.push_back({scenario, name, results[c]});
    }
    writeFileAtomically(out.staging() / "metrics.yaml", simulationMetricsYaml(records));
    writeFileAtomically(out.staging() / "metrics.csv", simulationMetricsCsv(records));
    writeFileAtomically(out.staging() / "runs.csv", campaignRunsCsv({controllers, {run}, false}));
    std::cout << "campaign run " << options.run << " (seed " << run.seed << ")\n"
              << simulationMetricsTable(records) << "wrote "
              << (fs::path(options.out_dir) / "runs.csv").string() << ", metrics.yaml, "
              << "metrics.csv and " << scenario << "/<controller>/log.csv\n";
    figures::plotAndPublish(out, options.plot, [&](const fs::path& dir) {
      return figures::writeSimulationFigures(dir, &config.vehicle);
    });
    return;
  }

  const bool resuming = !options.resume_dir.empty();
  const std::string out_dir = resuming ? options.resume_dir : options.out_dir;
  const bool root = ranks.isRoot();
  if (resuming && root && !fs::is_directory(out_dir))
    throw CommandError(kExitUsageError, "campaign: --resume " + out_dir +
                                            ": no such folder (start with -o)");
  // Every checkpoint publishes a complete result (config, runs so far, summary) at once.
  // Only rank 0 holds the folder (and the runs: runCampaign gathers them there).
  std::optional<OutputFolder> out;
  if (root)
    out.emplace(out_dir, "campaign",
                resuming ? OutputFolder::Start::kFromTarget : OutputFolder::Start::kEmpty);
  const std::string resolved_config = configToYaml(
      config, "The resolved config of this campaign: `flemc campaign config.yaml` flies it again.");
  std::vector<CampaignRun> done;
  if (resuming && root) done = storedRuns(out->staging(), out_dir, resolved_config, config);
  if (root) writeFileAtomically(out->staging() / kResolvedConfigFile, resolved_config);

  const auto start = std::chrono::steady_clock::now();
  double last_print_s = -kProgressPeriod_s;
  std::size_t last_checkpoint = done.size();
  // Every rank catches SIGINT and SIGTERM (mpirun forwards them); rank 0's flag stops them all.
  // runCampaign calls the hooks on rank 0 only.
  ScopedInterruptHandler interrupt;
  CampaignHooks hooks;
  hooks.progress = [&](std::size_t runs_done, std::size_t total) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed - last_print_s < kProgressPeriod_s && runs_done < total) return;
    last_print_s = elapsed;
    const double flown = static_cast<double>(runs_done - std::min(runs_done, last_checkpoint));
    const double left =
        flown > 0.0 ? elapsed / flown * static_cast<double>(total - runs_done) : 0.0;
    char line[128];
    std::snprintf(line, sizeof line, "campaign: %zu/%zu runs  elapsed %.1f s  left ~%.0f s\n",
                  runs_done, total, elapsed, left);
    std::cerr << line;
  };
  hooks.stop_requested = [] { return ScopedInterruptHandler::flag().load(); };
  const std::size_t resumed_from = done.size();
  hooks.after_batch = [&](const CampaignResult& so_far) {
    if (so_far.runs.size() - last_checkpoint < static_cast<std::size_t>(campaign.checkpoint_every))
      return;
    last_checkpoint = so_far.runs.size();
    writeCampaignFiles(out->staging(), so_far, campaign);
    out->checkpoint();
  };
  CampaignResult result;
  try {
    result = runCampaign(campaign, base, controllers, config.vehicle, *reference, factory, hooks,
                         std::move(done), &ranks);
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsageError, e.what());
  }
  if (!root) {
    // Interrupted like rank 0 (its decision), so the job ends with one code.
    if (!result.complete) throw CommandError(kExitRuntimeFailure, "campaign: interrupted");
    return;
  }
  const std::vector<CampaignControllerSummary> summaries =
      writeCampaignFiles(out->staging(), result, campaign);
  if (!result.complete) {
    out->publish();
    throw CommandError(kExitRuntimeFailure,
                       "campaign: interrupted after " + std::to_string(result.runs.size()) +
                           " of " + std::to_string(campaign.runs) + " runs (" +
                           std::to_string(result.runs.size() - resumed_from) +
                           " this session); continue with: flemc campaign " +
                           options.config_file + " --resume " + out_dir);
  }
  std::cout << campaignSummaryTable(summaries);
  std::cout << "wrote " << (fs::path(out_dir) / "runs.csv").string()
            << ", summary.yaml, config.yaml\n";
  figures::plotAndPublish(*out, options.plot, figures::writeCampaignFigures);
}

}  // namespace

void registerCampaignCommand(CLI::App& app) {
  auto options = std::make_shared<CampaignOptions>();
  CLI::App* sub = app.add_subcommand(
      "campaign",
      "Monte Carlo campaign: fly the controllers over campaign.runs draws of the "
      "campaign.uncertainty distribution (failure shares, error quantiles, worst runs)");
  sub->footer(
      "MPI: `mpirun -n R flemc campaign CONFIG -o DIR` splits the runs over R processes (threads "
      "inside each) and writes the same files for any R (rank 0 writes them); --resume works "
      "with any R; --run K runs without mpirun.");
  sub->add_option("CONFIG", options->config_file,
                  "Config file with a campaign: section (and the simulation: reference and "
                  "scenario it starts from)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--out", options->out_dir,
                  "Output folder: runs.csv, summary.yaml, config.yaml")
      ->capture_default_str();
  figures::addPlotFlag(*sub, options->plot);
  addGainsOption(*sub, options->gains_file);
  sub->add_option("--run", options->run,
                  "Fly run K alone (the same draw and seed as in the campaign) and write its "
                  "flight logs: DIR/<controller>/log.csv and DIR/runs.csv")
      ->check(CLI::NonNegativeNumber)
      ->type_name("K");
  sub->add_option("--resume", options->resume_dir,
                  "Continue the interrupted (or shorter: campaign.runs may grow) campaign stored "
                  "in DIR; the rest of the config must be the stored one")
      ->type_name("DIR");
  sub->callback([options] {
    if (!options->resume_dir.empty() && options->run >= 0)
      throw CommandError(kExitUsageError, "campaign: --run and --resume exclude each other");
    runCampaignCommand(*options);
  });
}

}  // namespace flemc::cli
