#include "hull3d.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace taskwrench::detail {

Hull3d convex_hull_3d(const Points& points) {
  Hull3d out;
  if (points.rows() < 4) {
    out.message = "fewer than 4 points";
    return out;
  }
  // Qhull writes its messages to a FILE*: an in-memory stream keeps them off the terminal.
  char* buffer = nullptr;
  std::size_t size = 0;
  FILE* errors = open_memstream(&buffer, &size);
  std::vector<coordT> coords(points.data(), points.data() + points.size());  // row-major
  char command[] = "qhull Qt";
  qhT qh_state;
  qhT* qh = &qh_state;
  qh_zero(qh, errors);
  const int exitcode = qh_new_qhull(qh, 3, static_cast<int>(points.rows()), coords.data(), False,
                                    command, nullptr, errors);
  if (exitcode == 0) {
    std::vector<Eigen::Vector3i> triangles;
    facetT* facet;
    FORALLfacets {
      if (qh_setsize(qh, facet->vertices) != 3) continue;  // 'Qt' makes every facet simplicial
      int ids[3];
      int k = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) ids[k++] = qh_pointid(qh, vertex->point);
      const Vec3 a = points.row(ids[0]), b = points.row(ids[1]), c = points.row(ids[2]);
      const Vec3 normal(facet->normal[0], facet->normal[1], facet->normal[2]);
      if ((b - a).cross(c - a).dot(normal) < 0) std::swap(ids[1], ids[2]);
      triangles.emplace_back(ids[0], ids[1], ids[2]);
    }
    out.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
    for (std::size_t t = 0; t < triangles.size(); ++t) out.triangles.row(t) = triangles[t];
    vertexT* vertex;
    FORALLvertices { out.vertex_ids.push_back(qh_pointid(qh, vertex->point)); }
    std::sort(out.vertex_ids.begin(), out.vertex_ids.end());
    out.ok = !triangles.empty();
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fflush(errors);
  if (!out.ok) out.message = std::string(buffer ? buffer : "", size);
  std::fclose(errors);
  std::free(buffer);
  return out;
}

namespace {

Points rows_of(const Points& points, const std::vector<int>& ids) {
  Points out(static_cast<Eigen::Index>(ids.size()), 3);
  for (std::size_t i = 0; i < ids.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = points.row(ids[i]);
  return out;
}

}  // namespace

SimplifiedHull simplify_hull(const Points& points, int max_vertices, double tolerance) {
  SimplifiedHull out;
  const Hull3d full = convex_hull_3d(points);
  if (!full.ok) {
    out.points = points;
    return out;
  }
  const Points hull = rows_of(points, full.vertex_ids);
  const Eigen::Index n = hull.rows();
  if (n <= max_vertices) {
    out.points = hull;
    return out;
  }
  // Seeds: the extreme points along +-x, +-y, +-z (distinct ones), so the first hull already
  // spans the shape.
  std::vector<int> chosen;
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Index lo, hi;
    hull.col(axis).minCoeff(&lo);
    hull.col(axis).maxCoeff(&hi);
    for (Eigen::Index i : {lo, hi})
      if (std::find(chosen.begin(), chosen.end(), static_cast<int>(i)) == chosen.end())
        chosen.push_back(static_cast<int>(i));
  }
  while (true) {
    const Points subset = rows_of(hull, chosen);
    const Hull3d h = convex_hull_3d(subset);
    double worst = 0.0;
    Eigen::Index worst_i = -1;
    if (!h.ok) {
      // Flat seeds (a thin plate): add the point farthest from their centroid and retry.
      const Vec3 c = subset.colwise().mean().transpose();
      (hull.rowwise() - c.transpose()).rowwise().squaredNorm().maxCoeff(&worst_i);
      worst = std::numeric_limits<double>::infinity();
    } else {
      // Outward facet planes of the subset's hull.
      std::vector<std::pair<Vec3, double>> planes;
      for (Eigen::Index t = 0; t < h.triangles.rows(); ++t) {
        const Vec3 a = subset.row(h.triangles(t, 0)), b = subset.row(h.triangles(t, 1)),
                   c = subset.row(h.triangles(t, 2));
        const Vec3 normal = (b - a).cross(c - a);
        if (normal.norm() <= 0) continue;
        planes.push_back({normal.normalized(), normal.normalized().dot(a)});
      }
      for (Eigen::Index i = 0; i < n; ++i) {
        double d = -std::numeric_limits<double>::infinity();
        for (const auto& [normal, offset] : planes) d = std::max(d, normal.dot(hull.row(i).transpose()) - offset);
        if (d > worst) {
          worst = d;
          worst_i = i;
        }
      }
    }
    if (worst <= tolerance || static_cast<int>(chosen.size()) >= max_vertices || worst_i < 0) {
      out.points = subset;
      out.deviation = std::isfinite(worst) ? std::max(worst, 0.0) : 0.0;
      return out;
    }
    if (std::find(chosen.begin(), chosen.end(), static_cast<int>(worst_i)) != chosen.end()) {
      out.points = subset;
      out.deviation = std::max(worst, 0.0);
      return out;
    }
    chosen.push_back(static_cast<int>(worst_i));
  }
}

}  // namespace taskwrench::detail
