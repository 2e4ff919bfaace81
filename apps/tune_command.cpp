// flemc tune CONFIG -o DIR | --resume DIR: tunes the controllers of the config's tune: section
// against the simulated closed loop. Writes DIR/gains.yaml (the controller: section with the
// tuned values), DIR/history.csv (history_<controller>.csv when several are tuned) and
// DIR/summary.yaml and DIR/config.yaml (the resolved config); each checkpoint publishes all of
// them at once (flemc/logs/output_folder.hpp), so an interrupted or killed run leaves a
// complete result of its history and best gains so far. --resume replays the stored history (the optimiser retraces
// the same trajectory without simulating) and continues. Under mpirun every rank runs this
// alike (lockstep, flemc/tune/process_group.hpp): rank 0 alone reads the stored run (and
// broadcasts it), writes files, prints, and decides when to stop.
#include <unistd.h>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.hpp"
#include "commands.hpp"
#include "figures/figures.hpp"
#include "figures/plot_option.hpp"
#include "flemc/config/config.hpp"
#include "flemc/logs/atomic_file.hpp"
#include "flemc/logs/output_folder.hpp"
#include "flemc/schema/config_diff.hpp"
#include "flemc/tune/closed_loop_cost.hpp"
#include "flemc/tune/controller_designs.hpp"
#include "flemc/tune/history.hpp"
#include "flemc/tune/interrupt.hpp"
#include "flemc/tune/process_group.hpp"
#include "flemc/tune/progress.hpp"
#include "flemc/tune/recorder.hpp"
#include "flemc/tune/report.hpp"
#include "flemc/tune/text_io.hpp"
#include "flemc/tune/thread_pool.hpp"
#include "flemc/tune/tuner.hpp"
#include "simulation_setup.hpp"
#include "tune_setup.hpp"

namespace flemc::cli {
namespace {

namespace fs = std::filesystem;

struct TuneCliOptions {
  std::string config_file;
  std::string out_dir = "out/tune";
  std::string resume_dir;
  int threads = -1;  ///< -1: the config's tune.threads
  bool list_parameters = false;
  bool plot = false;
};

/// Digits of the figures printed for reading (files carry exact values).
constexpr int kPrintDigits = 4;

std::string shortNumber(double x) {
  std::ostringstream s;
  s << std::setprecision(kPrintDigits) << x;
  return s.str();
}

/// Writes gains.yaml and summary.yaml from the sessions' current state.
void writeCheckpoint(const Config& config, const fs::path& out_dir,
                     const std::vector<TuneSession>& sessions, TuneRunStatus status) {
  const TuneOutcome outcome = tuneOutcome(sessions);
  if (outcome.reports.empty()) return;
  writeFileAtomically(out_dir / "gains.yaml", tunedControllerYaml(config, outcome.designs));
  writeFileAtomically(out_dir / "summary.yaml", formatTuneSummaryYaml(outcome.reports, status));
}

/// The resolved config of the run, stored beside its results for --resume.
constexpr const char* kResolvedConfigFile = "config.yaml";

/// Keys that do not change what a run computes: the wall-clock limit (raising it is how a run
/// stopped by it continues), threads (bit-identical results), progress and checkpoint rates,
/// and the sections tune does not read.
const std::vector<std::string>& keysResumeMayChange() {
  static const std::vector<std::string> keys{"tune.max_wall_time", "tune.threads",
                                             "tune.progress_period", "tune.checkpoint_every",
                                             "identify"};
  return keys;
}

/// --resume continues only the run that the stored config describes.
void refuseChangedConfig(const fs::path& stored_dir, const std::string& shown_dir,
                         const std::string& resolved_config) {
  const fs::path stored_file = stored_dir / kResolvedConfigFile;
  if (!fs::exists(stored_file)) {
    throw CommandError(kExitUsageError, "tune: --resume " + shown_dir + ": no " +
                                            kResolvedConfigFile +
                                            " (not a folder written by flemc tune -o)");
  }
  const auto difference =
      firstConfigDifference(readWholeFile(stored_file), resolved_config, keysResumeMayChange());
  if (difference) {
    throw CommandError(kExitUsageError,
                       "tune: --resume " + shown_dir + ": the config differs from the stored "
                       "run at " + difference->key + " (stored " + difference->stored +
                           ", now " + difference->current +
                           "); a resumed run must compute what the stored one did: start a new "
                           "run with -o, or restore the key");
  }
}

void listParameters(const std::vector<TuneSession>& sessions) {
  for (const auto& s : sessions) {
    std::cout << s.name << ":\n";
    for (const auto& p : s.design->parameters()) {
      std::cout << "  " << std::left << std::setw(40) << p.name << " value " << std::setw(10)
                << shortNumber(p.value) << " default bounds [" << shortNumber(p.lower) << ", "
                << shortNumber(p.upper) << "] " << toString(p.scale)
                << (p.tuned_by_default ? ", tuned by default" : "") << "\n      " << p.description
                << "\n";
    }
  }
}

void printOutcome(const TuneSession& s) {
  const auto& r = s.report;
  const auto& sum = r.summary;
  // Relative costs are ratios to the initial design's, which scores 1.
  std::cout << s.name << ": training cost" << (r.aggregate.relative_to_initial ? " (relative)" : "")
            << " " << shortNumber(sum.initial_cost.cost) << " -> "
            << shortNumber(sum.best_cost.cost) << " ("
            << shortNumber(sum.best_cost.cost / sum.initial_cost.cost) << " x)";
  if (r.validation_initial && r.validation_tuned) {
    std::cout << ", validation " << shortNumber(r.validation_initial->cost) << " -> "
              << shortNumber(r.validation_tuned->cost) << " ("
              << shortNumber(r.validation_tuned->cost / r.validation_initial->cost) << " x)";
  }
  std::cout << "; " << sum.evaluations << " evaluations";

  if (sum.replayed_evaluations > 0) std::cout << " (" << sum.replayed_evaluations << " replayed)";
  std::cout << ", " << shortNumber(sum.wall_time_s) << " s, " << toString(sum.stop_reason);
  if (sum.strict_global.ran) std::cout << ", strict global " << sum.strict_global.nlopt_result_name;
  if (sum.strict_local.ran) std::cout << ", strict local " << sum.strict_local.nlopt_result_name;
  if (sum.global.ran) std::cout << ", global " << sum.global.nlopt_result_name;
  if (sum.local.ran) std::cout << ", local " << sum.local.nlopt_result_name;
  std::cout << "\n";
  if (r.gate) {
    const SafetyGateOutcome& g = *r.gate;
    const GateCheck& tuned = g.checks.front();
    std::cout << "  safety gate (" << g.draws << " fresh draws, " << g.initial_diverged
              << " the initial design loses): the tuned design diverges on " << tuned.diverged
              << " and is above " << shortNumber(g.max_ratio) << " x on " << tuned.above_ratio
              << " of the others; ";
    if (g.step == 1.0) {
      std::cout << "kept\n";
    } else if (g.step > 0.0) {
      std::cout << "kept " << shortNumber(g.step) << " of the way from the initial design (mean ratio "
                << shortNumber(g.checks.back().mean_ratio) << ")\n";
    } else {
      std::cout << "no step toward it passes: the initial design is kept\n";
    }
  }
  if (r.validation_metrics.empty()) return;
  for (const ValidationSetSummary& v :
       summarizeValidationSets(r.validation_metrics, r.aggregate.cvar_share)) {
    if (v.set == "written") continue;
    std::cout << "  " << v.set << " draws (" << v.scenarios << "): mean RMS "
              << shortNumber(1e3 * v.initial_mean_rms_m) << " -> "
              << shortNumber(1e3 * v.tuned_mean_rms_m) << " mm, worst "
              << shortNumber(1e3 * v.initial_worst_rms_m) << " -> "
              << shortNumber(1e3 * v.tuned_worst_rms_m) << " mm, diverged " << v.initial_diverged
              << " -> " << v.tuned_diverged << " (" << v.tuned_diverged_where_initial_held
              << " where the initial held); tuned / initial RMS mean "
              << shortNumber(v.mean_rms_ratio) << ", worst " << shortNumber(v.worst_rms_ratio)
              << "\n";
  }
}

/// Rank 0's text of `file` on every rank ("" when it does not exist there).
std::string rootFileText(ProcessGroup& ranks, const fs::path& file) {
  std::string text;
  if (ranks.isRoot() && fs::exists(file)) text = readWholeFile(file);
  ranks.broadcast(text);
  return text;
}

void runTune(const TuneCliOptions& cli) {
  ProcessGroup& ranks = ProcessGroup::world();
  const bool root = ranks.isRoot();
  const bool resuming = !cli.resume_dir.empty();
  const fs::path out_dir(resuming ? cli.resume_dir : cli.out_dir);
  const Config config = loadConfigFile(cli.config_file);
  const TuneConfig& tune = config.tune;
  const fs::path config_dir = fs::absolute(cli.config_file).parent_path();

  if (!cli.list_parameters && tune.training.empty()) {
    throw CommandError(kExitUsageError, "tune: " + cli.config_file +
                                            ": tune.training: the training scenario list is "
                                            "empty (name at least one scenario)");
  }

  std::vector<TuneSession> sessions = makeTuneSessions(config);
  if (cli.list_parameters) {
    if (root) listParameters(sessions);
    return;
  }
  const TunerOptions options = tunerOptions(tune);
  asUsageError("", [&] { options.validate(); });
  const std::unique_ptr<FlatReference> reference = makeSimulationReference(config, config_dir);

  const bool several = sessions.size() > 1;
  for (auto& s : sessions) {
    prepareTuneSession(s, config, *reference, options);
    s.history_path = out_dir / (several ? "history_" + s.name + ".csv" : "history.csv");
  }

  if (resuming && root && !fs::is_directory(out_dir)) {
    throw CommandError(kExitUsageError,
                       "tune: --resume " + out_dir.string() + ": no such folder (start with -o)");
  }
  // Every checkpoint publishes a complete result (config, history, gains, summary) at once.
  // A resumed run starts from a copy of the stored one, read under the lock.
  // Only rank 0 holds the folder; the other ranks keep no file.
  std::optional<OutputFolder> out;
  if (root) {
    out.emplace(out_dir, "tune",
                resuming ? OutputFolder::Start::kFromTarget : OutputFolder::Start::kEmpty);
  }
  const std::string resolved_config = configToYaml(config);
  if (resuming && root) refuseChangedConfig(out->staging(), cli.resume_dir, resolved_config);
  const fs::path staging = root ? out->staging() : fs::path();
  const std::string previous_summary =
      resuming ? rootFileText(ranks, staging / "summary.yaml") : std::string();
  if (root) writeFileAtomically(staging / kResolvedConfigFile, resolved_config);
  for (auto& s : sessions)
    s.history_path = staging / (several ? "history_" + s.name + ".csv" : "history.csv");

  const int threads = cli.threads >= 0 ? cli.threads : tune.threads;
  ThreadPool pool(static_cast<std::size_t>(threads));
  const bool terminal = ::isatty(STDOUT_FILENO) == 1;
  if (root) {
    std::cout << "flemc tune: " << sessions.size() << " controller(s), "
              << sessions.front().report.training_scenarios.size() << " training and "
              << sessions.front().report.validation_scenarios.size() << " validation scenario(s), "
              << pool.threadCount() << " thread(s)"
              << (ranks.distributed() ? " x " + std::to_string(ranks.size()) + " MPI ranks" : "")
              << ", budget " << tune.max_evaluations << " evaluations / "
              << shortNumber(tune.max_wall_time_s) << " s per controller\n";
  }

  // Every rank catches SIGINT and SIGTERM (mpirun forwards them) and carries on until rank 0,
  // which alone polls its flag, broadcasts the stop.
  ScopedInterruptHandler interrupt;
  for (auto& s : sessions) {
    TuneResume resume;
    const std::string stored_history =
        resuming ? rootFileText(ranks, s.history_path) : std::string();
    if (!stored_history.empty()) {
      resume.records = asUsageError("--resume: ", [&] {
        return parseHistoryCsv(stored_history, s.tuned->space(), s.report.training_scenarios,
                               s.history_path.string());
      });
      if (!previous_summary.empty()) {
        resume.previous_wall_time_s = asUsageError(
            "--resume: ", [&] { return previousTuneWallTime(previous_summary, s.name); });
      }
    }
    s.started = true;
    ProgressOptions progress_options;
    progress_options.label = "tune " + s.name;
    progress_options.live = terminal;
    progress_options.plain_period_s = tune.progress_period_s;
    ProgressReporter progress(std::cout, progress_options);
    double last_elapsed_s = resume.previous_wall_time_s;
    RecorderOptions recorder_options;
    recorder_options.flush_every_evaluations = static_cast<std::size_t>(tune.checkpoint_every);
    std::optional<TuneRecorder> recorder;
    TuneHooks hooks;
    if (root) {
      recorder.emplace(s.history_path, s.tuned->space(), s.report.training_scenarios,
                       recorder_options, [&](const std::vector<EvaluationRecord>& records) {
                         s.report.summary = summarizeRecords(records, last_elapsed_s);
                         writeCheckpoint(config, staging, sessions, TuneRunStatus::kRunning);
                         out->checkpoint();
                       });
      hooks.stop_requested = &ScopedInterruptHandler::flag();
      hooks.on_evaluation = [&](const EvaluationRecord& record, const TuneProgress& p) {
        last_elapsed_s = p.elapsed_s;
        recorder->record(record, p);
        progress.update(p);
      };
    }
    TuneSummary summary = asUsageError("", [&] {
      return runTuner(*s.training, s.tuned->space(), s.tuned->initial(), options, &pool, hooks,
                      resume, &ranks);
    });
    if (root) {
      progress.finish();
      recorder->flush();  // the whole history (its hook writes a provisional summary)
    }
    s.report.summary = std::move(summary);
    // The stop reason is the same on every rank (rank 0 decided it), so all end alike.
    if (s.report.summary.stop_reason == TuneStopReason::kInterrupted) {
      if (root) {
        writeCheckpoint(config, staging, sessions, TuneRunStatus::kInterrupted);
        out->publish();
      }
      throw CommandError(kExitRuntimeFailure,
                         "tune: interrupted after " + std::to_string(s.report.summary.evaluations) +
                             " evaluations of " + s.name + "; the best gains so far are in " +
                             (out_dir / "gains.yaml").string() + "; continue with: flemc tune " +
                             cli.config_file + " --resume " + out_dir.string());
    }
    if (s.report.summary.stop_reason == TuneStopReason::kWallTimeBudget) {
      // The best gains after a machine-speed-dependent number of evaluations are not the
      // outcome of the budget: published for inspection, but the run has failed.
      if (root) {
        writeCheckpoint(config, staging, sessions, TuneRunStatus::kStoppedByWallTime);
        out->publish();
      }
      throw CommandError(
          kExitRuntimeFailure,
          "tune: " + s.name + " stopped by tune.max_wall_time (" + shortNumber(tune.max_wall_time_s) +
              " s) after " + std::to_string(s.report.summary.evaluations) + " of " +
              std::to_string(tune.max_evaluations) + " evaluations; the gains in " +
              (out_dir / "gains.yaml").string() +
              " are the best so far, not the outcome of the budget. Raise tune.max_wall_time "
              "and continue with: flemc tune " + cli.config_file + " --resume " + out_dir.string());
    }
    gateTuneSession(s, &pool, &ranks);
    validateTuneSession(s, options, &pool, &ranks);
    s.finished = true;
    if (!root) continue;
    printOutcome(s);
    writeCheckpoint(config, staging, sessions, TuneRunStatus::kRunning);
    out->checkpoint();
  }
  if (!root) return;
  writeCheckpoint(config, staging, sessions, TuneRunStatus::kFinished);
  std::cout << "wrote " << (out_dir / "gains.yaml").string() << ", "
            << (out_dir / "summary.yaml").string() << " and the history\n";
  figures::plotAndPublish(*out, cli.plot, figures::writeTuneFigures);
}

}  // namespace

void registerTuneCommand(CLI::App& app) {
  auto options = std::make_shared<TuneCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "tune",
      "Auto-tune controller gains against simulated scenarios (the config's tune: section)");
  sub->footer(
      "MPI: `mpirun -n R flemc tune CONFIG -o DIR` splits every candidate's scenarios over R "
      "processes (threads inside each) and writes the same files for any R (rank 0 writes "
      "them); --resume works with any R. FLEMC_MPI_TIMING=1 prints each rank's time in the "
      "collectives.");
  sub->add_option("CONFIG", options->config_file, "Config file with a tune: section")
      ->required()
      ->check(CLI::ExistingFile);
  CLI::Option* out = sub->add_option("-o,--out", options->out_dir,
                                     "Output folder: gains.yaml, history.csv, summary.yaml")
                         ->capture_default_str();
  sub->add_option("--resume", options->resume_dir,
                  "Continue an interrupted run in DIR (replays its history.csv)")
      ->type_name("DIR")
      ->excludes(out);
  sub->add_option("--threads", options->threads,
                  "Threads for the scenarios of a candidate (default: tune.threads; 0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--list-parameters", options->list_parameters,
                "Print the numbers each controller offers to the tuner and exit");
  figures::addPlotFlag(*sub, options->plot);
  sub->callback([options] { runTune(*options); });
}

}  // namespace flemc::cli
