#include "hull3d.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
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

}  // namespace taskwrench::detail
