// The demonstration recorder against physics: a resting tool reads its weight, a tool held a
// known distance into a wall reads Hooke's law, sliding reads Coulomb friction, the momentum
// balance of eq. 7 closes, the same input repeats bit for bit, and bad input is refused by name.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <taskwrench/demonstration.hpp>
#include <taskwrench/errors.hpp>

namespace taskwrench {
namespace {

constexpr double kG = 9.80665;

// Tolerances, in one place.
// A converged contact solve at rest returns impulse = m g h per step; what remains is the
// sequential-impulse solver's residual (50 iterations on a handful of points), well under 1 %.
constexpr double kStaticForceRel = 5e-3;
// Newton's second law per step is exact in Bullet's integrator (linear damping 0), so the force
// balance of contact + non-contact + coupling closes to round-off.
constexpr double kBalanceAbs = 1e-9;

ToolModel box_tool(const Vec3& half, double mass) {
  ToolModel t;
  t.parts.push_back(ShapePart::box(half));
  t.mass = mass;
  const Vec3 s = 2.0 * half;
  t.inertia = (mass / 12.0) * Eigen::Vector3d(s.y() * s.y() + s.z() * s.z(),
                                               s.x() * s.x() + s.z() * s.z(),
                                               s.x() * s.x() + s.y() * s.y())
                                  .asDiagonal();
  t.friction = 1.0;
  return t;
}

ToolModel sphere_tool(double radius, double mass) {
  ToolModel t;
  t.parts.push_back(ShapePart::sphere(radius));
  t.mass = mass;
  t.inertia = Eigen::Matrix3d::Identity() * (0.4 * mass * radius * radius);
  return t;
}

/// A trajectory holding one pose from 0 to `duration` (two knots).
OperatorTrajectory hold(const Vec3& p, const Eigen::Quaterniond& q, double duration) {
  OperatorTrajectory tr;
  tr.times = Eigen::Vector2d(0.0, duration);
  tr.positions.resize(2, 3);
  tr.positions.row(0) = p.transpose();
  tr.positions.row(1) = p.transpose();
  tr.orientations.resize(2, 4);
  tr.orientations.row(0) << q.w(), q.x(), q.y(), q.z();
  tr.orientations.row(1) = tr.orientations.row(0);
  return tr;
}

Environment table() {
  Environment env;
  env.parts.push_back(ShapePart::plane(Vec3::UnitZ()));
  return env;
}

TEST(SimRecorder, RestingToolReadsItsWeightAndNoTorque) {
  const Vec3 half(0.05, 0.025, 0.01);
  const double mass = 0.2;
  ToolModel tool = box_tool(half, mass);
  // Free tool (no coupling), placed touching the plane: the environment alone holds it.
  DemonstrationRecord r = record_demonstration(
      tool, table(), hold(Vec3(0, 0, half.z()), Eigen::Quaterniond::Identity(), 1.0), Coupling{});
  ASSERT_EQ(r.times.size(), 100);
  for (Eigen::Index k = 20; k < r.times.size(); ++k) {  // after 0.2 s of settling
    const Vec3 f = r.contact.row(k).head<3>().transpose();
    const Vec3 tau = r.contact.row(k).tail<3>().transpose();
    EXPECT_NEAR(f.z(), mass * kG, kStaticForceRel * mass * kG) << "sample " << k;
    EXPECT_NEAR(f.head<2>().norm(), 0.0, kStaticForceRel * mass * kG) << "sample " << k;
    // At rest the contact torque about the COM must vanish (the weight has none): compare with
    // the torque the weight would give at the box's half length.
    EXPECT_LT(tau.norm(), kStaticForceRel * mass * kG * half.x()) << "sample " << k;
    // The disturbance (eq. 7, w_c + w_n) of a resting tool is zero: the support cancels gravity.
    const Wrench w = (r.contact.row(k) + r.noncontact.row(k)).transpose();
    EXPECT_LT(w.head<3>().norm(), kStaticForceRel * mass * kG) << "sample " << k;
  }
}

TEST(SimRecorder, RestingCapsuleReadsItsWeight) {
  // A capsule (any convex Shape makes a tool part) lying along x on the table, its axis a
  // radius above it.
  const double r = 0.01, half_length = 0.04, mass = 0.1;
  ToolModel tool;
  tool.parts.push_back(ShapePart{});
  tool.parts[0].shape = Shape::capsule(r, half_length);
  tool.mass = mass;
  tool.inertia = Eigen::Matrix3d::Identity() * (0.1 * mass * half_length * half_length);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()));
  DemonstrationRecord rec =
      record_demonstration(tool, table(), hold(Vec3(0, 0, r), q, 0.6), Coupling{});
  const Vec3 up_in_object = q.toRotationMatrix().transpose() * Vec3::UnitZ();
  const Vec3 f = rec.contact.row(rec.times.size() - 1).head<3>().transpose();
  EXPECT_LT((f - mass * kG * up_in_object).norm(), kStaticForceRel * mass * kG);
  // Still resting where it was put: the capsule's radius is its true size.
  EXPECT_NEAR(rec.positions(rec.times.size() - 1, 2), r, 5e-4);
}

TEST(SimRecorder, RestingToolTiltedFrameReadsWeightInObjectFrame) {
  // The box rotated 90 degrees about x, so its +y axis points up: the support (world +z) must
  // appear in the object frame as R^T z = +y, and gravity as -y.
  const Vec3 half(0.05, 0.025, 0.01);
  const double mass = 0.3;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()));
  DemonstrationRecord r = record_demonstration(box_tool(half, mass), table(),
                                               hold(Vec3(0, 0, half.y()), q, 0.6), Coupling{});
  const Vec3 up_in_object = q.toRotationMatrix().transpose() * Vec3::UnitZ();
  const Vec3 f = r.contact.row(r.times.size() - 1).head<3>().transpose();
  EXPECT_LT((f - mass * kG * up_in_object).norm(), kStaticForceRel * mass * kG);
  const Vec3 fg = r.noncontact.row(r.times.size() - 1).head<3>().transpose();
  EXPECT_LT((fg + mass * kG * up_in_object).norm(), kStaticForceRel * mass * kG);
}

TEST(SimRecorder, HeldIntoWallReadsHookesLaw) {
  // No gravity: the wall force is then the coupling spring alone. A sphere of radius r is held
  // with its centre d inside the wall x = 0 (solid at x > 0): at equilibrium it touches the wall,
  // the spring is stretched by d, and the wall pushes back with Kp d along -x (world).
  const double r = 0.02, d = 0.005, kp = 500.0, mass = 0.1;
  ToolModel tool = sphere_tool(r, mass);
  Environment wall;
  wall.gravity = Vec3::Zero();
  wall.parts.push_back(ShapePart::plane(-Vec3::UnitX()));
  // An arbitrary tool orientation, so the object-frame force is a rotated copy of the world's.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  Coupling c = Coupling::for_tool(tool, kp);
  DemonstrationRecord rec =
      record_demonstration(tool, wall, hold(Vec3(-r + d, 0, 0), q, 1.0), c);
  const Vec3 expected = q.toRotationMatrix().transpose() * Vec3(-kp * d, 0, 0);
  for (Eigen::Index k = 50; k < rec.times.size(); ++k) {
    const Vec3 f = rec.contact.row(k).head<3>().transpose();
    // The sphere's only contact point is on the line of action through its centre: no torque.
    EXPECT_LT((f - expected).norm(), 1e-2 * kp * d) << "sample " << k;
    EXPECT_LT(rec.contact.row(k).tail<3>().norm(), 1e-6) << "sample " << k;
  }
}

TEST(SimRecorder, PressedBoxReadsHookesLawPlusWeight) {
  // Under gravity, a box held d below its resting height is pushed up by Kp d + m g.
  const Vec3 half(0.03, 0.03, 0.01);
  const double mass = 0.15, kp = 800.0, d = 0.004;
  ToolModel tool = box_tool(half, mass);
  DemonstrationRecord rec = record_demonstration(
      tool, table(), hold(Vec3(0, 0, half.z() - d), Eigen::Quaterniond::Identity(), 1.0),
      Coupling::for_tool(tool, kp));
  const double expected = kp * d + mass * kG;
  const Vec3 f = rec.contact.row(rec.times.size() - 1).head<3>().transpose();
  EXPECT_NEAR(f.z(), expected, kStaticForceRel * expected);
  EXPECT_LT(f.head<2>().norm(), kStaticForceRel * expected);
}

TEST(SimRecorder, SlidingReadsCoulombFriction) {
  // A box dragged along x at constant speed over the plane: the friction force opposes the
  // motion with mu = mu_tool * mu_plane (Bullet combines friction by product) times the normal.
  const Vec3 half(0.03, 0.03, 0.01);
  const double mass = 0.2, kp = 2000.0, d = 0.002;
  ToolModel tool = box_tool(half, mass);
  tool.friction = 0.6;
  Environment env = table();
  env.parts[0].friction = 0.5;
  OperatorTrajectory tr;
  const int n = 3;
  tr.times = Eigen::Vector3d(0.0, 0.3, 1.3);
  tr.positions.resize(n, 3);
  tr.positions << 0, 0, half.z() - d, 0, 0, half.z() - d, 0.1, 0, half.z() - d;  // 0.1 m/s
  tr.orientations.resize(n, 4);
  for (int i = 0; i < n; ++i) tr.orientations.row(i) << 1, 0, 0, 0;
  DemonstrationRecord rec = record_demonstration(tool, env, tr, Coupling::for_tool(tool, kp));
  // Per sample the four corner contacts share the load unevenly from step to step (Bullet clamps
  // each point's friction to its own mu * normal), so single samples scatter by a few per cent;
  // the mean over the steady slide is the Coulomb law.
  int checked = 0;
  Vec3 mean = Vec3::Zero();
  for (Eigen::Index k = 0; k < rec.times.size(); ++k) {
    if (rec.times(k) < 0.6) continue;  // steady sliding only
    // The friction couple tilts the box, so compare in the world frame (object -> world by the
    // recorded orientation).
    const Eigen::Quaterniond q(rec.orientations(k, 0), rec.orientations(k, 1),
                               rec.orientations(k, 2), rec.orientations(k, 3));
    const Vec3 f = q * Vec3(rec.contact.row(k).head<3>().transpose());
    EXPECT_NEAR(f.x() / f.z(), -0.3, 0.05) << "t = " << rec.times(k);
    EXPECT_LT(std::abs(f.y()), 0.05 * f.z()) << "t = " << rec.times(k);
    mean += f;
    ++checked;
  }
  ASSERT_GT(checked, 50);
  mean /= checked;
  EXPECT_NEAR(mean.x() / mean.z(), -0.3, 0.005);
  // The normal load is the pressing spring plus the weight, less what the spring's damper and
  // the rocking of the four corners take (a few per cent while sliding).
  EXPECT_NEAR(mean.z(), kp * d + mass * kG, 0.1 * (kp * d + mass * kG));
  EXPECT_LT(std::abs(mean.y()), 0.005 * mean.z());
}

TEST(SimRecorder, MomentumBalanceOfEquation7Closes) {
  // Whatever the motion, contact + non-contact = -(the hand's wrench) for the force part.
  ToolModel tool = box_tool(Vec3(0.04, 0.02, 0.01), 0.25);
  OperatorTrajectory tr;
  const int n = 50;
  tr.times = VectorX::LinSpaced(n, 0.0, 1.0);
  tr.positions.resize(n, 3);
  tr.orientations.resize(n, 4);
  for (int i = 0; i < n; ++i) {
    const double t = tr.times(i);
    tr.positions.row(i) << 0.05 * std::sin(6 * t), 0.03 * t, 0.008 - 0.004 * std::sin(9 * t);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * std::sin(5 * t), Vec3::UnitY()));
    tr.orientations.row(i) << q.w(), q.x(), q.y(), q.z();
  }
  DemonstrationRecord rec =
      record_demonstration(tool, table(), tr, Coupling::for_tool(tool, 1500.0));
  double max_contact = 0.0;
  for (Eigen::Index k = 0; k < rec.times.size(); ++k) {
    const Vec3 sum = (rec.contact.row(k) + rec.noncontact.row(k) + rec.coupling.row(k))
                         .head<3>()
                         .transpose();
    EXPECT_LT(sum.norm(), kBalanceAbs * 1e3) << "sample " << k;
    max_contact = std::max(max_contact, rec.contact.row(k).head<3>().norm());
  }
  EXPECT_GT(max_contact, 1.0);  // the motion did touch the table
}

TEST(SimRecorder, SameInputSameOutput) {
  ToolModel tool = box_tool(Vec3(0.04, 0.02, 0.01), 0.25);
  OperatorTrajectory tr;
  const int n = 20;
  tr.times = VectorX::LinSpaced(n, 0.0, 0.5);
  tr.positions.resize(n, 3);
  tr.orientations.resize(n, 4);
  for (int i = 0; i < n; ++i) {
    tr.positions.row(i) << 0.1 * tr.times(i), 0.0, 0.005;
    tr.orientations.row(i) << 1, 0, 0, 0;
  }
  const Coupling c = Coupling::for_tool(tool, 1000.0);
  DemonstrationRecord a = record_demonstration(tool, table(), tr, c);
  DemonstrationRecord b = record_demonstration(tool, table(), tr, c);
  EXPECT_TRUE((a.contact.array() == b.contact.array()).all());
  EXPECT_TRUE((a.noncontact.array() == b.noncontact.array()).all());
  EXPECT_TRUE((a.positions.array() == b.positions.array()).all());
  EXPECT_TRUE((a.orientations.array() == b.orientations.array()).all());
  EXPECT_GT(a.contact.col(2).maxCoeff(), 0.0);
}

/// Expects InvalidArgument whose message starts with `name`.
template <typename F>
void expect_refused(F&& f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << "expected InvalidArgument naming " << name;
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(name, 0), 0u) << e.what();
  }
}

TEST(SimRecorder, BadInputIsRefusedByName) {
  const ToolModel tool = box_tool(Vec3(0.04, 0.02, 0.01), 0.25);
  const Environment env = table();
  const OperatorTrajectory good = hold(Vec3(0, 0, 0.01), Eigen::Quaterniond::Identity(), 0.1);
  const Coupling c = Coupling::for_tool(tool, 100.0);

  OperatorTrajectory tr = good;
  tr.orientations.row(1) << 1.0, 0.1, 0.0, 0.0;
  expect_refused([&] { record_demonstration(tool, env, tr, c); }, "trajectory.orientations[1]");

  tr = good;
  tr.times(1) = -0.1;
  expect_refused([&] { record_demonstration(tool, env, tr, c); }, "trajectory.times");

  tr = good;
  tr.positions(0, 2) = std::nan("");
  expect_refused([&] { record_demonstration(tool, env, tr, c); }, "trajectory.positions");

  tr = OperatorTrajectory{};
  expect_refused([&] { record_demonstration(tool, env, tr, c); }, "trajectory.times");

  ToolModel bad = tool;
  bad.mass = 0.0;
  expect_refused([&] { record_demonstration(bad, env, good, c); }, "tool.mass");
  bad = tool;
  bad.mass = -1.0;
  expect_refused([&] { record_demonstration(bad, env, good, c); }, "tool.mass");
  bad = tool;
  bad.parts.clear();
  expect_refused([&] { record_demonstration(bad, env, good, c); }, "tool.parts");
  bad = tool;
  bad.inertia(0, 1) = 1.0;
  expect_refused([&] { record_demonstration(bad, env, good, c); }, "tool.inertia");
  bad = tool;
  bad.parts[0] = ShapePart::plane(Vec3::UnitZ());
  expect_refused([&] { record_demonstration(bad, env, good, c); },
                 "tool.parts[0].shape: expected a convex shape");
  bad = tool;
  bad.parts[0].shape.half_sizes.y() = 0.0;
  expect_refused([&] { record_demonstration(bad, env, good, c); },
                 "tool.parts[0].shape.half_sizes[1] (box half extent)");
  bad = tool;
  bad.parts[0] = ShapePart::convex_hull(Points::Identity(3, 3));
  expect_refused([&] { record_demonstration(bad, env, good, c); },
                 "tool.parts[0].shape.points: expected at least 4 hull vertices");
  Environment broken = env;
  TriangleIndices triangle(1, 3);
  triangle << 0, 1, 2;
  broken.parts.push_back(ShapePart::triangle_mesh(Points::Identity(3, 3), triangle));
  broken.parts.back().shape.triangles(0, 2) = 3;
  expect_refused([&] { record_demonstration(tool, broken, good, c); },
                 "environment.parts[1].shape.triangles: expected indices in [0, 3)");

  Coupling neg = c;
  neg.linear_stiffness = -1.0;
  expect_refused([&] { record_demonstration(tool, env, good, neg); },
                 "coupling.linear_stiffness");

  RecorderOptions o;
  o.internal_step = 0.003;  // 10 ms is not a whole number of 3 ms steps
  expect_refused([&] { record_demonstration(tool, env, good, c, o); }, "options.internal_step");
}

}  // namespace
}  // namespace taskwrench
