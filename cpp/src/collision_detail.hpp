// Private: the Bullet side of CollisionMesh, shared by collision_mesh.cpp and collision_scene.cpp.
#pragma once

#include <btBulletCollisionCommon.h>

#include <array>
#include <memory>
#include <taskwrench/collision_scene.hpp>
#include <vector>

#include "bullet_eigen.hpp"

namespace taskwrench {

using detail::from_bt;
using detail::to_bt;

struct CollisionMesh::Impl {
  // Bullet's mesh interface points into these two arrays, so they never move after construction.
  Points vertices;
  TriangleIndices triangles;
  Points normals;  // outward when closed
  // neighbours[t][k]: the triangle across edge (t[k], t[(k+1) % 3]), or -1 (open or non-manifold).
  std::vector<std::array<int, 3>> neighbours;
  // Triangles around each vertex, compressed: vertex_faces[vertex_offsets[v] .. vertex_offsets[v+1]).
  std::vector<int> vertex_offsets;
  std::vector<int> vertex_faces;
  bool closed = false;
  double volume = 0.0;
  Vec3 aabb_min = Vec3::Zero();
  Vec3 aabb_max = Vec3::Zero();
  std::unique_ptr<btTriangleIndexVertexArray> arrays;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  // The convex hull of the vertices: one GJK against it bounds the distance to the mesh from below.
  std::unique_ptr<btConvexHullShape> hull;

  Vec3 vertex(int triangle, int corner) const {
    return vertices.row(triangles(triangle, corner)).transpose();
  }
  bool contains(const Vec3& point) const;
};

}  // namespace taskwrench
