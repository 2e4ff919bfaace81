#pragma once
// Graceful interruption: while a ScopedInterruptHandler lives, SIGINT and SIGTERM only raise a
// flag (polled by the tuner through TuneHooks::stop_requested), so the run can stop between two
// evaluations and leave its history and best gains on disk. A second signal while the flag is
// already up restores the previous handlers, so a third press of Ctrl-C kills the process.

#include <atomic>

namespace flemc {

class ScopedInterruptHandler {
 public:
  /// Installs the handlers and clears the flag. Only one may live at a time (asserted).
  ScopedInterruptHandler();
  /// Restores the previous handlers.
  ~ScopedInterruptHandler();
  ScopedInterruptHandler(const ScopedInterruptHandler&) = delete;
  ScopedInterruptHandler& operator=(const ScopedInterruptHandler&) = delete;

  /// The flag the handlers raise.
  static const std::atomic<bool>& flag();
  /// Signal number that raised the flag (0 if none).
  static int signalNumber();
};

}  // namespace flemc
