// Bullet contact layer against analytic answers: tessellated spheres, boxes and cylinders as the
// object, small primitive and hull shapes pressed onto them.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <taskwrench/collision_scene.hpp>
#include <taskwrench/errors.hpp>
#include <thread>

namespace taskwrench {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Tolerances, in one place.
constexpr double kExact = 1e-9;    // flat faces, no tessellation error, GJK path
constexpr double kEpa = 1e-6;      // flat faces measured through EPA or the release bisection
constexpr double kSphereR = 0.05;  // object sphere radius, metres
constexpr int kRings = 32, kSegments = 64;
// The facets of the UV sphere lie inside the true sphere by at most this (a quad's centre).
const double kSag = kSphereR * (1.0 - std::cos(kPi / kRings) * std::cos(kPi / kSegments));
// A facet normal is within this of the radial direction anywhere on the UV sphere.
constexpr double kFacetAngle = 2.0 * kPi / kSegments;

struct Mesh {
  Points v;
  TriangleIndices f;
};

// Vertices welded by exact coordinates, so that faces built separately share their edges.
struct Welder {
  std::map<std::array<double, 3>, int> index;
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
  int add(const Vec3& p) {
    auto [it, fresh] = index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()},
                                     static_cast<int>(vertices.size()));
    if (fresh) vertices.push_back(p);
    return it->second;
  }
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c) { faces.push_back({add(a), add(b), add(c)}); }
  Mesh mesh() const {
    Mesh m{Points(static_cast<Eigen::Index>(vertices.size()), 3),
           TriangleIndices(static_cast<Eigen::Index>(faces.size()), 3)};
    for (size_t i = 0; i < vertices.size(); ++i) m.v.row(static_cast<Eigen::Index>(i)) = vertices[i].transpose();
    for (size_t i = 0; i < faces.size(); ++i)
      m.f.row(static_cast<Eigen::Index>(i)) << faces[i][0], faces[i][1], faces[i][2];
    return m;
  }
};

// UV sphere centred at the origin, vertices on the sphere, poles on z, wound outward.
Mesh uv_sphere(double r = kSphereR, int rings = kRings, int segments = kSegments) {
  Welder w;
  auto at = [&](int i, int j) {
    if (i == 0) return Vec3(0, 0, r);
    if (i == rings) return Vec3(0, 0, -r);
    const double theta = kPi * i / rings, phi = 2.0 * kPi * (j % segments) / segments;
    return Vec3(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), r * std::cos(theta));
  };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      if (i > 0) w.triangle(at(i, j), at(i + 1, j), at(i, j + 1));
      if (i + 1 < rings) w.triangle(at(i, j + 1), at(i + 1, j), at(i + 1, j + 1));
    }
  return w.mesh();
}

// Axis-aligned box centred at the origin, each face split into n x n squares, wound outward.
Mesh box_mesh(const Vec3& half, int n = 1) {
  Welder w;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      auto at = [&](int i, int j) {
        Vec3 p;
        p[axis] = sign * half[axis];
        p[u] = -half[u] + 2.0 * half[u] * i / n;
        p[v] = -half[v] + 2.0 * half[v] * j / n;
        return p;
      };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          // (u, v, axis) is right-handed, so (i, j) counter-clockwise faces +axis.
          if (sign > 0) {
            w.triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
            w.triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
          } else {
            w.triangle(at(i, j), at(i + 1, j + 1), at(i + 1, j));
            w.triangle(at(i, j), at(i, j + 1), at(i + 1, j + 1));
          }
        }
    }
  return w.mesh();
}

// Cylinder along z centred at the origin, caps as fans around a centre vertex, wound outward.
Mesh cylinder_mesh(double r, double half_height, int segments = 64) {
  Welder w;
  auto rim = [&](int j, double z) {
    const double phi = 2.0 * kPi * (j % segments) / segments;
    return Vec3(r * std::cos(phi), r * std::sin(phi), z);
  };
  const Vec3 top(0, 0, half_height), bottom(0, 0, -half_height);
  for (int j = 0; j < segments; ++j) {
    w.triangle(rim(j, -half_height), rim(j + 1, -half_height), rim(j + 1, half_height));
    w.triangle(rim(j, -half_height), rim(j + 1, half_height), rim(j, half_height));
    w.triangle(top, rim(j, half_height), rim(j + 1, half_height));
    w.triangle(bottom, rim(j + 1, -half_height), rim(j, -half_height));
  }
  return w.mesh();
}

Mesh reversed(Mesh m) {
  for (Eigen::Index t = 0; t < m.f.rows(); ++t) std::swap(m.f(t, 1), m.f(t, 2));
  return m;
}

Eigen::Isometry3d at(const Vec3& p, const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = r;
  pose.translation() = p;
  return pose;
}

// Rotation taking the shape's +z to direction d (so the shape's -z face looks along -d).
Eigen::Matrix3d facing(const Vec3& d) {
  return Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix();
}

double angle(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  } catch (...) {
    return "<another exception>";
  }
  return "<no exception>";
}

#define EXPECT_INVALID(statement, name) \
  EXPECT_NE(message_of([&] { statement; }).find(name), std::string::npos) << message_of([&] { statement; })

const std::vector<Vec3> kDirections = {Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0.3, -0.5, 0.8).normalized(),
                                       Vec3(-0.7, 0.2, -0.4).normalized(), Vec3(0.1, 0.9, 0.05).normalized()};

// ---------------------------------------------------------------------------------------------
TEST(CollisionMesh, AnalyticShapesAreClosedWithOutwardNormals) {
  for (const Mesh& m : {uv_sphere(), box_mesh(Vec3(0.03, 0.02, 0.01), 3), cylinder_mesh(0.02, 0.04)}) {
    const CollisionMesh mesh(m.v, m.f);
    EXPECT_TRUE(mesh.closed());
    for (Eigen::Index t = 0; t < m.f.rows(); ++t) {
      const Vec3 centroid = (m.v.row(m.f(t, 0)) + m.v.row(m.f(t, 1)) + m.v.row(m.f(t, 2))).transpose() / 3.0;
      EXPECT_GT(Vec3(mesh.face_normals().row(t)).dot(centroid), 0.0) << "triangle " << t;
    }
  }
  EXPECT_NEAR(CollisionMesh(box_mesh(Vec3(0.03, 0.02, 0.01), 3).v, box_mesh(Vec3(0.03, 0.02, 0.01), 3).f).volume(),
              0.06 * 0.04 * 0.02, 1e-15);
  const Mesh s = uv_sphere();
  const double ball = 4.0 / 3.0 * kPi * std::pow(kSphereR, 3);
  const double v = CollisionMesh(s.v, s.f).volume();
  EXPECT_LT(v, ball);
  EXPECT_GT(v, ball * 0.99);
}

TEST(CollisionMesh, InwardWindingIsFlippedOutward) {
  const Mesh m = reversed(box_mesh(Vec3(0.02, 0.02, 0.02)));
  const CollisionMesh mesh(m.v, m.f);
  ASSERT_TRUE(mesh.closed());
  for (Eigen::Index t = 0; t < m.f.rows(); ++t)
    EXPECT_GT(Vec3(mesh.face_normals().row(t)).dot(Vec3(m.v.row(m.f(t, 0)))), 0.0);
}

TEST(CollisionMesh, OpenMeshIsNotClosedAndHasNoInside) {
  Mesh m = box_mesh(Vec3(0.02, 0.02, 0.02));
  const TriangleIndices open = m.f.topRows(m.f.rows() - 1);
  const CollisionMesh mesh(m.v, open);
  EXPECT_FALSE(mesh.closed());
  EXPECT_EQ(mesh.volume(), 0.0);
  EXPECT_INVALID(mesh.contains(Vec3::Zero()), "closed");
}

TEST(CollisionMesh, ContainsByRayParity) {
  const Mesh s = uv_sphere();
  const CollisionMesh sphere(s.v, s.f);
  // Points on symmetry axes and planes, where rays along axes would graze vertices and edges.
  EXPECT_TRUE(sphere.contains(Vec3::Zero()));
  EXPECT_TRUE(sphere.contains(Vec3(0, 0, 0.049)));
  EXPECT_TRUE(sphere.contains(Vec3(0.03, 0.0, 0.0)));
  EXPECT_FALSE(sphere.contains(Vec3(0, 0, 0.051)));
  EXPECT_FALSE(sphere.contains(Vec3(0.04, 0.04, 0.0)));
  EXPECT_FALSE(sphere.contains(Vec3(1.0, 0.0, 0.0)));
  const Mesh b = box_mesh(Vec3(0.02, 0.02, 0.02), 4);
  const CollisionMesh box(b.v, b.f);
  EXPECT_TRUE(box.contains(Vec3(0.0, 0.0, 0.0)));
  EXPECT_TRUE(box.contains(Vec3(0.01, 0.01, 0.0199)));
  EXPECT_FALSE(box.contains(Vec3(0.01, 0.01, 0.0201)));
}

TEST(CollisionBadInput, MeshArgumentsAreNamed) {
  const Mesh b = box_mesh(Vec3(0.02, 0.02, 0.02));
  EXPECT_INVALID(CollisionMesh(Points(0, 3), b.f), "vertices");
  EXPECT_INVALID(CollisionMesh(b.v, TriangleIndices(0, 3)), "triangles");
  TriangleIndices bad = b.f;
  bad(3, 1) = static_cast<int>(b.v.rows());
  EXPECT_INVALID(CollisionMesh(b.v, bad), "triangles: expected indices in [0, 8), got 8");
  bad(3, 1) = -1;
  EXPECT_INVALID(CollisionMesh(b.v, bad), "triangles");
  Points nan = b.v;
  nan(2, 1) = std::nan("");
  EXPECT_INVALID(CollisionMesh(nan, b.f), "vertices: expected finite values");
  EXPECT_INVALID(CollisionScene(std::shared_ptr<const CollisionMesh>()), "mesh");
}

TEST(CollisionBadInput, ShapesPosesAndRequestsAreNamed) {
  EXPECT_INVALID(Shape::sphere(-1.0), "radius");
  EXPECT_INVALID(Shape::sphere(0.0), "radius");
  EXPECT_INVALID(Shape::box(Vec3(0.01, -0.01, 0.01)), "half_extents");
  EXPECT_INVALID(Shape::box(Vec3(0.01, std::nan(""), 0.01)), "half_extents");
  EXPECT_INVALID(Shape::cylinder(0.01, -0.02), "half_length");
  EXPECT_INVALID(Shape::capsule(-0.01, 0.02), "radius");
  EXPECT_INVALID(Shape::capsule(0.01, -0.02), "half_length");
  EXPECT_INVALID(Shape::convex_hull(Points(0, 3)), "points");
  Points hull = Points::Zero(4, 3);
  hull(1, 0) = INFINITY;
  EXPECT_INVALID(Shape::convex_hull(hull), "points");

  const Mesh b = box_mesh(Vec3(0.02, 0.02, 0.02));
  CollisionScene scene(b.v, b.f);
  const int shape = scene.add_shape(Shape::sphere(0.01), at(Vec3(0, 0, 0.1)));
  Eigen::Isometry3d scaled = at(Vec3::Zero());
  scaled.linear() *= 2.0;
  EXPECT_INVALID(scene.add_shape(Shape::sphere(0.01), scaled), "pose");
  EXPECT_INVALID(scene.set_pose(shape, scaled), "pose");
  Eigen::Isometry3d nan_pose = at(Vec3(std::nan(""), 0, 0));
  EXPECT_INVALID(scene.set_pose(shape, nan_pose), "pose");
  EXPECT_INVALID(scene.set_pose(7, at(Vec3::Zero())), "shape: expected an id in [0, 1), got 7");
  EXPECT_INVALID(scene.contacts(-1), "shape");
  EXPECT_INVALID(scene.distance(1), "shape");
  // Shapes built field by field are checked when added; the scene holds convex shapes only.
  Shape flat;
  flat.type = ShapeType::Cylinder;
  flat.half_sizes = Vec3(0.01, 0.0, 0.0);
  EXPECT_INVALID(scene.add_shape(flat), "shape.half_sizes[1] (half length)");
  EXPECT_INVALID(scene.add_shape(Shape::plane()), "shape: expected a convex shape, got a plane");
  EXPECT_EQ(scene.num_shapes(), 1);
  ContactRequest request;
  request.max_distance = -1e-3;
  EXPECT_INVALID(scene.contacts(shape, request), "request.max_distance");
  request = {};
  request.merge_radius = 0.0;
  EXPECT_INVALID(scene.contacts(shape, request), "request.merge_radius");
  request = {};
  request.merge_angle = 4.0;
  EXPECT_INVALID(scene.contacts(shape, request), "request.merge_angle");
  EXPECT_INVALID(scene.any_penetration(-1.0), "tolerance");

}

// ---------------------------------------------------------------------------------------------
TEST(CollisionSphere, SphereShapeReportsRadialInwardNormalsAndDepth) {
  const Mesh s = uv_sphere();
  CollisionScene scene(s.v, s.f);
  const double r = 0.01, depth = 0.5e-3;
  const int shape = scene.add_shape(Shape::sphere(r));
  for (const Vec3& d : kDirections) {
    scene.set_pose(shape, at((kSphereR + r - depth) * d));
    const ShapeContacts c = scene.contacts(shape);
    ASSERT_FALSE(c.empty()) << d.transpose();
    // The deepest contact faces the shape: point at R d, normal -d, depth as the analytic overlap
    // (facets sit up to kSag inside the sphere, so they overlap less).
    const Vec3 p = c.points.row(0).transpose();
    EXPECT_LT(angle(p, d), kFacetAngle);
    EXPECT_LT(angle(c.normals.row(0).transpose(), -d), kFacetAngle);
    EXPECT_NEAR(c.depths(0), depth - 0.5 * kSag, 0.5 * kSag + kEpa);
    for (Eigen::Index i = 0; i < c.size(); ++i) {
      const Vec3 q = c.points.row(i).transpose();
      EXPECT_NEAR(q.norm(), kSphereR - 0.5 * kSag, 0.5 * kSag + kEpa);  // on the surface
      EXPECT_NEAR(c.normals.row(i).norm(), 1.0, 1e-12);
      EXPECT_LT(angle(c.normals.row(i).transpose(), -q), kFacetAngle);  // inward, -p/|p|
      EXPECT_GT(c.depths(i), 0.0);
      EXPECT_LE(c.depths(i), c.depths(0));
    }
    EXPECT_NEAR(scene.distance(shape), -depth, kSag + kEpa);
    EXPECT_NEAR(scene.penetration(shape), depth, kSag + kEpa);
  }
}

TEST(CollisionSphere, BoxShapeFaceOnSphereReportsInwardNormals) {
  const Mesh s = uv_sphere();
  CollisionScene scene(s.v, s.f);
  const Vec3 half(0.005, 0.004, 0.002);
  const double depth = 0.2e-3;
  const int shape = scene.add_shape(Shape::box(half));
  // A flat face on a sphere touches where the sphere is deepest inside it: within the cap of
  // angular radius acos(1 - depth / R) around d.
  const double cap = std::acos(1.0 - depth / kSphereR);
  for (const Vec3& d : kDirections) {
    scene.set_pose(shape, at((kSphereR + half.z() - depth) * d, facing(d)));
    const ShapeContacts c = scene.contacts(shape);
    ASSERT_FALSE(c.empty());
    EXPECT_NEAR(c.depths(0), depth - 0.5 * kSag, 0.5 * kSag + kEpa);
    for (Eigen::Index i = 0; i < c.size(); ++i) {
      const Vec3 q = c.points.row(i).transpose();
      const Vec3 n = c.normals.row(i).transpose();
      EXPECT_NEAR(q.norm(), kSphereR - 0.5 * kSag, 0.5 * kSag + kEpa);
      EXPECT_LT(angle(q, d), cap + kFacetAngle);
      EXPECT_LT(angle(n, -q), cap + kFacetAngle);  // inward
      EXPECT_LT(angle(n, -d), kFacetAngle);        // along the pressing face
    }
  }
}

TEST(CollisionSphere, FarShapesHaveNoContactsAndTheirDistance) {
  const Mesh s = uv_sphere();
  CollisionScene scene(s.v, s.f);
  const double r = 0.01;
  const int shape = scene.add_shape(Shape::sphere(r));
  for (const double gap : {1e-3, 0.02, 0.5, 3.0}) {
    const Vec3 d = Vec3(0.3, -0.5, 0.8).normalized();
    scene.set_pose(shape, at((kSphereR + r + gap) * d));
    EXPECT_TRUE(scene.contacts(shape).empty());
    const ClosestPoints cp = scene.closest(shape);
    EXPECT_NEAR(cp.distance, gap + 0.5 * kSag, 0.5 * kSag + kEpa) << gap;
    EXPECT_LT(angle(cp.normal, -d), kFacetAngle);
    EXPECT_NEAR(cp.object_point.norm(), kSphereR - 0.5 * kSag, 0.5 * kSag + kEpa);
    EXPECT_EQ(scene.penetration(shape), 0.0);
    EXPECT_FALSE(scene.any_penetration(0.0));
  }
  // A near contact shows up once the request's max_distance reaches the gap.
  scene.set_pose(shape, at(Vec3(kSphereR + r + 0.3e-3, 0, 0)));  // (R, 0, 0) is a vertex
  ContactRequest near;
  near.max_distance = 0.5e-3;
  const ShapeContacts c = scene.contacts(shape, near);
  ASSERT_EQ(c.size(), 1);
  EXPECT_NEAR(c.depths(0), -0.3e-3, kEpa);
  EXPECT_TRUE(c.points.row(0).isApprox(Points::Constant(1, 3, 0.0) + Eigen::RowVector3d(kSphereR, 0, 0).replicate(1, 1), 1e-9));
  EXPECT_TRUE(c.normals.row(0).isApprox(Eigen::RowVector3d(-1, 0, 0), 1e-6));
}

TEST(CollisionSphere, ShapeInsideIsPenetrating) {
  const Mesh s = uv_sphere();
  for (const Mesh& m : {s, reversed(s)}) {
    CollisionScene scene(m.v, m.f);
    const double r = 0.01;
    scene.add_shape(Shape::sphere(r), at(Vec3(0.005, 0, 0)));
    EXPECT_TRUE(scene.contacts(0).empty());  // it touches no triangle
    // To get out it must travel to the surface and then its own diameter: R - 5 mm + r.
    EXPECT_NEAR(scene.penetration(0), kSphereR - 0.005 + r, kSag + kEpa);
    EXPECT_NEAR(scene.distance(0), -(kSphereR - 0.005 + r), kSag + kEpa);
    EXPECT_TRUE(scene.any_penetration(0.01));
  }
}

// ---------------------------------------------------------------------------------------------
TEST(CollisionBox, FlatFaceOnSubdividedFaceHasExactNormalsAndDepth) {
  const Vec3 half_object(0.05, 0.05, 0.03);
  const Mesh b = box_mesh(half_object, 5);  // 2 cm squares: internal edges run under the shape
  CollisionScene scene(b.v, b.f);
  const Vec3 half(0.007, 0.006, 0.005);
  const int shape = scene.add_shape(Shape::box(half));
  // Shallow (the GJK path, within the margins) and deep (EPA) presses, rotated about z so that
  // the shape's edges cross the grid's at an angle; centred over a grid vertex and off it.
  for (const double depth : {0.2e-3, 2e-3})
    for (const double yaw : {0.0, 0.5})
      for (const Vec3& xy : {Vec3(0.01, 0.01, 0), Vec3(0.003, -0.0071, 0)}) {
        const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
        scene.set_pose(shape, at(xy + Vec3(0, 0, half_object.z() + half.z() - depth), r));
        const ShapeContacts c = scene.contacts(shape);
        ASSERT_FALSE(c.empty());
        EXPECT_NEAR(c.depths(0), depth, kEpa);
        int merged = 0;
        for (Eigen::Index i = 0; i < c.size(); ++i) {
          EXPECT_TRUE(c.normals.row(i).isApprox(Eigen::RowVector3d(0, 0, -1), kEpa))
              << "depth " << depth << " yaw " << yaw << ": " << c.normals.row(i);
          EXPECT_NEAR(c.points(i, 2), half_object.z(), kEpa);
          // A contact seeded under the shape's edge sees the edge rounded by the shape margin.
          EXPECT_LE(c.depths(i), depth + kEpa);
          EXPECT_GE(c.depths(i), depth - collision::kShapeMargin);
          merged += c.merged(i);
        }
        EXPECT_GE(merged, c.size());
        EXPECT_NEAR(scene.penetration(shape), depth, kEpa);
        EXPECT_NEAR(scene.distance(shape), -depth, kEpa);
        // The face is flush: unmerged, the contacts are the corners of its footprint on each
        // triangle, so every point lies in the footprint and its four corners are among them.
        ContactRequest fine;
        fine.merge_radius = 1e-6;
        const ShapeContacts corners = scene.contacts(shape, fine);
        for (Eigen::Index i = 0; i < corners.size(); ++i) {
          const Vec3 local = r.transpose() * (corners.points.row(i).transpose() - xy);
          EXPECT_LE(std::abs(local.x()), half.x() + kExact) << local.transpose();
          EXPECT_LE(std::abs(local.y()), half.y() + kExact) << local.transpose();
        }
        for (const double sx : {-1.0, 1.0})
          for (const double sy : {-1.0, 1.0}) {
            const Vec3 corner = xy + r * Vec3(sx * half.x(), sy * half.y(), 0.0) +
                                Vec3(0, 0, half_object.z());
            double nearest = kInf;
            for (Eigen::Index i = 0; i < corners.size(); ++i)
              nearest = std::min(nearest, (corners.points.row(i).transpose() - corner).norm());
            EXPECT_LT(nearest, kExact) << "corner " << corner.transpose() << " yaw " << yaw;
          }
      }
}

TEST(CollisionBox, HullShapeMatchesBoxShapeDespiteItsOuterMargin) {
  const Vec3 half_object(0.03, 0.03, 0.03);
  const Mesh b = box_mesh(half_object, 2);
  CollisionScene scene(b.v, b.f);
  const Vec3 half(0.004, 0.005, 0.006);
  Points corners(8, 3);
  for (int i = 0; i < 8; ++i)
    corners.row(i) << ((i & 1) ? 1 : -1) * half.x(), ((i & 2) ? 1 : -1) * half.y(), ((i & 4) ? 1 : -1) * half.z();
  const int box = scene.add_shape(Shape::box(half));
  const int hull = scene.add_shape(Shape::convex_hull(corners));
  for (const double gap : {-1.5e-3, -0.3e-3, 0.0, 0.4e-3, 0.02}) {
    const Eigen::Isometry3d pose = at(Vec3(0.005, 0.002, half_object.z() + half.z() + gap));
    scene.set_pose(box, pose);
    scene.set_pose(hull, pose);
    EXPECT_NEAR(scene.distance(box), gap, kEpa) << gap;
    EXPECT_NEAR(scene.distance(hull), gap, kEpa) << gap;
    EXPECT_NEAR(scene.penetration(hull), std::max(0.0, -gap), kEpa);
  }
}

TEST(CollisionBox, SphereOnConvexEdgeKeepsTheEdgeNormal) {
  const double h = 0.02, r = 0.005, depth = 0.4e-3;
  const Mesh b = box_mesh(Vec3(h, h, h), 2);
  CollisionScene scene(b.v, b.f);
  // Centre off the edge x = z = h along the bisector: the contact normal is the bisector, which
  // no single face has but the edge's cone does.
  const Vec3 bisector = Vec3(1, 0, 1).normalized();
  const Vec3 edge_point(h, 0.003, h);
  scene.add_shape(Shape::sphere(r), at(edge_point + (r - depth) * bisector));
  const ShapeContacts c = scene.contacts(0);
  ASSERT_FALSE(c.empty());
  EXPECT_TRUE(c.normals.row(0).transpose().isApprox(-bisector, 1e-6)) << c.normals.row(0);
  EXPECT_TRUE(c.points.row(0).transpose().isApprox(edge_point, 1e-6)) << c.points.row(0);
  EXPECT_NEAR(c.depths(0), depth, kEpa);
}

TEST(CollisionBox, ShapePushedPastItsMiddleStillPushesOut) {
  const double h = 0.03;
  const Mesh b = box_mesh(Vec3(h, h, h), 3);
  CollisionScene scene(b.v, b.f);
  const Vec3 half(0.006, 0.006, 0.002);
  // Centre 1 mm below the top face: through the face is the shorter way out of each triangle,
  // but out of the object the shape must rise its whole bottom (3 mm) above the face.
  scene.add_shape(Shape::box(half), at(Vec3(0.001, 0.002, h - 0.001)));
  EXPECT_NEAR(scene.penetration(0), 0.003, kEpa);
  const ShapeContacts c = scene.contacts(0);
  ASSERT_FALSE(c.empty());
  for (Eigen::Index i = 0; i < c.size(); ++i)
    EXPECT_TRUE(c.normals.row(i).isApprox(Eigen::RowVector3d(0, 0, -1), kEpa)) << c.normals.row(i);
  EXPECT_TRUE(scene.any_penetration(0.0025));
  EXPECT_FALSE(scene.any_penetration(0.0035));
}

TEST(CollisionBox, ShapeWhollyInsideAndPenetrationThresholds) {
  const double h = 0.03, r = 0.004;
  for (const Mesh& m : {box_mesh(Vec3(h, h, h), 2), reversed(box_mesh(Vec3(h, h, h), 2))}) {
    CollisionScene scene(m.v, m.f);
    scene.add_shape(Shape::sphere(r), at(Vec3(0.0, 0.0, 0.02)));  // nearest face: top, 1 cm
    EXPECT_NEAR(scene.distance(0), -(h - 0.02 + r), kEpa);
    EXPECT_TRUE(scene.closest(0).normal.isApprox(Vec3(0, 0, -1), 1e-9));
    EXPECT_TRUE(scene.any_penetration(0.0));
  }
  CollisionScene scene(box_mesh(Vec3(h, h, h), 2).v, box_mesh(Vec3(h, h, h), 2).f);
  const int shape = scene.add_shape(Shape::sphere(r), at(Vec3(0, 0, h + r - 0.2e-3)));
  EXPECT_FALSE(scene.any_penetration(0.5e-3));
  EXPECT_TRUE(scene.any_penetration(0.1e-3));
  scene.set_pose(shape, at(Vec3(0, 0, h + r + 0.2e-3)));
  EXPECT_FALSE(scene.any_penetration(0.0));
  // An open mesh has no inside: a shape wholly within it is not seen (documented limitation).
  const Mesh b = box_mesh(Vec3(h, h, h), 2);
  CollisionScene open(b.v, TriangleIndices(b.f.topRows(b.f.rows() - 1)));
  open.add_shape(Shape::sphere(r));
  EXPECT_EQ(open.penetration(0), 0.0);
}

// ---------------------------------------------------------------------------------------------
TEST(CollisionCylinder, SideAndCapNormalsPointInward) {
  const double radius = 0.02, half_height = 0.04, depth = 0.3e-3;
  const Mesh m = cylinder_mesh(radius, half_height, 64);
  CollisionScene scene(m.v, m.f);
  const Vec3 half(0.003, 0.004, 0.002);
  const int shape = scene.add_shape(Shape::box(half));
  // Side: the box face tangent at angle phi (phi = 0 is a rim vertex line: exact depth).
  for (const double phi : {0.0, 0.7, 2.0}) {
    const Vec3 radial(std::cos(phi), std::sin(phi), 0.0);
    scene.set_pose(shape, at((radius + half.z() - depth) * radial + Vec3(0, 0, 0.01), facing(radial)));
    const ShapeContacts c = scene.contacts(shape);
    ASSERT_FALSE(c.empty());
    // The box face meets the facets within the strip where the cylinder is deeper than zero:
    // half-width acos(1 - depth / radius) in angle. Each normal is the box face's (-radial) or,
    // where a box edge cuts a facet, that facet's: inward at the contact point either way.
    const double strip = std::acos(1.0 - depth / radius);
    for (Eigen::Index i = 0; i < c.size(); ++i) {
      const Vec3 q(c.points(i, 0), c.points(i, 1), 0.0);
      EXPECT_NEAR(q.norm(), radius, radius * (1.0 - std::cos(kPi / 64)) + kEpa);
      EXPECT_LT(angle(q, radial), strip + 2.0 * kPi / 64) << phi;
      EXPECT_LT(angle(c.normals.row(i).transpose(), -q), strip + 2.0 * kPi / 64) << phi;
      EXPECT_LT(angle(c.normals.row(i).transpose(), -radial), strip + 2.0 * kPi / 64) << phi;
      EXPECT_NEAR(c.normals(i, 2), 0.0, 1e-3);
    }
    if (phi == 0.0) EXPECT_NEAR(c.depths(0), depth, kEpa);
  }
  // Cap: a fan of triangles meeting at the centre, straddled by the shape.
  scene.set_pose(shape, at(Vec3(0.001, -0.002, half_height + half.z() - depth)));
  const ShapeContacts c = scene.contacts(shape);
  ASSERT_FALSE(c.empty());
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    EXPECT_TRUE(c.normals.row(i).isApprox(Eigen::RowVector3d(0, 0, -1), kEpa)) << c.normals.row(i);
    EXPECT_NEAR(c.points(i, 2), half_height, kEpa);
    EXPECT_NEAR(c.depths(i), depth, kEpa);
  }
}

TEST(CollisionCylinder, CapsuleAndCylinderShapesMeasureTheirTrueSurface) {
  const double h = 0.03;
  const Mesh b = box_mesh(Vec3(h, h, h), 2);
  CollisionScene scene(b.v, b.f);
  // A capsule lying along x (rotated about y) and an upright cylinder, each 0.25 mm into the top.
  const int capsule = scene.add_shape(Shape::capsule(0.004, 0.01),
                                     at(Vec3(0, 0, h + 0.004 - 0.25e-3), facing(Vec3::UnitX())));
  const int cylinder = scene.add_shape(Shape::cylinder(0.005, 0.015), at(Vec3(0.01, 0.0, h + 0.015 - 0.25e-3)));
  EXPECT_NEAR(scene.penetration(capsule), 0.25e-3, kEpa);
  EXPECT_NEAR(scene.penetration(cylinder), 0.25e-3, kEpa);
  const std::vector<ShapeContacts> all = scene.contacts();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(capsule, 0);  // ids in order of addition index contacts()
  EXPECT_EQ(cylinder, 1);
  for (const ShapeContacts& c : all) {
    ASSERT_FALSE(c.empty());
    EXPECT_NEAR(c.max_depth(), 0.25e-3, kEpa);
    for (Eigen::Index i = 0; i < c.size(); ++i)
      EXPECT_TRUE(c.normals.row(i).isApprox(Eigen::RowVector3d(0, 0, -1), kEpa));
  }
}

// ---------------------------------------------------------------------------------------------
// Flush contacts: a flat side along an object edge touches a segment, and Bullet's closest point
// per triangle may be any point of it. The scene reports the overlap's ends instead, which do not
// move with rounding noise.

// A shape lying along the edge y = z = h of the box [-h, h]^3 (split at x = 0 by box_mesh(.., 2)),
// its flat side facing the edge along the bisector, `gap` (m) off it (< 0 penetrating); the side
// spans x in [x0, x1] (m).
struct EdgeCase {
  const char* name;
  Shape shape;
  double x0, x1;
  // Pose of the shape for a gap: its flat side's centre at the edge point (centre_x, h, h) plus
  // gap along the bisector.
  Eigen::Isometry3d pose(double h, double gap) const {
    const Vec3 bisector = Vec3(0, 1, 1).normalized();
    const double centre_x = 0.5 * (x0 + x1);
    // Boxes and hulls have their flat side at local -z, capsules their axis along local z (turned
    // onto x), `reach` from the origin.
    Eigen::Matrix3d r = facing(bisector);
    double reach = 0.0;
    switch (shape.type) {
      case ShapeType::Box: reach = shape.half_sizes.z(); break;
      case ShapeType::ConvexHull: reach = -shape.points.col(2).minCoeff(); break;
      case ShapeType::Capsule:
        reach = shape.half_sizes.x();
        // Axis (local z) along x, then the radius towards the edge.
        r = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX()).toRotationMatrix();
        break;
      default: break;
    }
    return at(Vec3(centre_x, h, h) + (reach + gap) * bisector, r);
  }
};

std::vector<EdgeCase> edge_cases() {
  const Vec3 half(0.02, 0.004, 0.003);  // box: 40 mm along its x, centred at x = -0.01
  Points corners(8, 3);
  for (int i = 0; i < 8; ++i)
    corners.row(i) << ((i & 1) ? 1 : -1) * half.x(), ((i & 2) ? 1 : -1) * half.y(),
        ((i & 4) ? 1 : -1) * half.z();
  return {
      {"box", Shape::box(half), -0.03, 0.01},
      {"hull", Shape::convex_hull(corners), -0.03, 0.01},
      // A line contact along the axis, between the cap centres.
      {"capsule", Shape::capsule(0.004, 0.015), -0.03, 0.0},
  };
}

TEST(CollisionFlush, ShapeAlongAnEdgeReportsTheEndsOfTheOverlap) {
  const double h = 0.02;
  const Mesh b = box_mesh(Vec3(h, h, h), 2);
  ContactRequest request;
  request.max_distance = 0.4e-3;
  request.merge_radius = 1e-3;  // the planner's: the overlap's ends stay apart
  for (const EdgeCase& e : edge_cases())
    for (const double gap : {0.2e-3, 0.0, -0.1e-3}) {
      CollisionScene scene(b.v, b.f);
      scene.add_shape(e.shape, e.pose(h, gap));
      const ShapeContacts c = scene.contacts(0, request);
      // Expected: the overlap [max(x0, -h), min(x1, h)] of the side with the edge, cut at the
      // edge's vertex x = 0 into the two triangles' pieces: their ends, each once.
      std::vector<double> expected = {std::max(e.x0, -h), std::min(e.x1, h)};
      if (expected[0] < 0.0 && expected[1] > 0.0) expected.insert(expected.begin() + 1, 0.0);
      std::vector<double> xs;
      for (Eigen::Index i = 0; i < c.size(); ++i) {
        EXPECT_NEAR(c.points(i, 1), h, kExact) << e.name;
        EXPECT_NEAR(c.points(i, 2), h, kExact) << e.name;
        EXPECT_LT(angle(c.normals.row(i).transpose(), -Vec3(0, 1, 1).normalized()), 1e-6) << e.name;
        EXPECT_NEAR(c.depths(i), -gap, kEpa) << e.name;
        xs.push_back(c.points(i, 0));
      }
      std::sort(xs.begin(), xs.end());
      ASSERT_EQ(xs.size(), expected.size()) << e.name << " gap " << gap;
      for (std::size_t i = 0; i < xs.size(); ++i)
        EXPECT_NEAR(xs[i], expected[i], kExact) << e.name << " gap " << gap;
    }
}

// The same contacts, to 1e-12 m, when the shape moves by rounding noise (1e-15 m and rad): Bullet's
// own closest point on such an edge moves by millimetres (issue 22's plug grasp).
TEST(CollisionFlush, EdgeContactsDoNotMoveWithFemtometreNoise) {
  const double h = 0.02;
  const Mesh b = box_mesh(Vec3(h, h, h), 2);
  ContactRequest request;
  request.max_distance = 0.4e-3;
  request.merge_radius = 1e-3;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-1e-15, 1e-15);
  for (const EdgeCase& e : edge_cases()) {
    CollisionScene scene(b.v, b.f);
    const Eigen::Isometry3d pose = e.pose(h, 0.1e-3);
    scene.add_shape(e.shape, pose);
    const ShapeContacts base = scene.contacts(0, request);
    ASSERT_GE(base.size(), 2) << e.name;
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::Isometry3d moved = pose;
      moved.translation() += Vec3(noise(rng), noise(rng), noise(rng));
      moved.linear() = (Eigen::AngleAxisd(noise(rng), Vec3::UnitX()) *
                        Eigen::AngleAxisd(noise(rng), Vec3::UnitY()) *
                        Eigen::AngleAxisd(noise(rng), Vec3::UnitZ()))
                           .toRotationMatrix() *
                       pose.linear();
      scene.set_pose(0, moved);
      const ShapeContacts c = scene.contacts(0, request);
      ASSERT_EQ(c.size(), base.size()) << e.name << " trial " << trial;
      EXPECT_LT((c.points - base.points).cwiseAbs().maxCoeff(), 1e-12) << e.name;
      EXPECT_LT((c.normals - base.normals).cwiseAbs().maxCoeff(), 1e-9) << e.name;
    }
  }
}

// The mesh's triangles in another order, each with its corners rotated (the winding kept), give
// the same contacts in the same order: the merge visits points by their own snapped values.
TEST(CollisionFlush, ContactsDoNotDependOnTheOrderOfTheTriangles) {
  const std::vector<Mesh> meshes = {box_mesh(Vec3(0.02, 0.02, 0.02), 3), uv_sphere()};
  std::mt19937 rng(11);
  for (const Mesh& m : meshes) {
    Mesh p = m;
    std::vector<int> order(static_cast<std::size_t>(m.f.rows()));
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::shuffle(order.begin(), order.end(), rng);
    for (Eigen::Index t = 0; t < m.f.rows(); ++t) {
      const int shift = static_cast<int>(rng() % 3);
      for (int k = 0; k < 3; ++k) p.f(t, k) = m.f(order[static_cast<std::size_t>(t)], (k + shift) % 3);
    }
    CollisionScene a(m.v, m.f), b(p.v, p.f);
    ASSERT_EQ(a.mesh().closed(), b.mesh().closed());
    for (CollisionScene* s : {&a, &b}) {
      s->add_shape(Shape::box(Vec3(0.006, 0.005, 0.003)));
      s->add_shape(Shape::capsule(0.004, 0.01));
    }
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    int touching = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const Vec3 d = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
      const double radius = m.v.rowwise().norm().maxCoeff();
      // Some flush (facing d), some tilted; some apart, some pressed in.
      Eigen::Matrix3d r = facing(d);
      if (trial % 2) r = r * Eigen::AngleAxisd(0.3 * unit(rng), Vec3::UnitX()).toRotationMatrix();
      const Eigen::Isometry3d pose = at((radius * 0.9 + 0.004 * unit(rng)) * d, r);
      for (CollisionScene* s : {&a, &b}) {
        s->set_pose(0, pose);
        s->set_pose(1, pose);
      }
      ContactRequest request;
      request.max_distance = 0.4e-3;
      request.merge_radius = 1e-3;
      for (int shape = 0; shape < 2; ++shape) {
        const ShapeContacts ca = a.contacts(shape, request), cb = b.contacts(shape, request);
        ASSERT_EQ(ca.size(), cb.size()) << "trial " << trial << " shape " << shape;
        if (ca.empty()) continue;
        ++touching;
        EXPECT_LT((ca.points - cb.points).cwiseAbs().maxCoeff(), 1e-12) << trial;
        EXPECT_LT((ca.normals - cb.normals).cwiseAbs().maxCoeff(), 1e-9) << trial;
        EXPECT_LT((ca.depths - cb.depths).cwiseAbs().maxCoeff(), 1e-9) << trial;
        EXPECT_EQ(ca.merged, cb.merged) << trial;
      }
    }
    EXPECT_GE(touching, 20);  // of 80 shape poses: the comparison is not vacuous
  }
}

// ---------------------------------------------------------------------------------------------
TEST(CollisionThreads, ScenesSharingOneMeshAgreeWithASerialRun) {
  const Mesh s = uv_sphere();
  const std::shared_ptr<const CollisionMesh> mesh = CollisionMesh::make(s.v, s.f);
  auto run = [&](int offset, std::vector<double>& out) {
    CollisionScene scene(mesh);
    const int box = scene.add_shape(Shape::box(Vec3(0.004, 0.003, 0.002)));
    for (int i = 0; i < 200; ++i) {
      const double a = 0.05 * (i + offset);
      const Vec3 d(std::cos(a) * std::sin(0.3 * a + 0.2), std::sin(a) * std::sin(0.3 * a + 0.2), std::cos(0.3 * a + 0.2));
      scene.set_pose(box, at((kSphereR + 0.002 - 0.3e-3 + 1e-3 * std::sin(7.0 * a)) * d, facing(d)));
      const ShapeContacts c = scene.contacts(box);
      out.push_back(scene.distance(box) + (c.empty() ? 0.0 : c.points.sum() + c.normals.sum()));
    }
  };
  std::vector<double> serial0, serial1, threaded0, threaded1;
  run(0, serial0);
  run(1000, serial1);
  std::thread t0(run, 0, std::ref(threaded0));
  std::thread t1(run, 1000, std::ref(threaded1));
  t0.join();
  t1.join();
  EXPECT_EQ(serial0, threaded0);
  EXPECT_EQ(serial1, threaded1);
  EXPECT_EQ(mesh.use_count(), 1);
}

}  // namespace
}  // namespace taskwrench
