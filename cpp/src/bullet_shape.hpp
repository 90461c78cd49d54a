// Private: the Bullet shape of a convex taskwrench::Shape, for every source that hands shapes to
// Bullet (the collision scene, the demonstration recorder, grasp execution). Sizes follow
// shape.hpp (half sizes); the margin policy stays with the caller.
#pragma once

#include <btBulletCollisionCommon.h>

#include <memory>
#include <taskwrench/shape.hpp>

#include "bullet_eigen.hpp"
#include "check.hpp"

namespace taskwrench::detail {

/// A box, sphere, cylinder, capsule or convex hull as a Bullet shape. `margin` (m) goes to boxes
/// and cylinders, which keep it INSIDE their size (faces exact, edges rounded by it: callers keep
/// it below the smallest half size), and to hulls, which grow OUTWARD by it; a sphere's or a
/// capsule's radius is its margin, so they are exact. Throws InvalidArgument for a plane or mesh.
inline std::unique_ptr<btConvexShape> convex_bullet_shape(const Shape& shape, double margin) {
  const Vec3& h = shape.half_sizes;
  switch (shape.type) {
    case ShapeType::Box: {
      auto box = std::make_unique<btBoxShape>(to_bt(h));
      box->setMargin(margin);
      return box;
    }
    case ShapeType::Sphere:
      return std::make_unique<btSphereShape>(h.x());
    case ShapeType::Cylinder: {
      auto cylinder = std::make_unique<btCylinderShapeZ>(btVector3(h.x(), h.x(), h.y()));
      cylinder->setMargin(margin);
      return cylinder;
    }
    case ShapeType::Capsule:
      // Bullet takes the distance between the cap centres.
      return std::make_unique<btCapsuleShapeZ>(h.x(), 2.0 * h.y());
    case ShapeType::ConvexHull: {
      auto hull = std::make_unique<btConvexHullShape>();
      for (Eigen::Index i = 0; i < shape.points.rows(); ++i)
        hull->addPoint(to_bt(Vec3(shape.points.row(i).transpose())), false);
      hull->recalcLocalAabb();
      hull->setMargin(margin);
      return hull;
    }
    case ShapeType::Plane:
    case ShapeType::TriangleMesh:
      break;
  }
  fail("shape: expected a convex shape (box, sphere, cylinder, capsule or convex_hull), got ",
       shape_type_name(shape.type));
}

}  // namespace taskwrench::detail
