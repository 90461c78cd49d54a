#include <taskwrench/grasp_wrench_space.hpp>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "check.hpp"
#include "qhull_backend.hpp"

namespace taskwrench {

namespace {

// The points whose hull is the UGWS. L1: the origin and every primitive (eq. 4). L-infinity: every
// sum that picks, per contact, the origin or one of its cone edges (a Minkowski sum of polytopes
// is the hull of the sums of their vertices).
MatrixXr hull_points(const Wrenches& primitives, Eigen::Index contacts, int edges, Norm norm,
                     std::size_t max_points) {
  if (norm == Norm::L1) {
    MatrixXr points = MatrixXr::Zero(primitives.rows() + 1, 6);
    points.bottomRows(primitives.rows()) = primitives;
    return points;
  }
  std::size_t count = 1;
  for (Eigen::Index i = 0; i < contacts; ++i) {
    if (count > max_points / static_cast<std::size_t>(edges + 1)) {
      detail::fail("norm: the L-infinity UGWS of ", contacts, " contacts with ", edges,
                   " cone edges needs (m + 1)^n = ", edges + 1, "^", contacts,
                   " points, expected at most max_minkowski_points = ", max_points,
                   "; use norm=\"L1\", fewer cone edges or fewer contacts");
    }
    count *= static_cast<std::size_t>(edges + 1);
  }
  MatrixXr points = MatrixXr::Zero(static_cast<Eigen::Index>(count), 6);
  // Enumerate choices in mixed radix: digit i in [0, m] picks nothing (0) or edge (digit - 1).
  std::vector<int> digit(contacts, 0);
  for (std::size_t p = 0; p < count; ++p) {
    Wrench sum = Wrench::Zero();
    for (Eigen::Index i = 0; i < contacts; ++i)
      if (digit[i] > 0) sum += primitives.row(i * edges + digit[i] - 1).transpose();
    points.row(static_cast<Eigen::Index>(p)) = sum.transpose();
    for (Eigen::Index i = 0; i < contacts; ++i) {
      if (++digit[i] <= edges) break;
      digit[i] = 0;
    }
  }
  return points;
}

}  // namespace

GraspWrenchSpace::GraspWrenchSpace(const ContactSet& contacts, const GwsOptions& options)
    : contacts_(contacts), norm_(options.norm), center_(options.center),
      cone_edges_(options.cone_edges) {
  if (contacts.size() < 1) detail::fail("contacts: expected at least one contact, got 0");
  if (options.cone_edges < 3)
    detail::fail("cone_edges: expected an integer >= 3, got ", options.cone_edges);
  const std::size_t primitives =
      static_cast<std::size_t>(contacts.size()) * static_cast<std::size_t>(options.cone_edges);
  if (primitives > options.max_hull_points)
    detail::fail("contacts: expected at most max_hull_points = ", options.max_hull_points,
                 " primitive wrenches (contacts x cone_edges), got ", contacts.size(), " x ",
                 options.cone_edges, " = ", primitives,
                 "; a 6-D hull costs about the cube of its points: use fewer contacts or cone "
                 "edges, or raise max_hull_points");
  detail::require_finite(options.center, "center");
  if (options.torque_scale) {
    detail::require_positive(*options.torque_scale, "torque_scale");
    torque_scale_ = *options.torque_scale;
  } else {
    torque_scale_ = default_torque_scale(contacts, center_);
  }
  primitives_ = taskwrench::primitive_wrenches(contacts, center_, torque_scale_, cone_edges_);

  // The span of the UGWS is the span of its primitives (both norms).
  Eigen::JacobiSVD<MatrixXr> svd(MatrixXr(primitives_), Eigen::ComputeFullV);
  const VectorX& sigma = svd.singularValues();
  rank_ = 0;
  for (Eigen::Index k = 0; k < sigma.size(); ++k)
    if (sigma[k] > tol::kRank * sigma[0]) ++rank_;
  const MatrixXr basis = svd.matrixV();  // 6 x 6, columns ordered by singular value
  span_basis_ = basis.leftCols(rank_);

  const MatrixXr points =
      hull_points(primitives_, contacts.size(), cone_edges_, norm_, options.max_minkowski_points);
  const double size = points.rowwise().norm().maxCoeff();

  MatrixXr normals;  // K x 6
  VectorX offsets;
  double volume = 0.0;
  if (rank_ == 1) {
    // A segment through the origin along the one basis vector: two "facets", one per end.
    const VectorX t = points * span_basis_;
    normals.resize(2, 6);
    normals.row(0) = span_basis_.col(0).transpose();
    normals.row(1) = -span_basis_.col(0).transpose();
    offsets.resize(2);
    offsets << std::max(0.0, t.maxCoeff()), std::max(0.0, -t.minCoeff());
  } else {
    const bool full = rank_ == 6;
    const MatrixXr projected = full ? points : MatrixXr(points * span_basis_);
    detail::Hull hull = detail::convex_hull(projected, full, options.joggle);
    normals = full ? hull.normals : MatrixXr(hull.normals * span_basis_.transpose());
    offsets = hull.offsets;
    volume = hull.volume;
  }
  const double zero = tol::kZeroOffset * size;
  for (Eigen::Index j = 0; j < offsets.size(); ++j)
    if (offsets[j] < zero) offsets[j] = 0.0;  // the origin lies on this facet
  facet_normals_ = normals;
  facet_offsets_ = offsets;

  const double smallest = offsets.size() ? offsets.minCoeff() : 0.0;
  force_closure_ = rank_ == 6 && smallest > 0.0;
  epsilon_ = force_closure_ ? smallest : 0.0;
  volume_ = rank_ == 6 ? volume : 0.0;

  // Gauge table in physical units (see the header).
  Wrench& s = gauge_table_.scale;
  s << 1.0, 1.0, 1.0, 1.0 / torque_scale_, 1.0 / torque_scale_, 1.0 / torque_scale_;
  Eigen::Index positive = (offsets.array() > 0.0).count();
  gauge_table_.over_offset.resize(positive, 6);
  gauge_table_.through_origin.resize(offsets.size() - positive, 6);
  Eigen::Index p = 0, z = 0;
  for (Eigen::Index j = 0; j < offsets.size(); ++j) {
    const Wrench a = normals.row(j).transpose().cwiseProduct(s);
    if (offsets[j] > 0.0)
      gauge_table_.over_offset.row(p++) = (a / offsets[j]).transpose();
    else
      gauge_table_.through_origin.row(z++) = a.transpose();
  }
  gauge_table_.off_span.resize(6 - rank_, 6);
  for (int k = rank_; k < 6; ++k)
    gauge_table_.off_span.row(k - rank_) = basis.col(k).cwiseProduct(s).transpose();
}

}  // namespace taskwrench
