// One geometric shape for every part of taskwrench: a hand link's collision geometry
// (hand_model.hpp), a convex shape of the collision scene (collision_scene.hpp) and a tool or
// environment part of a demonstration (demonstration.hpp). Each of those places a Shape (an
// origin or a pose) and adds what only it needs; none repeats the type or the size.
//
// The size convention, the only one: every entry of `half_sizes` is a HALF size, metres, in the
// shape's own frame (MuJoCo's geom size and Bullet's btBoxShape / btCylinderShape take the same):
//   Box       (hx, hy, hz)  half extents, centred on the origin
//   Sphere    (r, 0, 0)     centred on the origin
//   Cylinder  (r, h, 0)     along z from -h to +h
//   Capsule   (r, h, 0)     cap centres at z = -h and +h (total half length h + r)
// Other types ignore it. Files convert at their boundary: a URDF box gives full sides and a URDF
// cylinder its full length (the URDF reader halves them); MJCF sizes are half sizes already.
#pragma once

#include <string>
#include <taskwrench/types.hpp>

namespace taskwrench {

/// (T, 3) vertex indices of a triangle mesh, row-major so int32 numpy arrays map without a copy.
/// The same type as taskwrench::Triangles (mesh.hpp), so a loaded Mesh passes straight in.
using TriangleIndices = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

enum class ShapeType {
  Box,
  Sphere,
  Cylinder,
  Capsule,
  ConvexHull,    ///< the convex hull of `points`
  Plane,         ///< the half-space z <= 0 of the shape frame (outward normal +z); not convex
  TriangleMesh,  ///< `points` (vertices) and `triangles`, a static BVH mesh; not convex
};

struct Shape {
  ShapeType type = ShapeType::Sphere;
  Vec3 half_sizes = Vec3::Zero();  ///< m, see the file comment
  Points points = Points(0, 3);    ///< ConvexHull: (n, 3) points; TriangleMesh: (V, 3) vertices; m
  TriangleIndices triangles = TriangleIndices(0, 3);  ///< TriangleMesh: (T, 3) indices into points

  /// Box of half extents > 0 each.
  static Shape box(const Vec3& half_extents);
  /// Sphere of radius > 0.
  static Shape sphere(double radius);
  /// Cylinder along z from -half_length to +half_length. radius, half_length > 0.
  static Shape cylinder(double radius, double half_length);
  /// Capsule along z, cap centres at +-half_length (>= 0). radius > 0.
  static Shape capsule(double radius, double half_length);
  /// The convex hull of (n >= 1, 3) finite points.
  static Shape convex_hull(const Eigen::Ref<const Points>& points);
  /// The half-space z <= 0 of the shape frame: a placement's pose puts the plane in place.
  static Shape plane();
  /// A triangle mesh: (V, 3) finite vertices and (T >= 1, 3) indices in [0, V).
  static Shape triangle_mesh(const Eigen::Ref<const Points>& vertices,
                             const Eigen::Ref<const TriangleIndices>& triangles);

  /// Box, Sphere, Cylinder, Capsule and ConvexHull are convex; Plane and TriangleMesh are not.
  bool convex() const;
};

/// "box", "sphere", "cylinder", "capsule", "convex_hull", "plane" or "triangle_mesh": the names
/// the Python side and the hand description use.
const char* shape_type_name(ShapeType type);

/// Throws InvalidArgument naming `name` (for example "tool.parts[0].shape") unless the fields
/// make a shape of their type: finite sizes > 0 where the type uses them (a capsule's half length
/// >= 0), at least one finite hull point, a mesh's finite vertices and indices in range.
void check_shape(const Shape& shape, const std::string& name);

}  // namespace taskwrench
