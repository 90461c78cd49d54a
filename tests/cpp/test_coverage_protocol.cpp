// The coverage protocol (coverage_protocol.hpp) on a toy backend whose breaking force is known:
// the bracket and the bisection, the snapshot use, the "not executed as planned" path and the
// refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <taskwrench/coverage_protocol.hpp>
#include <taskwrench/errors.hpp>

#include "planning_support.hpp"

namespace taskwrench {
namespace {

const std::string kAssets = TASKWRENCH_ASSETS_DIR;

// One closing joint that stalls at once, and an object that jumps 1 m along x at the first step
// whose applied force exceeds `breaking_force` (N); while its weight acts it drifts along x at
// `settle_drift` m/s. The snapshot keeps its pose.
struct CoverageToy : ExecutionBackend {
  VectorX q;
  double h = 1e-3, breaking_force = 7.3, settle_drift = 0.0, applied = 0.0;
  ObjectPose pose, saved;
  ObjectRegime regime;
  std::vector<ObjectRegime> regimes;
  int saves = 0, restores = 0;
  bool snapshots = true;

  double step_size() const override { return h; }
  VectorX joint_positions() override { return q; }
  void command_joints(const VectorX&, const VectorX&, const VectorX&) override {}
  void set_object_regime(const ObjectRegime& r) override {
    regime = r;
    regimes.push_back(r);
  }
  void apply_object_wrench(const Vec3& f, const Vec3&) override { applied = f.norm(); }
  void step() override {
    if (applied > breaking_force) pose.com.x() += 1.0;
    if (regime.weight && !regime.held) pose.com.x() += settle_drift * h;
    applied = 0.0;
  }
  ObjectPose object_pose() override { return pose; }
  PalmOverlap palm_overlap() override { return {}; }
  void translate_object(const Vec3& s) override { pose.com += s; }
  std::vector<LinkContact> links{{"finger", 3.0, 2}, {"thumb", 3.0, 1}, {"grazing", 0.01, 1}};
  std::vector<LinkContact> link_contacts() override { return links; }
  void save_state() override {
    if (!snapshots) ExecutionBackend::save_state();
    saved = pose;
    ++saves;
  }
  void restore_state() override {
    pose = saved;
    ++restores;
  }
};

struct Fixture {
  HandModel hand = load_hand(kAssets + "/hands/barrett_bh8_280.urdf");
  TriangleMesh mesh = testing::cylinder(0.02, 0.2, 24, 5);
  PlanningObject object = make_planning_object(mesh, unconstrained_thumb_regions(mesh));
  ExecutionGrasp grasp{Eigen::Isometry3d::Identity(),
                       VectorX::Zero(static_cast<Eigen::Index>(hand.joints.size()))};
  ExecutionRequest request = [] {
    ExecutionRequest r;
    r.settle_time = 0.05;
    r.close_time = 0.0;
    return coverage_execution_request(r);
  }();

  CoverageToy toy(const ExecutionSetup& s) const {
    CoverageToy b;
    b.q = s.start_joints;
    b.pose.com = s.object_com;
    return b;
  }
};

TEST(ExecCoverage, TheBisectionBracketsTheKnownBreakingScale) {
  const Fixture f;
  const ExecutionSetup s = execution_setup(f.hand, f.object, f.grasp, f.request, {});
  for (std::size_t j = 0; j < s.locked.size(); ++j) EXPECT_FALSE(s.locked[j]);  // backdrivable
  CoverageToy b = f.toy(s);
  CoverageRequest cov;
  cov.ramp_time = 0.01;
  cov.hold_time = 0.02;
  // Unit force along x (breaks above 7.3), 100 N along y (above 0.073), nothing (never), a
  // force too large for min_scale, and the first again.
  Wrenches w = Wrenches::Zero(5, 6);
  w(0, 0) = 1.0;
  w(1, 1) = 100.0;
  w(3, 2) = 1e6;
  w(4, 0) = 1.0;
  Progress progress;
  const CoverageResult r = run_coverage(b, f.hand, s, w, f.request, cov, &progress);
  ASSERT_TRUE(r.executed_as_planned);
  EXPECT_EQ(progress.done.load(), 5u);
  const double width0 = 4.0 / 64.0;  // bracket [4, 8] halved 6 times
  EXPECT_LE(r.brackets(0, 0), 7.3);
  EXPECT_GT(r.brackets(0, 1), 7.3);
  EXPECT_NEAR(r.brackets(0, 1) - r.brackets(0, 0), width0, 1e-15);
  EXPECT_EQ(r.breaking_scales[0], r.brackets(0, 0));
  EXPECT_EQ(r.holds[0], 4 + 6);  // 1, 2, 4 held, 8 broke, then the halvings
  // Downward: 1, 0.5, 0.25, 0.125 broke, 0.0625 held: [0.0625, 0.125] halved 6 times.
  EXPECT_LE(r.brackets(1, 0), 0.073);
  EXPECT_GT(r.brackets(1, 1), 0.073);
  EXPECT_NEAR(r.brackets(1, 1) - r.brackets(1, 0), 0.0625 / 64.0, 1e-15);
  EXPECT_EQ(r.holds[1], 5 + 6);
  // Censored at max_scale: held at 1024, no upper end, no halvings.
  EXPECT_EQ(r.brackets(2, 0), cov.max_scale);
  EXPECT_TRUE(std::isinf(r.brackets(2, 1)));
  EXPECT_EQ(r.holds[2], 11);
  // Broke even at min_scale: the bracket [0, min_scale] halved.
  EXPECT_EQ(r.brackets(3, 0), 0.0);
  EXPECT_NEAR(r.brackets(3, 1), cov.min_scale / 64.0, 1e-18);
  // Every hold starts from the one snapshot: the same wrench gives the same bracket.
  EXPECT_EQ(r.brackets(4, 0), r.brackets(0, 0));
  EXPECT_EQ(r.brackets(4, 1), r.brackets(0, 1));
  EXPECT_EQ(b.saves, 1);
  EXPECT_EQ(b.restores, r.holds.sum());
  // Closing held, then free and weighted (the wrenches hold no weight) in every hold.
  ASSERT_GE(b.regimes.size(), 2u);
  EXPECT_TRUE(b.regimes[0].held);
  EXPECT_FALSE(b.regimes[1].held);
  EXPECT_TRUE(b.regimes[1].weight);
  ASSERT_EQ(r.pressing_links.size(), 2u);  // the grazing link is below the floor
  EXPECT_EQ(r.pressing_links[0].link, "finger");
}

TEST(ExecCoverage, AGraspThatDriftsFromThePlannedPoseIsNotExecutedAsPlanned) {
  const Fixture f;
  const ExecutionSetup s = execution_setup(f.hand, f.object, f.grasp, f.request, {});
  CoverageToy b = f.toy(s);
  b.settle_drift = 0.5;  // 25 mm over the 50 ms settling, beyond 10 mm
  const CoverageResult r = run_coverage(b, f.hand, s, Wrenches::Identity(3, 6), f.request, {});
  EXPECT_FALSE(r.executed_as_planned);
  EXPECT_NEAR(r.close_slip_distance, 0.025, 1e-9);
  EXPECT_TRUE(r.breaking_scales.array().isNaN().all());
  EXPECT_EQ(r.holds.sum(), 0);
  EXPECT_EQ(b.saves, 0);
  // Beyond the slip threshold but within a wider closing threshold: executed.
  ExecutionRequest wide = f.request;
  wide.close_slip_distance = 0.03;
  CoverageToy b2 = f.toy(s);
  b2.settle_drift = 0.5;
  EXPECT_TRUE(run_coverage(b2, f.hand, s, Wrenches::Identity(1, 6), wide, {}).executed_as_planned);
  // An object that did not move because nothing touches it (no weight) is no grasp either.
  CoverageToy alone = f.toy(s);
  alone.links = {{"finger", 3.0, 2}, {"grazing", 0.01, 1}};
  const CoverageResult untouched = run_coverage(alone, f.hand, s, Wrenches::Identity(1, 6), f.request, {});
  EXPECT_EQ(untouched.close_slip_distance, 0.0);
  EXPECT_FALSE(untouched.executed_as_planned);
}

TEST(ExecCoverage, BadInputIsRefusedByName) {
  const Fixture f;
  const ExecutionSetup s = execution_setup(f.hand, f.object, f.grasp, f.request, {});
  const Wrenches w = Wrenches::Identity(2, 6);
  auto expect_invalid = [&](auto body, const std::string& part) {
    try {
      body();
      ADD_FAILURE() << "expected InvalidArgument naming " << part;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  auto with = [&](auto edit) {
    CoverageRequest c;
    edit(c);
    return c;
  };
  expect_invalid([&] { with([](CoverageRequest& c) { c.ramp_time = 0; }).validate(); }, "coverage.ramp_time");
  expect_invalid([&] { with([](CoverageRequest& c) { c.hold_time = -1; }).validate(); }, "coverage.hold_time");
  expect_invalid([&] { with([](CoverageRequest& c) { c.halvings = 0; }).validate(); }, "coverage.halvings");
  expect_invalid([&] { with([](CoverageRequest& c) { c.initial_scale = 0; }).validate(); },
                 "coverage.initial_scale");
  expect_invalid([&] { with([](CoverageRequest& c) { c.max_scale = 0.5; }).validate(); }, "coverage.max_scale");
  expect_invalid([&] { with([](CoverageRequest& c) { c.min_scale = 2.0; }).validate(); }, "coverage.min_scale");
  CoverageToy b = f.toy(s);
  expect_invalid([&] { run_coverage(b, f.hand, s, Wrenches::Zero(0, 6), f.request, {}); }, "wrenches");
  // A request that is not the coverage protocol's (a ratchet hand, a free closing object).
  ExecutionRequest ratchet = f.request;
  ratchet.backdrivable = false;
  expect_invalid([&] { run_coverage(b, f.hand, s, w, ratchet, {}); }, "coverage_execution_request");
  // A hand whose fingers close no joint has no torque-limited closing joint.
  HandModel still = f.hand;
  for (Finger& finger : still.fingers) finger.closing.setZero();
  const ExecutionSetup ss = execution_setup(still, f.object, f.grasp, f.request, {});
  expect_invalid([&] { run_coverage(b, still, ss, w, f.request, {}); }, "force-limited");
  // A backend without snapshots.
  CoverageToy plain = f.toy(s);
  plain.snapshots = false;
  expect_invalid([&] { run_coverage(plain, f.hand, s, w, f.request, {}); }, "save_state");
}

}  // namespace
}  // namespace taskwrench
