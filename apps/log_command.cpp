// `flemc log FILE`: prints what a flight log (PX4 .ulg or CSV) holds; the logic is
// flemc::summarizeLog() in lib/, this file only parses options and prints.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "flemc/logs/log_summary.hpp"

namespace flemc::cli {
namespace {

struct LogArgs {
  std::string file;
  flemc::LogSummaryOptions options;
};

}  // namespace

void registerLogCommand(CLI::App& app) {
  auto args = std::make_shared<LogArgs>();
  CLI::App* cmd = app.add_subcommand(
      "log", "Print what a flight log holds: topics or columns, rates, duration, airborne time, gaps");
  cmd->add_option("FILE", args->file, "PX4 .ulg or CSV flight log")->required()->check(CLI::ExistingFile);
  cmd->add_option("--gap-factor", args->options.gap_factor,
                  "report spacings longer than this many median periods as gaps")
      ->capture_default_str();
  cmd->add_option("--time-column", args->options.time_column,
                  "CSV time column (default: t, t_s, time, time_s, timestamp or timestamp_us)");
  cmd->add_option("--time-scale", args->options.time_scale_s,
                  "CSV seconds per time unit (default: 1e-6 for timestamp[_us], else 1)");
  // Errors propagate to cli::run(), which prints them and maps them to the exit code.
  cmd->callback([args]() {
    std::cout << formatLogSummary(summarizeLog(args->file, args->options));
  });
}

}  // namespace flemc::cli
