// Simulated grasp execution: one fresh btMultiBodyDynamicsWorld per run holding the hand (a
// fixed-base btMultiBody with torque-limited joint motors) and the object (a convex-hull rigid
// body), stepped at a fixed rate through closing, holding and the disturbance sequence.
#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <taskwrench/errors.hpp>
#include <taskwrench/execution.hpp>
#include <tuple>
#include <utility>
#include <vector>

#include "bullet_eigen.hpp"
#include "bullet_shape.hpp"
#include "check.hpp"
#include "parallel.hpp"
#include "seeded_rng.hpp"
#include "tolerances.hpp"

namespace taskwrench {
namespace {

using detail::fail;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Iso = Eigen::Isometry3d;

using detail::from_bt;
using detail::to_bt;
using detail::convex_bullet_shape;
using detail::to_bt_through_quaternion;

Mat3 exp_map(const Vec3& w) {
  const double a = w.norm();
  if (a < detail::tol::kSmallAngle) return Mat3::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

// --------------------------------------------------------------------------- checks
void check_request(const ExecutionRequest& r) {
  if (!r.gravity.allFinite()) fail("request.gravity: expected finite values, got NaN or inf");
  detail::require_positive(r.sample_rate, "request.sample_rate");
  detail::require_positive(r.internal_step, "request.internal_step");
  if (r.internal_step * r.sample_rate > 1.0 + detail::tol::kRateProductSlack)
    fail("request.internal_step: expected at most one sample period (", 1.0 / r.sample_rate,
         " s), got ", r.internal_step);
  if (r.solver_iterations < 1)
    fail("request.solver_iterations: expected >= 1, got ", r.solver_iterations);
  detail::require_positive(r.friction, "request.friction");
  detail::require_positive(r.fingertip_force, "request.fingertip_force");
  detail::require_positive(r.closing_speed, "request.closing_speed");
  auto nonneg = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0.0)) fail(name, ": expected a finite value >= 0, got ", v);
  };
  nonneg(r.preopen, "request.preopen");
  nonneg(r.close_time, "request.close_time");
  if (!(std::isfinite(r.max_close_time) && r.max_close_time >= r.close_time))
    fail("request.max_close_time: expected a finite value >= close_time (", r.close_time, " s), got ",
         r.max_close_time);
  detail::require_positive(r.settle_time, "request.settle_time");
  detail::require_positive(r.slip_distance, "request.slip_distance");
  detail::require_positive(r.slip_angle, "request.slip_angle");
  nonneg(r.object_density, "request.object_density");
  detail::require_positive(r.link_density, "request.link_density");
  nonneg(r.object_margin, "request.object_margin");
  if (!(std::isfinite(r.closing_damping) && r.closing_damping >= 0.0 && r.closing_damping <= 1.0))
    fail("request.closing_damping: expected a value in [0, 1], got ", r.closing_damping);
}

void check_grasp(const HandModel& hand, const ExecutionGrasp& g, const std::string& name) {
  const auto n = static_cast<Eigen::Index>(hand.joints.size());
  if (g.joints.size() != n)
    fail(name, ".joints: expected ", n, " values (every joint of hand '", hand.name,
         "', in HandModel::joints order), got ", g.joints.size());
  detail::require_finite(g.joints, (name + ".joints").c_str());
  const Eigen::Matrix4d m = g.wrist.matrix();
  if (!m.allFinite()) fail(name, ".wrist: expected a finite 4x4 pose, got NaN or inf");
  const Mat3 R = g.wrist.rotation();
  const double err = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (err > detail::tol::kRigidRotation || R.determinant() < 0)
    fail(name, ".wrist: expected a rigid transform (orthonormal rotation, det +1), got "
               "|R^T R - I| = ", err, ", det = ", R.determinant());
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > detail::tol::kHomogeneousRow)
    fail(name, ".wrist: expected a last row of (0, 0, 0, 1), got ", m.row(3));
}

void check_disturbances(const Eigen::Ref<const Wrenches>& w) {
  if (w.rows() < 1) fail("disturbances: expected at least one (6,) wrench sample, got 0 rows");
  detail::require_finite(w, "disturbances");
}

void check_perturbation(const Perturbation& p) {
  if (!p.translation.allFinite())
    fail("perturbation.translation: expected finite values, got NaN or inf");
  if (!p.rotation.allFinite())
    fail("perturbation.rotation: expected finite values, got NaN or inf");
  detail::require_positive(p.friction_scale, "perturbation.friction_scale");
}

// --------------------------------------------------------------------------- the hand
// How fast each joint closes relative to the others: the fingers' closing rates for actuated
// joints, multiplier x the leader's rate for mimic joints (the Barrett distal closes at 1/3 of the
// proximal, as the coupling says, until the proximal stalls and it goes on alone: the clutch).
// 0 for joints that only hold (the spread) and fixed joints.
std::vector<double> closing_rates(const HandModel& hand) {
  VectorX rate = VectorX::Zero(hand.n_dofs());
  for (const Finger& f : hand.fingers)
    if (f.closing.size() == rate.size()) rate += f.closing;
  std::vector<double> out(hand.joints.size(), 0.0);
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    const Joint& jt = hand.joints[j];
    if (jt.type == JointType::Fixed) continue;
    if (jt.dof >= 0) {
      out[j] = rate[jt.dof];
    } else if (jt.mimic_joint >= 0) {
      const Joint& leader = hand.joints[static_cast<std::size_t>(jt.mimic_joint)];
      if (leader.dof >= 0) out[j] = jt.multiplier * rate[leader.dof];
    }
  }
  return out;
}

// A moving body of the multibody: one non-fixed joint's child link plus every link hanging off it
// by fixed joints. Index -1 is the base (the root link and its fixed children).
struct BodyShape {
  const Shape* shape;
  Iso pose;  // in the body's LINK frame
};
struct BodyPlan {
  int joint = -1;        // the hand joint this body moves on (-1 for the base)
  int parent = -1;       // parent body (-1 = base)
  Iso joint_in_parent = Iso::Identity();  // joint frame (child link frame at q = 0) in parent link
  std::vector<BodyShape> shapes;
  Vec3 com = Vec3::Zero();      // in the body's link frame
  double mass = 0.0;
  Vec3 inertia = Vec3::Zero();  // diagonal, about com, link axes
};

struct HandPlan {
  BodyPlan base;
  std::vector<BodyPlan> bodies;
  std::vector<int> body_of_link;  // -1 = base
  std::vector<Iso> link_in_body;
};

HandPlan plan_hand(const HandModel& hand, double density) {
  HandPlan plan;
  const std::size_t n = hand.links.size();
  plan.body_of_link.assign(n, -1);
  plan.link_in_body.assign(n, Iso::Identity());
  std::vector<bool> done(n, false);
  done[static_cast<std::size_t>(hand.root_link)] = true;
  // Links are stored parents first, so one pass in order sees every parent before its child.
  for (std::size_t l = 0; l < n; ++l) {
    if (static_cast<int>(l) == hand.root_link) continue;
    const int j = hand.links[l].parent_joint;
    if (j < 0) fail("hand: link '", hand.links[l].name, "' has no parent joint and is not the root");
    const Joint& jt = hand.joints[static_cast<std::size_t>(j)];
    const auto p = static_cast<std::size_t>(jt.parent_link);
    if (!done[p]) fail("hand: link '", hand.links[l].name, "' comes before its parent");
    if (jt.type == JointType::Fixed) {
      plan.body_of_link[l] = plan.body_of_link[p];
      plan.link_in_body[l] = plan.link_in_body[p] * jt.origin;
    } else {
      BodyPlan b;
      b.joint = j;
      b.parent = plan.body_of_link[p];
      b.joint_in_parent = plan.link_in_body[p] * jt.origin;
      plan.body_of_link[l] = static_cast<int>(plan.bodies.size());
      plan.bodies.push_back(b);
    }
    done[l] = true;
  }
  auto body = [&](int k) -> BodyPlan& { return k < 0 ? plan.base : plan.bodies[static_cast<std::size_t>(k)]; };
  for (std::size_t l = 0; l < n; ++l)
    for (const LinkCollision& c : hand.links[l].collisions)
      body(plan.body_of_link[l]).shapes.push_back({&c.shape, plan.link_in_body[l] * c.origin});

  // Mass properties from the shapes: each a solid of its own volume, spread over its bounding box
  // in the link frame (a diagonal inertia is what Bullet's Featherstone links take).
  auto mass_props = [&](BodyPlan& b) {
    struct Piece { double m; Vec3 centre, extent; };
    std::vector<Piece> pieces;
    for (const BodyShape& s : b.shapes) {
      Points local;
      double volume = 0.0;
      const ShapeType type = s.shape->type;
      const Vec3& h = s.shape->half_sizes;
      switch (type) {
        case ShapeType::Box:
          volume = (2.0 * h).prod();
          local = Points(2, 3);
          local.row(0) = -h.transpose();
          local.row(1) = h.transpose();
          break;
        case ShapeType::Cylinder:
          volume = M_PI * h.x() * h.x() * (2.0 * h.y());
          local = Points(2, 3);
          local.row(0) << -h.x(), -h.x(), -h.y();
          local.row(1) << h.x(), h.x(), h.y();
          break;
        case ShapeType::Sphere:
          volume = 4.0 / 3.0 * M_PI * std::pow(h.x(), 3);
          local = Points(2, 3);
          local.row(0) = -h.x() * Eigen::RowVector3d::Ones();
          local.row(1) = h.x() * Eigen::RowVector3d::Ones();
          break;
        case ShapeType::Capsule: {
          const double r = h.x(), half = h.y();
          volume = M_PI * r * r * (2.0 * half) + 4.0 / 3.0 * M_PI * r * r * r;
          local = Points(2, 3);
          local.row(0) << -r, -r, -(half + r);
          local.row(1) << r, r, half + r;
          break;
        }
        case ShapeType::ConvexHull:
          local = s.shape->points;
          break;
        case ShapeType::Plane:
        case ShapeType::TriangleMesh:
          break;  // refused by build_hand: a hand's shapes are convex
      }
      if (local.rows() == 0) continue;
      Vec3 lo = local.colwise().minCoeff().transpose(), hi = local.colwise().maxCoeff().transpose();
      if (type == ShapeType::ConvexHull) volume = 0.5 * (hi - lo).prod();  // hull ~ half its box
      // The box's corners in the body's link frame.
      Vec3 blo = Vec3::Constant(1e30), bhi = Vec3::Constant(-1e30);
      for (int c = 0; c < 8; ++c) {
        const Vec3 corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
        const Vec3 w = s.pose * corner;
        blo = blo.cwiseMin(w);
        bhi = bhi.cwiseMax(w);
      }
      pieces.push_back({density * volume, 0.5 * (blo + bhi), bhi - blo});
    }
    double m = 0.0;
    Vec3 c = Vec3::Zero();
    for (const Piece& p : pieces) {
      m += p.m;
      c += p.m * p.centre;
    }
    // A link without geometry still needs a finite mass for the Featherstone solve.
    constexpr double kMinMass = 0.005, kMinInertia = 1e-7;
    if (m <= 0.0) {
      b.mass = kMinMass;
      b.com = Vec3::Zero();
      b.inertia = Vec3::Constant(kMinInertia);
      return;
    }
    c /= m;
    Vec3 I = Vec3::Zero();
    for (const Piece& p : pieces) {
      const Vec3 e = p.extent, d = p.centre - c;
      I.x() += p.m * (e.y() * e.y() + e.z() * e.z()) / 12.0 + p.m * (d.y() * d.y() + d.z() * d.z());
      I.y() += p.m * (e.x() * e.x() + e.z() * e.z()) / 12.0 + p.m * (d.x() * d.x() + d.z() * d.z());
      I.z() += p.m * (e.x() * e.x() + e.y() * e.y()) / 12.0 + p.m * (d.x() * d.x() + d.y() * d.y());
    }
    b.mass = std::max(m, kMinMass);
    b.com = c;
    b.inertia = I.cwiseMax(Vec3::Constant(kMinInertia));
  };
  mass_props(plan.base);
  for (BodyPlan& b : plan.bodies) mass_props(b);
  plan.base.com = Vec3::Zero();  // the base is fixed: its frame stays the root link frame
  return plan;
}

// --------------------------------------------------------------------------- one world
// Everything Bullet for one run; the destructor takes it apart in the order Bullet needs.
struct World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btMultiBody> hand;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  std::unique_ptr<btRigidBody> object;
  bool object_in_world = false;

  ~World() {
    for (auto& c : motors) world.removeMultiBodyConstraint(c.get());
    for (auto& c : limits) world.removeMultiBodyConstraint(c.get());
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    if (hand) world.removeMultiBody(hand.get());
    if (object && object_in_world) world.removeRigidBody(object.get());
  }
};

btCollisionShape* hand_shape(World& w, const BodyPlan& b) {
  auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(b.shapes.size()));
  // The collider's frame is the body's COM frame: the link frame shifted by com.
  const Iso com_from_link = Iso(Eigen::Translation3d(-b.com));
  for (const BodyShape& s : b.shapes) {
    const Vec3& h = s.shape->half_sizes;
    // Boxes and cylinders keep the margin inside their size, so they are exactly their size;
    // hulls grow by it: keep it small.
    const double margin = s.shape->type == ShapeType::Box ? std::min(1e-3, 0.5 * h.minCoeff())
                          : s.shape->type == ShapeType::Cylinder
                              ? std::min({1e-3, 0.25 * h.x(), 0.25 * h.y()})
                              : 2e-4;
    std::unique_ptr<btCollisionShape> child = convex_bullet_shape(*s.shape, margin);
    compound->addChildShape(to_bt_through_quaternion(Iso(com_from_link * s.pose)), child.get());
    w.shapes.push_back(std::move(child));
  }
  btCollisionShape* out = compound.get();
  w.shapes.push_back(std::move(compound));
  return out;
}

double lever_of(const HandModel& hand, int joint, const std::vector<Iso>& poses0) {
  const Joint& jt = hand.joints[static_cast<std::size_t>(joint)];
  const Iso& child = poses0[static_cast<std::size_t>(jt.child_link)];
  const Vec3 p = child.translation(), a = (child.linear() * jt.axis).normalized();
  double lever = 0.0;
  for (const Finger& f : hand.fingers) {
    if (std::find(f.links.begin(), f.links.end(), jt.child_link) == f.links.end()) continue;
    const Vec3 d = poses0[static_cast<std::size_t>(f.tip_link)].translation() - p;
    lever = std::max(lever, (d - d.dot(a) * a).norm());
  }
  return lever;
}

// A point uniform in the unit ball (rejection sampling from the cube).
Vec3 in_unit_ball(detail::SplitMix64& rng) {
  for (;;) {
    const Vec3 v(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
    if (v.squaredNorm() <= 1.0) return v;
  }
}

// A direction uniform on the unit sphere: a ball point pushed out, rejecting points so near the
// centre that their direction would be rounding.
Vec3 on_unit_sphere(detail::SplitMix64& rng) {
  constexpr double kMinRadius = 1e-3;
  for (;;) {
    const Vec3 v = in_unit_ball(rng);
    const double n = v.norm();
    if (n > kMinRadius) return v / n;
  }
}

// --------------------------------------------------------------------------- scene builders
// A world with the request's gravity and a deterministic solver.
void configure_world(World& w, const ExecutionRequest& request) {
  w.world.setGravity(to_bt(request.gravity));
  btContactSolverInfo& info = w.world.getSolverInfo();
  info.m_numIterations = request.solver_iterations;
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;  // determinism
}

// The hand in the world, per body of its multibody (index k): the grasp value, the start value
// (preopened) and the range of its limit constraint.
struct HandRig {
  HandPlan plan;
  std::vector<double> rate;  // closing rate per hand joint (closing_rates)
  int n_bodies = 0;
  std::vector<double> q0, q_start;
  std::vector<double> range_lo, range_hi;
  btMultiBody* mb = nullptr;
};

// The hand's fixed-base multibody at the wrist, fingers preopened, with its colliders.
HandRig build_hand(World& w, const HandModel& hand, const ExecutionGrasp& grasp,
                   const ExecutionRequest& request) {
  HandRig rig;
  rig.plan = plan_hand(hand, request.link_density);
  rig.rate = closing_rates(hand);
  const HandPlan& plan = rig.plan;
  const std::vector<double>& rate = rig.rate;
  const int n_bodies = static_cast<int>(plan.bodies.size());
  rig.n_bodies = n_bodies;
  w.hand = std::make_unique<btMultiBody>(n_bodies, std::max(plan.base.mass, 0.1),
                                         to_bt(plan.base.inertia.cwiseMax(Vec3::Constant(1e-4))),
                                         /*fixedBase=*/true, /*canSleep=*/false);
  btMultiBody& mb = *w.hand;
  rig.mb = &mb;
  // World = the object's nominal frame.
  mb.setBaseWorldTransform(to_bt_through_quaternion(grasp.wrist));
  std::vector<double>& q0 = rig.q0;
  std::vector<double>& q_start = rig.q_start;
  q0.assign(static_cast<std::size_t>(n_bodies), 0.0);
  q_start.assign(q0.size(), 0.0);
  for (int k = 0; k < n_bodies; ++k) {
    const BodyPlan& b = plan.bodies[static_cast<std::size_t>(k)];
    const Joint& jt = hand.joints[static_cast<std::size_t>(b.joint)];
    const Vec3 parent_com = b.parent < 0 ? Vec3::Zero() : plan.bodies[static_cast<std::size_t>(b.parent)].com;
    const Quat rot_parent_to_this(Mat3(b.joint_in_parent.linear().transpose()));
    const Vec3 pivot = Vec3(b.joint_in_parent.translation()) - parent_com;
    if (jt.type == JointType::Prismatic)
      mb.setupPrismatic(k, b.mass, to_bt(b.inertia), b.parent, to_bt(rot_parent_to_this), to_bt(jt.axis),
                        to_bt(pivot), to_bt(b.com), true);
    else
      mb.setupRevolute(k, b.mass, to_bt(b.inertia), b.parent, to_bt(rot_parent_to_this), to_bt(jt.axis),
                       to_bt(pivot), to_bt(b.com), true);
    const double q = grasp.joints[b.joint];
    q0[static_cast<std::size_t>(k)] = q;
    double start = q - request.preopen * rate[static_cast<std::size_t>(b.joint)];
    if (std::isfinite(jt.lower) && std::isfinite(jt.upper))
      start = std::clamp(start, std::min(jt.lower, q), std::max(jt.upper, q));
    q_start[static_cast<std::size_t>(k)] = start;
  }
  mb.finalizeMultiDof();
  for (int k = 0; k < n_bodies; ++k) mb.setJointPos(k, q_start[static_cast<std::size_t>(k)]);
  mb.setHasSelfCollision(false);
  mb.setCanSleep(false);
  w.world.addMultiBody(&mb);

  auto add_collider = [&](int k, const BodyPlan& b) {
    if (b.shapes.empty()) return;
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, k);
    col->setCollisionShape(hand_shape(w, b));
    col->setFriction(1.0);  // Bullet multiplies the two bodies' coefficients: the object's is mu
    col->setRestitution(0.0);
    if (k < 0) {
      // The fixed palm only needs to meet moving bodies.
      w.world.addCollisionObject(col.get(), btBroadphaseProxy::StaticFilter,
                                 btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
      mb.setBaseCollider(col.get());
    } else {
      w.world.addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter,
                                 btBroadphaseProxy::AllFilter);
      mb.getLink(k).m_collider = col.get();
    }
    w.colliders.push_back(std::move(col));
  };
  add_collider(-1, plan.base);
  for (int k = 0; k < n_bodies; ++k) add_collider(k, plan.bodies[static_cast<std::size_t>(k)]);
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  mb.forwardKinematics(scratch_q, scratch_m);
  mb.updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  return rig;
}

// One torque-capped velocity motor and one limit constraint per moving joint.
void build_motors(World& w, const HandModel& hand, HandRig& rig, const VectorX& torque_limits,
                  double h) {
  btMultiBody& mb = *rig.mb;
  rig.range_lo.assign(rig.q0.size(), 0.0);
  rig.range_hi.assign(rig.q0.size(), 0.0);
  for (int k = 0; k < rig.n_bodies; ++k) {
    const BodyPlan& b = rig.plan.bodies[static_cast<std::size_t>(k)];
    const Joint& jt = hand.joints[static_cast<std::size_t>(b.joint)];
    const double limit = torque_limits[b.joint];
    auto motor = std::make_unique<btMultiBodyJointMotor>(&mb, k, 0.0, limit * h);
    w.world.addMultiBodyConstraint(motor.get());
    w.motors.push_back(std::move(motor));
    // Every joint gets a limit constraint: its URDF range, which the worm-gear ratchet of the
    // drive narrows as the finger closes (an unbounded joint gets a range no step can cross).
    const bool bounded = jt.type != JointType::Continuous && std::isfinite(jt.lower) &&
                         std::isfinite(jt.upper);
    const double lo = bounded ? std::min(jt.lower, rig.q_start[static_cast<std::size_t>(k)]) : -1e6;
    const double hi = bounded ? std::max(jt.upper, rig.q_start[static_cast<std::size_t>(k)]) : 1e6;
    rig.range_lo[static_cast<std::size_t>(k)] = lo;
    rig.range_hi[static_cast<std::size_t>(k)] = hi;
    auto lim = std::make_unique<btMultiBodyJointLimitConstraint>(&mb, k, lo, hi);
    w.world.addMultiBodyConstraint(lim.get());
    w.limits.push_back(std::move(lim));
  }
}

// The object in the world: body frame B = COM with principal axes (V: principal -> object axes).
struct ObjectRig {
  double mass = 0.0;
  Mat3 V = Mat3::Identity();
  Vec3 principal = Vec3::Zero();  // principal moments of inertia (kg m^2)
  btRigidBody* body = nullptr;
};

// The object's convex hull at its perturbed pose, created static (mass 0) so that it can be
// placed out of the palm; the closing phase makes it dynamic unless
// request.hold_object_while_closing.
ObjectRig build_object(World& w, const PlanningObject& object, const ExecutionRequest& request,
                       const Perturbation& perturbation, double friction) {
  ObjectRig rig;
  const double mass = request.object_density > 0
                          ? request.object_density * object.mass.volume
                          : object.mass.mass;
  rig.mass = mass;
  const Mat3 inertia = object.mass.inertia * (mass / object.mass.mass);
  Eigen::SelfAdjointEigenSolver<Mat3> es(inertia);
  Mat3 V = es.eigenvectors();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  rig.V = V;
  rig.principal = es.eigenvalues().cwiseMax(Vec3::Constant(1e-12));
  const Vec3 com = object.mass.center_of_mass;
  auto hull = std::make_unique<btConvexHullShape>();
  for (Eigen::Index i = 0; i < object.mesh.vertices.rows(); ++i)
    hull->addPoint(to_bt(Vec3(V.transpose() * (object.mesh.vertices.row(i).transpose() - com))), false);
  hull->optimizeConvexHull();  // keep only the hull's vertices: GJK support cost per vertex
  hull->recalcLocalAabb();
  hull->setMargin(request.object_margin);
  btCollisionShape* object_shape = hull.get();
  w.shapes.push_back(std::move(hull));

  const Mat3 R_pert = exp_map(perturbation.rotation);
  btTransform body_start(to_bt(Quat(Mat3(R_pert * V)).normalized()), to_bt(Vec3(com + perturbation.translation)));
  btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, object_shape, btVector3(0, 0, 0));
  ci.m_startWorldTransform = body_start;
  ci.m_friction = friction;
  ci.m_restitution = 0.0;
  ci.m_linearDamping = 0.0;
  ci.m_angularDamping = 0.0;
  w.object = std::make_unique<btRigidBody>(ci);
  rig.body = w.object.get();
  w.world.addRigidBody(rig.body);
  w.object_in_world = true;
  return rig;
}

// The planner accepts contacts a little inside the surfaces (depths up to ~0.6 mm) and Bullet's
// margins add the object's and the palm's on top. The fingers close on the object and push
// themselves clear of it, but the palm is fixed and the object is static while closing (a
// static pair gets no contact), so a palm overlap survived into phase 2, where the solver
// removed it in one step at ERP velocity (~1 m/s): the object was kicked into the ratcheted
// fingers, wedged and spun out of the 10 degree threshold before any disturbance. The object is
// rigid and cannot sit inside the palm: start it where it touches the palm instead.
void clear_of_palm(World& w, btRigidBody& body) {
  btCollisionObject* palm = w.hand->getBaseCollider();
  if (!palm) return;
  struct Deepest : btCollisionWorld::ContactResultCallback {
    const btCollisionObject* object = nullptr;
    double depth = 0.0;
    btVector3 normal{0, 0, 0};  // the way the object must move to get out
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      const double d = -cp.getDistance();
      if (d > depth) {
        depth = d;
        normal = a->getCollisionObject() == object ? cp.m_normalWorldOnB : -cp.m_normalWorldOnB;
      }
      return 0;
    }
  };
  // A few passes: one shift along the deepest contact's normal can leave a shallower one.
  for (int pass = 0; pass < 8; ++pass) {
    Deepest deepest;
    deepest.object = &body;
    w.world.contactPairTest(&body, palm, deepest);
    if (deepest.depth < detail::tol::kPalmClear) break;
    btTransform T = body.getWorldTransform();
    T.setOrigin(T.getOrigin() + deepest.depth * deepest.normal);
    body.setWorldTransform(T);
    body.setCenterOfMassTransform(T);
  }
}

// --------------------------------------------------------------------------- the run
// A closing joint has stalled when it moved less than this fraction of its free closing speed
// times kStallTime over the last kStallTime (s); the fingers have, when every closing joint has.
constexpr double kStallFraction = 0.02;
constexpr double kStallTime = 0.02;

// One execution in a built world: the drive of the fingers, the stepping and the object's pose.
class Run {
 public:
  Run(World& w, HandRig& hand, const ObjectRig& object, const ExecutionRequest& request,
      Progress* progress)
      : w_(w), hand_(hand), object_(object), body_(*object.body), request_(request),
        progress_(progress), h_(request.internal_step), most_closed_(hand.q_start) {}

  // The object becomes a dynamic body of its own mass and inertia, at rest.
  void make_dynamic() {
    w_.world.removeRigidBody(&body_);
    body_.setCollisionFlags(body_.getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT);
    body_.setMassProps(object_.mass, to_bt(object_.principal));
    body_.updateInertiaTensor();
    body_.setLinearVelocity(btVector3(0, 0, 0));
    body_.setAngularVelocity(btVector3(0, 0, 0));
    body_.setActivationState(DISABLE_DEACTIVATION);
    body_.setSleepingThresholds(0.0, 0.0);
    w_.world.addRigidBody(&body_);  // a dynamic body gets the world's gravity here
  }

  btRigidBody& body() { return body_; }
  double h() const { return h_; }

  // Every closing joint's value (0 for the others), to tell whether the fingers still move.
  std::vector<double> closing_values() const {
    const btMultiBody& mb = *hand_.mb;
    std::vector<double> q(static_cast<std::size_t>(hand_.n_bodies), 0.0);
    for (int k = 0; k < hand_.n_bodies; ++k) {
      const double r = hand_.rate[static_cast<std::size_t>(hand_.plan.bodies[static_cast<std::size_t>(k)].joint)];
      if (r != 0.0) q[static_cast<std::size_t>(k)] = mb.getJointPos(k);
    }
    return q;
  }

  // Whether every closing joint moved less than kStallFraction of its free closing speed times
  // `dt` since it had the values `before` (closing_values() `dt` seconds ago).
  bool fingers_stalled(const std::vector<double>& before, double dt) const {
    const std::vector<double> now = closing_values();
    for (int k = 0; k < hand_.n_bodies; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const double r = hand_.rate[static_cast<std::size_t>(hand_.plan.bodies[kk].joint)];
      if (std::abs(now[kk] - before[kk]) > kStallFraction * std::abs(r) * request_.closing_speed * dt)
        return false;
    }
    return true;
  }

  // The object's COM and axes in the world.
  void pose(Vec3& p, Mat3& R) const {
    const btTransform& T = body_.getCenterOfMassTransform();
    p = from_bt(T.getOrigin());
    R = from_bt(T.getBasis()) * object_.V.transpose();  // object axes in the world
  }

  // One step of length h, the drive first; throws Cancelled when asked to stop.
  void step() {
    if (progress_ && progress_->cancel.load(std::memory_order_relaxed))
      throw Cancelled("execute_grasp: cancelled");
    drive();
    w_.world.stepSimulation(h_, 0);  // maxSubSteps = 0: exactly one step of length h
  }

 private:
  // The drive. Closing joints: a velocity motor toward "closed further" whose impulse is capped
  // at torque_limit * h, so a stalled finger squeezes with exactly its torque limit.
  // Non-backdrivable (default, the Barrett's worm gears): a ratchet keeps every closing joint
  // from reopening past the most closed value it reached (the limit constraint's open-side bound
  // follows it), and holding joints (the spread) are locked at the grasp value. Backdrivable: the
  // same motors also resist opening with at most the torque limit, and holding joints are held
  // by a proportional velocity servo under the same cap.
  void drive() {
    btMultiBody& mb = *hand_.mb;
    for (int k = 0; k < hand_.n_bodies; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const int j = hand_.plan.bodies[kk].joint;
      const double r = hand_.rate[static_cast<std::size_t>(j)];
      const double q = mb.getJointPos(k);
      double v;
      if (r != 0.0) {
        v = r * request_.closing_speed;
        if (!request_.backdrivable) {
          most_closed_[kk] = r > 0 ? std::max(most_closed_[kk], q) : std::min(most_closed_[kk], q);
          if (r > 0)
            w_.limits[kk]->setLowerBound(std::min(most_closed_[kk], hand_.range_hi[kk]));
          else
            w_.limits[kk]->setUpperBound(std::max(most_closed_[kk], hand_.range_lo[kk]));
        }
      } else if (!request_.backdrivable) {
        v = 0.0;
        w_.limits[kk]->setLowerBound(hand_.q0[kk]);
        w_.limits[kk]->setUpperBound(hand_.q0[kk]);
      } else {
        // Hold the grasp value: a proportional velocity servo (bandwidth 50 rad/s).
        v = std::clamp(50.0 * (hand_.q0[kk] - q), -request_.closing_speed, request_.closing_speed);
      }
      w_.motors[kk]->setVelocityTarget(v, 1.0);
    }
  }

  World& w_;
  HandRig& hand_;
  const ObjectRig& object_;
  btRigidBody& body_;
  const ExecutionRequest& request_;
  Progress* progress_;
  double h_;
  std::vector<double> most_closed_;
};

// Distance (m) and angle (rad) from the reference pose.
std::pair<double, double> slip(const Vec3& p, const Mat3& R, const Vec3& p_ref, const Mat3& R_ref) {
  return std::pair<double, double>((p - p_ref).norm(),
                                   Eigen::AngleAxisd(R * R_ref.transpose()).angle());
}

// Phase 1: the fingers close on the object. On a free object (the default; the header says why a
// held one was wrong): its own mass and inertia, no gravity, damped while the fingers close, so
// that it is pushed to where their squeeze balances instead of being released out of balance.
void close_phase(Run& run, const ExecutionRequest& request, ExecutionResult& res) {
  if (!request.hold_object_while_closing) {
    run.make_dynamic();
    run.body().setGravity(btVector3(0, 0, 0));
    run.body().setDamping(request.closing_damping, request.closing_damping);
  }
  Vec3 p_ref;
  Mat3 R_ref;
  run.pose(p_ref, R_ref);  // where the object sits when the fingers start closing
  // close_time, then until every closing joint has stalled (checked every kStallTime: moved
  // less than kStallFraction of its free closing speed times kStallTime), at most max_close_time.
  // Positions, not velocities: a stalled finger's velocity jitters in the solver.
  const long min_steps = std::lround(request.close_time / run.h());
  const long max_steps = std::max(min_steps, std::lround(request.max_close_time / run.h()));
  const long window = std::max(1L, std::lround(kStallTime / run.h()));
  std::vector<double> mark = run.closing_values();
  long steps = 0;
  while (steps < max_steps) {
    run.step();
    ++steps;
    if (steps % window != 0) continue;
    const bool stalled = run.fingers_stalled(mark, static_cast<double>(window) * run.h());
    mark = run.closing_values();
    if (steps >= min_steps && stalled) break;
  }
  res.close_duration = static_cast<double>(steps) * run.h();
  Vec3 p;
  Mat3 R;
  run.pose(p, R);
  std::tie(res.close_slip_distance, res.close_slip_angle) = slip(p, R, p_ref, R_ref);
}

// Phase 2: lifted, holding against gravity (undamped from here on).
void settle_phase(Run& run, const ExecutionRequest& request, ExecutionResult& res) {
  if (request.hold_object_while_closing) {
    run.make_dynamic();
  } else {
    run.body().setDamping(0.0, 0.0);
    run.body().setGravity(to_bt(request.gravity));
  }
  Vec3 p_ref;
  Mat3 R_ref;
  run.pose(p_ref, R_ref);
  const double h = run.h();
  const long settle_steps = std::max(1L, std::lround(request.settle_time / h));
  for (long i = 0; i < settle_steps; ++i) {
    run.step();
    Vec3 p;
    Mat3 R;
    run.pose(p, R);
    const auto [d, a] = slip(p, R, p_ref, R_ref);
    res.settle_slip_distance = std::max(res.settle_slip_distance, d);
    res.settle_slip_angle = std::max(res.settle_slip_angle, a);
    if (res.failure.empty() && (d > request.slip_distance || a > request.slip_angle)) {
      res.failure = "settle";
      res.failure_time = static_cast<double>(i + 1) * h;
      if (request.stop_at_failure) break;
    }
  }
}

// Phase 3: the disturbance sequence, sample k during [k/rate, (k+1)/rate); records the slip of
// every sample in res.slip_trace.
void disturb_phase(Run& run, const Eigen::Ref<const Wrenches>& disturbances,
                   const ExecutionRequest& request, ExecutionResult& res) {
  btRigidBody& body = run.body();
  const double h = run.h();
  const Eigen::Index K = disturbances.rows();
  Vec3 p_ref;
  Mat3 R_ref;
  run.pose(p_ref, R_ref);
  if (request.disturbances_include_gravity) body.setGravity(btVector3(0, 0, 0));
  const long total = std::lround(static_cast<double>(K) / (request.sample_rate * h));
  std::vector<Eigen::RowVector2d> trace;
  trace.reserve(static_cast<std::size_t>(K));
  Eigen::Index last_sample = 0;
  double sample_d = 0.0, sample_a = 0.0;
  for (long i = 0; i < total; ++i) {
    const double t = static_cast<double>(i) * h;
    const Eigen::Index k = std::min<Eigen::Index>(
        K - 1, static_cast<Eigen::Index>(
                   std::floor(t * request.sample_rate + detail::tol::kSampleCountSlack)));
    if (k != last_sample) {
      trace.emplace_back(sample_d, sample_a);
      last_sample = k;
    }
    Vec3 p;
    Mat3 R;
    run.pose(p, R);
    const Wrench wr = disturbances.row(k).transpose();
    body.applyCentralForce(to_bt(Vec3(R * wr.head<3>())));
    body.applyTorque(to_bt(Vec3(R * wr.tail<3>())));
    run.step();
    run.pose(p, R);
    const auto [d, a] = slip(p, R, p_ref, R_ref);
    sample_d = d;
    sample_a = a;
    res.max_slip_distance = std::max(res.max_slip_distance, d);
    res.max_slip_angle = std::max(res.max_slip_angle, a);
    if (res.failure.empty() && (d > request.slip_distance || a > request.slip_angle)) {
      res.failure = "disturbance";
      res.failure_time = static_cast<double>(i + 1) * h;
      if (request.stop_at_failure) break;
    }
  }
  trace.emplace_back(sample_d, sample_a);
  res.slip_trace.resize(static_cast<Eigen::Index>(trace.size()), 2);
  for (std::size_t r = 0; r < trace.size(); ++r) res.slip_trace.row(static_cast<Eigen::Index>(r)) = trace[r];
}

}  // namespace

// --------------------------------------------------------------------------- public
VectorX joint_torque_limits(const HandModel& hand, double fingertip_force) {
  detail::require_positive(fingertip_force, "fingertip_force");
  const std::vector<Iso> poses0 = link_poses(hand, VectorX::Zero(hand.n_dofs()));
  // The floor: the Barrett's distal lever, so a joint outside every finger still holds.
  constexpr double kMinLever = 0.05;
  VectorX out = VectorX::Zero(static_cast<Eigen::Index>(hand.joints.size()));
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    const Joint& jt = hand.joints[j];
    if (jt.type == JointType::Fixed) continue;
    if (jt.type == JointType::Prismatic) {
      out[static_cast<Eigen::Index>(j)] = fingertip_force;  // a slide pushes the tip directly
      continue;
    }
    out[static_cast<Eigen::Index>(j)] =
        fingertip_force * std::max(kMinLever, lever_of(hand, static_cast<int>(j), poses0));
  }
  return out;
}

ExecutionResult execute_grasp(const HandModel& hand, const PlanningObject& object,
                              const ExecutionGrasp& grasp,
                              const Eigen::Ref<const Wrenches>& disturbances,
                              const ExecutionRequest& request, const Perturbation& perturbation,
                              Progress* progress) {
  check_request(request);
  check_grasp(hand, grasp, "grasp");
  check_disturbances(disturbances);
  check_perturbation(perturbation);
  if (!(object.mass.volume > 0.0 && object.mass.mass > 0.0))
    fail("object: expected a solid with positive volume and mass, got volume ",
         object.mass.volume, " m^3, mass ", object.mass.mass, " kg");

  ExecutionResult res;
  res.slip_distance_threshold = request.slip_distance;
  res.slip_angle_threshold = request.slip_angle;
  res.perturbation = perturbation;
  res.friction = request.friction * perturbation.friction_scale;
  res.fingertip_force = request.fingertip_force;
  res.internal_step = request.internal_step;
  res.torque_limits = joint_torque_limits(hand, request.fingertip_force);
  res.sequence_duration = static_cast<double>(disturbances.rows()) / request.sample_rate;
  res.failure_time = std::numeric_limits<double>::quiet_NaN();

  World w;
  configure_world(w, request);
  HandRig hand_rig = build_hand(w, hand, grasp, request);
  build_motors(w, hand, hand_rig, res.torque_limits, request.internal_step);
  const ObjectRig object_rig = build_object(w, object, request, perturbation, res.friction);
  res.object_mass = object_rig.mass;
  clear_of_palm(w, *object_rig.body);

  Run run(w, hand_rig, object_rig, request, progress);
  close_phase(run, request, res);
  settle_phase(run, request, res);
  res.slip_trace.setZero(0, 2);
  if (res.failure.empty() || !request.stop_at_failure) disturb_phase(run, disturbances, request, res);
  res.success = res.failure.empty();
  return res;
}

void ExecutionRequest::validate() const { check_request(*this); }

void Perturbation::validate() const { check_perturbation(*this); }

void TrialRequest::validate() const {
  if (trials < 1) fail("trials.trials: expected >= 1, got ", trials);
  auto nonneg = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0.0)) fail(name, ": expected a finite value >= 0, got ", v);
  };
  nonneg(pose_jitter, "trials.pose_jitter");
  nonneg(angle_jitter, "trials.angle_jitter");
  if (!(std::isfinite(friction_jitter) && friction_jitter >= 0.0 && friction_jitter < 1.0))
    fail("trials.friction_jitter: expected a value in [0, 1), got ", friction_jitter);
  if (threads < 0) fail("trials.threads: expected >= 0 (0: every core), got ", threads);
}

Perturbation trial_perturbation(const TrialRequest& request, int trial,
                                std::uint64_t* trial_seed) {
  // Each trial's stream starts from its own mixed seed, so trial t does not depend on how many
  // trials run or in which order.
  detail::SplitMix64 mix(request.seed ^
                         (0xD1B54A32D192ED03ull * (static_cast<std::uint64_t>(trial) + 1)));
  const std::uint64_t s = mix.next();
  if (trial_seed) *trial_seed = s;
  detail::SplitMix64 rng(s);
  Perturbation p;
  p.translation = request.pose_jitter * in_unit_ball(rng);
  const Vec3 axis = on_unit_sphere(rng);
  p.rotation = request.angle_jitter * rng.uniform() * axis;
  p.friction_scale = 1.0 + request.friction_jitter * (2.0 * rng.uniform() - 1.0);
  return p;
}

std::vector<TrialsResult> run_trials(const HandModel& hand, const PlanningObject& object,
                                     const std::vector<ExecutionGrasp>& grasps,
                                     const Eigen::Ref<const Wrenches>& disturbances,
                                     const ExecutionRequest& request, const TrialRequest& trials,
                                     Progress* progress) {
  check_request(request);
  check_disturbances(disturbances);
  if (grasps.empty()) fail("grasps: expected at least one grasp, got none");
  for (std::size_t g = 0; g < grasps.size(); ++g)
    check_grasp(hand, grasps[g], "grasps[" + std::to_string(g) + "]");
  trials.validate();

  const auto n_trials = static_cast<std::size_t>(trials.trials);
  std::vector<Perturbation> perturbations(n_trials);
  std::vector<std::uint64_t> seeds(n_trials);
  for (std::size_t t = 0; t < n_trials; ++t)
    perturbations[t] = trial_perturbation(trials, static_cast<int>(t), &seeds[t]);

  std::vector<TrialsResult> out(grasps.size());
  for (TrialsResult& r : out) {
    r.trials.resize(n_trials);
    r.seed = trials.seed;
  }
  // parallel_for counts finished items in progress->done; cancellation is checked per step by
  // execute_grasp (through the same Progress) and between items by parallel_for.
  Progress* inner = progress;
  detail::parallel_for(grasps.size() * n_trials, resolve_threads(trials.threads), progress,
                       [&](int, std::size_t item) {
                         const std::size_t g = item / n_trials, t = item % n_trials;
                         ExecutionResult r = execute_grasp(hand, object, grasps[g], disturbances,
                                                           request, perturbations[t], inner);
                         r.seed = seeds[t];
                         out[g].trials[t] = std::move(r);
                       });
  if (progress && progress->cancel) throw Cancelled("run_trials: cancelled");
  for (TrialsResult& r : out) {
    std::size_t ok = 0;
    for (const ExecutionResult& e : r.trials) ok += e.success ? 1 : 0;
    r.success_rate = static_cast<double>(ok) / static_cast<double>(n_trials);
  }
  return out;
}

}  // namespace taskwrench
