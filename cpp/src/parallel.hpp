// Private: a small pool for independent items. Workers pull the next index from an atomic
// counter, so uneven items balance themselves, and item results never depend on the thread count.
#pragma once

#include <atomic>
#include <cstddef>
#include <algorithm>
#include <exception>
#include <new>
#include <system_error>
#include <mutex>
#include <thread>
#include <vector>

#include <taskwrench/batch.hpp>

namespace taskwrench::detail {

/// More workers than this are never started, whatever was asked: far past any core count, and
/// low enough that a request for thousands of threads cannot exhaust the process.
inline constexpr int kMaxWorkers = 256;

/// Runs body(worker, item) for every item in [0, count) over at most `threads` workers (the
/// caller's thread is one of them; at most kMaxWorkers; fewer if threads cannot start). Stops early when progress->cancel is set. The first exception (lowest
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

  const int workers = std::max(
      1, std::min<int>({threads, static_cast<int>(std::min<std::size_t>(count, kMaxWorkers)),
                        kMaxWorkers}));
  std::vector<std::thread> pool;
  try {
    pool.reserve(static_cast<std::size_t>(workers - 1));
    // A thread that cannot start (a process or memory limit) leaves the pool smaller: items are
    // pulled from one counter, so fewer workers give the same results, only later.
    for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  } catch (const std::system_error&) {
  } catch (const std::bad_alloc&) {
  }
  work(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace taskwrench::detail
