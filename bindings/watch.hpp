// Runs long native work off the GIL while the calling thread reports progress to Python and
// watches for Ctrl-C. Shared by every binding that starts a batch.
#pragma once

#include <chrono>
#include <exception>
#include <future>
#include <optional>
#include <thread>
#include <taskwrench/batch.hpp>

#include "common.hpp"

namespace taskwrench::bindings {

/// Runs work() on a native thread. Every `period`, with the GIL held, calls
/// on_progress(progress.done) if it is not None and checks for signals; on KeyboardInterrupt it
/// sets progress.cancel and waits for the workers. Then it re-raises the interrupt, unless
/// `keep_partial` is set and the work returned a result anyway (a search that stops early with
/// the best so far): that result is returned and the interrupt is dropped.
template <typename Work>
auto run_watched(Work&& work, Progress& progress, const py::object& on_progress,
                 bool keep_partial = false,
                 std::chrono::milliseconds period = std::chrono::milliseconds(100)) {
  using Result = decltype(work());
  std::optional<Result> result;
  std::exception_ptr error;
  std::optional<py::error_already_set> interrupt;
  std::promise<void> finished;
  std::future<void> done = finished.get_future();
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(work());
      } catch (...) {
        error = std::current_exception();
      }
      finished.set_value();
    });
    while (done.wait_for(period) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (!interrupt && PyErr_CheckSignals() != 0) {
        interrupt.emplace();  // takes the pending KeyboardInterrupt
        progress.cancel = true;
      }
      if (!interrupt && !on_progress.is_none()) {
        try {
          on_progress(progress.done.load());
        } catch (py::error_already_set& e) {
          interrupt.emplace(std::move(e));
          progress.cancel = true;
        }
      }
    }
    worker.join();
  }
  if (interrupt && !(keep_partial && result)) throw std::move(*interrupt);
  if (error) std::rethrow_exception(error);
  if (!interrupt && !on_progress.is_none()) on_progress(progress.done.load());
  return std::move(*result);
}

}  // namespace taskwrench::bindings
