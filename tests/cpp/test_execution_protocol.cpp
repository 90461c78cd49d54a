// The execution protocol on its own (execution_protocol.hpp): the seeded draws pinned to golden
// values (so every compiler draws the same perturbations), and a toy backend of a few lines that
// drives the protocol deterministically through each phase and each way a trial ends.
#include <gtest/gtest.h>

#include <cmath>
#include <taskwrench/errors.hpp>
#include <taskwrench/execution_protocol.hpp>

#include "planning_support.hpp"

namespace taskwrench {
namespace {

const std::string kAssets = TASKWRENCH_ASSETS_DIR;

// The golden draws: trial_perturbation(seed, trial) with the default jitters (3 mm, 3 degrees,
// 20 %), written as exact hexadecimal doubles. They were computed by the Python copy of the draw
// that the MuJoCo harness used before the protocol was one (GCC's argument order, z then y then
// x), so they also pin that every earlier recorded perturbation is unchanged.
struct Golden {
  std::uint64_t seed;
  int trial;
  std::uint64_t trial_seed;
  double t[3], r[3], friction_scale;
};
const Golden kGolden[] = {
    {0, 0, 0x2d0f28c7e7e786b2ull,
     {-0x1.d1f1552b3ab5cp-10, -0x1.10535d26cb042p-15, 0x1.2ff711265ef3ep-11},
     {-0x1.5765b4659406fp-10, -0x1.ecfefa88d55b1p-9, -0x1.292594f1ae92fp-11}, 0x1.b883b6d8e8762p-1},
    {0, 1, 0x3c5b66874b9e8a84ull,
     {-0x1.09626a089ac96p-10, 0x1.5793ac5a491bfp-9, -0x1.e51577e158cb0p-12},
     {-0x1.f1514c82687d9p-10, -0x1.f30137e2a58e9p-6, -0x1.83090245774bap-10}, 0x1.2e0d623242e4ep+0},
    {0, 7, 0x3b20f285f6126b46ull,
     {0x1.42dd18b847140p-11, -0x1.15330a77c0b19p-11, 0x1.0d473d9ae823ep-12},
     {-0x1.79c18c38f291ap-8, -0x1.b17a6a291e069p-10, -0x1.dc4d991fcdba3p-9}, 0x1.3223661ff6d96p+0},
    {11, 0, 0x9fefbae6b6cb6c20ull,
     {-0x1.4ad96bcdfe625p-13, 0x1.76086c4a50635p-12, -0x1.92b3ed436d492p-10},
     {-0x1.85b6ab99e9a27p-10, 0x1.571000923a940p-7, -0x1.17049724e0c20p-6}, 0x1.2eee591c73575p+0},
    {123456789, 3, 0xde9af52f9b3f28d5ull,
     {0x1.dd9b9d5dc1f96p-11, -0x1.230e09b51c69cp-12, 0x1.7079cf119b98ep-9},
     {-0x1.97f148903c072p-7, -0x1.c5bdd9e682040p-6, -0x1.4d43cb2af2c4ap-7}, 0x1.22c77a53e9545p+0},
};

TEST(ExecProtocol, PerturbationsMatchTheGoldenDrawsBitForBit) {
  for (const Golden& g : kGolden) {
    TrialRequest req;
    req.seed = g.seed;
    std::uint64_t s = 0;
    const Perturbation p = trial_perturbation(req, g.trial, &s);
    EXPECT_EQ(s, g.trial_seed) << "seed " << g.seed << " trial " << g.trial;
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(p.translation[i], g.t[i]) << "seed " << g.seed << " trial " << g.trial << " t" << i;
      EXPECT_EQ(p.rotation[i], g.r[i]) << "seed " << g.seed << " trial " << g.trial << " r" << i;
    }
    EXPECT_EQ(p.friction_scale, g.friction_scale);
  }
  // The batch form gives the same draws, in trial order.
  TrialRequest req;
  req.trials = 8;
  const auto all = trial_perturbations(req);
  ASSERT_EQ(all.size(), 8u);
  EXPECT_EQ(all[7].second, kGolden[2].trial_seed);
  EXPECT_EQ(all[1].first.rotation[1], kGolden[1].r[1]);
}

// A toy backend: one closing joint that moves at its commanded velocity until it reaches
// `contact` (then it stalls), and an object whose COM drifts along x at `settle_drift` m/s while
// its weight acts and by `push` m per N of applied force per step in the disturbance phase.
// `press` > 0 is an elastic contact: the closing impact carries a finger `press` rad past
// `contact`, and once it is pressed that far the contact pushes it back to `contact` whenever
// its range lets it reopen (after which the motor alone holds it there: the impact's
// compression is gone).
struct ToyBackend : ExecutionBackend {
  int n = 0;
  VectorX q;
  double contact = 0.0, press = 0.0, settle_drift = 0.0, push = 0.0, h = 1e-3;
  VectorX lower, upper;
  std::vector<VectorX> lowers;  // the commanded lower bounds, per step
  bool released = false;        // a pressed finger has backed off: no press from then on
  double overlap = 0.0;  // the palm overlap left, m
  ObjectPose pose;
  ObjectRegime regime;
  Vec3 force = Vec3::Zero();
  int steps = 0, wrench_steps = 0;
  std::vector<ObjectRegime> regimes;

  double step_size() const override { return h; }
  VectorX joint_positions() override { return q; }
  VectorX velocity = VectorX::Zero(0);
  void command_joints(const VectorX& v, const VectorX& lo, const VectorX& hi) override {
    velocity = v;
    lower = lo;
    upper = hi;
    lowers.push_back(lo);
  }
  void set_object_regime(const ObjectRegime& r) override {
    regime = r;
    regimes.push_back(r);
  }
  void apply_object_wrench(const Vec3& f, const Vec3&) override {
    force = f;
    ++wrench_steps;
  }
  void step() override {
    ++steps;
    const double over = released ? 0.0 : press;
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      if (velocity[j] > 0.0) {
        q[j] = std::min(contact + over, q[j] + velocity[j] * h);
        if (over > 0.0 && q[j] >= contact + over && lower[j] < contact) q[j] = contact, released = true;
      } else if (velocity[j] < 0.0) {
        q[j] = std::max(-contact - over, q[j] + velocity[j] * h);
        if (over > 0.0 && q[j] <= -contact - over && upper[j] > -contact) q[j] = -contact, released = true;
      }
    }
    if (regime.weight) pose.com.x() += settle_drift * h;
    pose.com.x() += push * force.norm();
    force.setZero();
  }
  ObjectPose object_pose() override { return pose; }
  PalmOverlap palm_overlap() override { return {overlap, Vec3::UnitZ()}; }
  void translate_object(const Vec3& s) override {
    pose.com += s;
    overlap = 0.0;
  }
  std::vector<LinkContact> link_contacts() override { return {{"finger", 3.0, 2}, {"grazing", 0.01, 1}}; }
};

struct ToyFixture {
  HandModel hand = load_hand(kAssets + "/hands/barrett_bh8_280.urdf");
  TriangleMesh mesh = testing::cylinder(0.02, 0.2, 24, 5);
  PlanningObject object = make_planning_object(mesh, unconstrained_thumb_regions(mesh));
  ExecutionGrasp grasp{Eigen::Isometry3d::Identity(), VectorX::Zero(static_cast<Eigen::Index>(hand.joints.size()))};

  ToyBackend backend(const ExecutionSetup& s, double contact) const {
    ToyBackend b;
    b.q = s.start_joints;
    b.contact = contact;
    b.pose.com = s.object_com;
    return b;
  }
};

TEST(ExecProtocol, AToyBackendHoldsThroughEveryPhase) {
  const ToyFixture f;
  ExecutionRequest req;
  req.settle_time = 0.1;
  const ExecutionSetup s = execution_setup(f.hand, f.object, f.grasp, req, {});
  ToyBackend b = f.backend(s, 0.03);  // the fingers stall 0.03 rad past the grasp after preopen
  b.overlap = 2e-3;
  const Wrenches w = Wrenches::Zero(10, 6);
  const ExecutionResult r = run_protocol(b, f.hand, s, w, req);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.failure, "");
  EXPECT_TRUE(std::isnan(r.failure_time));
  // The palm overlap was cleared along its direction before the first step.
  EXPECT_NEAR(b.pose.com.z() - s.object_com.z(), 2e-3, 1e-15);
  // Closing: the fingers move 0.08 rad at 1 rad/s (stall at 80 ms), but closing lasts at least
  // close_time (0.25 s) and ends at the first 20 ms stall check after it.
  EXPECT_NEAR(r.close_duration, 0.26, 1e-12);
  // Phases: closing (free, weightless, damped), settle (weight), disturbance (weight: the
  // sequence holds none).
  ASSERT_EQ(b.regimes.size(), 3u);
  EXPECT_FALSE(b.regimes[0].weight);
  EXPECT_EQ(b.regimes[0].damping, req.closing_damping);
  EXPECT_TRUE(b.regimes[1].weight);
  EXPECT_TRUE(b.regimes[2].weight);
  // 10 samples at 100 Hz with a 1 ms step: 100 disturbance steps, each with a wrench.
  EXPECT_EQ(b.wrench_steps, 100);
  EXPECT_EQ(r.slip_trace.rows(), 10);
  EXPECT_EQ(b.steps, 260 + 100 + 100);
}

// equalize_time: the ratchet keeps the compression of the closing impact (the toy's `press`);
// released for equalize_time after the stall, the fingers back off to where the contact balances
// the motors, and the ratchet locks again there.
TEST(ExecProtocol, EqualizingReleasesTheRatchetAfterTheStallThenLocksWhereTheFingersAre) {
  const ToyFixture f;
  ExecutionRequest req;
  req.settle_time = 0.1;
  const ExecutionSetup s = execution_setup(f.hand, f.object, f.grasp, req, {});
  const Wrenches w = Wrenches::Zero(10, 6);
  auto closing_values = [&](const ToyBackend& b) {
    std::vector<double> out;
    for (Eigen::Index j = 0; j < b.q.size(); ++j)
      if (s.closing_rates[j] != 0.0) out.push_back(std::abs(b.q[j]));
    return out;
  };
  ToyBackend kept = f.backend(s, 0.03);
  kept.press = 0.01;
  const ExecutionResult r0 = run_protocol(kept, f.hand, s, w, req);
  ASSERT_TRUE(r0.success);
  const std::vector<double> pressed = closing_values(kept);
  ASSERT_FALSE(pressed.empty());
  for (double v : pressed) EXPECT_NEAR(v, 0.04, 1e-12);  // the ratchet kept the impact's 0.01

  req.equalize_time = 0.05;
  ToyBackend relaxed = f.backend(s, 0.03);
  relaxed.press = 0.01;
  const ExecutionResult r1 = run_protocol(relaxed, f.hand, s, w, req);
  ASSERT_TRUE(r1.success);
  for (double v : closing_values(relaxed)) EXPECT_NEAR(v, 0.03, 1e-12);  // backed off to contact
  EXPECT_NEAR(r1.close_duration, r0.close_duration + 0.05, 1e-12);
  EXPECT_EQ(relaxed.steps, kept.steps + 50);
  // During the 50 equalizing steps the closing joints' lower bounds are their ranges; after, the
  // ratchet locks at the backed-off values.
  const auto stall = static_cast<std::size_t>(std::lround(r0.close_duration / relaxed.h));
  for (Eigen::Index j = 0; j < relaxed.q.size(); ++j) {
    if (!(s.closing_rates[j] > 0.0)) continue;
    EXPECT_NEAR(relaxed.lowers[stall - 1][j], 0.04, 1e-12);  // the ratchet before it
    for (std::size_t i = stall; i < stall + 50; ++i) EXPECT_EQ(relaxed.lowers[i][j], s.range_lower[j]);
    EXPECT_NEAR(relaxed.lowers[stall + 50][j], 0.03, 1e-12);
    EXPECT_NEAR(relaxed.lowers.back()[j], 0.03, 1e-12);
  }

  // A backdrivable hand has no ratchet to release: no equalizing steps.
  ExecutionRequest bd = req;
  bd.backdrivable = true;
  ToyBackend servo = f.backend(s, 0.03);
  const ExecutionResult r2 = run_protocol(servo, f.hand, s, w, bd);
  EXPECT_NEAR(r2.close_duration, 0.26, 1e-12);

  for (double bad : {-0.1, std::nan("")}) {
    ExecutionRequest r = req;
    r.equalize_time = bad;
    ToyBackend b = f.backend(s, 0.03);
    try {
      run_protocol(b, f.hand, s, w, r);
      ADD_FAILURE() << "equalize_time " << bad << " was accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("request.equalize_time"), std::string::npos) << e.what();
    }
  }
}

TEST(ExecProtocol, AToyBackendFailsInTheSettlePhaseAtTheThreshold) {
  const ToyFixture f;
  ExecutionRequest req;
  req.settle_time = 0.5;
  const ExecutionSetup s = execution_setup(f.hand, f.object, f.grasp, req, {});
  ToyBackend b = f.backend(s, 0.0);
  b.settle_drift = 0.15;  // 0.15 m/s: crosses 10 mm in the 67th step
  const ExecutionResult r = run_protocol(b, f.hand, s, Wrenches::Zero(5, 6), req);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, "settle");
  EXPECT_NEAR(r.failure_time, 0.067, 1e-9);  // the first step beyond 10 mm
  EXPECT_EQ(b.wrench_steps, 0);              // stopped at the failure
  EXPECT_GT(r.settle_slip_distance, req.slip_distance);
}

TEST(ExecProtocol, AToyBackendFailsUnderTheDisturbanceAndRecordsItsTrace) {
  const ToyFixture f;
  ExecutionRequest req;
  req.settle_time = 0.1;
  const ExecutionSetup s = execution_setup(f.hand, f.object, f.grasp, req, {});
  ToyBackend b = f.backend(s, 0.0);
  b.push = 1.1e-4;  // 0.11 mm per N per step: 5 N moves it 0.55 mm a step, 10 mm in the 19th
  Wrenches w = Wrenches::Zero(10, 6);
  w.col(0).setConstant(5.0);
  const ExecutionResult r = run_protocol(b, f.hand, s, w, req);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, "disturbance");
  EXPECT_NEAR(r.failure_time, 0.019, 1e-9);
  EXPECT_EQ(r.slip_trace.rows(), 2);  // sample 0 complete (10 steps), sample 1 up to the failure
  EXPECT_NEAR(r.slip_trace(0, 0), 0.0055, 1e-12);
  // Without stop_at_failure the whole sequence runs and the failure stays the first one.
  req.stop_at_failure = false;
  ToyBackend all = f.backend(s, 0.0);
  all.push = 1.1e-4;
  const ExecutionResult r2 = run_protocol(all, f.hand, s, w, req);
  EXPECT_EQ(r2.failure, "disturbance");
  EXPECT_EQ(r2.slip_trace.rows(), 10);
  EXPECT_NEAR(r2.max_slip_distance, 0.055, 1e-12);
}

TEST(ExecProtocol, TheDriveRatchetsClosingJointsAndLocksHoldingOnes) {
  const ToyFixture f;
  ExecutionRequest req;
  const int spread = f.hand.joint_index("f1_spread_joint");
  const int prox = f.hand.joint_index("f1_prox_joint");
  ExecutionGrasp grasp = f.grasp;
  grasp.joints[prox] = 0.5;  // mid-range, so the preopened start is not clamped at the limit
  const ExecutionSetup s = execution_setup(f.hand, f.object, grasp, req, {});
  EXPECT_TRUE(s.locked[static_cast<std::size_t>(spread)]);
  EXPECT_FALSE(s.locked[static_cast<std::size_t>(prox)]);
  EXPECT_NEAR(s.start_joints[prox], 0.5 - req.preopen * s.closing_rates[prox], 1e-15);
  struct Recorder : ToyBackend {
    VectorX lower, upper;
    void command_joints(const VectorX& v, const VectorX& lo, const VectorX& hi) override {
      velocity = v;
      lower = lo;
      upper = hi;
    }
  } b;
  b.q = s.start_joints;
  b.contact = 0.6;
  const ClosingState c = run_closing(b, f.hand, s, req);
  // The spread is locked at its grasp value; the proximal joint's open side follows it closed.
  EXPECT_EQ(b.lower[spread], 0.0);
  EXPECT_EQ(b.upper[spread], 0.0);
  EXPECT_EQ(b.velocity[spread], 0.0);
  EXPECT_NEAR(b.lower[prox], 0.6, 1e-15);
  EXPECT_EQ(b.upper[prox], s.range_upper[prox]);
  EXPECT_EQ(b.velocity[prox], s.closing_rates[prox] * req.closing_speed);
  // The diagnosis leaves out links pressing less than the floor.
  ASSERT_EQ(c.links.size(), 1u);
  EXPECT_EQ(c.links[0].link, "finger");
}

// The protocol measures how far an engine lets a ratcheted joint reopen: the toy's finger is
// pushed back `give` rad past its ratchet once it has stalled (what Bullet's solver lets
// through under contact load), and the closing state reports exactly that; a toy that holds
// reports 0, and a backdrivable hand has no ratchet to measure.
TEST(ExecProtocol, TheClosingStateReportsHowFarAJointReopenedPastItsRatchet) {
  const ToyFixture f;
  ExecutionRequest req;
  const int prox = f.hand.joint_index("f1_prox_joint");
  ExecutionGrasp grasp = f.grasp;
  grasp.joints[prox] = 0.5;
  const ExecutionSetup s = execution_setup(f.hand, f.object, grasp, req, {});
  struct Giving : ToyBackend {
    double give = 0.0;
    int at_contact = 0;  // steps the finger has stood at the contact
    void step() override {
      ToyBackend::step();
      for (Eigen::Index j = 0; j < q.size(); ++j)
        if (velocity[j] > 0.0 && q[j] >= contact && ++at_contact == 5)
          q[j] = contact - give;  // pushed back open once, after the protocol saw it closed
    }
  };
  for (const double give : {0.0, 0.03}) {
    Giving b;
    b.q = s.start_joints;
    b.contact = 0.6;
    b.give = give;
    const ClosingState c = run_closing(b, f.hand, s, req);
    EXPECT_NEAR(c.ratchet_reopening, give, 1e-12) << "give " << give;
  }
  req.backdrivable = true;
  Giving b;
  b.q = s.start_joints;
  b.contact = 0.6;
  b.give = 0.03;
  EXPECT_EQ(run_closing(b, f.hand, s, req).ratchet_reopening, 0.0);
}

TEST(ExecProtocol, ABackendStepLongerThanASamplePeriodIsRefused) {
  const ToyFixture f;
  ExecutionRequest req;
  const ExecutionSetup s = execution_setup(f.hand, f.object, f.grasp, req, {});
  ToyBackend b = f.backend(s, 0.0);
  b.h = 0.02;  // 50 Hz against 100 Hz samples
  EXPECT_THROW(run_protocol(b, f.hand, s, Wrenches::Zero(3, 6), req), InvalidArgument);
  b.h = std::nan("");
  EXPECT_THROW(run_protocol(b, f.hand, s, Wrenches::Zero(3, 6), req), InvalidArgument);
}

}  // namespace
}  // namespace taskwrench
