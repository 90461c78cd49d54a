// Private: a hand link's convex shape cut into pieces whose union is the shape, for Bullet.
//
// Why: Bullet's convex-convex contact (GJK/EPA) gives one point per shape pair and step, and a
// finger pad lying along a handle or a palm flat on a face (a line or a patch contact) is then
// held at one point that wanders along the line: the object turns in the fingers (measured on
// generated handles: 13-20 degrees of closing turn in Bullet, 2.9 in MuJoCo). The children of
// one compound share the pair's manifold (up to 4 points, kept for the largest area), so a link
// cut along its long axes gives one point per touching piece: a line or a patch of support.
//
// The union of the pieces is the shape exactly:
//   capsule  collinear capsules of the same radius whose segments tile the axis segment;
//   box      boxes that tile it, each grown across its inner cuts by the margin Bullet rounds
//            its edges with (clamped to the box), so the faces stay flat across the cuts;
//   hull     the hull clipped to slabs: the points of the hull inside the slab and where the
//            segments between the hull's points cross the slab's planes (the clipped polytope's
//            vertices are among them, and each lies in the hull and the slab).
// Other shapes (spheres, cylinders) stay whole.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include <taskwrench/shape.hpp>
#include <taskwrench/types.hpp>

#include "hull3d.hpp"

namespace taskwrench::detail {

/// One piece: its shape and its pose in the frame of the shape it was cut from.
struct ShapePiece {
  Shape shape;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// Pieces per axis of extent `extent` when the shape's thickness is `thickness`: one piece per
/// thickness of length (a piece about as long as it is thick), at most `max_pieces`.
inline int pieces_along(double extent, double thickness, int max_pieces) {
  if (max_pieces <= 1 || !(thickness > 0.0)) return 1;
  const double n = std::floor(extent / thickness + 1e-9);
  return static_cast<int>(std::clamp(n, 1.0, static_cast<double>(max_pieces)));
}

/// The vertices of the convex hull of `points` (none if the points are flat or too few): a mesh
/// link lists thousands of points, and the slab cut visits pairs. The input points themselves
/// (convex_hull_3d's vertex ids), so a piece's points are exactly the shape's or its cuts'.
inline Points hull_vertices(const Points& points) {
  if (points.rows() < 4) return Points(0, 3);
  const Hull3d hull = convex_hull_3d(points);
  if (!hull.ok || hull.vertex_ids.size() < 4) return Points(0, 3);
  Points out(static_cast<Eigen::Index>(hull.vertex_ids.size()), 3);
  for (std::size_t r = 0; r < hull.vertex_ids.size(); ++r)
    out.row(static_cast<Eigen::Index>(r)) = points.row(hull.vertex_ids[r]);
  return out;
}

/// Points whose hull is hull(`vertices`) within the slab lo <= x[axis] <= hi: the vertices in
/// the slab and where the segments between vertices cross its two planes (the clipped
/// polytope's vertices are among them: its own vertices and its edges' crossings).
inline Points clip_to_slab(const Points& vertices, int axis, double lo, double hi) {
  std::vector<Vec3> kept;
  const Eigen::Index m = vertices.rows();
  for (Eigen::Index r = 0; r < m; ++r) {
    const Vec3 x = vertices.row(r).transpose();
    if (x[axis] >= lo && x[axis] <= hi) kept.push_back(x);
    for (Eigen::Index s = r + 1; s < m; ++s) {
      const Vec3 y = vertices.row(s).transpose();
      for (double plane : {lo, hi}) {
        if (!std::isfinite(plane)) continue;
        const double dx = x[axis] - plane, dy = y[axis] - plane;
        if ((dx < 0.0) == (dy < 0.0) || dx == dy) continue;
        Vec3 z = x + (y - x) * (dx / (dx - dy));
        z[axis] = plane;
        kept.push_back(z);
      }
    }
  }
  Points out(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t r = 0; r < kept.size(); ++r)
    out.row(static_cast<Eigen::Index>(r)) = kept[r].transpose();
  return out;
}

/// `shape` cut into at most `max_pieces` per axis (1: the shape whole). `box_margin` (m): the
/// margin the caller gives Bullet's boxes (kept inside their size; see bullet_shape.hpp).
inline std::vector<ShapePiece> contact_pieces(const Shape& shape, int max_pieces,
                                              double box_margin) {
  std::vector<ShapePiece> out;
  if (max_pieces <= 1) {  // the default: links whole, nothing to cut (and no hull to compute)
    out.push_back(ShapePiece{shape, Eigen::Isometry3d::Identity()});
    return out;
  }
  const Vec3& h = shape.half_sizes;
  switch (shape.type) {
    case ShapeType::Capsule: {
      // The cut runs along the segment between the cap centres, a piece per radius of length.
      const int n = pieces_along(2.0 * h.y(), h.x(), max_pieces);
      const double half = h.y() / n;
      for (int i = 0; i < n; ++i) {
        ShapePiece p{Shape::capsule(h.x(), half), Eigen::Isometry3d::Identity()};
        p.pose.translation() = Vec3(0.0, 0.0, -h.y() + (2 * i + 1) * half);
        out.push_back(std::move(p));
      }
      return out;
    }
    case ShapeType::Box: {
      const double thick = 2.0 * h.minCoeff();
      int n[3];
      for (int a = 0; a < 3; ++a) n[a] = pieces_along(2.0 * h[a], thick, max_pieces);
      for (int i = 0; i < n[0]; ++i)
        for (int j = 0; j < n[1]; ++j)
          for (int k = 0; k < n[2]; ++k) {
            const int idx[3] = {i, j, k};
            Vec3 lo, hi;
            for (int a = 0; a < 3; ++a) {
              const double step = 2.0 * h[a] / n[a];
              lo[a] = -h[a] + idx[a] * step;
              hi[a] = lo[a] + step;
              if (idx[a] > 0) lo[a] = std::max(-h[a], lo[a] - box_margin);
              if (idx[a] < n[a] - 1) hi[a] = std::min(h[a], hi[a] + box_margin);
            }
            ShapePiece p{Shape::box(0.5 * (hi - lo)), Eigen::Isometry3d::Identity()};
            p.pose.translation() = 0.5 * (hi + lo);
            out.push_back(std::move(p));
          }
      return out;
    }
    case ShapeType::ConvexHull: {
      const Points P = hull_vertices(shape.points);
      if (P.rows() < 4) break;
      const Vec3 lo = P.colwise().minCoeff().transpose(), hi = P.colwise().maxCoeff().transpose();
      const Vec3 ext = hi - lo;
      const double thick = ext.minCoeff();
      int n[3];
      for (int a = 0; a < 3; ++a) n[a] = pieces_along(ext[a], thick, max_pieces);
      if (n[0] * n[1] * n[2] == 1) break;
      // One axis at a time: a cell of several axes has corners where its edges pierce the
      // hull's faces, which no segment between hull vertices reaches; a slab has none.
      std::vector<Points> cells{P};
      for (int a = 0; a < 3; ++a) {
        if (n[a] == 1) continue;
        std::vector<Points> next;
        for (const Points& cell : cells)
          for (int i = 0; i < n[a]; ++i) {
            const double s_lo = i == 0 ? -INFINITY : lo[a] + ext[a] * i / n[a];
            const double s_hi = i == n[a] - 1 ? INFINITY : lo[a] + ext[a] * (i + 1) / n[a];
            Points piece = hull_vertices(clip_to_slab(cell, a, s_lo, s_hi));
            if (piece.rows() >= 4) next.push_back(std::move(piece));  // else a flat sliver
          }
        cells = std::move(next);
      }
      for (Points& cell : cells)
        out.push_back(ShapePiece{Shape::convex_hull(cell), Eigen::Isometry3d::Identity()});
      if (!out.empty()) return out;
      break;
    }
    default:
      break;
  }
  out.push_back(ShapePiece{shape, Eigen::Isometry3d::Identity()});
  return out;
}

}  // namespace taskwrench::detail
