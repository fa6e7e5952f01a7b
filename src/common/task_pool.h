#pragma once
/// @file A fixed pool of worker threads for fork-join loops: run(n, fn)
/// calls fn(0) ... fn(n - 1), spread over the workers and the calling
/// thread, and returns when all are done. Which thread runs which index is
/// not fixed, so fn(i) must touch only what index i owns. The first
/// exception thrown (lowest index) is rethrown by run() after every index ran.

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace laflector {

class TaskPool {
 public:
  /// `threads` in all, the caller's included (<= 1: no worker, run() is a plain loop).
  explicit TaskPool(int threads) {
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
  }
  ~TaskPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  void run(std::size_t n, const std::function<void(std::size_t)>& fn) {
    if (n == 0) return;
    if (workers_.empty() || n == 1) {
      for (std::size_t i = 0; i < n; ++i) fn(i);
      return;
    }
    errors_.assign(n, nullptr);
    {
      std::lock_guard<std::mutex> lock(m_);
      fn_ = &fn;
      n_ = n;
      next_.store(0);
      left_ = n;
      ++generation_;
    }
    wake_.notify_all();
    const std::size_t mine = drain();
    {
      std::unique_lock<std::mutex> lock(m_);
      left_ -= mine;
      done_.wait(lock, [&] { return left_ == 0 && active_ == 0; });
      fn_ = nullptr;
    }
    for (auto& e : errors_)
      if (e) std::rethrow_exception(e);
  }

 private:
  // Runs indices until none is left; returns how many it ran.
  std::size_t drain() {
    std::size_t finished = 0;
    for (;;) {
      const std::size_t i = next_.fetch_add(1);
      if (i >= n_) break;
      try {
        (*fn_)(i);
      } catch (...) {
        errors_[i] = std::current_exception();
      }
      ++finished;
    }
    return finished;
  }
  void work() {
    std::size_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m_);
        wake_.wait(lock, [&] { return stop_ || (generation_ != seen && fn_ != nullptr); });
        if (stop_) return;
        seen = generation_;
        ++active_;  // run() returns only once no worker is inside drain()
      }
      const std::size_t finished = drain();
      std::lock_guard<std::mutex> lock(m_);
      --active_;
      left_ -= finished;
      if (left_ == 0 && active_ == 0) done_.notify_all();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex m_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* fn_ = nullptr;
  std::size_t n_ = 0, left_ = 0, generation_ = 0, active_ = 0;
  std::atomic<std::size_t> next_{0};
  std::vector<std::exception_ptr> errors_;
  bool stop_ = false;
};

}  // namespace laflector
