#include <taskwrench/mass_properties.hpp>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "check.hpp"
#include "hull3d.hpp"
#include "tolerances.hpp"

namespace taskwrench {

namespace {

// Vertex ids after welding identical coordinates: assimp keeps a vertex per colour (and STL
// writers per triangle), but topology is about positions.
std::vector<int> weld(const Points& vertices) {
  std::map<std::array<double, 3>, int> ids;
  std::vector<int> welded(static_cast<std::size_t>(vertices.rows()));
  for (Eigen::Index v = 0; v < vertices.rows(); ++v) {
    std::array<double, 3> key{vertices(v, 0), vertices(v, 1), vertices(v, 2)};
    welded[v] = ids.emplace(key, static_cast<int>(ids.size())).first->second;
  }
  return welded;
}

// Volume integrals of the solid bounded by triangles, about reference point r: the sum over
// signed tetrahedra (r, a, b, c). Exact for any closed polyhedron whatever r is; r near the
// vertices' centre keeps the cancellation small.
struct Integrals {
  double volume = 0.0;
  Vec3 first = Vec3::Zero();                         // integral of (x - r)
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of (x - r)(x - r)^T
};

Integrals integrate(const Points& vertices, const Triangles& triangles, const Vec3& r) {
  Integrals out;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const Vec3 a = vertices.row(triangles(t, 0)).transpose() - r;
    const Vec3 b = vertices.row(triangles(t, 1)).transpose() - r;
    const Vec3 c = vertices.row(triangles(t, 2)).transpose() - r;
    const double det = a.dot(b.cross(c));  // 6 x signed volume of the tetrahedron
    const Vec3 s = a + b + c;
    out.volume += det / 6.0;
    out.first += det / 24.0 * s;
    // Tetrahedron with one vertex at the origin: integral of x x^T = det/120 (sum v v^T + s s^T).
    out.second += det / 120.0 *
                  (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  return out;
}

void fill_from(const Integrals& in, const Vec3& r, double density, MassProperties& out) {
  out.volume = in.volume;
  const Vec3 offset = in.first / in.volume;  // COM - r
  out.center_of_mass = r + offset;
  // Second moment about the COM (parallel axis theorem), then I = rho (tr(C) 1 - C).
  const Eigen::Matrix3d c = in.second - in.volume * offset * offset.transpose();
  out.inertia = density * (c.trace() * Eigen::Matrix3d::Identity() - c);
  out.inertia = 0.5 * (out.inertia + out.inertia.transpose());
}

std::string where(const TriangleMesh& mesh) {
  return mesh.source.empty() ? std::string("mesh") : "mesh '" + mesh.source + "'";
}

}  // namespace

bool is_watertight(const TriangleMesh& mesh) {
  const std::vector<int> id = weld(mesh.vertices);
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const int v[3] = {id[mesh.triangles(t, 0)], id[mesh.triangles(t, 1)], id[mesh.triangles(t, 2)]};
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) continue;  // zero area: no edges to close
    for (int k = 0; k < 3; ++k) ++directed[{v[k], v[(k + 1) % 3]}];
  }
  if (directed.empty()) return false;
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto twin = directed.find({edge.second, edge.first});
    if (twin == directed.end() || twin->second != 1) return false;
  }
  return true;
}

MassProperties mass_properties(const TriangleMesh& mesh, double density) {
  detail::require_positive(density, "density");
  TriangleMesh::make(mesh.vertices, mesh.triangles, mesh.colors, mesh.source);  // validates

  MassProperties out;
  out.density = density;
  out.watertight = is_watertight(mesh);
  const Vec3 r = mesh.vertices.colwise().mean().transpose();
  const Vec3 extent =
      (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).transpose();
  // A volume below this is numerically nothing: a flat or collapsed shape.
  const double tiny_volume = detail::tol::kFlatVolumeRelative * std::pow(extent.norm(), 3);

  bool done = false;
  if (out.watertight) {
    Integrals in = integrate(mesh.vertices, mesh.triangles, r);
    if (in.volume < -tiny_volume) {
      // Consistently wound, but inside-out: the same solid with every sign flipped.
      in.volume = -in.volume;
      in.first = -in.first;
      in.second = -in.second;
      out.inward_facing = true;
      out.warning = where(mesh) + ": triangles face inward; used the reversed orientation";
    }
    if (in.volume > tiny_volume) {
      fill_from(in, r, density, out);
      out.source = MassSource::ClosedMesh;
      done = true;
    } else {
      out.warning = where(mesh) + ": closed but encloses no volume";
    }
  } else {
    out.warning = where(mesh) +
                  ": not watertight (an edge not shared by exactly two consistently wound "
                  "triangles)";
  }

  if (!done) {
    const detail::Hull3d hull = detail::convex_hull_3d(mesh.vertices);
    Integrals in;
    if (hull.ok) in = integrate(mesh.vertices, hull.triangles, r);
    if (hull.ok && in.volume > tiny_volume) {
      fill_from(in, r, density, out);
      out.source = MassSource::ConvexHull;
      out.warning += "; mass properties are those of the convex hull of its vertices";
    } else {
      // Flat: no solid to speak of. The surface centroid still gives a torque reference.
      double area = 0.0;
      Vec3 centroid = Vec3::Zero();
      for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
        const Vec3 a = mesh.vertices.row(mesh.triangles(t, 0));
        const Vec3 b = mesh.vertices.row(mesh.triangles(t, 1));
        const Vec3 c = mesh.vertices.row(mesh.triangles(t, 2));
        const double w = 0.5 * (b - a).cross(c - a).norm();
        area += w;
        centroid += w * (a + b + c) / 3.0;
      }
      out.center_of_mass = area > 0.0 ? Vec3(centroid / area) : r;
      out.volume = 0.0;
      out.inertia.setZero();
      out.source = MassSource::Surface;
      out.warning += "; the shape is flat, so volume, mass and inertia are 0 and the centre of "
                     "mass is the area-weighted surface centroid";
    }
  }
  out.mass = density * out.volume;
  out.max_radius = (mesh.vertices.rowwise() - out.center_of_mass.transpose()).rowwise().norm().maxCoeff();
  return out;
}

}  // namespace taskwrench
