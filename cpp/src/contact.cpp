#include <Eigen/Geometry>
#include <cmath>
#include <taskwrench/contact.hpp>

#include "check.hpp"
#include "tolerances.hpp"

namespace taskwrench {

namespace {

// A unit vector orthogonal to n: n crossed with the axis least aligned with it. Deterministic, so
// the same normal always gets the same cone orientation.
Vec3 default_tangent(const Vec3& n) {
  Eigen::Index axis;
  n.cwiseAbs().minCoeff(&axis);
  return n.cross(Vec3::Unit(axis)).normalized();
}

}  // namespace

ContactSet ContactSet::make(const Eigen::Ref<const Points>& points,
                            const Eigen::Ref<const Points>& normals,
                            const Eigen::Ref<const VectorX>& friction,
                            const Eigen::Ref<const Points>& tangents) {
  using detail::fail;
  const Eigen::Index n = points.rows();
  if (n < 1) fail("points: expected at least one contact, shape (n >= 1, 3), got 0 rows");
  if (normals.rows() != n)
    fail("normals: expected shape (", n, ", 3) to match points, got (", normals.rows(), ", 3)");
  if (friction.size() != 1 && friction.size() != n)
    fail("friction: expected a scalar or shape (", n, ",), got ", friction.size(), " values");
  if (tangents.rows() != 0 && tangents.rows() != n)
    fail("tangents: expected shape (", n, ", 3) or none, got (", tangents.rows(), ", 3)");
  detail::require_finite(points, "points");
  detail::require_finite(normals, "normals");
  detail::require_finite(friction, "friction");
  detail::require_finite(tangents, "tangents");

  ContactSet set;
  set.points = points;
  set.normals.resize(n, 3);
  set.tangents.resize(n, 3);
  set.friction.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 raw = normals.row(i).transpose();
    // Only a vector whose norm would overflow (or underflow) is scaled by its largest component
    // first, so 1e308 * (a unit vector) stays that unit vector instead of dividing down to zero;
    // every other normal is divided by its norm exactly as before.
    const double largest = raw.cwiseAbs().maxCoeff();
    const bool scale = largest > 1e150 || (largest > 0.0 && largest < 1e-150);
    const Vec3 direction = scale ? Vec3(raw / largest) : raw;
    const double length = scale ? largest * direction.norm() : raw.norm();
    if (!(length > detail::tol::kZeroLength))
      fail("normals: expected non-zero vectors, got length ", length, " at row ", i);
    const Vec3 unit = scale ? Vec3(direction.normalized()) : Vec3(raw / length);
    set.normals.row(i) = unit.transpose();

    const double mu = friction.size() == 1 ? friction[0] : friction[i];
    if (mu < 0.0) fail("friction: expected mu >= 0, got ", mu, " at contact ", i);
    set.friction[i] = mu;

    Vec3 t1;
    if (tangents.rows() == 0) {
      t1 = default_tangent(unit);
    } else {
      const Vec3 row = tangents.row(i).transpose();
      const double big = row.cwiseAbs().maxCoeff();
      const Vec3 given = big > 1e150 ? Vec3(row / big) : row;  // no overflow in the projection
      t1 = given - unit * unit.dot(given);
      if (!(t1.norm() > detail::tol::kParallelRelative * std::max(1.0, given.norm())))
        fail("tangents: expected a vector not parallel to its normal, got row ", i);
      t1.normalize();
    }
    set.tangents.row(i) = t1.transpose();
  }
  return set;
}

Points friction_cone_edges(const ContactSet& contacts, Eigen::Index i, int cone_edges) {
  if (cone_edges < 3) detail::fail("cone_edges: expected an integer >= 3, got ", cone_edges);
  const Vec3 n = contacts.normals.row(i).transpose();
  const Vec3 t1 = contacts.tangents.row(i).transpose();
  const Vec3 t2 = n.cross(t1);
  const double mu = contacts.friction[i];
  Points edges(cone_edges, 3);
  for (int j = 0; j < cone_edges; ++j) {
    const double a = 2.0 * M_PI * j / cone_edges;
    edges.row(j) = (n + mu * (std::cos(a) * t1 + std::sin(a) * t2)).transpose();
  }
  return edges;
}

double default_torque_scale(const ContactSet& contacts, const Vec3& center) {
  double rho = 0.0;
  for (Eigen::Index i = 0; i < contacts.size(); ++i)
    rho = std::max(rho, (contacts.points.row(i).transpose() - center).norm());
  return rho > 0.0 ? rho : 1.0;
}

Wrenches primitive_wrenches(const ContactSet& contacts, const Vec3& center, double torque_scale,
                            int cone_edges) {
  if (cone_edges < 3) detail::fail("cone_edges: expected an integer >= 3, got ", cone_edges);
  detail::require_positive(torque_scale, "torque_scale");
  detail::require_finite(center, "center");
  const Eigen::Index n = contacts.size();
  Wrenches w(n * cone_edges, 6);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 r = contacts.points.row(i).transpose() - center;
    const Points edges = friction_cone_edges(contacts, i, cone_edges);
    for (int j = 0; j < cone_edges; ++j) {
      const Vec3 f = edges.row(j).transpose();
      auto row = w.row(i * cone_edges + j);
      row.head<3>() = f.transpose();
      row.tail<3>() = (r.cross(f) / torque_scale).transpose();
    }
  }
  return w;
}

}  // namespace taskwrench
