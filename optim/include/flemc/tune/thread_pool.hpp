#pragma once
// A fixed pool of worker threads for "run these n independent jobs, then continue".
// The tuner runs the scenarios of one candidate through it. Each job writes only its own
// result slot and the caller reduces the slots in index order afterwards, so a parallel
// evaluation is bit-identical to a serial one whatever the scheduling.

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace flemc {

class ThreadPool {
 public:
  /// thread_count counts the calling thread too: 1 runs everything in the caller (serial),
  /// 0 means one thread per hardware core.
  explicit ThreadPool(std::size_t thread_count = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Threads that run jobs, the caller included (>= 1).
  std::size_t threadCount() const { return workers_.size() + 1; }

  /// Runs task(i) exactly once for every i in [0, n) on the workers and the calling thread and
  /// returns when all are done. If jobs throw, all jobs still run and the exception of the lowest
  /// index is rethrown (deterministic). Not re-entrant: a task must not call parallelFor.
  void parallelFor(std::size_t n, const std::function<void(std::size_t)>& task);

 private:
  void workerLoop();
  /// Takes job indices until none are left; returns after the last one it took finished.
  void drain();

  std::vector<std::thread> workers_;
  std::mutex caller_mutex_;  ///< one parallelFor at a time
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  // Current job (guarded by mutex_).
  const std::function<void(std::size_t)>* task_ = nullptr;
  std::size_t job_size_ = 0;
  std::size_t next_index_ = 0;
  std::size_t finished_ = 0;
  std::size_t generation_ = 0;
  std::size_t busy_workers_ = 0;
  bool stopping_ = false;
  std::vector<std::exception_ptr> errors_;
};

/// task(i) for every i in [0, n): on the pool, or in order on the calling thread when pool is
/// null (callers that may run without threads).
void parallelForOrSerial(ThreadPool* pool, std::size_t n,
                         const std::function<void(std::size_t)>& task);

}  // namespace flemc
