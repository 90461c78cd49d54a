// Private: the one place that talks to reentrant Qhull (libqhull_r). No Qhull type leaves this file.
#pragma once

#include <taskwrench/types.hpp>

namespace taskwrench::detail {

struct Hull {
  MatrixXr normals;  ///< (K, dim) unit outward normals
  VectorX offsets;   ///< (K,) so that the hull is { x : normals * x <= offsets }
  double volume = 0.0;
  bool joggled = false;  ///< true if Qhull needed 'QJ' after a precision failure
};

/// Convex hull of `points` (N x dim, full rank in dim >= 2) through Qhull with its default merging
/// (or, with `joggle`, on joggled input: 'QJ', about twice as fast in 6-D, facets within ~1e-8
/// of the exact ones). Precision failures are retried with 'Q12', then 'QJ'. Thread-safe: each
/// call owns its Qhull state. Qhull's messages are captured, never printed; failures throw
/// QhullError with them.
Hull convex_hull(const MatrixXr& points, bool want_volume, bool joggle = false);

}  // namespace taskwrench::detail
