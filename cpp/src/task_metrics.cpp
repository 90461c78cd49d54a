#include <taskwrench/task_metrics.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include <taskwrench/coverage.hpp>

#include "check.hpp"
#include "tolerances.hpp"

namespace taskwrench {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

double km_ball(const GraspWrenchSpace& gws, double radius) {
  detail::require_positive(radius, "radius");
  return gws.force_closure() ? radius / gws.epsilon() : kInf;
}

double km_ellipsoid(const GraspWrenchSpace& gws, const Wrench& center, const Mat6& shape) {
  detail::require_finite(center, "center");
  detail::require_finite(shape, "shape");
  if (!shape.isApprox(shape.transpose(), detail::tol::kSymmetricRelative))
    detail::fail("shape: expected a symmetric 6 x 6 matrix, got an asymmetric one");
  Eigen::SelfAdjointEigenSolver<Mat6> eig(shape);
  const double scale = std::max(1.0, eig.eigenvalues().cwiseAbs().maxCoeff());
  if (eig.eigenvalues().minCoeff() < -detail::tol::kPsdRelative * scale)
    detail::fail("shape: expected a positive semi-definite matrix, got smallest eigenvalue ",
                 eig.eigenvalues().minCoeff());
  const GaugeTable& table = gws.gauge_table();
  // Support of -E along a row q: q . (-c) + sqrt(q^T Sigma q).
  auto support = [&](const Wrench& q) {
    return -q.dot(center) + std::sqrt(std::max(0.0, q.dot(shape * q)));
  };
  const double size = std::sqrt(std::max(0.0, center.cwiseProduct(table.scale).squaredNorm() +
                                                  (table.scale.asDiagonal() * shape *
                                                   table.scale.asDiagonal()).trace()));
  const double slack = tol::kSpan * size;
  for (Eigen::Index j = 0; j < table.through_origin.rows(); ++j)
    if (support(table.through_origin.row(j).transpose()) > slack) return kInf;
  for (Eigen::Index j = 0; j < table.off_span.rows(); ++j) {
    const Wrench q = table.off_span.row(j).transpose();
    // The ellipsoid must lie in the span: zero centre component and zero spread off it.
    if (std::abs(q.dot(center)) > slack || q.dot(shape * q) > slack * slack) return kInf;
  }
  double km = 0.0;
  for (Eigen::Index j = 0; j < table.over_offset.rows(); ++j)
    km = std::max(km, support(table.over_offset.row(j).transpose()));
  return km;
}

double km_polytope(const GraspWrenchSpace& gws, const Eigen::Ref<const Wrenches>& vertices) {
  if (vertices.rows() < 1) detail::fail("vertices: expected shape (V >= 1, 6), got an empty set");
  const Disturbances d(vertices);
  return gauge(gws, d).maxCoeff();
}

}  // namespace taskwrench
