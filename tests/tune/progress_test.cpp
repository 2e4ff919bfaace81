#include "flemc/tune/progress.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <pthread.h>
#include <sstream>
#include <thread>

#include "flemc/tune/interrupt.hpp"

namespace flemc {
namespace {

TuneProgress progressAt(std::size_t evaluations, double session_s) {
  TuneProgress p;
  p.evaluations = evaluations;
  p.max_evaluations = 100;
  p.best_cost = 0.125;
  p.elapsed_s = session_s;
  p.session_elapsed_s = session_s;
  p.max_wall_time_s = 1000.0;
  p.stage = TuneStage::kGlobal;
  return p;
}

TEST(TuneProgress, RemainingTimeFromRateAndClock) {
  // 20 evaluations in 10 s -> 80 left at 0.5 s each = 40 s.
  EXPECT_DOUBLE_EQ(estimateRemainingTime(progressAt(20, 10.0)), 40.0);
  // The clock budget is the tighter bound.
  auto p = progressAt(20, 10.0);
  p.max_wall_time_s = 25.0;
  EXPECT_DOUBLE_EQ(estimateRemainingTime(p), 15.0);
  // Replayed evaluations do not count toward the rate: 10 fresh in 10 s -> 1 s each.
  p = progressAt(20, 10.0);
  p.replayed = 10;
  EXPECT_DOUBLE_EQ(estimateRemainingTime(p), 80.0);
  p.replayed = 20;
  EXPECT_LT(estimateRemainingTime(p), 0.0);  // unknown
}

TEST(TuneProgress, LineShowsEvaluationsBestElapsedAndRemaining) {
  EXPECT_EQ(formatProgressLine(progressAt(20, 10.0)),
            "eval 20/100  best 0.125  elapsed 10.0 s  left ~40 s  (global)");
}

TEST(TuneProgress, PlainModePrintsPeriodicLines) {
  std::ostringstream out;
  ProgressOptions options;
  options.label = "tune se3";
  options.plain_period_s = 5.0;
  ProgressReporter reporter(out, options);
  for (int i = 1; i <= 20; ++i) reporter.update(progressAt(i, 1.0 * i));  // one per second
  reporter.finish();
  const std::string text = out.str();
  EXPECT_EQ(text.find('\r'), std::string::npos);
  // First update (1 s), then 6, 11, 16 s, then the final line.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5) << text;
  EXPECT_NE(text.find("tune se3: eval 20/100"), std::string::npos);
}

TEST(TuneProgress, LiveModeRewritesOneLine) {
  std::ostringstream out;
  ProgressOptions options;
  options.live = true;
  ProgressReporter reporter(out, options);
  for (int i = 1; i <= 10; ++i) reporter.update(progressAt(i, 0.5 * i));
  reporter.finish();
  const std::string text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 11);
  ProgressOptions bad;
  bad.live_period_s = 0.0;
  EXPECT_THROW(ProgressReporter(out, bad), std::invalid_argument);
}

TEST(TuneInterrupt, SignalRaisesTheFlagInsteadOfKilling) {
  {
    ScopedInterruptHandler handler;
    EXPECT_FALSE(ScopedInterruptHandler::flag().load());
    std::raise(SIGTERM);
    EXPECT_TRUE(ScopedInterruptHandler::flag().load());
    EXPECT_EQ(ScopedInterruptHandler::signalNumber(), SIGTERM);
  }
  {
    ScopedInterruptHandler handler;  // a new scope starts with the flag down
    EXPECT_FALSE(ScopedInterruptHandler::flag().load());
    std::raise(SIGINT);
    EXPECT_TRUE(ScopedInterruptHandler::flag().load());
  }
}

// A signal that only raises the flag must not make the call in progress fail: a Ctrl-C during a
// checkpoint's file copy once ended the tune with "Interrupted system call" instead of a clean
// interrupted summary.
TEST(ScopedInterruptHandler, RestartsTheSystemCallTheSignalInterrupts) {
  ScopedInterruptHandler handler;
  for (const int signal_number : {SIGINT, SIGTERM}) {
    struct sigaction installed {};
    ASSERT_EQ(sigaction(signal_number, nullptr, &installed), 0);
    EXPECT_NE(installed.sa_flags & SA_RESTART, 0) << "signal " << signal_number;
  }
  // And in effect: a read blocked on a pipe survives the signal and returns the byte written
  // after it (without SA_RESTART it returns -1 with EINTR).
  int pipe_ends[2];
  ASSERT_EQ(::pipe(pipe_ends), 0);
  const pthread_t reader = pthread_self();
  std::thread signaller([&] {
    constexpr auto kLetTheReadBlock = std::chrono::milliseconds(100);
    std::this_thread::sleep_for(kLetTheReadBlock);
    pthread_kill(reader, SIGINT);
    std::this_thread::sleep_for(kLetTheReadBlock);
    const char byte = 'x';
    EXPECT_EQ(::write(pipe_ends[1], &byte, 1), 1);
  });
  char received = 0;
  const ssize_t got = ::read(pipe_ends[0], &received, 1);
  const int read_errno = errno;
  signaller.join();
  ::close(pipe_ends[0]);
  ::close(pipe_ends[1]);
  EXPECT_EQ(got, 1) << "read failed: " << std::strerror(read_errno);
  EXPECT_EQ(received, 'x');
  EXPECT_TRUE(ScopedInterruptHandler::flag().load());
}

}  // namespace
}  // namespace flemc
