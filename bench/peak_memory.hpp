#pragma once
// Peak resident memory of one piece of work, for benchmark counters. Linux only: the kernel's
// high-water mark (VmHWM in /proc/self/status) is reset by writing 5 to /proc/self/clear_refs
// (Linux >= 4.0), so the mark read after the work is the peak during it. This counts every
// allocator (C++, malloc, MUMPS's Fortran arrays) and every page the work touches, which a
// counting operator new would miss. start() first hands the heap's free pages back to the
// kernel (glibc's malloc_trim), so that pages freed by earlier work in the process, which this
// work would reuse, are counted as its growth. What is left resident is in use; the growth is
// then the work's own peak, less whatever it reuses of the allocator's bookkeeping.

#include <malloc.h>

#include <fstream>
#include <optional>
#include <string>

namespace flemc::bench {

class PeakResidentMemory {
 public:
  /// Resets the high-water mark; false where the kernel does not allow it (then no figure).
  bool start() {
    malloc_trim(0);
    std::ofstream clear("/proc/self/clear_refs");
    clear << "5";
    clear.flush();
    started_ = static_cast<bool>(clear);
    baseline_kib_ = started_ ? readStatusKib("VmRSS:") : std::nullopt;
    return started_ && baseline_kib_.has_value();
  }

  /// Peak resident set since start(), in MiB, or nothing if start() failed.
  [[nodiscard]] std::optional<double> peakMiB() const {
    const std::optional<double> peak = started_ ? readStatusKib("VmHWM:") : std::nullopt;
    if (!peak) return std::nullopt;
    return *peak / kKibPerMib;
  }

  /// Peak resident set since start() above the resident set at start(), in MiB.
  [[nodiscard]] std::optional<double> growthMiB() const {
    const std::optional<double> peak = peakMiB();
    if (!peak || !baseline_kib_) return std::nullopt;
    return *peak - *baseline_kib_ / kKibPerMib;
  }

 private:
  static constexpr double kKibPerMib = 1024.0;

  static std::optional<double> readStatusKib(const std::string& key) {
    std::ifstream status("/proc/self/status");
    std::string name;
    double value_kib = 0.0;
    std::string unit;
    while (status >> name) {
      if (name == key && status >> value_kib >> unit) return value_kib;
      std::getline(status, unit);
    }
    return std::nullopt;
  }

  bool started_ = false;
  std::optional<double> baseline_kib_;
};

}  // namespace flemc::bench
