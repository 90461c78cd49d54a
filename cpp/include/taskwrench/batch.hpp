// Many contact sets against one task, over a pool of threads.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>
#include <taskwrench/coverage.hpp>
#include <taskwrench/grasp_wrench_space.hpp>

namespace taskwrench {

/// Shared state a caller can watch from another thread: how many items are done out of how many
/// (total is 0 until the work knows it), and a flag that asks the workers to stop (they finish
/// the item at hand and return).
struct Progress {
  std::atomic<std::size_t> done{0};
  std::atomic<std::size_t> total{0};
  std::atomic<bool> cancel{false};
};

struct BatchOptions {
  /// Options of every grasp's UGWS. If torque_scale is unset, ONE torque scale is used for the
  /// whole batch, the largest center-to-contact distance over all sets, so that epsilon and
  /// volume compare across grasps (gamma and Q do not depend on it).
  GwsOptions gws;
  /// Scales k at which Q is reported; each finite and > 0.
  std::vector<double> ks;
  /// Worker threads; 0 means one per hardware thread.
  int threads = 0;
};

/// Per-grasp metrics, row g for contact set g.
struct BatchResult {
  MatrixXr coverage;                 ///< (G, len(ks)) Q(k)
  VectorX epsilon;                   ///< (G,)
  VectorX volume;                    ///< (G,)
  VectorX k_m;                       ///< (G,) max gauge, +inf if some disturbance is never covered
  std::vector<std::uint8_t> force_closure;  ///< (G,)
  Eigen::VectorXi rank;              ///< (G,)
  Eigen::VectorXi facets;            ///< (G,) facet count
  double torque_scale = 0.0;         ///< the rho used (batch-wide, or the one given)
  int threads = 1;                   ///< workers actually used
};

/// Evaluates every contact set. Results do not depend on the thread count. Throws Cancelled if
/// progress->cancel was set, and rethrows the first error of a worker (naming the grasp index).
BatchResult evaluate_grasps(const std::vector<ContactSet>& contact_sets,
                            const Disturbances& disturbances, const BatchOptions& options,
                            Progress* progress = nullptr);

/// The number of workers a request for `threads` gets (0 = hardware concurrency, at least 1).
int resolve_threads(int threads);

}  // namespace taskwrench
