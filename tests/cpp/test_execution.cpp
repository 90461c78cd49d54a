#include <gtest/gtest.h>

#include <cmath>
#include <taskwrench/errors.hpp>
#include <taskwrench/execution.hpp>

#include "planning_support.hpp"

namespace taskwrench {
namespace {

const std::string kAssets = TASKWRENCH_ASSETS_DIR;

// The planner tests' cylinder, with 48 sides here.
TriangleMesh cylinder(double r, double h) { return testing::cylinder(r, h, 48, 21); }

// The Barrett hand and a 40 mm x 200 mm cylinder (0.25 kg at 1000 kg/m^3).
struct Fixture {
  HandModel hand = load_hand(kAssets + "/hands/barrett_bh8_280.urdf");
  TriangleMesh mesh = cylinder(0.02, 0.2);
  PlanningObject object = make_planning_object(mesh, unconstrained_thumb_regions(mesh));

  // The thumb on the vertex (r, 0, z_ring) pointing along +y, the other two fingers closing
  // opposite it: all three fingers wrap the cylinder at the height of ring `ring`.
  // Ring 10 is mid-height; near an end (ring 1, 10 mm from the face) one of F1/F2 (25 mm off
  // the thumb's plane) passes beyond the face: only the thumb and one finger touch.
  ExecutionGrasp grasp_at_ring(int ring, int links_touching = 3) const {
    PlanRequest request;
    request.ks = {1.0};
    VectorX q = VectorX::Zero(hand.n_dofs());
    q[hand.dof_index("f3_prox_joint")] = 0.3;
    request.preshapes = {q};
    GraspCandidate c;
    c.vertex = ring * 48;
    c.direction = Vec3::UnitY();
    const AutoGrasp g = auto_grasp(hand, object, request, c);
    EXPECT_EQ(g.rejection, Rejection::None);
    int touching = 0;
    for (const ShapeContacts& lc : g.contacts) touching += lc.empty() ? 0 : 1;
    EXPECT_EQ(touching, links_touching);
    return {g.wrist, g.joints};
  }
};

// K samples at 100 Hz of a constant force (N) at the COM, object frame, ramped in over 0.1 s.
Wrenches constant_force(const Vec3& f, int K = 60) {
  Wrenches w = Wrenches::Zero(K, 6);
  for (int k = 0; k < K; ++k) w.row(k).head<3>() = std::min(1.0, (k + 1) / 10.0) * f.transpose();
  return w;
}

ExecutionRequest quick() {
  ExecutionRequest r;
  r.settle_time = 0.3;
  return r;
}

TEST(ExecTorques, BarrettLimitsFollowTheFingertipForce) {
  const Fixture f;
  const VectorX tau = joint_torque_limits(f.hand, 20.0);
  // 20 N at the tip: proximal lever 0.07 + 0.05 m, distal 0.05 m, spread 0.05 m (FACTS.md).
  EXPECT_NEAR(tau[f.hand.joint_index("f1_prox_joint")], 2.4, 1e-9);
  EXPECT_NEAR(tau[f.hand.joint_index("f3_prox_joint")], 2.4, 1e-9);
  EXPECT_NEAR(tau[f.hand.joint_index("f2_dist_joint")], 1.0, 1e-9);
  EXPECT_NEAR(tau[f.hand.joint_index("f1_spread_joint")], 1.0, 1e-9);
  EXPECT_EQ(tau[f.hand.joint_index("f1_tip_joint")], 0.0);
}

TEST(ExecDiscrimination, EnclosingGraspHoldsGravityAndASmallDisturbance) {
  const Fixture f;
  const ExecutionGrasp g = f.grasp_at_ring(10);  // mid-height: the COM between the fingers
  // 2 N sideways plus 2 N along the axis, on top of the 2.5 N weight: well inside 3 x 20 N.
  const ExecutionResult r =
      execute_grasp(f.hand, f.object, g, constant_force(Vec3(2.0, 0.0, 2.0)), quick());
  EXPECT_TRUE(r.success) << r.failure << " at " << r.failure_time << " s, slip "
                         << r.max_slip_distance << " m " << r.max_slip_angle << " rad";
  EXPECT_LT(r.max_slip_distance, 0.5 * r.slip_distance_threshold);
  EXPECT_LT(r.settle_slip_distance, r.slip_distance_threshold);
  EXPECT_EQ(r.slip_trace.rows(), 60);
  EXPECT_NEAR(r.object_mass, M_PI * 0.02 * 0.02 * 0.2 * 1000.0, 0.01);
  EXPECT_EQ(r.slip_distance_threshold, 0.01);
  EXPECT_NEAR(r.slip_angle_threshold, 10.0 * M_PI / 180.0, 1e-12);
  std::printf("good grasp, 2.8 N: max slip %.4f m, %.4f rad\n", r.max_slip_distance,
              r.max_slip_angle);
}

TEST(ExecDiscrimination, TheSameGraspFailsFarAboveTheHandsCapability) {
  const Fixture f;
  const ExecutionGrasp g = f.grasp_at_ring(10);
  // 200 N along the axis: friction can give at most mu x (sum of normal forces) ~ 60 N.
  const ExecutionResult r =
      execute_grasp(f.hand, f.object, g, constant_force(Vec3(0.0, 0.0, 200.0)), quick());
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, "disturbance");
  EXPECT_GT(r.failure_time, 0.0);
  EXPECT_LE(r.failure_time, 0.6);
  EXPECT_GT(std::max(r.max_slip_distance / r.slip_distance_threshold,
                     r.max_slip_angle / r.slip_angle_threshold),
            1.0);
  std::printf("good grasp, 200 N: failed at %.3f s\n", r.failure_time);
}

TEST(ExecDiscrimination, AGraspAtTheVeryEndFailsWhereTheCentredOneHolds) {
  const Fixture f;
  // Ring 1 is 10 mm from the bottom face: the fingers hold the last centimetre of a 200 mm rod
  // whose COM is 90 mm away. A 10 N push at the top end (as a torque about the COM plus the
  // force) levers it out; the centred grasp has the COM between its fingers.
  Wrenches w = constant_force(Vec3(10.0, 0.0, 0.0));
  for (Eigen::Index k = 0; k < w.rows(); ++k)
    w.row(k).tail<3>() = Vec3(0, 0, 0.1).cross(Vec3(w.row(k).head<3>().transpose())).transpose();
  const ExecutionResult centred = execute_grasp(f.hand, f.object, f.grasp_at_ring(10), w, quick());
  const ExecutionResult end = execute_grasp(f.hand, f.object, f.grasp_at_ring(1, 2), w, quick());
  EXPECT_TRUE(centred.success) << centred.failure << " slip " << centred.max_slip_distance
                               << " m " << centred.max_slip_angle << " rad";
  EXPECT_FALSE(end.success);
  std::printf("10 N at the tip: centred slip %.4f m %.4f rad; end grasp %s at %.3f s\n",
              centred.max_slip_distance, centred.max_slip_angle, end.failure.c_str(),
              end.failure_time);
}

TEST(ExecClosing, TheFreeObjectComesToRestBetweenTheFingersAndTheDriftIsRecorded) {
  const Fixture f;
  const ExecutionGrasp g = f.grasp_at_ring(10);
  Perturbation p;  // placed 2 mm and 2 degrees off the planned pose
  p.translation = Vec3(0.002, 0.0, 0.0);
  p.rotation = Vec3(0.0, 0.0, 0.035);
  const Wrenches w = constant_force(Vec3(2.0, 0.0, 0.0), 20);
  const ExecutionResult free = execute_grasp(f.hand, f.object, g, w, quick(), p);
  // The fingers move the free object while they close (they do not meet it all at once), a
  // little: they centre the offset rod (1.9 mm here), they do not throw it.
  EXPECT_GT(free.close_slip_distance + free.close_slip_angle, 0.0);
  EXPECT_LT(free.close_slip_distance, 0.005);
  EXPECT_TRUE(free.success) << free.failure << " at " << free.failure_time << " s";
  EXPECT_LT(free.settle_slip_distance, 0.5 * free.slip_distance_threshold);
  // The earlier protocol (a static object while closing) is kept to compare against; nothing
  // moves the object then.
  ExecutionRequest held = quick();
  held.hold_object_while_closing = true;
  const ExecutionResult fixed = execute_grasp(f.hand, f.object, g, w, held, p);
  EXPECT_LT(fixed.close_slip_distance, 1e-12);
  EXPECT_LT(fixed.close_slip_angle, 1e-12);
  std::printf("closing on a free rod: drift %.4f m %.4f rad, settle %.4f m %.4f rad\n",
              free.close_slip_distance, free.close_slip_angle, free.settle_slip_distance,
              free.settle_slip_angle);
}

TEST(ExecDeterminism, SameInputsGiveTheSameResultBitForBit) {
  const Fixture f;
  const ExecutionGrasp g = f.grasp_at_ring(10);
  Perturbation p;
  p.translation = Vec3(0.001, -0.002, 0.0015);
  p.rotation = Vec3(0.02, 0.0, -0.03);
  p.friction_scale = 0.85;
  const Wrenches w = constant_force(Vec3(3.0, -1.0, 1.0), 30);
  const ExecutionResult a = execute_grasp(f.hand, f.object, g, w, quick(), p);
  const ExecutionResult b = execute_grasp(f.hand, f.object, g, w, quick(), p);
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.max_slip_distance, b.max_slip_distance);
  EXPECT_EQ(a.max_slip_angle, b.max_slip_angle);
  EXPECT_EQ(a.close_slip_distance, b.close_slip_distance);
  EXPECT_EQ(a.settle_slip_angle, b.settle_slip_angle);
  EXPECT_TRUE(a.slip_trace == b.slip_trace);
  EXPECT_EQ(a.friction, 0.85);
}

TEST(ExecTrials, SeededTrialsRepeatAndDoNotDependOnThreads) {
  const Fixture f;
  const std::vector<ExecutionGrasp> grasps = {f.grasp_at_ring(10), f.grasp_at_ring(1, 2)};
  const Wrenches w = constant_force(Vec3(4.0, 0.0, 0.0), 20);
  TrialRequest t;
  t.trials = 3;
  t.seed = 11;
  t.threads = 1;
  const auto one = run_trials(f.hand, f.object, grasps, w, quick(), t);
  t.threads = 2;
  const auto two = run_trials(f.hand, f.object, grasps, w, quick(), t);
  ASSERT_EQ(one.size(), 2u);
  for (std::size_t g = 0; g < 2; ++g) {
    ASSERT_EQ(one[g].trials.size(), 3u);
    EXPECT_EQ(one[g].success_rate, two[g].success_rate);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(one[g].trials[i].max_slip_distance, two[g].trials[i].max_slip_distance);
      EXPECT_EQ(one[g].trials[i].seed, two[g].trials[i].seed);
      // Common random numbers: trial i perturbs every grasp the same way.
      EXPECT_EQ(one[g].trials[i].perturbation.translation, one[0].trials[i].perturbation.translation);
    }
  }
  // The perturbations are within the requested jitter and differ between trials and seeds.
  for (const ExecutionResult& r : one[0].trials) {
    EXPECT_LE(r.perturbation.translation.norm(), t.pose_jitter);
    EXPECT_LE(r.perturbation.rotation.norm(), t.angle_jitter);
    EXPECT_LE(std::abs(r.perturbation.friction_scale - 1.0), t.friction_jitter);
  }
  EXPECT_NE(one[0].trials[0].perturbation.translation, one[0].trials[1].perturbation.translation);
  std::uint64_t s11 = 0, s12 = 0;
  t.seed = 12;
  const Perturbation p12 = trial_perturbation(t, 0, &s12);
  t.seed = 11;
  const Perturbation p11 = trial_perturbation(t, 0, &s11);
  EXPECT_NE(s11, s12);
  EXPECT_NE(p11.translation, p12.translation);
  EXPECT_EQ(p11.translation, one[0].trials[0].perturbation.translation);
}

TEST(ExecBadInput, IsRefusedNamingTheArgument) {
  const Fixture f;
  const ExecutionGrasp good = f.grasp_at_ring(10);
  const Wrenches w = constant_force(Vec3(1, 0, 0), 5);
  auto message = [&](const ExecutionGrasp& g, const Wrenches& d, const ExecutionRequest& r) {
    try {
      execute_grasp(f.hand, f.object, g, d, r);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ExecutionGrasp short_joints = good;
  short_joints.joints = VectorX::Zero(f.hand.n_dofs());
  EXPECT_NE(message(short_joints, w, quick()).find("grasp.joints"), std::string::npos);
  ExecutionGrasp nan_wrist = good;
  nan_wrist.wrist.translation().x() = std::nan("");
  EXPECT_NE(message(nan_wrist, w, quick()).find("grasp.wrist"), std::string::npos);
  ExecutionGrasp sheared = good;
  sheared.wrist.linear()(0, 1) += 0.3;
  EXPECT_NE(message(sheared, w, quick()).find("grasp.wrist"), std::string::npos);
  EXPECT_NE(message(good, Wrenches(0, 6), quick()).find("disturbances"), std::string::npos);
  Wrenches bad = w;
  bad(2, 4) = INFINITY;
  EXPECT_NE(message(good, bad, quick()).find("disturbances"), std::string::npos);
  ExecutionRequest r = quick();
  r.sample_rate = 0.0;
  EXPECT_NE(message(good, w, r).find("request.sample_rate"), std::string::npos);
  r = quick();
  r.slip_distance = -0.01;
  EXPECT_NE(message(good, w, r).find("request.slip_distance"), std::string::npos);
  r = quick();
  r.slip_angle = 0.0;
  EXPECT_NE(message(good, w, r).find("request.slip_angle"), std::string::npos);
  r = quick();
  r.friction = 0.0;
  EXPECT_NE(message(good, w, r).find("request.friction"), std::string::npos);
  r = quick();
  r.closing_damping = 1.5;
  EXPECT_NE(message(good, w, r).find("request.closing_damping"), std::string::npos);
  r.closing_damping = -0.1;
  EXPECT_NE(message(good, w, r).find("request.closing_damping"), std::string::npos);
  r = quick();
  r.link_contact_pieces = 0;
  EXPECT_NE(message(good, w, r).find("request.link_contact_pieces"), std::string::npos);
  r = quick();
  r.equalize_time = -0.05;
  EXPECT_NE(message(good, w, r).find("request.equalize_time"), std::string::npos);
  Perturbation p;
  p.friction_scale = -1.0;
  EXPECT_THROW(execute_grasp(f.hand, f.object, good, w, quick(), p), InvalidArgument);
  TrialRequest t;
  t.trials = 0;
  EXPECT_THROW(run_trials(f.hand, f.object, {good}, w, quick(), t), InvalidArgument);
  t.trials = 2;
  t.friction_jitter = 1.5;
  EXPECT_THROW(run_trials(f.hand, f.object, {good}, w, quick(), t), InvalidArgument);
  EXPECT_THROW(run_trials(f.hand, f.object, {}, w, quick(), TrialRequest{}), InvalidArgument);
}

}  // namespace
}  // namespace taskwrench
