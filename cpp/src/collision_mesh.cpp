#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "collision_detail.hpp"  // first: check.hpp expects Eigen already included
#include "check.hpp"
#include "hull3d.hpp"
#include "tolerances.hpp"

namespace taskwrench {

namespace {

// Counts crossings of the ray origin + s * direction, 0 < s <= length, with the mesh's triangles
// (Moller-Trumbore in doubles on our own copy: Bullet's BVH only narrows the candidates).
struct ParityCallback : btTriangleCallback {
  const CollisionMesh::Impl& mesh;
  Vec3 origin;
  Vec3 direction;
  int crossings = 0;

  ParityCallback(const CollisionMesh::Impl& m, const Vec3& o, const Vec3& d)
      : mesh(m), origin(o), direction(d) {}

  void processTriangle(btVector3*, int, int index) override {
    const Vec3 a = mesh.vertex(index, 0);
    const Vec3 e1 = mesh.vertex(index, 1) - a;
    const Vec3 e2 = mesh.vertex(index, 2) - a;
    const Vec3 p = direction.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < detail::tol::kRayParallel) return;  // ray parallel to the triangle: no crossing
    const Vec3 s = origin - a;
    const double u = s.dot(p) / det;
    if (u < 0.0 || u > 1.0) return;
    const Vec3 q = s.cross(e1);
    const double v = direction.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) return;
    if (e2.dot(q) / det > 0.0) ++crossings;
  }
};

}  // namespace

bool CollisionMesh::Impl::contains(const Vec3& point) const {
  // Three fixed directions with no rational relation to the axes, so rays through axis-aligned or
  // symmetric meshes do not graze shared edges or vertices; the majority vote covers the rare ray
  // that still hits an edge (counted twice) or a vertex.
  static const std::array<Vec3, 3> kDirections = {Vec3(1.0, 0.4142135623, 0.2360679775).normalized(),
                                                  Vec3(-0.3166247904, 1.0, 0.7320508076).normalized(),
                                                  Vec3(0.1213203436, -0.5857864376, 1.0).normalized()};
  if ((point.array() < aabb_min.array()).any() || (point.array() > aabb_max.array()).any())
    return false;
  const double length = (aabb_max - aabb_min).norm() * 2.0 + 1.0;
  int inside_votes = 0;
  for (const Vec3& d : kDirections) {
    ParityCallback callback(*this, point, d);
    // performRaycast is not declared const but only reads the BVH and the mesh arrays, so it is
    // safe on a shared immutable mesh from several threads.
    const_cast<btBvhTriangleMeshShape&>(*shape).performRaycast(&callback, to_bt(point),
                                                               to_bt(point + length * d));
    inside_votes += callback.crossings % 2;
  }
  return inside_votes >= 2;
}

CollisionMesh::CollisionMesh(const Eigen::Ref<const Points>& vertices,
                             const Eigen::Ref<const TriangleIndices>& triangles)
    : impl_(std::make_unique<Impl>()) {
  using detail::fail;
  const Eigen::Index nv = vertices.rows();
  const Eigen::Index nt = triangles.rows();
  if (nv < 3) fail("vertices: expected shape (V >= 3, 3), got (", nv, ", 3)");
  if (nt < 1) fail("triangles: expected shape (T >= 1, 3), got (", nt, ", 3)");
  detail::require_finite(vertices, "vertices");
  for (Eigen::Index t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      if (triangles(t, k) < 0 || triangles(t, k) >= nv)
        fail("triangles: expected indices in [0, ", nv, "), got ", triangles(t, k), " at row ", t,
             ", column ", k);

  Impl& m = *impl_;
  m.vertices = vertices;
  m.triangles = triangles;
  m.aabb_min = m.vertices.colwise().minCoeff().transpose();
  m.aabb_max = m.vertices.colwise().maxCoeff().transpose();
  // GJK's support mapping scans every point of the shape, and the closing fingers ask for the
  // hull distance at every advancement step: keep only the hull's own vertices (13 of the
  // pencil's 386), the same convex set. Flat or tiny inputs keep every vertex.
  const detail::Hull3d hull = detail::convex_hull_3d(m.vertices);
  m.hull = std::make_unique<btConvexHullShape>();
  if (hull.ok) {
    for (const int v : hull.vertex_ids)
      m.hull->addPoint(to_bt(Vec3(m.vertices.row(v).transpose())), false);
  } else {
    for (Eigen::Index v = 0; v < nv; ++v)
      m.hull->addPoint(to_bt(Vec3(m.vertices.row(v).transpose())), false);
  }
  m.hull->recalcLocalAabb();
  m.hull->setMargin(collision::kObjectMargin);  // outside the hull: removed from every distance

  // Topology: each undirected edge with the triangles (and directions) that use it.
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> edges;  // -> (triangle, corner)
  std::vector<int> degree(static_cast<size_t>(nv), 0);
  bool manifold = true;
  for (int t = 0; t < static_cast<int>(nt); ++t) {
    const int a = triangles(t, 0), b = triangles(t, 1), c = triangles(t, 2);
    if (a == b || b == c || a == c) {
      manifold = false;  // a degenerate index triangle leaves a hole in the topology
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int i = triangles(t, k), j = triangles(t, (k + 1) % 3);
      edges[{std::min(i, j), std::max(i, j)}].push_back({t, k});
      ++degree[static_cast<size_t>(i)];
    }
  }
  m.neighbours.assign(static_cast<size_t>(nt), {-1, -1, -1});
  for (const auto& [edge, uses] : edges) {
    if (uses.size() != 2) {
      manifold = false;
      continue;
    }
    const auto [t0, k0] = uses[0];
    const auto [t1, k1] = uses[1];
    // Consistent orientation: the two triangles walk the shared edge in opposite directions.
    if (triangles(t0, k0) == triangles(t1, k1)) manifold = false;
    m.neighbours[static_cast<size_t>(t0)][static_cast<size_t>(k0)] = t1;
    m.neighbours[static_cast<size_t>(t1)][static_cast<size_t>(k1)] = t0;
  }
  m.vertex_offsets.assign(static_cast<size_t>(nv) + 1, 0);
  for (Eigen::Index v = 0; v < nv; ++v)
    m.vertex_offsets[static_cast<size_t>(v) + 1] = m.vertex_offsets[static_cast<size_t>(v)] + degree[static_cast<size_t>(v)];
  m.vertex_faces.assign(static_cast<size_t>(m.vertex_offsets.back()), -1);
  std::vector<int> fill(m.vertex_offsets.begin(), m.vertex_offsets.end() - 1);
  for (int t = 0; t < static_cast<int>(nt); ++t) {
    const int a = triangles(t, 0), b = triangles(t, 1), c = triangles(t, 2);
    if (a == b || b == c || a == c) continue;
    for (int k = 0; k < 3; ++k) m.vertex_faces[static_cast<size_t>(fill[static_cast<size_t>(triangles(t, k))]++)] = t;
  }

  // Face normals by winding, and the signed volume (divergence theorem about the box centre, to
  // keep the sum well conditioned far from the origin).
  const Vec3 centre = 0.5 * (m.aabb_min + m.aabb_max);
  m.normals.setZero(nt, 3);
  double six_volume = 0.0;
  for (int t = 0; t < static_cast<int>(nt); ++t) {
    const Vec3 a = m.vertex(t, 0), b = m.vertex(t, 1), c = m.vertex(t, 2);
    const Vec3 cross = (b - a).cross(c - a);
    const double norm = cross.norm();
    if (norm > 0.0) m.normals.row(t) = (cross / norm).transpose();
    six_volume += (a - centre).dot((b - centre).cross(c - centre));
  }
  const double extent = (m.aabb_max - m.aabb_min).norm();
  m.closed = manifold && std::abs(six_volume) >
                             detail::tol::kFlatVolumeRelative * extent * extent * extent;
  if (m.closed) {
    // Inward-wound meshes are fine: flip the normals so that they point out.
    if (six_volume < 0.0) m.normals = -m.normals;
    m.volume = std::abs(six_volume) / 6.0;
  }

  m.arrays = std::make_unique<btTriangleIndexVertexArray>(
      static_cast<int>(nt), m.triangles.data(), static_cast<int>(3 * sizeof(int)),
      static_cast<int>(nv), m.vertices.data(), static_cast<int>(3 * sizeof(double)));
  m.shape = std::make_unique<btBvhTriangleMeshShape>(m.arrays.get(), true);
  m.shape->setMargin(collision::kObjectMargin);
}

CollisionMesh::~CollisionMesh() = default;

std::shared_ptr<const CollisionMesh> CollisionMesh::make(
    const Eigen::Ref<const Points>& vertices, const Eigen::Ref<const TriangleIndices>& triangles) {
  return std::make_shared<const CollisionMesh>(vertices, triangles);
}

const Points& CollisionMesh::vertices() const { return impl_->vertices; }
const TriangleIndices& CollisionMesh::triangles() const { return impl_->triangles; }
const Points& CollisionMesh::face_normals() const { return impl_->normals; }
bool CollisionMesh::closed() const { return impl_->closed; }
double CollisionMesh::volume() const { return impl_->volume; }

bool CollisionMesh::contains(const Vec3& point) const {
  if (!impl_->closed)
    detail::fail("mesh: expected a closed, consistently oriented mesh for an inside test, got an open one");
  detail::require_finite(point, "point");
  return impl_->contains(point);
}

}  // namespace taskwrench
