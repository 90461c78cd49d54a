// Task demonstrations in Bullet dynamics (paper sec. 2.2, eq. 7): a tool held by a 6-DOF virtual
// spring-damper to an operator trajectory (the way haptic rendering couples a device to its proxy)
// touches a static environment; the recorder returns, at a fixed sample rate, the contact wrench
// the environment applies to the tool and the non-contact (gravity + inertia) wrench, both in the
// OBJECT frame with torques about the centre of mass. No Bullet type appears here: the world lives
// and dies inside one call of record_demonstration.
#pragma once

#include <string>
#include <taskwrench/batch.hpp>
#include <taskwrench/shape.hpp>
#include <taskwrench/types.hpp>
#include <vector>

namespace taskwrench {

/// (N, 4) quaternions, scalar FIRST: (w, x, y, z), row-major like Points.
using Quaternions = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

/// One shape (shape.hpp) placed in its owner's frame (the object frame for a tool part, the world
/// for the environment), with its collision margin and, for the environment, its surface. Build
/// with the factories; they leave the other fields at their defaults.
struct ShapePart {
  Shape shape;  ///< a tool part is convex; the environment may also use Plane and TriangleMesh
  Vec3 position = Vec3::Zero();                     ///< m, part origin in the owner's frame
  Eigen::Vector4d orientation{1.0, 0.0, 0.0, 0.0};  ///< (w, x, y, z), unit
  /// Bullet's collision margin (m). Convex shapes are rounded by it (hulls grow by it), so keep it
  /// well below the thinnest feature (a 1.8 mm knife blade): 0.2 mm by default.
  double margin = 2e-4;

  // --- environment-only surface properties (a tool's are in ToolModel) ---
  double friction = 0.5;  ///< Coulomb coefficient; Bullet multiplies the two bodies' values
  /// Contact stiffness (N/m) and damping (N s/m) of a soft surface; 0 = rigid (Bullet's default
  /// constraint). A finite stiffness turns an impact into a force pulse of finite length, like
  /// the compliant contacts of a haptic simulator (the hammer task uses it).
  double contact_stiffness = 0.0;
  double contact_damping = 0.0;

  static ShapePart box(const Vec3& half_extents, const Vec3& position = Vec3::Zero(),
                       const Eigen::Vector4d& orientation = Eigen::Vector4d(1, 0, 0, 0));
  static ShapePart sphere(double radius, const Vec3& position = Vec3::Zero());
  /// Along the part's z axis, from -half_length to +half_length.
  static ShapePart cylinder(double radius, double half_length,
                            const Vec3& position = Vec3::Zero(),
                            const Eigen::Vector4d& orientation = Eigen::Vector4d(1, 0, 0, 0));
  static ShapePart convex_hull(const Eigen::Ref<const Points>& points);
  /// The plane through `point` with outward unit `normal` (solid below it).
  static ShapePart plane(const Vec3& normal, const Vec3& point = Vec3::Zero());
  static ShapePart triangle_mesh(const Eigen::Ref<const Points>& vertices,
                                 const Eigen::Ref<const TriangleIndices>& triangles);
};

/// The tool: compound convex parts plus mass properties, all in the OBJECT frame (the frame the
/// TWC is expressed in). Mass properties are given by the caller (e.g. mass_properties() of the
/// tool's mesh), not derived from the collision parts, so the dynamics match the real tool.
struct ToolModel {
  std::vector<ShapePart> parts;                       ///< convex shapes (a hull of >= 4 points)
  double mass = 0.0;                                  ///< kg, > 0
  Vec3 center_of_mass = Vec3::Zero();                 ///< m, object frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< kg m^2 about the COM, object axes; SPD
  double friction = 0.5;                              ///< the tool's Coulomb coefficient
};

/// The static world the tool touches.
struct Environment {
  std::vector<ShapePart> parts;  ///< any shape type; may be empty (free motion)
  Vec3 gravity{0.0, 0.0, -9.80665};  ///< m/s^2, world frame
};

/// The operator's (haptic device's) pose of the OBJECT frame in the world over time. Between
/// knots the position is interpolated linearly and the orientation by slerp, so the operator
/// velocity is piecewise constant (the segment's).
struct OperatorTrajectory {
  VectorX times;             ///< (N,) s, strictly increasing, N >= 2
  Points positions;          ///< (N, 3) m, object-frame origin in the world
  Quaternions orientations;  ///< (N, 4) (w, x, y, z), unit within 1e-6; object-to-world
};

/// The 6-DOF virtual coupling between the operator's pose and the tool, applied as an external
/// force at the COM and an external torque every internal step (explicit, like a haptic loop):
///   f   = Kp (p_op - p) + Kd (v_op - v)                 (world; p = COM, p_op = operator's COM)
///   tau = R [Kr e + Dr (w_op - w)],  e = R^T log(R_op R^T)  (object-frame gains, axis-angle e)
/// Stability of this explicit coupling needs omega_n h < 2 per axis (omega_n = sqrt(Kp / m),
/// and likewise for each principal axis of Kr against the inertia); `for_tool` stays far inside.
struct Coupling {
  double linear_stiffness = 0.0;  ///< Kp, N/m
  double linear_damping = 0.0;    ///< Kd, N s/m
  Eigen::Matrix3d angular_stiffness = Eigen::Matrix3d::Zero();  ///< Kr, N m/rad (object axes)
  Eigen::Matrix3d angular_damping = Eigen::Matrix3d::Zero();    ///< Dr, N m s/rad (object axes)

  /// Gains that give the free tool the natural frequency `angular_frequency` (rad/s) and damping
  /// ratio `damping_ratio` about every axis, with the linear stiffness set independently
  /// (`linear_stiffness`, N/m: it is what turns a pressing depth into a force, F = Kp d):
  /// Kd = 2 zeta sqrt(Kp m), Kr = omega^2 I, Dr = 2 zeta omega I. Scaling the rotational gains by
  /// the inertia keeps a slender tool (a pencil's tiny axial inertia) as stable as a hammer.
  static Coupling for_tool(const ToolModel& tool, double linear_stiffness,
                           double angular_frequency = 60.0, double damping_ratio = 1.0);
};

struct RecorderOptions {
  double sample_rate = 100.0;    ///< Hz (paper: 100 Hz); the sample period must be a whole
                                 ///< number of internal steps
  double internal_step = 1e-3;   ///< s, Bullet's fixed step (1 kHz, a haptic loop's rate)
  int solver_iterations = 50;    ///< sequential-impulse iterations (Bullet's default is 10)
};

/// What the recorder measured, one row per sample. Sample k covers the window
/// (t_k - T, t_k] with T = 1 / sample_rate; wrenches are averages over the window's internal
/// steps (impulse / T: the momentum the environment exchanged, what a force sensor with an
/// anti-aliasing filter reports), each step's wrench taken in the object frame at that step.
struct DemonstrationRecord {
  VectorX times;             ///< (K,) s, t_k = t_0 + k T, k = 1..K
  /// (K, 6) N, N m: the contact wrench w_c of eq. 7, the environment on the tool; force = sum of
  /// the normal and friction impulses at every manifold point / h, torque = (p - COM) x f.
  Wrenches contact;
  /// (K, 6): the non-contact wrench w_n of eq. 7 as a DISTURBANCE (what the grasp must resist):
  /// [R^T m (g - a),  -(I alpha + omega x I omega)], object frame, about the COM, with a and
  /// omega, alpha the tool's COM acceleration (world) and body rates (object frame) over each
  /// internal step. Newton gives m a = f_grasp + f_c + m g, so the grasp must supply
  /// -(f_c + m g - m a): disturbance = w_c + w_n, the sign convention of DESIGN.md.
  Wrenches noncontact;
  /// (K, 6): the coupling (the "hand") wrench on the tool, object frame, about the COM. By
  /// Newton-Euler, coupling = -(contact + noncontact) up to the integrator's rotational terms:
  /// a consistency check of the recording.
  Wrenches coupling;
  Points positions;          ///< (K, 3) m, object-frame origin in the world at t_k
  Quaternions orientations;  ///< (K, 4) (w, x, y, z) object-to-world at t_k
  VectorX contact_points;    ///< (K,) mean number of contact points per internal step
  double internal_step = 0;  ///< s, as used
  double sample_rate = 0;    ///< Hz, as used
};

/// Runs one demonstration: the tool starts at the operator's first pose (at rest relative to it,
/// with the operator's initial velocity), the world is stepped from times(0) to times(N-1), and
/// every sample window is recorded. Deterministic: the same inputs give the same output bit for
/// bit (a fresh single-threaded Bullet world per call). `progress` (optional) counts internal
/// steps in `done` (of floor((t_end - t_0) sample_rate) * steps per sample); setting its `cancel`
/// stops the run with taskwrench::Cancelled.
/// Throws InvalidArgument naming the argument for: a tool without parts, mass <= 0, an inertia
/// that is not symmetric positive definite, non-finite values, non-unit quaternions, fewer than 2
/// knots, times not strictly increasing, negative gains, bad options, a plane or mesh in the tool.
DemonstrationRecord record_demonstration(const ToolModel& tool, const Environment& environment,
                                         const OperatorTrajectory& trajectory,
                                         const Coupling& coupling,
                                         const RecorderOptions& options = {},
                                         Progress* progress = nullptr);

}  // namespace taskwrench
