#include "planner_contacts.hpp"

#include "contact_order.hpp"
#include "tolerances.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

namespace taskwrench::detail {

Points vertex_normals(const TriangleMesh& mesh) {
  // The normals are a function of the mesh, not of how its file lists the triangles: each
  // triangle is read from its smallest vertex index (winding kept) and the triangles are summed
  // in the order of those keys, since a float sum's last bits follow its order and the thumb's
  // placement (and every contact after it) follows these normals.
  const Eigen::Index count = mesh.triangles.rows();
  std::vector<std::array<int, 3>> keys(static_cast<std::size_t>(count));
  for (Eigen::Index t = 0; t < count; ++t) {
    std::array<int, 3> k = {mesh.triangles(t, 0), mesh.triangles(t, 1), mesh.triangles(t, 2)};
    std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
    keys[static_cast<std::size_t>(t)] = k;
  }
  std::sort(keys.begin(), keys.end());
  Points normals = Points::Zero(mesh.vertices.rows(), 3);
  for (const std::array<int, 3>& k : keys) {
    const Vec3 a = mesh.vertices.row(k[0]).transpose();
    const Vec3 b = mesh.vertices.row(k[1]).transpose();
    const Vec3 c = mesh.vertices.row(k[2]).transpose();
    const Vec3 area_normal = (b - a).cross(c - a);  // length = twice the area: area weighting
    for (int v : k) normals.row(v) += area_normal.transpose();
  }
  for (Eigen::Index v = 0; v < normals.rows(); ++v) {
    const double length = normals.row(v).norm();
    if (length > 0) normals.row(v) /= length;
  }
  return normals;
}

// A rigid patch contact (a finger face on a flat or ruled piece of the object) arrives as many
// points with one normal. With the L1 budget the wrenches of forces spread over the patch are
// exactly the hull of those at the patch's corners (the wrench of a fixed force is affine in its
// point), so only the corners matter: per normal cluster we keep the two ends of a segment, or
// every vertex of the points' hull in the contact plane. Keeping a superset of the corners is
// harmless; dropping one shrinks the patch's wrench space, so every decision below is made on
// coordinates snapped to the tol::kPatchGrid grid, where rounding noise and the input order
// cannot flip it.
namespace {
constexpr double kPatchAngle = 10.0 * M_PI / 180.0;

// Indices (into `points`) of the vertices of the hull of `members` projected on the plane of
// unit normal `n`.
std::vector<Eigen::Index> plane_hull(const Points& points, const std::vector<Eigen::Index>& members,
                                     const Vec3& n) {
  Eigen::Index axis;
  n.cwiseAbs().minCoeff(&axis);
  const Vec3 t1 = n.cross(Vec3::Unit(axis)).normalized(), t2 = n.cross(t1);
  Vec3 centroid = Vec3::Zero();
  for (Eigen::Index i : members) centroid += points.row(i).transpose();
  centroid /= static_cast<double>(members.size());
  // The sort axis is the major axis of the points' spread, not a fixed tangent: a line contact
  // (a link flush along an edge) then lies along the sort axis at v ~ 0, far from any grid
  // boundary, instead of across it with every u equal up to rounding.
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
  for (Eigen::Index i : members) {
    const Vec3 d = points.row(i).transpose() - centroid;
    const Eigen::Vector2d q(d.dot(t1), d.dot(t2));
    spread += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> axes(spread);
  const Eigen::Vector2d major = axes.eigenvectors().col(1);  // eigenvalues ascend
  const Vec3 u = (major.x() * t1 + major.y() * t2).normalized(), v = n.cross(u);
  // Whole numbers of grid steps, held exactly in doubles: the sort has exact ties (an edge
  // perpendicular to the sort axis is ordered by v, as the monotone chain requires) and equal
  // point sets give equal decisions whatever their order.
  std::vector<std::pair<Eigen::Vector2d, Eigen::Index>> pts;
  for (Eigen::Index i : members) {
    const Vec3 d = points.row(i).transpose() - centroid;
    pts.push_back({Eigen::Vector2d(std::round(d.dot(u) / tol::kPatchGrid),
                                   std::round(d.dot(v) / tol::kPatchGrid)),
                   i});
  }
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.first.x() < b.first.x() || (a.first.x() == b.first.x() && a.first.y() < b.first.y());
  });
  // Andrew's monotone chain. The middle point a of o, a, b drops out when it lies inside the
  // chord ob or within one grid step of it (cross / |ob| is its distance from the chord, in grid
  // steps): collinear points of a segment go, its ends (the first and last in the sort) stay.
  auto flat = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double cross = (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    return cross <= (b - o).norm();
  };
  std::vector<std::pair<Eigen::Vector2d, Eigen::Index>> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && flat(hull[k - 2].first, hull[k - 1].first, pts[i].first)) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && flat(hull[k - 2].first, hull[k - 1].first, pts[i].first)) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  std::vector<Eigen::Index> out;
  for (const auto& h : hull) out.push_back(h.second);
  return out;
}
}  // namespace

ShapeContacts patch_corners(const ShapeContacts& in) {
  // Rows visited in the order of their snapped keys (contact_order.hpp): the seeds, hence the
  // normal clusters and the kept rows' order, depend on the set of contacts, not their order.
  std::vector<std::pair<ContactKey, Eigen::Index>> order;
  for (Eigen::Index i = 0; i < in.size(); ++i)
    order.push_back({contact_key(in.depths[i], in.points.row(i).transpose(),
                                 in.normals.row(i).transpose()),
                     i});
  std::sort(order.begin(), order.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Index> rank(static_cast<std::size_t>(in.size()));
  for (std::size_t r = 0; r < order.size(); ++r)
    rank[static_cast<std::size_t>(order[r].second)] = static_cast<Eigen::Index>(r);
  std::vector<int> cluster(static_cast<std::size_t>(in.size()), -1);
  std::vector<Vec3> seeds;
  for (const auto& [key, i] : order) {
    const Vec3 n = in.normals.row(i).transpose();
    for (std::size_t c = 0; c < seeds.size() && cluster[i] < 0; ++c)
      if (n.dot(seeds[c]) >= std::cos(kPatchAngle)) cluster[i] = static_cast<int>(c);
    if (cluster[i] < 0) {
      cluster[i] = static_cast<int>(seeds.size());
      seeds.push_back(n);
    }
  }
  std::vector<Eigen::Index> keep;
  for (std::size_t c = 0; c < seeds.size(); ++c) {
    std::vector<Eigen::Index> members;
    for (const auto& [key, i] : order)
      if (cluster[i] == static_cast<int>(c)) members.push_back(i);
    if (members.size() <= 2) {
      keep.insert(keep.end(), members.begin(), members.end());
      continue;
    }
    const std::vector<Eigen::Index> corners = plane_hull(in.points, members, seeds[c]);
    keep.insert(keep.end(), corners.begin(), corners.end());
  }
  std::sort(keep.begin(), keep.end(), [&](Eigen::Index a, Eigen::Index b) {
    return rank[static_cast<std::size_t>(a)] < rank[static_cast<std::size_t>(b)];
  });
  ShapeContacts out;
  const Eigen::Index m = static_cast<Eigen::Index>(keep.size());
  out.points.resize(m, 3);
  out.normals.resize(m, 3);
  out.depths.resize(m);
  out.merged.resize(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    out.points.row(j) = in.points.row(keep[j]);
    out.normals.row(j) = in.normals.row(keep[j]);
    out.depths[j] = in.depths[keep[j]];
    out.merged[j] = in.merged[keep[j]];
  }
  return out;
}

}  // namespace taskwrench::detail
