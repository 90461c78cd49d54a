#include <taskwrench/shape.hpp>

#include "check.hpp"

namespace taskwrench {

using detail::fail;

namespace {

void check_mesh(const Points& vertices, const TriangleIndices& triangles,
                const std::string& vertices_name, const std::string& triangles_name) {
  if (triangles.rows() < 1) fail(triangles_name, ": expected at least 1 triangle, got 0");
  detail::require_finite(vertices, vertices_name.c_str());
  if (triangles.minCoeff() < 0 || triangles.maxCoeff() >= vertices.rows())
    fail(triangles_name, ": expected indices in [0, ", vertices.rows(), "), got ",
         triangles.minCoeff(), "..", triangles.maxCoeff());
}

}  // namespace

Shape Shape::box(const Vec3& half_extents) {
  detail::require_finite(half_extents, "half_extents");
  if (!(half_extents.array() > 0.0).all())
    fail("half_extents: expected three values > 0, got (", half_extents.x(), ", ", half_extents.y(),
         ", ", half_extents.z(), ")");
  Shape s;
  s.type = ShapeType::Box;
  s.half_sizes = half_extents;
  return s;
}

Shape Shape::sphere(double radius) {
  detail::require_positive(radius, "radius");
  Shape s;
  s.type = ShapeType::Sphere;
  s.half_sizes = Vec3(radius, 0.0, 0.0);
  return s;
}

Shape Shape::cylinder(double radius, double half_length) {
  detail::require_positive(radius, "radius");
  detail::require_positive(half_length, "half_length");
  Shape s;
  s.type = ShapeType::Cylinder;
  s.half_sizes = Vec3(radius, half_length, 0.0);
  return s;
}

Shape Shape::capsule(double radius, double half_length) {
  detail::require_positive(radius, "radius");
  if (!(std::isfinite(half_length) && half_length >= 0.0))
    fail("half_length: expected a finite value >= 0, got ", half_length);
  Shape s;
  s.type = ShapeType::Capsule;
  s.half_sizes = Vec3(radius, half_length, 0.0);
  return s;
}

Shape Shape::convex_hull(const Eigen::Ref<const Points>& points) {
  if (points.rows() < 1) fail("points: expected shape (n >= 1, 3), got (0, 3)");
  detail::require_finite(points, "points");
  Shape s;
  s.type = ShapeType::ConvexHull;
  s.points = points;
  return s;
}

Shape Shape::plane() {
  Shape s;
  s.type = ShapeType::Plane;
  return s;
}

Shape Shape::triangle_mesh(const Eigen::Ref<const Points>& vertices,
                           const Eigen::Ref<const TriangleIndices>& triangles) {
  Shape s;
  s.type = ShapeType::TriangleMesh;
  s.points = vertices;
  s.triangles = triangles;
  check_mesh(s.points, s.triangles, "vertices", "triangles");
  return s;
}

bool Shape::convex() const { return type != ShapeType::Plane && type != ShapeType::TriangleMesh; }

const char* shape_type_name(ShapeType type) {
  switch (type) {
    case ShapeType::Box: return "box";
    case ShapeType::Sphere: return "sphere";
    case ShapeType::Cylinder: return "cylinder";
    case ShapeType::Capsule: return "capsule";
    case ShapeType::ConvexHull: return "convex_hull";
    case ShapeType::Plane: return "plane";
    case ShapeType::TriangleMesh: return "triangle_mesh";
  }
  return "?";
}

void check_shape(const Shape& s, const std::string& name) {
  const Vec3& h = s.half_sizes;
  const auto positive = [&](int i, const char* what) {
    if (!(std::isfinite(h(i)) && h(i) > 0.0))
      fail(name, ".half_sizes[", i, "] (", what, "): expected a finite value > 0 (m), got ", h(i));
  };
  switch (s.type) {
    case ShapeType::Box:
      for (int i = 0; i < 3; ++i) positive(i, "box half extent");
      break;
    case ShapeType::Sphere:
      positive(0, "radius");
      break;
    case ShapeType::Cylinder:
      positive(0, "radius");
      positive(1, "half length");
      break;
    case ShapeType::Capsule:
      positive(0, "radius");
      if (!(std::isfinite(h(1)) && h(1) >= 0.0))
        fail(name, ".half_sizes[1] (half length): expected a finite value >= 0 (m), got ", h(1));
      break;
    case ShapeType::ConvexHull:
      if (s.points.rows() < 1) fail(name, ".points: expected convex hull points, got none");
      detail::require_finite(s.points, (name + ".points").c_str());
      break;
    case ShapeType::Plane:
      break;
    case ShapeType::TriangleMesh:
      check_mesh(s.points, s.triangles, name + ".points", name + ".triangles");
      break;
  }
}

}  // namespace taskwrench
