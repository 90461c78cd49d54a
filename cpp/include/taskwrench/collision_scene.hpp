// Contacts between convex shapes (a hand's link geometry) and one static object, computed with
// Bullet.
//
// The object is a triangle mesh held in a Bullet BVH; the shapes (shape.hpp) have poses the
// planner moves freely. Everything is in the object frame (object frame = world frame), metres.
// Bullet types stay behind the pimpl: this header speaks Eigen only.
//
// Conventions (shared with contact.hpp and DESIGN.md):
// - A contact point lies ON THE OBJECT SURFACE; its normal is a unit vector pointing INTO the
//   object (the way a finger pushes); depth > 0 means the shape penetrates the object by that
//   much, depth < 0 is a gap of -depth. The signed distance of a shape is -depth: > 0 when apart.
// - Margins. Bullet rounds shapes by a collision margin; we keep every margin small and correct
//   for it, so reported points, distances and depths refer to the true geometry:
//   * object triangles get kObjectMargin, added outside the triangle; it is subtracted again from
//     each result (exact, because inflating a convex set by a ball of radius m lowers every signed
//     distance by exactly m);
//   * convex hulls get kShapeMargin outside the hull points, corrected the same way (exact);
//   * boxes and cylinders keep their margin inside the given size, so faces are exact and
//     only edges and corners are rounded by kShapeMargin (at most 0.5 mm * (sqrt(3) - 1) at a box
//     corner); sphere and capsule radii are their margins, so they are exact.
// - Flush contacts. Bullet yields one closest or deepest point per triangle the shape touches;
//   where a flat side of the shape lies flush on the triangle's edge or face (within 1 um along
//   the contact normal), that point may be any point of the touching segment or polygon and moves
//   with rounding noise. There the triangle reports the vertices of the overlap of the two
//   features instead (both ends of a line contact, every corner of a face contact), with the
//   exact normal of the flat feature. Boxes, convex hulls and capsules have such sides; spheres
//   and cylinders keep Bullet's point.
// - Merge rule. Points are merged greedily, in the order of a key of their own snapped values
//   (deepest first, then position, then normal; never the triangles' order): a point joins the
//   first cluster whose seed has a normal within ContactRequest::merge_angle and lies within
//   merge_radius; a cluster reports the member point nearest the members' mean (so it stays on
//   the surface), the normalised mean normal and the cluster's largest depth. The result does
//   not depend on the order of the mesh's triangles or of their corners.
// - Normals on a closed mesh. A per-triangle query can report a "ghost" normal, for example a
//   sideways push out of a triangle that only slivers under the shape. When the mesh is closed
//   and consistently oriented (CollisionMesh::closed()), every normal is checked against the faces
//   around the feature it touches (face, edge or vertex): a normal outside the cone of those face
//   normals (plus 2 degrees) is replaced by the nearest face normal and the depth is measured
//   again along it. Open meshes get Bullet's normals unchanged and no inside test.
//
// Threads: a CollisionMesh is immutable and may be shared between threads (shared_ptr); a
// CollisionScene is NOT thread-safe (it owns Bullet solvers and mutable shape poses): use one
// scene per worker thread. Building a scene on a shared mesh costs little (no BVH is rebuilt).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <taskwrench/shape.hpp>
#include <taskwrench/types.hpp>
#include <vector>

namespace taskwrench {

namespace collision {
/// Collision margin of the object's triangles, metres (corrected out of every result).
inline constexpr double kObjectMargin = 0.5e-3;
/// Collision margin of the convex shapes, metres (inside boxes and cylinders, outside hulls,
/// corrected).
inline constexpr double kShapeMargin = 0.5e-3;
/// A contact normal may leave the cone of the face normals around its feature by this much.
inline constexpr double kNormalConeSlack = 2.0 * 3.14159265358979323846 / 180.0;
}  // namespace collision

/// An immutable triangle mesh with its Bullet BVH. Owns the vertex and index arrays Bullet points
/// into. Shared edges must share vertex indices for the mesh to count as closed.
class CollisionMesh {
 public:
  /// vertices: (V, 3) metres, object frame, finite. triangles: (T, 3) indices into vertices.
  /// Throws InvalidArgument for an empty mesh, non-finite vertices or indices out of [0, V).
  /// Triangles with a repeated index are kept for collision but ignored for topology.
  CollisionMesh(const Eigen::Ref<const Points>& vertices,
                const Eigen::Ref<const TriangleIndices>& triangles);
  ~CollisionMesh();
  CollisionMesh(const CollisionMesh&) = delete;
  CollisionMesh& operator=(const CollisionMesh&) = delete;

  /// Convenience: a shared mesh, for several scenes (threads).
  static std::shared_ptr<const CollisionMesh> make(const Eigen::Ref<const Points>& vertices,
                                                   const Eigen::Ref<const TriangleIndices>& triangles);

  const Points& vertices() const;            ///< (V, 3), a view of the owned copy
  const TriangleIndices& triangles() const;  ///< (T, 3), a view of the owned copy
  /// (T, 3) unit face normals; outward when closed() (winding flipped if the volume was
  /// negative), otherwise by winding. Zero rows for zero-area triangles.
  const Points& face_normals() const;
  /// True when every edge is shared by exactly two triangles traversing it in opposite directions
  /// and the enclosed volume is non-zero: only then are "inside" and "outward" defined.
  bool closed() const;
  /// Enclosed volume (m^3) when closed(), else 0.
  double volume() const;
  /// Whether point lies inside a closed mesh (ray parity, majority of three rays). Throws
  /// InvalidArgument if the mesh is not closed or point is not finite.
  bool contains(const Vec3& point) const;

  struct Impl;  // defined in src/collision_detail.hpp

 private:
  friend class CollisionScene;
  std::unique_ptr<Impl> impl_;
};

/// Options of a contact query.
struct ContactRequest {
  /// Report points whose signed distance is at most this (metres): 0 reports touching and
  /// penetrating points only; a small positive value also reports near contacts, as a closing
  /// finger needs. Must be finite and >= 0.
  double max_distance = 0.0;
  /// Merge radius, metres (> 0): points within it of a cluster's seed may join it.
  double merge_radius = 3e-3;
  /// Merge angle, radians, in (0, pi]: normals within it of the cluster's seed may join it.
  double merge_angle = 10.0 * 3.14159265358979323846 / 180.0;
};

/// Merged contacts of one shape (or, in a planned grasp, of one hand link's shapes together),
/// deepest first (depths equal to 1e-9 m ordered by position). Rows of points/normals/depths belong together.
struct ShapeContacts {
  Points points;           ///< (k, 3) contact points on the object surface, object frame, metres
  Points normals;          ///< (k, 3) unit inward object normals
  VectorX depths;          ///< (k,) penetration depth, metres (> 0 penetrating, < 0 a gap)
  Eigen::VectorXi merged;  ///< (k,) how many Bullet points each contact stands for
  Eigen::Index size() const { return points.rows(); }
  bool empty() const { return points.rows() == 0; }
  /// Largest depth, or -infinity when there are no contacts.
  double max_depth() const;
};

/// The closest points between a shape and the object.
struct ClosestPoints {
  /// Signed distance, metres: > 0 apart, < 0 penetrating by -distance (also when the shape lies
  /// wholly inside a closed mesh: then the depth is the distance to the surface plus the shape's
  /// width along the way out).
  double distance = 0.0;
  Vec3 object_point = Vec3::Zero();  ///< on the object surface
  Vec3 normal = Vec3::Zero();        ///< unit inward object normal at object_point
};

/// One static object and any number of convex shapes, with contact and distance queries.
/// Not thread-safe: one scene per thread (see the file comment). Move-only.
class CollisionScene {
 public:
  /// A scene on a (possibly shared) mesh. Throws InvalidArgument if mesh is null.
  explicit CollisionScene(std::shared_ptr<const CollisionMesh> mesh);
  /// A scene with its own copy of the mesh (see CollisionMesh for the checks).
  CollisionScene(const Eigen::Ref<const Points>& vertices,
                 const Eigen::Ref<const TriangleIndices>& triangles);
  ~CollisionScene();
  CollisionScene(CollisionScene&&) noexcept;
  CollisionScene& operator=(CollisionScene&&) noexcept;

  const CollisionMesh& mesh() const;
  std::shared_ptr<const CollisionMesh> shared_mesh() const;

  /// Adds a convex shape (see check_shape; a plane or mesh is refused) and returns its id (0, 1,
  /// 2, ... in order of addition).
  int add_shape(const Shape& shape, const Eigen::Isometry3d& pose = Eigen::Isometry3d::Identity());
  int num_shapes() const;
  /// Moves a shape (cheap: no allocation). pose must be finite with an orthonormal rotation
  /// (within 1e-6); throws InvalidArgument naming "shape" or "pose" otherwise.
  void set_pose(int shape, const Eigen::Isometry3d& pose);
  const Eigen::Isometry3d& pose(int shape) const;

  /// Merged contacts of one shape (see the merge rule in the file comment).
  ShapeContacts contacts(int shape, const ContactRequest& request = {}) const;
  /// Merged contacts of every shape, indexed by shape id.
  std::vector<ShapeContacts> contacts(const ContactRequest& request = {}) const;

  /// Closest points and signed distance between a shape and the object (exact for shapes apart;
  /// any distance, however far).
  ClosestPoints closest(int shape) const;
  /// closest(shape).distance.
  double distance(int shape) const;

  /// Penetration depth of one shape, metres, >= 0 (0 when apart or just touching): the largest
  /// per-contact depth, or for a shape whose centre lies inside a closed mesh at least the
  /// distance from that centre to the surface (the depth closest() reports if it touches no
  /// triangle at all). Cheaper than closest() for a shape that is apart.
  double penetration(int shape) const;
  /// A lower bound on distance(shape), metres, from one GJK query against the convex hull of the
  /// object's vertices (which contains the object): exact for a convex object, cheap for any.
  /// Values <= 0 say only that the shape meets the hull.
  double hull_distance(int shape) const;
  /// True if any shape penetrates the object deeper than tolerance (metres, >= 0), including a
  /// shape wholly inside a closed mesh. For rejecting candidates in collision.
  bool any_penetration(double tolerance) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace taskwrench
