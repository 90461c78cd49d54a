// Private: 3-D convex hulls as triangle meshes (for the mass-properties fallback and for hand
// collision meshes), through reentrant Qhull. No Qhull type leaves this file.
#pragma once

#include <string>
#include <taskwrench/mesh.hpp>
#include <taskwrench/types.hpp>

namespace taskwrench::detail {

struct Hull3d {
  bool ok = false;        ///< false when the points are flat or too few (message says why)
  Triangles triangles;    ///< (T, 3) indices into the INPUT points, wound outward
  std::vector<int> vertex_ids;  ///< sorted indices of the input points on the hull
  std::string message;    ///< Qhull's text when !ok
};

/// Convex hull of (N, 3) points, triangulated ('Qt'). Thread-safe; Qhull never prints.
Hull3d convex_hull_3d(const Points& points);

}  // namespace taskwrench::detail
