// Private: the order in which contact points are clustered (the collision scene's merge and the
// planner's patch reduction). Both clusters greedily, and a greedy clustering depends on the
// order it visits its points in; visiting them in the order of a key made of the points' own
// snapped values (not of triangle indices, Bullet's visiting order or the caller's order) makes
// the clusters a function of the set of points.
#pragma once

#include <array>
#include <cmath>
#include <taskwrench/types.hpp>

#include "tolerances.hpp"

namespace taskwrench::detail {

/// Deepest first, then by position (x, y, z), then by normal, each value snapped to
/// tol::kOrderGrid: values that differ by rounding tie and the next entry decides. Points equal
/// on every snapped value (one edge end reported by the two triangles that share the edge) are
/// ordered by the same values unsnapped, so that sums over them run in one order too.
struct ContactKey {
  std::array<double, 14> values;
  bool operator<(const ContactKey& other) const { return values < other.values; }
};

/// depth: metres, > 0 penetrating; point (m) and unit normal in any one frame.
inline ContactKey contact_key(double depth, const Vec3& point, const Vec3& normal) {
  auto snap = [](double v) { return std::round(v / tol::kOrderGrid); };
  return {{snap(-depth), snap(point.x()), snap(point.y()), snap(point.z()), snap(normal.x()),
           snap(normal.y()), snap(normal.z()), -depth, point.x(), point.y(), point.z(),
           normal.x(), normal.y(), normal.z()}};
}

}  // namespace taskwrench::detail
