// Shared by the planner and execution tests: analytic meshes built in memory.
#pragma once

#include <cmath>
#include <taskwrench/mesh.hpp>
#include <vector>

namespace taskwrench::testing {

// A closed cylinder of radius r and height h along z, centred, with a vertex at (r, 0, 0) and a
// triangulation that is itself mirror-symmetric about z = 0 (the quads of the lower half are
// split along one diagonal, those of the upper half along the mirrored one).
inline TriangleMesh cylinder(double r, double h, int sides = 64, int rings = 21) {
  Points v(sides * rings + 2, 3);
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      const double a = 2 * M_PI * j / sides, z = -h / 2 + h * i / (rings - 1);
      v.row(i * sides + j) << r * std::cos(a), r * std::sin(a), z;
    }
  const int bottom = sides * rings, top = bottom + 1;
  v.row(bottom) << 0, 0, -h / 2;
  v.row(top) << 0, 0, h / 2;
  std::vector<Eigen::Vector3i> t;
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      const int p = i * sides + j, q = i * sides + (j + 1) % sides;
      if (2 * i + 1 < rings - 1) {
        t.emplace_back(p, q, q + sides);
        t.emplace_back(p, q + sides, p + sides);
      } else {
        t.emplace_back(p, q, p + sides);
        t.emplace_back(q, q + sides, p + sides);
      }
    }
  for (int j = 0; j < sides; ++j) {
    t.emplace_back(bottom, (j + 1) % sides, j);
    t.emplace_back(top, (rings - 1) * sides + j, (rings - 1) * sides + (j + 1) % sides);
  }
  Triangles tri(static_cast<Eigen::Index>(t.size()), 3);
  for (std::size_t k = 0; k < t.size(); ++k) tri.row(static_cast<Eigen::Index>(k)) = t[k].transpose();
  return TriangleMesh::make(v, tri);
}

}  // namespace taskwrench::testing
