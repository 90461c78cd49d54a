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

struct SimplifiedHull {
  Points points;           ///< (k, 3) a subset of the input's hull vertices
  double deviation = 0.0;  ///< largest distance of an input point outside their hull, m
};

/// A subset of at most `max_vertices` (>= 4) of the hull vertices of `points` whose hull lies
/// inside the input's hull and misses no input point by more than `tolerance` (m) where the
/// budget allows: greedy farthest-point insertion from the extreme points along the axes,
/// stopping as soon as every input point is within tolerance. Deviations are measured as the
/// largest facet-plane distance (exact for points beyond a facet, a lower bound at edges).
/// Flat or tiny inputs come back whole with deviation 0.
SimplifiedHull simplify_hull(const Points& points, int max_vertices, double tolerance);

}  // namespace taskwrench::detail
