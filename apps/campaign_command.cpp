// flemc campaign CONFIG -o DIR: a Monte Carlo campaign, every controller flown on campaign.runs
// draws of campaign.uncertainty along the simulation section's reference. Writes DIR/runs.csv
// (one row per run), DIR/summary.yaml (failure shares, RMS quantiles, the worst runs with their
// seeds, which drawn quantity drives the error) and DIR/config.yaml (the resolved config that
// reproduces it); --plot adds the figures. --run K flies run K alone with its flight logs.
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
#include "flemc/sim/simulation_log.hpp"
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
};

/// Least wall time between two progress lines [s].
constexpr double kProgressPeriod_s = 2.0;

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

  if (options.run >= 0) {
    if (options.run >= campaign.runs)
      throw CommandError(kExitUsageError, "campaign: --run " + std::to_string(options.run) +
                                              ": the campaign has runs 0.." +
                                              std::to_string(campaign.runs - 1));
    OutputFolder out(options.out_dir, "campaign");
    std::vector<SimulationLog> logs;
    CampaignRun run;
    try {
      run = flyCampaignRun(campaign, base, controllers, config.vehicle, *reference, factory,
                           static_cast<std::uint64_t>(options.run), &logs);
    } catch (const std::invalid_argument& e) {
      throw CommandError(kExitUsageError, e.what());
    }
    CampaignResult one{controllers, {run}};
    for (std::size_t c = 0; c < controllers.size(); ++c)
      writeSimulationLogCsv(logs[c], out.staging() / std::string(enumName(controllers[c])) /
                                         "log.csv");
    writeFileAtomically(out.staging() / "runs.csv", campaignRunsCsv(one));
    std::cout << "campaign run " << options.run << " (seed " << run.seed << "):\n";
    for (std::size_t c = 0; c < controllers.size(); ++c) {
      const CampaignFlight& f = run.flights[c];
      std::cout << "  " << enumName(controllers[c]) << ": rms " << 1e3 * f.rms_position_error_m
                << " mm, max " << 1e3 * f.max_position_error_m << " mm"
                << (f.diverged ? ", diverged at " + std::to_string(f.diverged_at_s) + " s (" +
                                     describe(f.cause) + ")"
                               : std::string())
                << "\n";
    }
    std::cout << "wrote " << (fs::path(options.out_dir) / "runs.csv").string()
              << " and <controller>/log.csv\n";
    figures::plotAndPublish(out, options.plot, [&](const fs::path& dir) {
      return figures::writeSimulationFigures(dir, &config.vehicle);
    });
    return;
  }

  OutputFolder out(options.out_dir, "campaign");  // locked before the work, published at the end
  const auto start = std::chrono::steady_clock::now();
  double last_print_s = -kProgressPeriod_s;
  const CampaignProgress progress = [&](std::size_t done, std::size_t total) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed - last_print_s < kProgressPeriod_s && done < total) return;
    last_print_s = elapsed;
    const double left = elapsed / static_cast<double>(done) * static_cast<double>(total - done);
    char line[128];
    std::snprintf(line, sizeof line, "campaign: %zu/%zu runs  elapsed %.1f s  left ~%.0f s\n",
                  done, total, elapsed, left);
    std::cerr << line;
  };
  CampaignResult result;
  try {
    result = runCampaign(campaign, base, controllers, config.vehicle, *reference, factory,
                         progress);
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsageError, e.what());
  }
  const std::vector<CampaignControllerSummary> summaries =
      summarizeCampaign(result, campaign.worst_cases);
  writeFileAtomically(out.staging() / "runs.csv", campaignRunsCsv(result));
  writeFileAtomically(out.staging() / "summary.yaml",
                      campaignSummaryYaml(result, summaries, campaign));
  writeFileAtomically(out.staging() / "config.yaml",
                      configToYaml(config, "The resolved config of this campaign: `flemc "
                                           "campaign config.yaml` flies it again."));
  std::cout << campaignSummaryTable(summaries);
  std::cout << "wrote " << (fs::path(options.out_dir) / "runs.csv").string()
            << ", summary.yaml, config.yaml\n";
  figures::plotAndPublish(out, options.plot, figures::writeCampaignFigures);
}

}  // namespace

void registerCampaignCommand(CLI::App& app) {
  auto options = std::make_shared<CampaignOptions>();
  CLI::App* sub = app.add_subcommand(
      "campaign",
      "Monte Carlo campaign: fly the controllers over campaign.runs draws of the "
      "campaign.uncertainty distribution (failure shares, error quantiles, worst runs)");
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
  sub->callback([options] { runCampaignCommand(*options); });
}

}  // namespace flemc::cli
