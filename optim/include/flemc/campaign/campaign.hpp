#pragma once
// A Monte Carlo campaign: every controller flown on `runs` draws of the uncertainty
// distribution (config/campaign.hpp), the runs spread over threads, each run's result in its
// own slot, so the result is bit-identical for any thread count; then the summary per
// controller: failure share with its 95 % Wilson interval, RMS quantiles over the runs that
// held, the worst runs with the seeds that reproduce them, and which drawn quantity drives the
// error (Spearman rank correlation, a diverged run ranking above every held one).

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flemc/config/campaign.hpp"
#include "flemc/config/simulation.hpp"
#include "flemc/control/controller.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/scenario_distribution.hpp"

namespace flemc {

class ProcessGroup;

/// What a campaign keeps of one flight (the wall time is left out: runs.csv is reproducible).
struct CampaignFlight {
  double rms_position_error_m = 0.0;
  double max_position_error_m = 0.0;
  double rms_yaw_error_rad = 0.0;
  double max_tilt_rad = 0.0;
  double saturation_fraction = 0.0;
  bool diverged = false;
  double diverged_at_s = 0.0;
  DivergenceCause cause = DivergenceCause::kNone;
};

inline constexpr int kMaxCampaignControllers = 3;

/// One run: its index, the seed that reproduces it, what was drawn, and each controller's
/// flight (in the order of CampaignResult::controllers).
struct CampaignRun {
  std::uint64_t run = 0;
  std::uint64_t seed = 0;
  DrawnParameters drawn{};
  std::array<CampaignFlight, kMaxCampaignControllers> flights{};
};

/// Builds the controller of `kind` for a run (the nominal vehicle, the run's scenario).
using CampaignControllerFactory =
    std::function<std::unique_ptr<Controller>(ControllerKind kind, const Scenario& scenario)>;

/// Called from the calling thread after each batch of runs: (runs done, runs in all).
using CampaignProgress = std::function<void(std::size_t done, std::size_t total)>;

struct CampaignResult {
  std::vector<ControllerKind> controllers;
  std::vector<CampaignRun> runs;  ///< runs 0 .. runs.size() - 1, in run order
  bool complete = false;          ///< every run of the campaign is in `runs`
};

struct CampaignHooks {
  CampaignProgress progress;  ///< after each batch of runs
  /// Polled between batches: true stops the campaign there (result.complete stays false).
  std::function<bool()> stop_requested;
  /// After each batch, with the runs so far (to publish a checkpoint).
  std::function<void(const CampaignResult&)> after_batch;
};

/// Flies the campaign from run `done.size()` on (`done`: runs 0 .. of an earlier, interrupted
/// or shorter, flight of the same campaign; their draws depend only on (seed, run), so the
/// result equals one uninterrupted flight). Exceptions of a run (a drawn scenario the simulator
/// refuses) are rethrown as std::invalid_argument naming the run.
/// With a distributed group every rank calls it alike (collective): each batch is split over the
/// ranks (threads inside each), gathered in run order, so the runs are bit-identical for any
/// rank count. Rank 0's `done` counts, its hooks alone are called (its stop decision is
/// broadcast), and only its result holds the runs (the other ranks' holds none, to spare memory).
CampaignResult runCampaign(const CampaignConfig& campaign, const Scenario& base,
                           const std::vector<ControllerKind>& controllers,
                           const Vehicle& vehicle, const FlatReference& reference,
                           const CampaignControllerFactory& make_controller,
                           const CampaignHooks& hooks = {}, std::vector<CampaignRun> done = {},
                           ProcessGroup* group = nullptr);

/// Flies run `run` of the campaign alone (what `flemc campaign --run K` reproduces): the same
/// draw and seed as inside the campaign; `logs` and `results` (per controller, if given)
/// receive the flight logs and the whole simulation results.
CampaignRun flyCampaignRun(const CampaignConfig& campaign, const Scenario& base,
                           const std::vector<ControllerKind>& controllers,
                           const Vehicle& vehicle, const FlatReference& reference,
                           const CampaignControllerFactory& make_controller, std::uint64_t run,
                           std::vector<SimulationLog>* logs = nullptr,
                           std::vector<SimulationResult>* results = nullptr);

/// The summary of one controller's flights.
struct CampaignControllerSummary {
  ControllerKind controller = ControllerKind::kFlEmc;
  long long runs = 0;
  long long diverged = 0;
  double failure_share = 0.0;
  double failure_share_lower = 0.0;  ///< 95 % Wilson interval
  double failure_share_upper = 1.0;
  /// Over the runs that held (all zero when none held).
  double rms_mean_m = 0.0;
  double rms_p50_m = 0.0, rms_p90_m = 0.0, rms_p99_m = 0.0, rms_p999_m = 0.0;
  double rms_max_m = 0.0;
  /// Worst runs first: diverged ones (earliest divergence first), then by RMS.
  std::vector<std::uint64_t> worst_runs;
  /// Spearman correlation of each drawn quantity with the RMS (diverged runs rank highest);
  /// 0 for a quantity that did not vary.
  std::array<double, kNumDrawnParameters> sensitivity{};
};

std::vector<CampaignControllerSummary> summarizeCampaign(const CampaignResult& result,
                                                         int worst_cases);

/// runs.csv: one row per run (run, the drawn quantities, then per controller
/// <c>_rms_position_m, <c>_max_position_m, <c>_rms_yaw_rad, <c>_max_tilt_rad,
/// <c>_saturation, <c>_diverged (0/1), <c>_diverged_at_s, <c>_cause (0 none, 1 NaN state,
/// 2 left the FL domain, 3 position error bound, 4 NaN command)); pandas, MATLAB and gnuplot
/// read it.
/// The run index reproduces a run (flyCampaignRun); its 64-bit seed is in summary.yaml's worst
/// runs (a double column could not hold it exactly).
std::string campaignRunsCsv(const CampaignResult& result);
/// The runs of a runs.csv written for `controllers` by campaign `campaign_seed` (what --resume
/// continues from). Throws std::invalid_argument naming `source` when the header is not the
/// one these controllers write or a row is not the next run.
std::vector<CampaignRun> parseCampaignRunsCsv(const std::string& text,
                                              const std::vector<ControllerKind>& controllers,
                                              std::uint64_t campaign_seed,
                                              const std::string& source);
/// summary.yaml: the status (finished or partial), per controller the summary, with the seeds
/// of the worst runs.
std::string campaignSummaryYaml(const CampaignResult& result,
                                const std::vector<CampaignControllerSummary>& summaries,
                                const CampaignConfig& campaign);
/// The summary as a table for the terminal.
std::string campaignSummaryTable(const std::vector<CampaignControllerSummary>& summaries);

}  // namespace flemc
