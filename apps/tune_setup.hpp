#pragma once
// What `flemc tune` (and the Python module's flemc.tune) builds from a config: one session per
// tuned controller (its design, searched parameters, training and validation cost), the tuner's
// options, the held-out validation of a finished session and the tuned gains.

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.hpp"
#include "flemc/config/config.hpp"
#include "flemc/tune/closed_loop_cost.hpp"
#include "flemc/tune/controller_designs.hpp"
#include "flemc/tune/process_group.hpp"
#include "flemc/tune/report.hpp"
#include "flemc/tune/thread_pool.hpp"
#include "flemc/tune/tuner.hpp"

namespace flemc::cli {

/// Everything needed to tune one controller.
struct TuneSession {
  ControllerKind kind = ControllerKind::kFlEmc;
  std::string name;
  std::unique_ptr<TunableController> design;
  std::unique_ptr<TunedParameters> tuned;
  std::unique_ptr<ClosedLoopCostEvaluator> training;
  std::unique_ptr<ClosedLoopCostEvaluator> validation;  ///< null without validation scenarios
  std::unique_ptr<ClosedLoopCostEvaluator> gate;        ///< null without tune.gate_draws
  SafetyGateOptions gate_options;
  std::filesystem::path history_path;                   ///< set by `flemc tune`
  ControllerTuneReport report;  ///< filled as the run proceeds
  bool started = false;
  bool finished = false;
};

/// The tuner's options from the tune: section.
TunerOptions tunerOptions(const TuneConfig& tune);

std::vector<std::string> scenarioNames(const std::vector<Scenario>& scenarios);

/// Rethrows user-input problems found while setting up as exit-code-2 errors.
template <class F>
auto asUsageError(const std::string& what, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsageError, "tune: " + what + e.what());
  }
}

/// One session per controller of tune.controllers, with its design only.
std::vector<TuneSession> makeTuneSessions(const Config& config);

/// Adds the searched parameters, the training and validation costs along `reference` (which
/// must outlive the session) and the report's fixed fields. CommandError (exit 2) for what the
/// config's tune: section gets wrong.
void prepareTuneSession(TuneSession& session, const Config& config, const FlatReference& reference,
                        const TunerOptions& options);

/// After the run, before validating: the safety gate (nothing without tune.gate_draws) sets
/// report.gate, whose design is then validated and written. Collective over `ranks` (may be
/// null: this process alone): each rank flies its block of the draws, all judge every draw, so
/// all agree on the design.
void gateTuneSession(TuneSession& session, ThreadPool* pool, ProcessGroup* ranks);

/// After the run: the initial and kept designs' cost and metrics on the validation scenarios
/// (nothing without them). Collective over `ranks` (may be null: this process alone); the
/// per-scenario metrics are filled on rank 0 only.
void validateTuneSession(TuneSession& session, const TunerOptions& options, ThreadPool* pool,
                         ProcessGroup* ranks = nullptr);

/// The tuned designs and reports of the sessions that have evaluated anything.
struct TuneOutcome {
  std::vector<DesignValues> designs;
  std::vector<ControllerTuneReport> reports;
};
TuneOutcome tuneOutcome(const std::vector<TuneSession>& sessions);

}  // namespace flemc::cli
