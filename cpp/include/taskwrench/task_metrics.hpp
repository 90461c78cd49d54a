// Classic task wrench space metrics (paper eqs. 5-6), for comparison with task coverage.
#pragma once

#include <taskwrench/grasp_wrench_space.hpp>

namespace taskwrench {

/// k_m for a ball of the given radius about the origin, in the SCALED space [f, tau / rho]:
/// the smallest k with ball in k * UGWS, i.e. radius / epsilon (+inf without force closure).
/// Q_m = 1 / k_m (eq. 5).
double km_ball(const GraspWrenchSpace& gws, double radius);

/// k_m for the disturbance ellipsoid { w : (w - c)^T Sigma^+ (w - c) <= 1 } in physical units,
/// with Sigma symmetric positive semi-definite (a degenerate ellipsoid is allowed). Exact: the
/// support function of -E on each facet is a . (-c) + sqrt(a^T Sigma a).
double km_ellipsoid(const GraspWrenchSpace& gws, const Wrench& center, const Mat6& shape);

/// k_m for the polytope conv(vertices), physical units, (V, 6). The gauge is convex, so its
/// maximum over the polytope is reached at a vertex.
double km_polytope(const GraspWrenchSpace& gws, const Eigen::Ref<const Wrenches>& vertices);

}  // namespace taskwrench
