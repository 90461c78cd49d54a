// Hand models: URDF + sidecar loading, mimic couplings, forward kinematics against positions
// computed by hand from FACTS.md, and every bad input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <taskwrench/hand_model.hpp>
#include <taskwrench/mesh.hpp>

#include "model_support.hpp"

namespace taskwrench {
namespace {

using model_testing::assets_dir;
using model_testing::expect_invalid;
using model_testing::TempDir;

constexpr double kFk = 1e-12;  // FK is a short product of exact rotations

const HandModel& barrett() {
  static const HandModel hand =
      load_hand((assets_dir() / "hands" / "barrett_bh8_280.urdf").string());
  return hand;
}

const HandModel& shadow() {
  static const HandModel hand = load_hand((assets_dir() / "hands" / "shadow_hand.urdf").string());
  return hand;
}

Vec3 position(const HandModel& hand, const std::vector<Eigen::Isometry3d>& poses,
              const std::string& link) {
  const int l = hand.link_index(link);
  EXPECT_GE(l, 0) << link;
  return poses[l].translation();
}

// --- Barrett BH8-280 ------------------------------------------------------------------------

// Fingertip of F1/F2 by hand (FACTS.md): spread pivot at (+-0.025, 0, 0.0415); the proximal
// joint 0.05 m out along the finger's radial direction r = (+-sin s, cos s, 0) and 0.0339 m up;
// links of 0.070 and 0.050 m that close towards -r; distal angle = proximal / 3.
Vec3 barrett_f12_tip(double side, double spread, double prox) {
  const Vec3 r(side * std::sin(spread), std::cos(spread), 0.0), z(0, 0, 1);
  const Vec3 knuckle = Vec3(side * 0.025, 0, 0.0415) + 0.05 * r + 0.0339 * z;
  const double dist = prox / 3.0;
  return knuckle + 0.070 * (std::cos(prox) * z - std::sin(prox) * r) +
         0.050 * (std::cos(prox + dist) * z - std::sin(prox + dist) * r);
}

// F3 (the thumb): knuckle at (0, -0.05, 0.0754), closing towards +y.
Vec3 barrett_f3_tip(double prox, double dist) {
  const Vec3 y(0, 1, 0), z(0, 0, 1);
  return Vec3(0, -0.05, 0.0754) + 0.070 * (std::cos(prox) * z + std::sin(prox) * y) +
         0.050 * (std::cos(prox + dist) * z + std::sin(prox + dist) * y);
}

VectorX barrett_q(double spread, double p1, double p2, double p3) {
  const HandModel& h = barrett();
  VectorX q = VectorX::Zero(h.n_dofs());
  q[h.dof_index("f1_spread_joint")] = spread;
  q[h.dof_index("f1_prox_joint")] = p1;
  q[h.dof_index("f2_prox_joint")] = p2;
  q[h.dof_index("f3_prox_joint")] = p3;
  return q;
}

TEST(ModelBarrett, StructureLimitsAndSidecar) {
  const HandModel& h = barrett();
  EXPECT_EQ(h.name, "barrett_bh8_280");
  EXPECT_EQ(h.n_dofs(), 4);  // one spread + three proximal joints; the rest are mimics
  EXPECT_EQ(h.links[h.root_link].name, "palm");
  EXPECT_EQ(h.palm_link, h.link_index("palm"));
  const Joint& f2_spread = h.joints[h.joint_index("f2_spread_joint")];
  EXPECT_EQ(f2_spread.mimic_joint, h.joint_index("f1_spread_joint"));
  EXPECT_EQ(f2_spread.multiplier, 1.0);
  const Joint& dist = h.joints[h.joint_index("f3_dist_joint")];
  EXPECT_EQ(dist.mimic_joint, h.joint_index("f3_prox_joint"));
  EXPECT_NEAR(dist.multiplier, 1.0 / 3.0, 1e-11);
  EXPECT_NEAR(h.upper_limits()[h.dof_index("f1_prox_joint")], 140.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(h.upper_limits()[h.dof_index("f1_spread_joint")], M_PI, 1e-9);
  EXPECT_NEAR(dist.upper, 48.0 * M_PI / 180.0, 1e-9);
  expect_invalid([&] { h.dof_index("f3_dist_joint"); }, {"f3_dist_joint", "mimic"});
  // F3 has no spread joint: its chain from the palm is proximal, distal, tip.
  ASSERT_EQ(h.thumb.joints.size(), 3u);
  EXPECT_EQ(h.joints[h.thumb.joints[0]].name, "f3_prox_joint");
  EXPECT_EQ(h.thumb.tip_link, h.link_index("f3_tip"));
  ASSERT_EQ(h.fingers.size(), 3u);
  EXPECT_EQ(h.fingers[0].closing[h.dof_index("f1_prox_joint")], 1.0);
  EXPECT_EQ(h.fingers[0].closing.cwiseAbs().sum(), 1.0);
  ASSERT_EQ(h.clutch.pairs.size(), 3u);
  EXPECT_NEAR(h.clutch.ratio, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(h.clutch.distal_limit, 48.0 * M_PI / 180.0, 1e-9);
  ASSERT_EQ(h.grasp_types.size(), 2u);
  EXPECT_TRUE(h.grasp_types[0].name == "power" && h.grasp_types[0].palm_contact);
  EXPECT_TRUE(h.grasp_types[1].name == "precision" && h.grasp_types[1].fingertips_only);
  // Palm from FACTS.md: a 0.089 x 0.1095 m footprint, here the hull of a round-ended plate
  // (its mesh beside the URDF) under F3's round knuckle, a cylinder about F3's proximal axis.
  const Link& palm = h.links[h.palm_link];
  ASSERT_EQ(palm.collisions.size(), 2u);
  EXPECT_EQ(palm.collisions[0].shape.type, ShapeType::Cylinder);
  EXPECT_LT((palm.collisions[0].origin.translation() - Vec3(0, -0.05, 0.0754)).norm(), 1e-12);
  EXPECT_LT((palm.collisions[0].origin.linear() * Vec3::UnitZ() - Vec3::UnitX()).norm(), 1e-9);
  const Shape& plate = palm.collisions[1].shape;
  ASSERT_EQ(plate.type, ShapeType::ConvexHull);
  const Eigen::RowVector3d lo = plate.points.colwise().minCoeff(), hi = plate.points.colwise().maxCoeff();
  EXPECT_LT((hi - lo - Eigen::RowVector3d(0.089, 0.1095, 0.066)).norm(), 1e-9);
  // Round-ended: no hull point near the corners of the bounding rectangle.
  for (Eigen::Index i = 0; i < plate.points.rows(); ++i)
    EXPECT_GT(std::hypot(0.0445 - std::abs(plate.points(i, 0)), 0.05475 - std::abs(plate.points(i, 1))), 0.01);
  // The finger links are capsules (half length between the cap centres), none a box.
  for (const char* f : {"f1", "f2", "f3"}) {
    const Shape& dist = h.links[h.link_index(std::string(f) + "_dist_link")].collisions.at(0).shape;
    EXPECT_EQ(dist.type, ShapeType::Capsule);
    EXPECT_EQ(dist.half_sizes.head<2>(), Eigen::Vector2d(0.008, 0.017));
  }
  for (const Link& link : h.links)
    for (const LinkCollision& c : link.collisions) EXPECT_NE(c.shape.type, ShapeType::Box) << link.name;
}

// The first bundled model, kept as barrett_boxes: one box palm of the FACTS.md footprint.
TEST(ModelBarrett, TheBoxModelKeepsItsBoxPalm) {
  const HandModel h = load_hand((assets_dir() / "hands" / "barrett_boxes.urdf").string());
  EXPECT_EQ(h.name, "barrett_boxes");
  EXPECT_EQ(h.n_dofs(), barrett().n_dofs());
  const Link& palm = h.links[h.palm_link];
  ASSERT_EQ(palm.collisions.size(), 1u);
  // The URDF gives full sides; the model keeps half extents.
  EXPECT_EQ(palm.collisions[0].shape.type, ShapeType::Box);
  EXPECT_NEAR(palm.collisions[0].shape.half_sizes.x(), 0.089 / 2, 1e-12);
  EXPECT_NEAR(palm.collisions[0].shape.half_sizes.y(), 0.1095 / 2, 1e-12);
}

TEST(ModelBarrett, FingertipsAtZeroMatchPublishedDimensions) {
  const HandModel& h = barrett();
  const auto poses = link_poses(h, VectorX::Zero(h.n_dofs()));
  // Knuckles 0.0754 m above the palm base, fingers 0.070 + 0.050 m long, straight up.
  EXPECT_LT((position(h, poses, "f1_tip") - Vec3(0.025, 0.05, 0.1954)).norm(), kFk);
  EXPECT_LT((position(h, poses, "f2_tip") - Vec3(-0.025, 0.05, 0.1954)).norm(), kFk);
  EXPECT_LT((position(h, poses, "f3_tip") - Vec3(0.0, -0.05, 0.1954)).norm(), kFk);
}

TEST(ModelBarrett, FingertipsAtKnownJointValues) {
  const HandModel& h = barrett();
  for (const auto& [spread, p1, p2, p3] :
       {std::tuple{M_PI / 2, M_PI / 2, 0.3, 1.2}, std::tuple{M_PI / 3, 2.0, 2.44, 0.0},
        std::tuple{0.1, 0.7, 1.0, 2.44}}) {
    SCOPED_TRACE(spread);
    const auto poses = link_poses(h, barrett_q(spread, p1, p2, p3));
    EXPECT_LT((position(h, poses, "f1_tip") - barrett_f12_tip(+1, spread, p1)).norm(), kFk);
    EXPECT_LT((position(h, poses, "f2_tip") - barrett_f12_tip(-1, spread, p2)).norm(), kFk);
    EXPECT_LT((position(h, poses, "f3_tip") - barrett_f3_tip(p3, p3 / 3.0)).norm(), kFk);
  }
  // One by hand in numbers: F1 at spread 90 deg, proximal 90 deg (distal 30 deg): the knuckle is
  // at (0.075, 0, 0.0754); the proximal link lies along -x, the distal link 30 degrees past it.
  const Vec3 tip = position(h, link_poses(h, barrett_q(M_PI / 2, M_PI / 2, 0, 0)), "f1_tip");
  EXPECT_LT((tip - Vec3(0.075 - 0.070 - 0.050 * std::cos(M_PI / 6), 0.0,
                        0.0754 - 0.050 * std::sin(M_PI / 6)))
                .norm(),
            kFk);
}

TEST(ModelBarrett, MimicCouplingsFollowTheirLeaders) {
  const HandModel& h = barrett();
  const VectorX all = joint_positions(h, barrett_q(0.8, 1.5, 0.9, 2.1));
  EXPECT_EQ(all[h.joint_index("f2_spread_joint")], 0.8);
  EXPECT_NEAR(all[h.joint_index("f1_dist_joint")], 0.5, 1e-12);
  EXPECT_NEAR(all[h.joint_index("f2_dist_joint")], 0.3, 1e-12);
  EXPECT_NEAR(all[h.joint_index("f3_dist_joint")], 0.7, 1e-12);
  EXPECT_EQ(all[h.joint_index("f3_tip_joint")], 0.0);
}

TEST(ModelBarrett, ClutchBreaksTheCouplingThroughFullJointValues) {
  // The proximal link stopped at 0.4 rad; the distal keeps closing to 0.8 rad on its own.
  const HandModel& h = barrett();
  VectorX all = joint_positions(h, barrett_q(0, 0, 0, 0.4));
  all[h.joint_index("f3_dist_joint")] = 0.8;
  const auto poses = link_poses_from_joints(h, all);
  EXPECT_LT((position(h, poses, "f3_tip") - barrett_f3_tip(0.4, 0.8)).norm(), kFk);
  expect_invalid([&] { link_poses_from_joints(h, VectorX::Zero(3)); }, {"joint_values", "got 3"});
}

TEST(ModelKinematics, AWorkspaceGivesTheSamePosesAndIsReusedWithoutReallocating) {
  // The workspace form against the allocating one, on both hands, at random postures: the same
  // values bit for bit; after the first call the workspace keeps its storage.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const HandModel* h : {&barrett(), &shadow()}) {
    KinematicsWorkspace ws;
    const Eigen::Isometry3d* storage = nullptr;
    for (int trial = 0; trial < 5; ++trial) {
      VectorX q(h->n_dofs());
      for (int d = 0; d < h->n_dofs(); ++d) {
        const double lo = h->lower_limits()[d], hi = h->upper_limits()[d];
        q[d] = lo + u(rng) * (hi - lo);
      }
      Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
      root.linear() = Eigen::AngleAxisd(u(rng), Vec3(1, 2, 3).normalized()).toRotationMatrix();
      root.translation() = Vec3(u(rng), u(rng), u(rng));
      const VectorX all = joint_positions(*h, q);
      const auto fresh = link_poses_from_joints(*h, all, root);
      const auto& reused = link_poses_from_joints(*h, all, root, ws);
      EXPECT_EQ(&reused, &ws.link_poses);
      ASSERT_EQ(reused.size(), fresh.size());
      for (std::size_t l = 0; l < fresh.size(); ++l)
        EXPECT_EQ(reused[l].matrix(), fresh[l].matrix()) << h->name << " link " << l;
      if (storage) EXPECT_EQ(ws.link_poses.data(), storage);
      storage = ws.link_poses.data();
    }
    expect_invalid([&] { link_poses_from_joints(*h, VectorX::Zero(3), Eigen::Isometry3d::Identity(), ws); },
                   {"joint_values", "got 3"});
  }
}

TEST(ModelBarrett, WristFollowsTheThumbTip) {
  const HandModel& h = barrett();
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    target.translation() = Vec3(g(rng), g(rng), g(rng)) * 0.1;
    const VectorX q = barrett_q(0.5, 0.3, 0.6, 0.2 * trial);
    const Eigen::Isometry3d root = root_pose_for_thumb(h, q, target);
    const auto poses = link_poses(h, q, root);
    const Eigen::Isometry3d thumb = poses[h.thumb.tip_link] * thumb_contact_frame(h);
    EXPECT_LT((thumb.matrix() - target.matrix()).norm(), 1e-12);
  }
  // The contact frame: on F3's pad (+y of its links), pointing along the finger.
  const auto poses = link_poses(h, VectorX::Zero(h.n_dofs()));
  const Eigen::Isometry3d pad = poses[h.thumb.tip_link] * thumb_contact_frame(h);
  EXPECT_LT((pad.translation() - Vec3(0, -0.05 + 0.008, 0.1954 - 0.012)).norm(), kFk);
  EXPECT_LT((pad.linear().col(0) - Vec3(0, 1, 0)).norm(), kFk);
  EXPECT_LT((pad.linear().col(2) - Vec3(0, 0, 1)).norm(), kFk);
}

TEST(ModelBarrett, RejectsWrongJointVectors) {
  const HandModel& h = barrett();
  expect_invalid([&] { link_poses(h, VectorX::Zero(3)); }, {"q", "expected 4", "got 3"});
  VectorX q = VectorX::Zero(4);
  q[2] = std::nan("");
  expect_invalid([&] { joint_positions(h, q); }, {"q", "finite"});
  q[2] = 9.0;
  EXPECT_NEAR(clamp_to_limits(h, q)[2], 140.0 * M_PI / 180.0, 1e-9);
}

// --- Shadow hand ------------------------------------------------------------------------------

// Position of a link in the palm frame.
Vec3 in_palm(const HandModel& h, const VectorX& q, const std::string& link) {
  const auto poses = link_poses(h, q);
  return poses[h.palm_link].inverse() * position(h, poses, link);
}

TEST(ModelShadow, TwentyFourJointsTwentyActuated) {
  const HandModel& h = shadow();
  int moving = 0;
  for (const Joint& j : h.joints) moving += j.type != JointType::Fixed;
  EXPECT_EQ(moving, 24);
  EXPECT_EQ(h.n_dofs(), 20);  // J1 of each of the four fingers follows its J2
  for (const char* f : {"FF", "MF", "RF", "LF"}) {
    const Joint& j1 = h.joints[h.joint_index(std::string(f) + "J1")];
    EXPECT_EQ(j1.mimic_joint, h.joint_index(std::string(f) + "J2"));
  }
  const auto deg = [](double d) { return d * M_PI / 180.0; };
  EXPECT_NEAR(h.lower_limits()[h.dof_index("WRJ1")], deg(-40), 1e-9);
  EXPECT_NEAR(h.upper_limits()[h.dof_index("WRJ2")], deg(10), 1e-9);
  EXPECT_NEAR(h.lower_limits()[h.dof_index("FFJ3")], deg(-15), 1e-9);
  EXPECT_NEAR(h.upper_limits()[h.dof_index("LFJ5")], deg(45), 1e-9);
  EXPECT_NEAR(h.upper_limits()[h.dof_index("THJ5")], deg(60), 1e-9);
  EXPECT_NEAR(h.upper_limits()[h.dof_index("THJ4")], deg(70), 1e-9);
  EXPECT_EQ(h.links[h.root_link].name, "forearm");
  EXPECT_EQ(h.fingers.size(), 5u);
}

TEST(ModelShadow, FingertipLengthsAndKnuckles) {
  const HandModel& h = shadow();
  const VectorX zero = VectorX::Zero(h.n_dofs());
  const double len = 0.045 + 0.025 + 0.026;  // proximal + middle + distal (FACTS.md)
  EXPECT_LT((in_palm(h, zero, "fftip") - Vec3(0.033, 0, 0.095 + len)).norm(), kFk);
  EXPECT_LT((in_palm(h, zero, "mftip") - Vec3(0.011, 0, 0.099 + len)).norm(), kFk);
  EXPECT_LT((in_palm(h, zero, "rftip") - Vec3(-0.011, 0, 0.095 + len)).norm(), kFk);
  EXPECT_LT((in_palm(h, zero, "lftip") - Vec3(-0.033, 0, 0.0207 + 0.0658 + len)).norm(), kFk);
  // Thumb: base at (0.034, -0.0086, 0.029) turned 45 degrees about y, links 38 + 32 mm and our
  // 27.5 mm distal estimate, straight along the base's z = (sin 45, 0, cos 45).
  const double th = 0.038 + 0.032 + 0.0275, c = std::sqrt(0.5);
  EXPECT_LT((in_palm(h, zero, "thtip") - Vec3(0.034 + th * c, -0.0086, 0.029 + th * c)).norm(), kFk);
}

TEST(ModelShadow, FingerFlexionTowardsThePalm) {
  const HandModel& h = shadow();
  VectorX q = VectorX::Zero(h.n_dofs());
  q[h.dof_index("FFJ3")] = M_PI / 2;  // the whole finger points to the palm's front (-y)
  EXPECT_LT((in_palm(h, q, "fftip") - Vec3(0.033, -0.096, 0.095)).norm(), kFk);
  q.setZero();
  q[h.dof_index("FFJ2")] = M_PI / 2;  // J1 follows: middle along -y, distal back along -z
  EXPECT_LT((in_palm(h, q, "fftip") - Vec3(0.033, -0.025, 0.095 + 0.045 - 0.026)).norm(), kFk);
  q.setZero();
  q[h.dof_index("FFJ4")] = 0.2;  // abduction away from the middle finger (+x)
  const Vec3 tip = in_palm(h, q, "fftip");
  EXPECT_LT((tip - Vec3(0.033 + 0.096 * std::sin(0.2), 0, 0.095 + 0.096 * std::cos(0.2))).norm(), kFk);
  // The wrist moves the palm but not the finger's position in the palm frame.
  q[h.dof_index("WRJ1")] = -0.5;
  q[h.dof_index("WRJ2")] = 0.1;
  EXPECT_LT((in_palm(h, q, "fftip") - tip).norm(), 1e-12);
}

TEST(ModelShadow, SynergiesSpanASmallPostureSpace) {
  const HandModel& h = shadow();
  ASSERT_EQ(h.synergies.basis.rows(), 2);
  ASSERT_EQ(h.synergies.basis.cols(), h.n_dofs());
  EXPECT_FALSE(h.synergies.note.empty());
  // Authored orthonormal; the wrist is not part of a grasp posture.
  const MatrixXr gram = h.synergies.basis * h.synergies.basis.transpose();
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(2, 2)).norm(), 1e-5);
  EXPECT_EQ(h.synergies.basis(0, h.dof_index("WRJ1")), 0.0);
  EXPECT_EQ(h.synergies.basis(1, h.dof_index("WRJ2")), 0.0);
  // The first synergy flexes every finger; the second spreads them.
  for (const char* j : {"FFJ3", "MFJ3", "RFJ3", "LFJ3", "FFJ2"})
    EXPECT_GT(h.synergies.basis(0, h.dof_index(j)), 0.0) << j;
  EXPECT_GT(h.synergies.basis(1, h.dof_index("FFJ4")), 0.0);
  EXPECT_GT(h.synergies.basis(1, h.dof_index("LFJ4")), 0.0);
  const VectorX mean = synergy_posture(h, VectorX::Zero(2));
  EXPECT_LT((mean - clamp_to_limits(h, h.synergies.mean)).norm(), 1e-15);
  const VectorX bent = synergy_posture(h, Eigen::Vector2d(0.5, 0.0));
  const int ffj3 = h.dof_index("FFJ3");
  EXPECT_NEAR(bent[ffj3], h.synergies.mean[ffj3] + 0.5 * h.synergies.basis(0, ffj3), 1e-15);
  // Far along a synergy every joint stays inside its limits.
  const VectorX far = synergy_posture(h, Eigen::Vector2d(50.0, -50.0));
  EXPECT_TRUE((far.array() <= h.upper_limits().array()).all());
  EXPECT_TRUE((far.array() >= h.lower_limits().array()).all());
  expect_invalid([&] { synergy_posture(h, VectorX::Zero(3)); }, {"coefficients", "expected 2"});
  expect_invalid([&] { synergy_posture(barrett(), VectorX::Zero(2)); }, {"synergies"});
}

// --- generic URDF features and bad input ------------------------------------------------------

const char* kSidecar = R"({"palm_link": "base", "thumb": {"tip_link": "tip"}})";

std::string urdf(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"test_hand\">\n" + body + "</robot>\n";
}

TEST(ModelUrdf, PrismaticContinuousSphereCylinderAndMeshGeometry) {
  TempDir dir;
  // A 2 x 4 x 6 box mesh beside the URDF, scaled by 0.01: hull vertices at +-0.01, 0.02, 0.03.
  save_mesh(model_testing::box_mesh(Vec3(2, 4, 6)), dir.file("box.stl"));
  const std::string path = dir.write("hand.urdf", urdf(R"(
  <link name="base">
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <link name="slider">
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.05"/></geometry></collision>
  </link>
  <link name="tip">
    <collision><geometry><mesh filename="box.stl" scale="0.01 0.01 0.01"/></geometry></collision>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="slider"/><origin xyz="0 0 0.1"/><axis xyz="0 0 2"/>
    <limit lower="0" upper="0.05" effort="1" velocity="1"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="slider"/><child link="tip"/><origin xyz="0.1 0 0"/><axis xyz="0 0 1"/>
  </joint>
)"));
  const HandModel h = load_hand(path, dir.write("hand.hand.json", kSidecar));
  ASSERT_EQ(h.n_dofs(), 2);
  const int spin = h.dof_index("spin");
  EXPECT_TRUE(std::isinf(h.lower_limits()[spin]) && std::isinf(h.upper_limits()[spin]));
  VectorX q(2);
  q[h.dof_index("slide")] = 0.03;
  q[spin] = M_PI / 2;
  const auto poses = link_poses(h, q);
  EXPECT_LT((poses[h.link_index("slider")].translation() - Vec3(0, 0, 0.13)).norm(), kFk);
  EXPECT_LT((poses[h.link_index("tip")].translation() - Vec3(0.1, 0, 0.13)).norm(), kFk);
  EXPECT_LT((poses[h.link_index("tip")].linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), kFk);
  const Shape& sphere = h.links[h.link_index("base")].collisions.at(0).shape;
  EXPECT_EQ(sphere.type, ShapeType::Sphere);
  EXPECT_EQ(sphere.half_sizes.x(), 0.02);
  // A URDF cylinder's length is full; the model keeps the half length.
  const LinkCollision& cyl = h.links[h.link_index("slider")].collisions.at(0);
  EXPECT_EQ(cyl.shape.type, ShapeType::Cylinder);
  EXPECT_EQ(cyl.shape.half_sizes.head<2>(), Eigen::Vector2d(0.01, 0.025));
  EXPECT_NEAR(cyl.origin.translation().z(), 0.1, 1e-15);
  const LinkCollision& mesh = h.links[h.link_index("tip")].collisions.at(0);
  EXPECT_EQ(mesh.shape.type, ShapeType::ConvexHull);
  EXPECT_EQ(mesh.mesh_file, dir.file("box.stl"));
  ASSERT_EQ(mesh.shape.points.rows(), 8);
  for (Eigen::Index v = 0; v < 8; ++v)
    EXPECT_LT((mesh.shape.points.row(v).cwiseAbs() - Eigen::RowVector3d(0.01, 0.02, 0.03)).norm(), 1e-8);
  // The default sidecar is <urdf stem>.hand.json beside the URDF.
  EXPECT_EQ(load_hand(path).sidecar_path, dir.file("hand.hand.json"));
}

// The pybullet / Drake <capsule radius length> extension: length between the cap centres, any
// collision of a link, self-closing or not; a capsule of a visual is read past (urdfdom would
// refuse the unknown element), and the urdfdom cylinders keep their own type.
TEST(ModelUrdf, CapsuleGeometryIsTheExtensionsCapsule) {
  TempDir dir;
  const std::string path = dir.write("capsules.urdf", urdf(R"(
  <link name="base">
    <visual><geometry><capsule radius="0.5" length="2"/></geometry></visual>
    <collision><geometry><cylinder radius="0.01" length="0.05"/></geometry></collision>
    <collision><origin xyz="0 0 0.03"/>
      <geometry><capsule radius="0.008" length="0.04"></capsule></geometry></collision>
  </link>
  <link name="tip">
    <collision><geometry><capsule length="0" radius="0.006"/></geometry></collision>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
)"));
  const HandModel h = load_hand(path, dir.write("capsules.hand.json", kSidecar));
  const auto& base = h.links[h.link_index("base")].collisions;
  ASSERT_EQ(base.size(), 2u);
  EXPECT_EQ(base[0].shape.type, ShapeType::Cylinder);
  EXPECT_EQ(base[0].shape.half_sizes.head<2>(), Eigen::Vector2d(0.01, 0.025));
  EXPECT_EQ(base[1].shape.type, ShapeType::Capsule);
  EXPECT_EQ(base[1].shape.half_sizes.head<2>(), Eigen::Vector2d(0.008, 0.02));
  EXPECT_NEAR(base[1].origin.translation().z(), 0.03, 1e-15);
  const Shape& tip = h.links[h.link_index("tip")].collisions.at(0).shape;
  EXPECT_EQ(tip.type, ShapeType::Capsule);
  EXPECT_EQ(tip.half_sizes.head<2>(), Eigen::Vector2d(0.006, 0.0));

  const std::string sidecar = dir.write("s.json", kSidecar);
  auto one = [&](const std::string& file, const std::string& capsule) {
    return dir.write(file, urdf("<link name=\"base\">\n<collision><geometry>" + capsule +
                                "</geometry></collision></link>\n"));
  };
  const std::string no_length = one("no_length.urdf", R"(<capsule radius="0.01"/>)");
  expect_invalid([&] { load_hand(no_length, sidecar); },
                 {no_length, "line 4", "\"base\"", "<capsule>", "no length"});
  const std::string flat = one("flat.urdf", R"(<capsule radius="0" length="0.02"/>)");
  expect_invalid([&] { load_hand(flat, sidecar); }, {flat, "radius > 0", "got radius 0"});
  const std::string negative = one("negative.urdf", R"(<capsule radius="0.01" length="-0.02"/>)");
  expect_invalid([&] { load_hand(negative, sidecar); }, {negative, "length >= 0", "-0.02"});
  const std::string two = one("two.urdf", R"(<capsule radius="0.01 0.02" length="0.02"/>)");
  expect_invalid([&] { load_hand(two, sidecar); }, {two, "radius", "one number"});
  const std::string nan = one("nan.urdf", R"(<capsule radius="nan" length="0.02"/>)");
  expect_invalid([&] { load_hand(nan, sidecar); }, {nan, "<capsule> radius", "finite"});
}

TEST(ModelUrdf, MimicOfAMimicComposes) {
  TempDir dir;
  const std::string path = dir.write("chain.urdf", urdf(R"(
  <link name="base"/><link name="a"/><link name="b"/><link name="tip"/>
  <joint name="j0" type="revolute"><parent link="base"/><child link="a"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j0" multiplier="2" offset="0.1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="tip"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1" multiplier="3" offset="0.2"/></joint>
)"));
  const HandModel h = load_hand(path, dir.write("s.json", kSidecar));
  EXPECT_EQ(h.n_dofs(), 1);
  const VectorX all = joint_positions(h, VectorX::Constant(1, 0.5));
  EXPECT_NEAR(all[h.joint_index("j1")], 2 * 0.5 + 0.1, 1e-15);
  EXPECT_NEAR(all[h.joint_index("j2")], 3 * (2 * 0.5 + 0.1) + 0.2, 1e-15);
}

TEST(ModelUrdf, BadUrdfsNameTheFile) {
  TempDir dir;
  const std::string sidecar = dir.write("s.json", kSidecar);
  const std::string joint_tail = R"(<axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>)";
  const std::string missing_link = dir.write("missing_link.urdf", urdf(
      R"(<link name="base"/><joint name="j" type="revolute"><parent link="base"/><child link="nowhere"/>)" +
      joint_tail + "</joint>\n"));
  expect_invalid([&] { load_hand(missing_link, sidecar); }, {missing_link, "nowhere"});
  const std::string broken_mimic = dir.write("broken_mimic.urdf", urdf(
      R"(<link name="base"/><link name="tip"/><joint name="j" type="revolute"><parent link="base"/><child link="tip"/>)" +
      joint_tail + R"(<mimic joint="ghost"/></joint>)" + "\n"));
  expect_invalid([&] { load_hand(broken_mimic, sidecar); }, {broken_mimic, "ghost", "mimic"});
  const std::string cycle = dir.write("cycle.urdf", urdf(
      R"(<link name="base"/><link name="a"/><link name="tip"/>
      <joint name="j0" type="revolute"><parent link="base"/><child link="a"/>)" + joint_tail +
      R"(<mimic joint="j1"/></joint><joint name="j1" type="revolute"><parent link="a"/><child link="tip"/>)" +
      joint_tail + R"(<mimic joint="j0" multiplier="0.5"/></joint>)"));
  expect_invalid([&] { load_hand(cycle, sidecar); }, {cycle, "cycle"});
  // A cycle of the model's own mimics that composes to the identity is a closed linkage written
  // both ways (a parallel gripper's jaws): one DOF, its first joint actuated.
  const std::string loop = dir.write("loop.urdf", urdf(
      R"(<link name="base"/><link name="a"/><link name="tip"/>
      <joint name="j0" type="revolute"><parent link="base"/><child link="a"/>)" + joint_tail +
      R"(<mimic joint="j1" multiplier="2"/></joint><joint name="j1" type="revolute"><parent link="a"/><child link="tip"/>)" +
      joint_tail + R"(<mimic joint="j0" multiplier="0.5"/></joint>)"));
  const HandModel linkage = build_hand(parse_urdf(loop), "");
  ASSERT_EQ(linkage.n_dofs(), 1);
  EXPECT_EQ(linkage.joints[static_cast<std::size_t>(linkage.dof_joints[0])].name, "j0");
  EXPECT_DOUBLE_EQ(linkage.joints[static_cast<std::size_t>(linkage.joint_index("j1"))].multiplier, 0.5);
  const std::string not_xml = dir.write("not_xml.urdf", "<robot name='x'><link name=");
  expect_invalid([&] { load_hand(not_xml, sidecar); }, {not_xml});
  expect_invalid([&] { load_hand(dir.file("absent.urdf"), sidecar); }, {"absent.urdf"});
  const std::string bad_mesh = dir.write("bad_mesh.urdf", urdf(
      R"(<link name="base"><collision><geometry><mesh filename="nope.stl"/></geometry></collision></link>)"));
  expect_invalid([&] { load_hand(bad_mesh, sidecar); }, {bad_mesh, "nope.stl"});
}

TEST(ModelUrdf, BadSidecarsNameTheFile) {
  TempDir dir;
  const std::string good = dir.write("h.urdf", urdf(R"(
  <link name="base"/><link name="tip"/><link name="other"/>
  <joint name="j" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="k" type="fixed"><parent link="base"/><child link="other"/></joint>
)"));
  struct Case {
    const char* file;
    const char* text;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {"no_thumb.json", R"({"palm_link": "base"})", {"thumb", "no thumb chain"}},
      {"thumb_outside.json", R"({"palm_link": "tip", "thumb": {"tip_link": "other"}})",
       {"thumb.tip_link", "no thumb chain"}},
      {"unknown_link.json", R"({"palm_link": "base", "thumb": {"tip_link": "thumb_tip"}})",
       {"thumb.tip_link", "thumb_tip"}},
      {"unknown_joint.json",
       R"({"palm_link": "base", "thumb": {"tip_link": "tip"},
           "fingers": [{"name": "f", "tip_link": "tip", "closing": {"ghost": 1}}]})",
       {"fingers[0].closing", "ghost"}},
      {"fixed_closing.json",
       R"({"palm_link": "base", "thumb": {"tip_link": "tip"},
           "fingers": [{"name": "f", "tip_link": "other", "closing": {"k": 1}}]})",
       {"actuated", "\"k\""}},
      {"typo.json", R"({"palm_link": "base", "thumb": {"tip_link": "tip", "pointng": [0, 0, 1]}})",
       {"pointng"}},
      {"parallel.json",
       R"({"palm_link": "base", "thumb": {"tip_link": "tip", "contact_normal": [0, 0, 1],
           "pointing": [0, 0, 2]}})",
       {"thumb.pointing", "parallel"}},
      {"synergy_size.json",
       R"({"palm_link": "base", "thumb": {"tip_link": "tip"},
           "synergies": {"joints": ["j"], "mean": [0, 1], "basis": [[1]]}})",
       {"synergies.mean", "1 numbers"}},
      {"not_json.json", "{palm_link: base}", {"invalid JSON", "line 1"}},
      // A syntax error far into the file: the line and column of the offending character.
      {"bad_line.json", "{\n  \"palm_link\": \"base\",\n  \"thumb\": {\"tip_link\": \"tip\",}\n}",
       {"invalid JSON", "line 3, column 31"}},
      {"overflow.json",
       "{\"palm_link\": \"base\",\n \"thumb\": {\"tip_link\": \"tip\", \"pointing\": [1e999, 0, 0]}}",
       {"invalid JSON", "line 2", "overflow"}},
      // A well-formed value of the wrong type: the member's JSON path, what was expected, what came.
      {"wrong_type.json",
       R"({"palm_link": "base", "thumb": {"tip_link": "tip", "contact_point": "up"}})",
       {"thumb.contact_point", "an array of 3 numbers", "a string"}},
      {"twice.json",
       R"({"palm_link": "base", "fingers": [{"name": "f", "name": "g"}]})",
       {"invalid JSON", "\"name\" twice", "fingers[0]"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = dir.write(c.file, c.text);
    std::vector<std::string> parts = c.parts;
    expect_invalid([&] { load_hand(good, path); }, {path});
    for (const auto& part : parts) expect_invalid([&] { load_hand(good, path); }, {part});
  }
  expect_invalid([&] { load_hand(good, dir.file("missing.json")); },
                 {"missing.json", "no thumb chain"});
}

}  // namespace
}  // namespace taskwrench
