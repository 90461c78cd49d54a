// The demonstration recorder: one fresh Bullet world per call (deterministic), a compound convex
// tool coupled to the operator trajectory by an explicit 6-DOF spring-damper, and per-step
// bookkeeping of the contact impulses and the tool's momentum change (eq. 7).
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <taskwrench/demonstration.hpp>
#include <vector>

#include "bullet_eigen.hpp"
#include "bullet_shape.hpp"
#include "check.hpp"
#include "tolerances.hpp"

namespace taskwrench {
namespace {

using detail::fail;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

using detail::from_bt;
using detail::to_bt;
using detail::tol::kUnitQuaternion;

Quat quat_of(const Eigen::Vector4d& wxyz) { return {wxyz(0), wxyz(1), wxyz(2), wxyz(3)}; }

/// Rotation vector (axis * angle, |angle| <= pi) of q.
Vec3 log_map(Quat q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  // The small-angle limit of 2 atan2(s, w) / s.
  if (s < detail::tol::kSmallAngleQuaternion) return 2.0 * q.vec();
  return (2.0 * std::atan2(s, q.w()) / s) * q.vec();
}

void check_unit(const Eigen::Vector4d& q, const std::string& name) {
  if (!q.allFinite()) fail(name, ": expected a finite quaternion (w, x, y, z), got NaN or inf");
  const double n = q.norm();
  if (std::abs(n - 1.0) > kUnitQuaternion)
    fail(name, ": expected a unit quaternion (w, x, y, z), |q| - 1 within ", kUnitQuaternion,
         ", got |q| = ", n);
}

void check_nonnegative(double value, const char* name) {
  if (!(std::isfinite(value) && value >= 0.0)) fail(name, ": expected a finite value >= 0, got ",
                                                    value);
}

void check_spd(const Mat3& m, const char* name, bool allow_zero) {
  if (!m.allFinite()) fail(name, ": expected finite values, got NaN or inf");
  if ((m - m.transpose()).cwiseAbs().maxCoeff() >
      detail::tol::kSymmetricRelative * std::max(1e-30, m.cwiseAbs().maxCoeff()))
    fail(name, ": expected a symmetric 3x3 matrix, got an asymmetric one");
  const double lo = Eigen::SelfAdjointEigenSolver<Mat3>(m, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (allow_zero ? lo < 0.0 : lo <= 0.0)
    fail(name, ": expected a symmetric positive ", allow_zero ? "semi-" : "",
         "definite matrix, got smallest eigenvalue ", lo);
}

void check_part(const ShapePart& p, const std::string& name, bool tool) {
  if (!p.position.allFinite()) fail(name, ".position: expected finite values, got NaN or inf");
  check_unit(p.orientation, name + ".orientation");
  check_nonnegative(p.margin, (name + ".margin").c_str());
  check_shape(p.shape, name + ".shape");
  if (tool && !p.shape.convex())
    fail(name, ".shape: expected a convex shape for a tool part (a dynamic body must be convex), "
               "got a ", shape_type_name(p.shape.type));
  if (p.shape.type == ShapeType::ConvexHull && p.shape.points.rows() < 4)
    fail(name, ".shape.points: expected at least 4 hull vertices, got ", p.shape.points.rows());
  if (!tool) {
    check_nonnegative(p.friction, (name + ".friction").c_str());
    check_nonnegative(p.contact_stiffness, (name + ".contact_stiffness").c_str());
    check_nonnegative(p.contact_damping, (name + ".contact_damping").c_str());
  }
}

void check_inputs(const ToolModel& tool, const Environment& env, const OperatorTrajectory& traj,
                  const Coupling& c, const RecorderOptions& o) {
  if (tool.parts.empty()) fail("tool.parts: expected at least one convex part, got none");
  for (std::size_t i = 0; i < tool.parts.size(); ++i)
    check_part(tool.parts[i], "tool.parts[" + std::to_string(i) + "]", true);
  detail::require_positive(tool.mass, "tool.mass");
  if (!tool.center_of_mass.allFinite())
    fail("tool.center_of_mass: expected finite values, got NaN or inf");
  check_spd(tool.inertia, "tool.inertia", false);
  check_nonnegative(tool.friction, "tool.friction");
  for (std::size_t i = 0; i < env.parts.size(); ++i)
    check_part(env.parts[i], "environment.parts[" + std::to_string(i) + "]", false);
  if (!env.gravity.allFinite()) fail("environment.gravity: expected finite values, got NaN or inf");

  const Eigen::Index n = traj.times.size();
  if (n < 2) fail("trajectory.times: expected at least 2 knots, got ", n);
  if (traj.positions.rows() != n)
    fail("trajectory.positions: expected ", n, " rows (one per time), got ",
         traj.positions.rows());
  if (traj.orientations.rows() != n)
    fail("trajectory.orientations: expected ", n, " rows (one per time), got ",
         traj.orientations.rows());
  detail::require_finite(traj.times, "trajectory.times");
  detail::require_finite(traj.positions, "trajectory.positions");
  for (Eigen::Index i = 1; i < n; ++i)
    if (!(traj.times(i) > traj.times(i - 1)))
      fail("trajectory.times: expected strictly increasing times, got t[", i, "] = ",
           traj.times(i), " after t[", i - 1, "] = ", traj.times(i - 1));
  for (Eigen::Index i = 0; i < n; ++i)
    check_unit(traj.orientations.row(i).transpose(),
               "trajectory.orientations[" + std::to_string(i) + "]");

  check_nonnegative(c.linear_stiffness, "coupling.linear_stiffness");
  check_nonnegative(c.linear_damping, "coupling.linear_damping");
  check_spd(c.angular_stiffness, "coupling.angular_stiffness", true);
  check_spd(c.angular_damping, "coupling.angular_damping", true);

  detail::require_positive(o.sample_rate, "options.sample_rate");
  detail::require_positive(o.internal_step, "options.internal_step");
  const double ratio = 1.0 / (o.sample_rate * o.internal_step);
  if (std::abs(ratio - std::round(ratio)) > detail::tol::kWholeNumberRelative * ratio ||
      std::round(ratio) < 1)
    fail("options.internal_step: expected the sample period 1/sample_rate to be a whole number "
         "of internal steps, got ", ratio, " steps per sample");
  if (o.solver_iterations < 1)
    fail("options.solver_iterations: expected >= 1, got ", o.solver_iterations);
  if ((traj.times(n - 1) - traj.times(0)) * o.sample_rate < 1.0 - detail::tol::kSampleCountSlack)
    fail("trajectory.times: expected a span of at least one sample period (",
         1.0 / o.sample_rate, " s), got ", traj.times(n - 1) - traj.times(0), " s");
}

/// Bullet shape of a part (its placement in the owner's frame is returned separately). Keeps
/// every allocation in `owned` so the world can reference them until the call returns.
struct Owned {
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;
};

btCollisionShape* make_shape(const ShapePart& p, Owned& owned) {
  std::unique_ptr<btCollisionShape> shape;
  switch (p.shape.type) {
    case ShapeType::Plane:
      shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0);
      break;
    case ShapeType::TriangleMesh: {
      const Shape& m = p.shape;
      auto mesh = std::make_unique<btTriangleMesh>(true, false);
      for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
        Vec3 a = m.points.row(m.triangles(t, 0)).transpose();
        Vec3 b = m.points.row(m.triangles(t, 1)).transpose();
        Vec3 c = m.points.row(m.triangles(t, 2)).transpose();
        mesh->addTriangle(to_bt(a), to_bt(b), to_bt(c), false);
      }
      shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true, true);
      shape->setMargin(p.margin);
      owned.meshes.push_back(std::move(mesh));
      break;
    }
    default:
      // The margin pads hulls outward (keep it small against the tool's features), lies inside
      // boxes and cylinders, and is the radius itself of spheres and capsules.
      shape = detail::convex_bullet_shape(p.shape, p.margin);
      break;
  }
  owned.shapes.push_back(std::move(shape));
  return owned.shapes.back().get();
}

btTransform part_transform(const ShapePart& p) {
  return btTransform(to_bt(quat_of(p.orientation).normalized()), to_bt(p.position));
}

/// The operator's pose and (piecewise constant) velocity at time t, from the knots.
struct OperatorState {
  Vec3 position;   // object-frame origin, world
  Quat rotation;   // object-to-world
  Vec3 velocity;   // of the object-frame origin, world
  Vec3 omega;      // world
};

class Interpolator {
 public:
  explicit Interpolator(const OperatorTrajectory& t) : traj_(t) {}
  OperatorState at(double t) {
    const Eigen::Index last = traj_.times.size() - 1;
    while (segment_ + 1 < last && t >= traj_.times(segment_ + 1)) ++segment_;
    const Eigen::Index i = segment_;
    const double t0 = traj_.times(i), t1 = traj_.times(i + 1), dt = t1 - t0;
    const double s = std::clamp((t - t0) / dt, 0.0, 1.0);
    const Vec3 p0 = traj_.positions.row(i).transpose(), p1 = traj_.positions.row(i + 1).transpose();
    const Quat q0 = quat_of(traj_.orientations.row(i).transpose()).normalized();
    const Quat q1 = quat_of(traj_.orientations.row(i + 1).transpose()).normalized();
    OperatorState out;
    out.position = p0 + s * (p1 - p0);
    out.rotation = q0.slerp(s, q1).normalized();
    out.velocity = (p1 - p0) / dt;
    out.omega = log_map(q1 * q0.conjugate()) / dt;
    return out;
  }

 private:
  const OperatorTrajectory& traj_;
  Eigen::Index segment_ = 0;
};

}  // namespace

// ------------------------------------------------------------------------------ factories
ShapePart ShapePart::box(const Vec3& half_extents, const Vec3& position,
                         const Eigen::Vector4d& orientation) {
  ShapePart p;
  p.shape = Shape::box(half_extents);
  p.position = position;
  p.orientation = orientation;
  return p;
}

ShapePart ShapePart::sphere(double radius, const Vec3& position) {
  ShapePart p;
  p.shape = Shape::sphere(radius);
  p.position = position;
  return p;
}

ShapePart ShapePart::cylinder(double radius, double half_length, const Vec3& position,
                              const Eigen::Vector4d& orientation) {
  ShapePart p;
  p.shape = Shape::cylinder(radius, half_length);
  p.position = position;
  p.orientation = orientation;
  return p;
}

ShapePart ShapePart::convex_hull(const Eigen::Ref<const Points>& points) {
  ShapePart p;
  p.shape = Shape::convex_hull(points);
  return p;
}

ShapePart ShapePart::plane(const Vec3& normal, const Vec3& point) {
  const double n = normal.norm();
  if (!(std::isfinite(n) && n > 0)) fail("normal: expected a finite non-zero vector, got ",
                                         normal.transpose());
  ShapePart p;
  p.shape = Shape::plane();
  p.position = point;
  const Quat q = Quat::FromTwoVectors(Vec3::UnitZ(), normal / n);
  p.orientation = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  return p;
}

ShapePart ShapePart::triangle_mesh(const Eigen::Ref<const Points>& vertices,
                                   const Eigen::Ref<const TriangleIndices>& triangles) {
  ShapePart p;
  p.shape = Shape::triangle_mesh(vertices, triangles);
  return p;
}

Coupling Coupling::for_tool(const ToolModel& tool, double linear_stiffness,
                            double angular_frequency, double damping_ratio) {
  detail::require_positive(tool.mass, "tool.mass");
  check_spd(tool.inertia, "tool.inertia", false);
  check_nonnegative(linear_stiffness, "linear_stiffness");
  detail::require_positive(angular_frequency, "angular_frequency");
  check_nonnegative(damping_ratio, "damping_ratio");
  Coupling c;
  c.linear_stiffness = linear_stiffness;
  c.linear_damping = 2.0 * damping_ratio * std::sqrt(linear_stiffness * tool.mass);
  c.angular_stiffness = angular_frequency * angular_frequency * tool.inertia;
  c.angular_damping = 2.0 * damping_ratio * angular_frequency * tool.inertia;
  return c;
}

// ------------------------------------------------------------------------------ recorder
DemonstrationRecord record_demonstration(const ToolModel& tool, const Environment& environment,
                                         const OperatorTrajectory& trajectory,
                                         const Coupling& coupling, const RecorderOptions& options,
                                         Progress* progress) {
  check_inputs(tool, environment, trajectory, coupling, options);
  const double h = options.internal_step;
  const int substeps = static_cast<int>(std::lround(1.0 / (options.sample_rate * h)));
  const double t0 = trajectory.times(0), t_end = trajectory.times(trajectory.times.size() - 1);
  const Eigen::Index samples =
      static_cast<Eigen::Index>(std::floor((t_end - t0) * options.sample_rate +
                                           detail::tol::kSampleCountSlack));
  const std::size_t total_steps = static_cast<std::size_t>(samples) * substeps;
  if (progress) progress->done = 0;

  // Body frame B: the COM with the principal axes (what btRigidBody needs). V maps principal to
  // object axes, made right-handed so it is a rotation.
  Eigen::SelfAdjointEigenSolver<Mat3> eig_solver(tool.inertia);
  Mat3 V = eig_solver.eigenvectors();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  const Vec3 principal = eig_solver.eigenvalues();
  const Quat q_ob(V);  // B's axes in the object frame
  const Vec3 com = tool.center_of_mass;
  const btTransform object_in_body = btTransform(to_bt(q_ob), to_bt(com)).inverse();

  // A fresh world per call: nothing carries over between demonstrations (determinism).
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(to_bt(environment.gravity));
  btContactSolverInfo& info = world.getSolverInfo();
  info.m_numIterations = options.solver_iterations;
  // Two friction directions: otherwise Bullet solves friction along the sliding direction only
  // and the second lateral impulse (which we record) would stay zero.
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
  // Penetration recovery by split impulse at every depth, so the recorded (velocity) impulses
  // carry no Baumgarte correction: resting contact then reads the weight, not the weight plus a
  // position-error push.
  info.m_splitImpulse = 1;
  info.m_splitImpulsePenetrationThreshold = 1e30;

  Owned owned;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  for (const ShapePart& part : environment.parts) {
    btCollisionShape* shape = make_shape(part, owned);
    btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, shape);
    ci.m_startWorldTransform = part_transform(part);
    ci.m_friction = part.friction;
    ci.m_restitution = 0.0;
    auto body = std::make_unique<btRigidBody>(ci);
    if (part.contact_stiffness > 0.0)
      body->setContactStiffnessAndDamping(part.contact_stiffness, part.contact_damping);
    world.addRigidBody(body.get());
    bodies.push_back(std::move(body));
  }

  auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(tool.parts.size()));
  for (const ShapePart& part : tool.parts)
    compound->addChildShape(object_in_body * part_transform(part), make_shape(part, owned));
  btCompoundShape* compound_ptr = compound.get();
  owned.shapes.push_back(std::move(compound));

  Interpolator op(trajectory);
  const OperatorState start = op.at(t0);
  const btTransform body_from_object = object_in_body.inverse();  // B in the object frame
  auto body_pose_of = [&](const Vec3& p, const Quat& q) {
    return btTransform(to_bt(q), to_bt(p)) * body_from_object;
  };
  btRigidBody::btRigidBodyConstructionInfo ci(tool.mass, nullptr, compound_ptr, to_bt(principal));
  ci.m_startWorldTransform = body_pose_of(start.position, start.rotation);
  ci.m_friction = tool.friction;
  ci.m_restitution = 0.0;
  ci.m_linearDamping = 0.0;  // no hidden forces: the momentum balance of eq. 7 must close
  ci.m_angularDamping = 0.0;
  btRigidBody body(ci);
  body.setActivationState(DISABLE_DEACTIVATION);
  body.setSleepingThresholds(0.0, 0.0);
  const Mat3 R0 = start.rotation.toRotationMatrix();
  body.setLinearVelocity(to_bt(Vec3(start.velocity + start.omega.cross(R0 * com))));
  body.setAngularVelocity(to_bt(start.omega));
  world.addRigidBody(&body);

  const Mat3 I = tool.inertia;
  const Vec3 g = environment.gravity;
  const double m = tool.mass;

  DemonstrationRecord rec;
  rec.internal_step = h;
  rec.sample_rate = options.sample_rate;
  rec.times.resize(samples);
  rec.contact.setZero(samples, 6);
  rec.noncontact.setZero(samples, 6);
  rec.coupling.setZero(samples, 6);
  rec.positions.resize(samples, 3);
  rec.orientations.resize(samples, 4);
  rec.contact_points.setZero(samples);

  // Object-frame pose of the tool (origin and rotation) from Bullet's body transform.
  auto object_pose = [&](Vec3& p_com, Mat3& R) {
    const btTransform& T = body.getCenterOfMassTransform();
    R = from_bt(T.getBasis()) * V.transpose();
    p_com = from_bt(T.getOrigin());
  };

  std::size_t step = 0;
  for (Eigen::Index k = 0; k < samples; ++k) {
    Wrench w_contact = Wrench::Zero(), w_non = Wrench::Zero(), w_coupling = Wrench::Zero();
    double points = 0.0;
    for (int s = 0; s < substeps; ++s, ++step) {
      if (progress) {
        if (progress->cancel) throw Cancelled("record_demonstration: cancelled");
        progress->done = step;
      }
      const double t = t0 + static_cast<double>(step) * h;
      Vec3 p;
      Mat3 R;
      object_pose(p, R);
      const Vec3 v = from_bt(body.getLinearVelocity());
      const Vec3 omega = from_bt(body.getAngularVelocity());

      // The coupling, evaluated at the start of the step (explicit, like a haptic servo loop).
      const OperatorState o = op.at(t);
      const Mat3 R_op = o.rotation.toRotationMatrix();
      const Vec3 p_op = o.position + R_op * com;
      const Vec3 v_op = o.velocity + o.omega.cross(R_op * com);
      const Vec3 f_cp = coupling.linear_stiffness * (p_op - p) + coupling.linear_damping * (v_op - v);
      const Vec3 e = R.transpose() * log_map(Quat(R_op * R.transpose()));
      const Vec3 tau_cp_obj = coupling.angular_stiffness * e +
                              coupling.angular_damping * (R.transpose() * (o.omega - omega));
      body.applyCentralForce(to_bt(f_cp));
      body.applyTorque(to_bt(Vec3(R * tau_cp_obj)));

      world.stepSimulation(h, 0);  // maxSubSteps = 0: exactly one step of length h

      // Contact impulses of this step on the tool (positions and normals are the ones the solver
      // used: collision detection runs before the solve, at the start-of-step pose).
      Vec3 f_c = Vec3::Zero(), tau_c = Vec3::Zero();
      const int manifolds = dispatcher.getNumManifolds();
      for (int i = 0; i < manifolds; ++i) {
        const btPersistentManifold* mf = dispatcher.getManifoldByIndexInternal(i);
        const bool tool_is_a = mf->getBody0() == &body;
        if (!tool_is_a && mf->getBody1() != &body) continue;
        const double sign = tool_is_a ? 1.0 : -1.0;  // impulses act on A along +normalWorldOnB
        for (int j = 0; j < mf->getNumContacts(); ++j) {
          const btManifoldPoint& pt = mf->getContactPoint(j);
          if (pt.getDistance() > mf->getContactProcessingThreshold()) continue;
          const Vec3 impulse = sign * (from_bt(pt.m_normalWorldOnB) * pt.m_appliedImpulse +
                                       from_bt(pt.m_lateralFrictionDir1) * pt.m_appliedImpulseLateral1 +
                                       from_bt(pt.m_lateralFrictionDir2) * pt.m_appliedImpulseLateral2);
          const Vec3 where = from_bt(tool_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
          const Vec3 f = impulse / h;
          f_c += f;
          tau_c += (where - p).cross(f);
          if (pt.m_appliedImpulse != 0.0) points += 1.0;
        }
      }

      // Momentum change over the step -> the d'Alembert (inertial) part of w_n.
      Vec3 p1;
      Mat3 R1;
      object_pose(p1, R1);
      const Vec3 v1 = from_bt(body.getLinearVelocity());
      const Vec3 omega1 = from_bt(body.getAngularVelocity());
      const Vec3 a = (v1 - v) / h;
      const Vec3 w_b0 = R.transpose() * omega, w_b1 = R1.transpose() * omega1;
      const Vec3 alpha = (w_b1 - w_b0) / h;

      const Mat3 Rt = R.transpose();
      w_contact.head<3>() += Rt * f_c;
      w_contact.tail<3>() += Rt * tau_c;
      w_non.head<3>() += m * (Rt * (g - a));
      w_non.tail<3>() -= I * alpha + w_b0.cross(I * w_b0);
      w_coupling.head<3>() += Rt * f_cp;
      w_coupling.tail<3>() += tau_cp_obj;
    }
    const double inv = 1.0 / substeps;
    rec.contact.row(k) = (w_contact * inv).transpose();
    rec.noncontact.row(k) = (w_non * inv).transpose();
    rec.coupling.row(k) = (w_coupling * inv).transpose();
    rec.contact_points(k) = points * inv;
    rec.times(k) = t0 + static_cast<double>(k + 1) / options.sample_rate;
    Vec3 p;
    Mat3 R;
    object_pose(p, R);
    rec.positions.row(k) = (p - R * com).transpose();
    Quat q(R);
    q.normalize();
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    rec.orientations.row(k) << q.w(), q.x(), q.y(), q.z();
  }
  if (progress) progress->done = total_steps;

  world.removeRigidBody(&body);
  for (auto& b : bodies) world.removeRigidBody(b.get());
  return rec;
}

}  // namespace taskwrench
