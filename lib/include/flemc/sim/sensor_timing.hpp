#pragma once
// Timing machinery shared by the simulated sensors: a clock that says when a sensor of a given
// rate takes a sample on the physics grid, and a fixed-capacity queue that holds samples until
// their latency has elapsed. Allocation-free.

#include <array>
#include <cassert>
#include <cmath>

namespace flemc {

/// Slack on time comparisons: physics times are i * step, sample times k / rate; both are exact
/// up to round-off, so a tolerance far below any step (1 ns) makes the comparisons exact.
inline constexpr double kSensorTimeTolerance_s = 1e-9;

/// Samples at t_k = k / rate_hz, k = 0, 1, ...: due() is true at the first physics time at or
/// after t_k (each scheduled sample is taken once, on the physics grid).
class SampleClock {
 public:
  explicit SampleClock(double rate_hz = 1.0) : period_s_(1.0 / rate_hz) {}
  void reset() { next_index_ = 0; }
  /// True when a sample is due at time t_s; advances the schedule past t_s.
  bool due(double t_s) {
    const double t_late_s = t_s + kSensorTimeTolerance_s;
    if (t_late_s < instant(next_index_)) return false;
    // Skip every scheduled instant up to t_s (one sample per physics step at most): the first
    // index after it, floor(t / period) + 1, found by the same products as the test above
    // (usually one step; no division or floor on the simulator's hot path).
    do ++next_index_; while (instant(next_index_) <= t_late_s);
    return true;
  }

 private:
  double instant(long index) const { return static_cast<double>(index) * period_s_; }

  double period_s_;
  long next_index_ = 0;
};

/// Samples waiting for their latency to elapse, oldest first. When full, the oldest sample is
/// dropped; the owner sizes the capacity so that this never drops an undelivered sample
/// (rate * (latency + control period) + 2 < Capacity).
template <typename Sample, int Capacity>
class DelayQueue {
 public:
  static constexpr int kCapacity = Capacity;
  void clear() { head_ = size_ = 0; }
  int size() const { return size_; }
  void push(double available_at_s, const Sample& value) {
    if (size_ == Capacity) pop();
    const int slot = (head_ + size_) % Capacity;
    available_at_s_[slot] = available_at_s;
    values_[slot] = value;
    ++size_;
  }
  /// Removes every sample available at t_s; writes the newest of them to *newest.
  /// Returns false (and leaves *newest alone) when none is available.
  bool popAvailable(double t_s, Sample* newest) {
    bool any = false;
    while (size_ > 0 && available_at_s_[head_] <= t_s + kSensorTimeTolerance_s) {
      *newest = values_[head_];
      pop();
      any = true;
    }
    // An empty queue starts again at slot 0: with little latency the samples then stay in the
    // first few slots (cache lines) instead of sweeping the whole ring.
    if (size_ == 0) head_ = 0;
    return any;
  }

 private:
  void pop() {
    assert(size_ > 0);
    head_ = (head_ + 1) % Capacity;
    --size_;
  }
  std::array<double, Capacity> available_at_s_{};
  std::array<Sample, Capacity> values_{};
  int head_ = 0;
  int size_ = 0;
};

}  // namespace flemc
