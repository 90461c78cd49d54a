// The Bullet backend of the execution protocol (execution_protocol.hpp): one fresh
// btMultiBodyDynamicsWorld per run holding the hand (a fixed-base btMultiBody with torque-capped
// joint motors and limit constraints) and the object (a convex-hull rigid body). What the scene is
// and why is in the header comment of execution.hpp; what a run does is the protocol's.
#include "bullet_backend.hpp"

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
#include <map>
#include <memory>
#include <taskwrench/errors.hpp>
#include <utility>
#include <vector>

#include "bullet_eigen.hpp"
#include "bullet_shape.hpp"
#include "contact_pieces.hpp"
#include "check.hpp"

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

// --------------------------------------------------------------------------- the hand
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
    constexpr double kMinMass = protocol::kMinLinkMass, kMinInertia = protocol::kMinLinkInertia;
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

// The body's collision compound: every link shape cut into its contact pieces
// (contact_pieces.hpp), so that a line or face contact gets several of Bullet's points.
btCollisionShape* hand_shape(World& w, const BodyPlan& b, int max_pieces) {
  auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(b.shapes.size()));
  // The collider's frame is the body's COM frame: the link frame shifted by com.
  const Iso com_from_link = Iso(Eigen::Translation3d(-b.com));
  for (const BodyShape& s : b.shapes) {
    const Vec3& h = s.shape->half_sizes;
    // Boxes and cylinders keep the margin inside their size, so they are exactly their size;
    // hulls grow by it: keep it small.
    const double box_margin = std::min(1e-3, 0.5 * h.minCoeff());
    for (const detail::ShapePiece& piece : detail::contact_pieces(*s.shape, max_pieces, box_margin)) {
      const Shape& ps = piece.shape;
      const Vec3& ph = ps.half_sizes;
      const double margin = ps.type == ShapeType::Box ? std::min(box_margin, 0.5 * ph.minCoeff())
                            : ps.type == ShapeType::Cylinder
                                ? std::min({1e-3, 0.25 * ph.x(), 0.25 * ph.y()})
                                : 2e-4;
      std::unique_ptr<btCollisionShape> child = convex_bullet_shape(ps, margin);
      compound->addChildShape(to_bt_through_quaternion(Iso(com_from_link * s.pose * piece.pose)),
                              child.get());
      w.shapes.push_back(std::move(child));
    }
  }
  btCollisionShape* out = compound.get();
  w.shapes.push_back(std::move(compound));
  return out;
}

// --------------------------------------------------------------------------- scene builders
// A world with the request's gravity and a deterministic solver.
void configure_world(World& w, const ExecutionRequest& request) {
  w.world.setGravity(to_bt(request.gravity));
  btContactSolverInfo& info = w.world.getSolverInfo();
  info.m_numIterations = request.solver_iterations;
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;  // determinism
  info.m_splitImpulse = request.split_impulse ? 1 : 0;  // ExecutionRequest::split_impulse says why
}

// The hand in the world, per body of its multibody (index k): the grasp value, the start value
// (preopened) and the range of its limit constraint.
struct HandRig {
  HandPlan plan;
  int n_bodies = 0;
  std::vector<double> q0, q_start;
  std::vector<double> range_lo, range_hi;
  btMultiBody* mb = nullptr;
};

// The hand's fixed-base multibody at the wrist, fingers preopened, with its colliders.
HandRig build_hand(World& w, const HandModel& hand, const ExecutionSetup& setup,
                   const ExecutionRequest& request) {
  HandRig rig;
  rig.plan = plan_hand(hand, request.link_density);
  const ExecutionGrasp& grasp = setup.grasp;
  const HandPlan& plan = rig.plan;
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
    q0[static_cast<std::size_t>(k)] = grasp.joints[b.joint];
    q_start[static_cast<std::size_t>(k)] = setup.start_joints[b.joint];
  }
  mb.finalizeMultiDof();
  for (int k = 0; k < n_bodies; ++k) mb.setJointPos(k, q_start[static_cast<std::size_t>(k)]);
  mb.setHasSelfCollision(false);
  mb.setCanSleep(false);
  w.world.addMultiBody(&mb);

  auto add_collider = [&](int k, const BodyPlan& b) {
    if (b.shapes.empty()) return;
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, k);
    col->setCollisionShape(hand_shape(w, b, request.link_contact_pieces));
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
void build_motors(World& w, const ExecutionSetup& setup, HandRig& rig, double h) {
  btMultiBody& mb = *rig.mb;
  rig.range_lo.assign(rig.q0.size(), 0.0);
  rig.range_hi.assign(rig.q0.size(), 0.0);
  for (int k = 0; k < rig.n_bodies; ++k) {
    const BodyPlan& b = rig.plan.bodies[static_cast<std::size_t>(k)];
    const double limit = setup.torque_limits[b.joint];
    auto motor = std::make_unique<btMultiBodyJointMotor>(&mb, k, 0.0, limit * h);
    w.world.addMultiBodyConstraint(motor.get());
    w.motors.push_back(std::move(motor));
    // Every joint gets a limit constraint: its URDF range, which the worm-gear ratchet of the
    // drive narrows as the finger closes (an unbounded joint gets a range no step can cross).
    const double lo = setup.range_lower[b.joint], hi = setup.range_upper[b.joint];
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
                       const ExecutionSetup& setup) {
  ObjectRig rig;
  const double mass = setup.object_mass;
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

  const Mat3& R_pert = setup.object_rotation;
  btTransform body_start(to_bt(Quat(Mat3(R_pert * V)).normalized()), to_bt(setup.object_com));
  btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, object_shape, btVector3(0, 0, 0));
  ci.m_startWorldTransform = body_start;
  ci.m_friction = setup.friction;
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

// --------------------------------------------------------------------------- the backend
class BulletBackend final : public ExecutionBackend {
 public:
  BulletBackend(const HandModel& hand, const PlanningObject& object, const ExecutionSetup& setup,
                const ExecutionRequest& request)
      : hand_model_(hand), setup_(setup), gravity_(request.gravity), h_(request.internal_step) {
    configure_world(w_, request);
    hand_ = build_hand(w_, hand, setup, request);
    build_motors(w_, setup, hand_, request.internal_step);
    object_ = build_object(w_, object, request, setup);
  }

  double step_size() const override { return h_; }

  VectorX joint_positions() override {
    VectorX q = setup_.grasp.joints;
    for (int k = 0; k < hand_.n_bodies; ++k)
      q[hand_.plan.bodies[static_cast<std::size_t>(k)].joint] = hand_.mb->getJointPos(k);
    return q;
  }

  void command_joints(const VectorX& velocity, const VectorX& lower, const VectorX& upper) override {
    for (int k = 0; k < hand_.n_bodies; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const int j = hand_.plan.bodies[kk].joint;
      w_.limits[kk]->setLowerBound(lower[j]);
      w_.limits[kk]->setUpperBound(upper[j]);
      w_.motors[kk]->setVelocityTarget(velocity[j], 1.0);
    }
  }

  void set_object_regime(const ObjectRegime& r) override {
    btRigidBody& body = *object_.body;
    if (r.held) {
      if (!static_) fail("backend: the object cannot be held again once released");
      return;  // created static
    }
    if (static_) make_dynamic();
    body.setGravity(r.weight ? to_bt(gravity_) : btVector3(0, 0, 0));
    body.setDamping(r.damping, r.damping);
  }

  void apply_object_wrench(const Vec3& force, const Vec3& torque) override {
    object_.body->applyCentralForce(to_bt(force));
    object_.body->applyTorque(to_bt(torque));
  }

  void step() override { w_.world.stepSimulation(h_, 0); }  // exactly one step of length h

  ObjectPose object_pose() override {
    const btTransform& T = object_.body->getCenterOfMassTransform();
    ObjectPose p;
    p.com = from_bt(T.getOrigin());
    p.rotation = from_bt(T.getBasis()) * object_.V.transpose();  // object axes in the world
    return p;
  }

  PalmOverlap palm_overlap() override {
    btCollisionObject* palm = w_.hand->getBaseCollider();
    PalmOverlap out;
    if (!palm) return out;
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
    Deepest deepest;
    deepest.object = object_.body;
    w_.world.contactPairTest(object_.body, palm, deepest);
    out.depth = deepest.depth;
    out.direction = from_bt(deepest.normal);
    return out;
  }

  void translate_object(const Vec3& shift) override {
    btRigidBody& body = *object_.body;
    btTransform T = body.getWorldTransform();
    T.setOrigin(T.getOrigin() + to_bt(shift));
    body.setWorldTransform(T);
    body.setCenterOfMassTransform(T);
  }

  // Every hand body touching the object, from the last step's contact manifolds: the summed
  // normal force (applied impulse / step) and the number of contact points.
  std::vector<LinkContact> link_contacts() override {
    std::map<const btCollisionObject*, std::string> names;
    const btCollisionObject* base = w_.hand->getBaseCollider();
    if (base) names[base] = hand_model_.links[static_cast<std::size_t>(hand_model_.root_link)].name;
    for (int k = 0; k < hand_.n_bodies; ++k) {
      const btCollisionObject* c = w_.hand->getLink(k).m_collider;
      const int j = hand_.plan.bodies[static_cast<std::size_t>(k)].joint;
      const int link = hand_model_.joints[static_cast<std::size_t>(j)].child_link;
      if (c) names[c] = hand_model_.links[static_cast<std::size_t>(link)].name;
    }
    std::map<std::string, LinkContact> found;
    btDispatcher& d = w_.dispatcher;
    for (int m = 0; m < d.getNumManifolds(); ++m) {
      const btPersistentManifold* mf = d.getManifoldByIndexInternal(m);
      const btCollisionObject* other = nullptr;
      if (mf->getBody0() == object_.body) other = mf->getBody1();
      else if (mf->getBody1() == object_.body) other = mf->getBody0();
      const auto it = other ? names.find(other) : names.end();
      if (it == names.end()) continue;
      LinkContact& c = found[it->second];
      c.link = it->second;
      for (int p = 0; p < mf->getNumContacts(); ++p) {
        const btManifoldPoint& pt = mf->getContactPoint(p);
        // A point within the margins (distance > 0) that carries an impulse presses too (a
        // sphere pad on a hull: every point of the pinch).
        if (pt.getDistance() > 0.0 && !(pt.getAppliedImpulse() > 0.0)) continue;
        c.force += pt.getAppliedImpulse() / h_;
        c.points += 1;
      }
    }
    std::vector<LinkContact> out;
    for (auto& [name, c] : found)
      if (c.points > 0) out.push_back(c);
    return out;
  }

 void save_state() override {
    Snapshot& s = snapshot_;
    s.q.resize(static_cast<std::size_t>(hand_.n_bodies));
    s.qd.resize(s.q.size());
    for (int k = 0; k < hand_.n_bodies; ++k) {
      s.q[static_cast<std::size_t>(k)] = hand_.mb->getJointPos(k);
      s.qd[static_cast<std::size_t>(k)] = hand_.mb->getJointVel(k);
    }
    const btRigidBody& body = *object_.body;
    s.transform = body.getCenterOfMassTransform();
    s.linear = body.getLinearVelocity();
    s.angular = body.getAngularVelocity();
    s.gravity = body.getGravity();
    s.damping = {body.getLinearDamping(), body.getAngularDamping()};
    s.is_static = static_;
    s.valid = true;
  }

  // Back to the snapshot, and Bullet's caches rebuilt from nothing: every collision object leaves
  // the world, the broadphase is reset (its dynamic trees and pair ids depend on the path taken,
  // and the pair order sets the solver's order) and they come back in the order they were built,
  // so that every run from the snapshot repeats bit for bit (tests/cpp: two restores).
  void restore_state() override {
    const Snapshot& s = snapshot_;
    if (!s.valid) fail("backend.restore_state: no state saved (call save_state first)");
    if (s.is_static != static_) fail("backend.restore_state: the object was released since the snapshot");
    btRigidBody& body = *object_.body;
    struct Entry { btCollisionObject* object; int group, mask; };
    std::vector<Entry> entries;
    for (auto& c : w_.colliders) {
      const btBroadphaseProxy* proxy = c->getBroadphaseHandle();
      entries.push_back({c.get(), proxy->m_collisionFilterGroup, proxy->m_collisionFilterMask});
    }
    for (const Entry& e : entries) w_.world.removeCollisionObject(e.object);
    w_.world.removeRigidBody(&body);
    w_.broadphase.resetPool(&w_.dispatcher);
    for (const Entry& e : entries) w_.world.addCollisionObject(e.object, e.group, e.mask);
    btMultiBody& mb = *hand_.mb;
    for (int k = 0; k < hand_.n_bodies; ++k) {
      mb.setJointPos(k, s.q[static_cast<std::size_t>(k)]);
      mb.setJointVel(k, s.qd[static_cast<std::size_t>(k)]);
    }
    mb.clearForcesAndTorques();
    btAlignedObjectArray<btQuaternion> scratch_q;
    btAlignedObjectArray<btVector3> scratch_m;
    mb.forwardKinematics(scratch_q, scratch_m);
    mb.updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
    body.setCenterOfMassTransform(s.transform);
    body.setInterpolationWorldTransform(s.transform);
    body.setLinearVelocity(s.linear);
    body.setAngularVelocity(s.angular);
    body.setInterpolationLinearVelocity(s.linear);
    body.setInterpolationAngularVelocity(s.angular);
    body.clearForces();
    w_.world.addRigidBody(&body);  // resets its gravity to the world's: the regime's comes back
    body.setGravity(s.gravity);
    body.setDamping(s.damping.first, s.damping.second);
  }

 private:
  // The object becomes a dynamic body of its own mass and inertia, at rest.
  void make_dynamic() {
    btRigidBody& body = *object_.body;
    w_.world.removeRigidBody(&body);
    body.setCollisionFlags(body.getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT);
    body.setMassProps(object_.mass, to_bt(object_.principal));
    body.updateInertiaTensor();
    body.setLinearVelocity(btVector3(0, 0, 0));
    body.setAngularVelocity(btVector3(0, 0, 0));
    body.setActivationState(DISABLE_DEACTIVATION);
    body.setSleepingThresholds(0.0, 0.0);
    w_.world.addRigidBody(&body);  // a dynamic body gets the world's gravity here
    static_ = false;
  }

  const HandModel& hand_model_;
  const ExecutionSetup& setup_;
  Vec3 gravity_;
  double h_;
  World w_;
  HandRig hand_;
  ObjectRig object_;
  bool static_ = true;
  struct Snapshot {
    bool valid = false, is_static = true;
    std::vector<double> q, qd;  // per multibody link
    btTransform transform;
    btVector3 linear{0, 0, 0}, angular{0, 0, 0}, gravity{0, 0, 0};
    std::pair<double, double> damping{0.0, 0.0};
  } snapshot_;
};

}  // namespace

std::unique_ptr<ExecutionBackend> make_bullet_backend(const HandModel& hand,
                                                      const PlanningObject& object,
                                                      const ExecutionSetup& setup,
                                                      const ExecutionRequest& request) {
  return std::make_unique<BulletBackend>(hand, object, setup, request);
}

}  // namespace taskwrench
