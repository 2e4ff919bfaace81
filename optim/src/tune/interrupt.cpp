#include "flemc/tune/interrupt.hpp"

#include <cassert>
#include <csignal>

namespace flemc {

namespace {

std::atomic<bool> g_flag{false};
std::atomic<int> g_signal{0};
std::atomic<bool> g_installed{false};
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};
static_assert(std::atomic<bool>::is_always_lock_free, "signal handlers need a lock-free flag");
static_assert(std::atomic<int>::is_always_lock_free, "signal handlers need a lock-free flag");

extern "C" void onSignal(int signal_number) {
  if (g_flag.load()) {
    // Second signal: give the user back the default behaviour for the next one.
    sigaction(SIGINT, &g_previous_int, nullptr);
    sigaction(SIGTERM, &g_previous_term, nullptr);
    return;
  }
  g_signal.store(signal_number);
  g_flag.store(true);
}

}  // namespace

ScopedInterruptHandler::ScopedInterruptHandler() {
  [[maybe_unused]] const bool was_installed = g_installed.exchange(true);
  assert(!was_installed && "only one ScopedInterruptHandler may live at a time");
  g_flag.store(false);
  g_signal.store(0);
  struct sigaction action {};
  action.sa_handler = &onSignal;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: the signal only raises the flag, so whatever the run was doing when it came
  // (copying a checkpoint, writing history) must carry on and not fail with EINTR.
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

ScopedInterruptHandler::~ScopedInterruptHandler() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
  g_installed.store(false);
}

const std::atomic<bool>& ScopedInterruptHandler::flag() { return g_flag; }
int ScopedInterruptHandler::signalNumber() { return g_signal.load(); }

}  // namespace flemc
