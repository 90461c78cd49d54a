#include "planner_contacts.hpp"
#include "tolerances.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace taskwrench::detail {

Points vertex_normals(const TriangleMesh& mesh) {
  Points normals = Points::Zero(mesh.vertices.rows(), 3);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Vec3 a = mesh.vertices.row(mesh.triangles(t, 0)).transpose();
    const Vec3 b = mesh.vertices.row(mesh.triangles(t, 1)).transpose();
    const Vec3 c = mesh.vertices.row(mesh.triangles(t, 2)).transpose();
    const Vec3 area_normal = (b - a).cross(c - a);  // length = twice the area: area weighting
    for (int k = 0; k < 3; ++k) normals.row(mesh.triangles(t, k)) += area_normal.transpose();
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
// the vertices of the points' hull in the contact plane (at most kMaxCorners).
namespace {
constexpr int kMaxCorners = 6;
constexpr double kPatchAngle = 10.0 * M_PI / 180.0;
}  // namespace

ShapeContacts patch_corners(const ShapeContacts& in) {
  if (in.size() <= 2) return in;
  std::vector<int> cluster(static_cast<std::size_t>(in.size()), -1);
  std::vector<Vec3> seeds;
  for (Eigen::Index i = 0; i < in.size(); ++i) {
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
    for (Eigen::Index i = 0; i < in.size(); ++i)
      if (cluster[i] == static_cast<int>(c)) members.push_back(i);
    if (members.size() <= 2) {
      keep.insert(keep.end(), members.begin(), members.end());
      continue;
    }
    // Coordinates in the contact plane (tangent basis of the seed normal).
    const Vec3 n = seeds[c];
    Eigen::Index axis;
    n.cwiseAbs().minCoeff(&axis);
    const Vec3 u = n.cross(Vec3::Unit(axis)).normalized(), v = n.cross(u);
    std::vector<std::pair<Eigen::Vector2d, Eigen::Index>> pts;
    for (Eigen::Index i : members) {
      const Vec3 p = in.points.row(i).transpose();
      pts.push_back({Eigen::Vector2d(p.dot(u), p.dot(v)), i});
    }
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
      return a.first.x() < b.first.x() || (a.first.x() == b.first.x() && a.first.y() < b.first.y());
    });
    // Andrew's monotone chain; collinear points drop out, so a segment keeps its two ends.
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    };
    std::vector<std::pair<Eigen::Vector2d, Eigen::Index>> hull(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      while (k >= 2 && cross(hull[k - 2].first, hull[k - 1].first, pts[i].first) <= tol::kCollinear) --k;
      hull[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
      while (k >= t && cross(hull[k - 2].first, hull[k - 1].first, pts[i].first) <= tol::kCollinear)
        --k;
      hull[k++] = pts[i];
    }
    hull.resize(k > 1 ? k - 1 : k);
    // Too many corners: keep an evenly spaced subset (the patch is then slightly under-covered).
    const std::size_t count = hull.size();
    const std::size_t take = std::min<std::size_t>(count, kMaxCorners);
    for (std::size_t j = 0; j < take; ++j) keep.push_back(hull[j * count / take].second);
  }
  std::sort(keep.begin(), keep.end());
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
