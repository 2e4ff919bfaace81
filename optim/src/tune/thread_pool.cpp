#include "flemc/tune/thread_pool.hpp"

#include <cassert>

namespace flemc {

ThreadPool::ThreadPool(std::size_t thread_count) {
  if (thread_count == 0) {
    thread_count = std::thread::hardware_concurrency();
    if (thread_count == 0) thread_count = 1;
  }
  workers_.reserve(thread_count - 1);
  for (std::size_t i = 0; i + 1 < thread_count; ++i) {
    workers_.emplace_back([this] { workerLoop(); });
  }
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::drain() {
  std::unique_lock lock(mutex_);
  while (next_index_ < job_size_) {
    const std::size_t i = next_index_++;
    const auto* task = task_;
    lock.unlock();
    std::exception_ptr error;
    try {
      (*task)(i);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error) errors_[i] = error;
    ++finished_;
  }
  if (finished_ == job_size_) done_.notify_all();
}

void ThreadPool::workerLoop() {
  std::size_t seen_generation = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || generation_ != seen_generation; });
    if (stopping_) return;
    seen_generation = generation_;
    ++busy_workers_;
    lock.unlock();
    drain();
    lock.lock();
    --busy_workers_;
    if (busy_workers_ == 0) done_.notify_all();
  }
}

void ThreadPool::parallelFor(std::size_t n, const std::function<void(std::size_t)>& task) {
  if (n == 0) return;
  std::lock_guard caller_lock(caller_mutex_);
  if (workers_.empty()) {
    // Serial: same semantics (all jobs run, lowest-index exception rethrown).
    std::exception_ptr first;
    for (std::size_t i = 0; i < n; ++i) {
      try {
        task(i);
      } catch (...) {
        if (!first) first = std::current_exception();
      }
    }
    if (first) std::rethrow_exception(first);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    assert(task_ == nullptr && "ThreadPool::parallelFor is not re-entrant");
    task_ = &task;
    job_size_ = n;
    next_index_ = 0;
    finished_ = 0;
    errors_.assign(n, nullptr);
    ++generation_;
  }
  wake_.notify_all();
  drain();
  std::unique_lock lock(mutex_);
  // Wait until every job finished and no worker still touches the job state.
  done_.wait(lock, [&] { return finished_ == job_size_ && busy_workers_ == 0; });
  task_ = nullptr;
  job_size_ = 0;
  next_index_ = 0;
  for (const auto& e : errors_) {
    if (e) {
      const auto first = e;
      errors_.clear();
      std::rethrow_exception(first);
    }
  }
}

void parallelForOrSerial(ThreadPool* pool, std::size_t n,
                         const std::function<void(std::size_t)>& task) {
  if (pool != nullptr) {
    pool->parallelFor(n, task);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) task(i);
}

}  // namespace flemc
