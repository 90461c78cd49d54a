// Private: a small pool for independent items. Workers pull the next index from an atomic
// counter, so uneven items balance themselves, and item results never depend on the thread count.
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <taskwrench/batch.hpp>

namespace taskwrench::detail {

/// Runs body(worker, item) for every item in [0, count) over `threads` workers (the caller's
/// thread is one of them). Stops early when progress->cancel is set. The first exception (lowest
/// item index) is rethrown once all workers have stopped. Each finished item adds 1 to
/// progress->done unless count_done is false (the body then reports progress itself).
template <typename Body>
void parallel_for(std::size_t count, int threads, Progress* progress, Body&& body,
                  bool count_done = true) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  std::size_t error_item = count;

  auto work = [&](int worker) {
    for (;;) {
      if (failed.load(std::memory_order_relaxed)) return;
      if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
      const std::size_t item = next.fetch_add(1, std::memory_order_relaxed);
      if (item >= count) return;
      try {
        body(worker, item);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (item < error_item) {
          error_item = item;
          error = std::current_exception();
        }
        failed = true;
      }
      if (progress && count_done) progress->done.fetch_add(1, std::memory_order_relaxed);
    }
  };

  const int workers = std::max(1, std::min<int>(threads, static_cast<int>(count)));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace taskwrench::detail
