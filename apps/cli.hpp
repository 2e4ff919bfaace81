#pragma once
// Shared pieces of the flemc command line: exit codes, the exception a command throws to end
// with a given code, the one place exceptions become exit codes, and the placeholder for
// sub-commands that later work fills in.

#include <CLI/CLI.hpp>

#include <stdexcept>
#include <string>

namespace flemc::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitRuntimeFailure = 1,  ///< the command ran and failed (solver failure, I/O, not available)
  kExitUsageError = 2,      ///< bad command line or bad configuration (message names key/file/line)
};

/// Thrown by a command to stop with `code` and print `what()` on stderr.
class CommandError : public std::runtime_error {
 public:
  CommandError(ExitCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

/// The --gains FILE option of the commands that fly controllers (simulate, campaign): a
/// gains.yaml from `flemc tune` in place of the config's controller: section.
CLI::Option* addGainsOption(CLI::App& command, std::string& gains_file);

/// Parses the command line and runs the chosen command; maps every exception to an exit code:
/// CLI11 usage errors, flemc::ConfigError and flemc::InputError (a bad log or input file) -> 2,
/// CommandError -> its code, anything else -> 1. The message goes to stderr, except on the
/// ranks other than 0 of an MPI job (rank 0 prints it): there it is kept in `error`, for
/// ProcessGroupSession::finish to print if rank 0 did not fail.
int run(CLI::App& app, int argc, char** argv, std::string* error = nullptr);

}  // namespace flemc::cli
