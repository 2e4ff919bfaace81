// flemc identify CONFIG [--log FILE] -o DIR: identify the vehicle from the log named by --log or
// by the config's `identify.log`; writes DIR/vehicle.yaml, DIR/identification.yaml and
// DIR/residuals.csv. With `identify.logs: [...]` each log is identified on its own into
// DIR/flight_<n>/ and DIR/flights.yaml holds the flight-to-flight spread of every parameter.
// The logic is flemc::runIdentification() in optim/; this file parses options and prints.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cli.hpp"
#include "commands.hpp"
#include "figures/figures.hpp"
#include "figures/plot_option.hpp"
#include "flemc/config/config.hpp"
#include "flemc/identify/flight_spread.hpp"
#include "flemc/identify/identification.hpp"
#include "flemc/identify/joint_identification.hpp"
#include "flemc/logs/atomic_file.hpp"
#include "flemc/logs/csv_table.hpp"
#include "flemc/logs/input_file.hpp"
#include "flemc/logs/output_folder.hpp"

namespace flemc::cli {

namespace {

struct IdentifyArgs {
  std::string config;
  std::string log;  ///< overrides identify.log; relative to the working directory
  std::string out_dir = "out/identify";
  bool plot = false;
};

void printSummary(const IdentificationSummary& s, const std::string& dir) {
  std::printf("identify: %s\n", s.log.source.c_str());
  std::printf("  rows %zu used %zu, airborne %zu (fit %zu, validation %zu), %.3f s\n",
              s.log.quality.rows_in, s.log.quality.rows_out, s.airborne_samples, s.fit_samples,
              s.validation_samples, s.wall_time_s);
  for (const auto& p : s.translational.uncertainty.parameters) {
    if (p.fixed) continue;
    if (p.identifiable && std::isfinite(p.std_dev_hac)) {
      std::printf("  %-28s %12.6g +- %.3g (correlated residuals: %.3g)\n", p.name.c_str(), p.value, p.std_dev,
                  p.std_dev_hac);
    } else if (p.identifiable) {
      std::printf("  %-28s %12.6g +- %.3g\n", p.name.c_str(), p.value, p.std_dev);
    } else {
      std::printf("  %-28s %12.6g (not identifiable from this log)\n", p.name.c_str(), p.value);
    }
  }
  if (s.has_rotational) {
    for (const auto& p : s.rotational.uncertainty.parameters) {
      if (p.fixed) continue;
      std::printf("  %-28s %12.6g +- %.3g (correlated residuals: %.3g)%s\n", p.name.c_str(), p.value,
                  p.std_dev, p.std_dev_hac, p.identifiable ? "" : " (not identifiable)");
    }
  }
  const char* ax = "xyz";
  if (s.validation_samples == 0) {
    std::printf("  held-out specific force: none (no validation samples)\n");
  } else {
    std::printf("  held-out specific force     R2 model / hover baseline\n");
  }
  for (int a = 0; a < 3 && s.validation_samples > 0; ++a) {
    if (!s.translational.axes[static_cast<std::size_t>(a)]) continue;
    const auto& m = s.validation.specific_force[static_cast<std::size_t>(a)];
    const auto& b = s.validation.specific_force_baseline[static_cast<std::size_t>(a)];
    std::printf("    %c: %8.4f / %8.4f  (rmse %.4g / %.4g m/s^2)\n", ax[a], m.r2, b.r2, m.rmse, b.rmse);
  }
  if (s.validation.open_loop_runs > 0) {
    std::printf("  open-loop velocity error after %.3g s: %.4g m/s (baseline %.4g m/s), %zu runs\n",
                s.validation.open_loop_horizon_s, s.validation.open_loop_velocity_rmse_mps,
                s.validation.open_loop_velocity_rmse_baseline_mps, s.validation.open_loop_runs);
  } else {
    std::printf("  open-loop velocity error: n/a (no validation stretch of %.3g s)\n", s.validation.open_loop_horizon_s);
  }
  for (const auto& w : s.warnings) std::printf("  warning: %s\n", w.c_str());
  if (!s.from_prior.empty()) {
    std::printf("  from the prior:");
    for (const auto& k : s.from_prior) std::printf(" %s", k.c_str());
    std::printf("\n");
  }
  for (const auto& r : s.refusals) std::printf("  refused: %s\n", r.c_str());
  if (s.accepted()) {
    std::printf("  wrote %s/{vehicle.yaml, identification.yaml, residuals.csv}\n", dir.c_str());
  } else {
    std::printf("  wrote %s/{identification.yaml, residuals.csv}; no vehicle.yaml\n", dir.c_str());
  }
}

void printJoint(const JointIdentification& j, const std::string& dir) {
  std::printf("identify: joint fit of %zu flights (shared vehicle; per flight wind, bias, battery gain, thrust scale)\n",
              j.sources.size());
  for (const auto& p : j.fit.shared.uncertainty.parameters) {
    if (p.fixed) continue;
    std::printf("  %-28s %12.6g +- %.3g (correlated residuals: %.3g)%s\n", p.name.c_str(), p.value, p.std_dev,
                p.std_dev_hac, p.identifiable ? "" : " (not identifiable)");
  }
  const char* ax = "xyz";
  for (std::size_t l = 0; l < j.fit.flights.size(); ++l) {
    std::printf("  flight %zu: %s\n", l + 1, j.sources[l].c_str());
    for (const auto& p : j.fit.flights[l].uncertainty.parameters) {
      if (p.fixed) continue;
      std::printf("    %-26s %12.6g +- %.3g (correlated residuals: %.3g)\n", p.name.c_str(), p.value, p.std_dev,
                  p.std_dev_hac);
    }
    for (int a = 0; a < 3; ++a) {
      const auto ia = static_cast<std::size_t>(a);
      if (!j.fit.flights[l].axes[ia]) continue;
      std::printf("    held-out specific force %c: rmse %.4g m/s^2 (hover baseline %.4g)\n", ax[a],
                  j.validation[l].model[ia].rmse, j.validation[l].baseline[ia].rmse);
    }
  }
  for (const auto& r : j.refusals) std::printf("  refused: %s\n", r.c_str());
  std::printf("  wrote %s/{%sidentification.yaml, flights.yaml}\n", dir.c_str(), j.accepted() ? "vehicle.yaml, " : "");
}

void printSpread(const char* title, const std::vector<ParameterSpread>& spread) {
  if (spread.empty()) return;
  std::printf("  %s: flight-to-flight spread / median single-flight sigma (robust)\n", title);
  for (const auto& p : spread) {
    std::printf("    %-28s mean %12.6g  spread %10.3g  sigma %10.3g  ratio %8.3g  (%zu flights)\n",
                p.name.c_str(), p.mean, p.spread, p.median_honest_std_dev, p.spreadOverStdDev(), p.flights);
  }
}

/// Exceptions of one log's run as the command's exit codes, naming the log.
template <class Fail>
IdentificationSummary runOne(const IdentifyConfig& config, const Vehicle& prior, const std::filesystem::path& base,
                             const std::string& name, Fail&& fail) {
  try {
    return runIdentification(config, prior, base);
  } catch (const IdentificationRefused& e) {  // too little airborne time, inputs too slow
    throw fail(kExitRuntimeFailure, name + e.what());
  } catch (const InputError& e) {  // bad log content or a column the map names is missing
    throw fail(kExitUsageError, name + e.what());
  } catch (const std::invalid_argument& e) {
    throw fail(kExitUsageError, name + e.what());
  } catch (const std::exception& e) {
    throw fail(kExitRuntimeFailure, name + e.what());
  }
}

}  // namespace

void registerIdentifyCommand(CLI::App& app) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* cmd = app.add_subcommand("identify", "Identify vehicle parameters from a flight log");
  cmd->add_option("CONFIG", args->config, "config with vehicle: (prior) and identify: sections")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--log", args->log,
                  "flight log to identify from, instead of the config's identify.log")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", args->out_dir, "output folder")->capture_default_str();
  figures::addPlotFlag(*cmd, args->plot);
  cmd->callback([args]() {
    Config config = loadConfigFile(args->config);
    if (!args->log.empty()) {
      // Absolute, so that runIdentification does not resolve it against the config's folder.
      config.identify.log = std::filesystem::absolute(args->log).string();
      config.identify.logs.reset();  // --log names the one log to identify
    }
    const bool several = config.identify.logs.has_value();
    if (config.identify.log.empty() && !several) {
      throw CommandError(kExitUsageError,
                         "identify: " + args->config +
                             ": no flight log: set identify.log (or identify.logs) in the config or pass --log FILE");
    }
    const std::filesystem::path base = std::filesystem::path(args->config).parent_path();
    const bool had_result = std::filesystem::exists(args->out_dir);
    OutputFolder out(args->out_dir, "identify");  // locked before the work, published at the end
    // A run that stops replaces an earlier result with what it wrote (maybe nothing), so that
    // the folder never shows an earlier run's result as if it were this one's; with no earlier
    // result and nothing written, no folder appears.
    bool wrote = false;
    auto fail = [&](ExitCode code, const std::string& message) {
      if (had_result || wrote) out.publish();
      return CommandError(code, "identify: " + message);
    };
    if (several) {
      // Each log on its own, then the spread; a log that cannot be read stops the run, a fit
      // that is refused is reported and the others go on.
      const std::vector<std::string>& logs = *config.identify.logs;
      // Every log is there before the first fit: a missing one must not leave the others' results.
      for (std::size_t i = 0; i < logs.size(); ++i) {
        const std::filesystem::path path(logs[i]);
        const auto problem = inputFileProblem(path.is_absolute() ? path : base / path,
                                              std::numeric_limits<std::size_t>::max(), "flight log");
        if (problem)
          throw fail(kExitUsageError, "identify.logs[" + std::to_string(i) + "]: " + logs[i] + ": " + *problem);
      }
      std::vector<IdentificationSummary> summaries;
      std::vector<FlightOutcome> flights;
      // A log that cannot be identified stops the run without the earlier flights' results: the
      // folder must not hold a partial set of flights as if it were the whole.
      auto failFlight = [&](ExitCode code, const std::string& message) {
        for (std::size_t k = 1; k <= summaries.size(); ++k)
          std::filesystem::remove_all(out.staging() / ("flight_" + std::to_string(k)));
        return fail(code, message);
      };
      for (std::size_t i = 0; i < logs.size(); ++i) {
        IdentifyConfig one = config.identify;
        one.logs.reset();
        one.log = logs[i];
        summaries.push_back(runOne(one, config.vehicle, base, "identify.logs[" + std::to_string(i) + "]: ", failFlight));
        const std::string folder = "flight_" + std::to_string(i + 1);
        writeIdentificationOutputs(summaries.back(), out.staging() / folder);
        printSummary(summaries.back(), args->out_dir + "/" + folder);
        flights.push_back({summaries.back().log.source, folder, summaries.back().accepted()});
      }
      wrote = true;
      std::vector<const UncertaintySummary*> translational, rotational;
      for (const auto& s : summaries) {
        translational.push_back(&s.translational.uncertainty);
        rotational.push_back(s.has_rotational ? &s.rotational.uncertainty : nullptr);
      }
      const auto t_spread = flightToFlightSpread(translational);
      const auto r_spread = flightToFlightSpread(rotational);
      writeFileAtomically(out.staging() / "flights.yaml", flightsYaml(flights, t_spread, r_spread));
      std::printf("identify: %zu flights, each fitted on its own\n", logs.size());
      printSpread("translational", t_spread);
      printSpread("rotational", r_spread);
      JointIdentification joint;
      try {
        joint = identifyJointly(config.identify, config.vehicle, summaries);
      } catch (const std::invalid_argument& e) {
        throw fail(kExitUsageError, std::string("identify.logs: ") + e.what());
      } catch (const std::exception& e) {
        throw fail(kExitRuntimeFailure, std::string("joint fit: ") + e.what());
      }
      writeFileAtomically(out.staging() / "identification.yaml", jointIdentificationYaml(joint));
      if (joint.accepted()) writeFileAtomically(out.staging() / "vehicle.yaml", jointVehicleYaml(joint));
      printJoint(joint, args->out_dir);
      if (!joint.accepted()) {
        std::string why;
        for (const auto& r : joint.refusals) why += (why.empty() ? "" : "; ") + r;
        throw fail(kExitRuntimeFailure, "no joint vehicle.yaml written: " + why);
      }
      out.publish();
      return;
    }
    const IdentificationSummary summary =
        runOne(config.identify, config.vehicle, base, std::string(), fail);
    writeIdentificationOutputs(summary, out.staging());
    wrote = true;
    printSummary(summary, args->out_dir);
    if (!summary.accepted()) {
      std::string why;
      for (const auto& r : summary.refusals) why += (why.empty() ? "" : "; ") + r;
      throw fail(kExitRuntimeFailure, "no vehicle.yaml written: " + why);
    }
    figures::plotAndPublish(out, args->plot, figures::writeIdentifyFigures);
  });
}

}  // namespace flemc::cli
