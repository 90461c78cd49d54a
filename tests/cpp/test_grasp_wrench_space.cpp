#include <gtest/gtest.h>

#include <limits>
#include <taskwrench/coverage.hpp>
#include <taskwrench/errors.hpp>
#include <taskwrench/grasp_wrench_space.hpp>

#include "test_support.hpp"

namespace taskwrench {
namespace {

using testing::kHull;
using testing::kTight;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Contacts at the centres of the six faces of a cube of half-size h, normals inward, tangents
// along the cube's axes so the cones share the cube's symmetry.
ContactSet cube_faces(double h, double mu) {
  Points p(6, 3), n(6, 3), t(6, 3);
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int i = 2 * axis + side;
      const double s = side ? 1.0 : -1.0;
      p.row(i).setZero();
      p(i, axis) = s * h;
      n.row(i) = -p.row(i) / h;
      t.row(i).setZero();
      t(i, (axis + 1) % 3) = 1.0;
    }
  return ContactSet::make(p, n, VectorX::Constant(1, mu), t);
}

double gauge_of(const GraspWrenchSpace& g, const Wrench& w) {
  Wrenches rows = w.transpose();
  return gauge(g, Disturbances(rows))[0];
}

TEST(GraspWrenchSpace, CubeWithFrictionIsForceClosureAndHullIsConsistent) {
  const GraspWrenchSpace g(cube_faces(0.05, 0.5));
  EXPECT_EQ(g.rank(), 6);
  EXPECT_TRUE(g.force_closure());
  EXPECT_GT(g.epsilon(), 0.0);
  EXPECT_GT(g.volume(), 0.0);
  EXPECT_DOUBLE_EQ(g.torque_scale(), 0.05);
  // Facet normals are unit; every hull point satisfies every facet; each facet is touched.
  for (Eigen::Index j = 0; j < g.facet_count(); ++j) {
    EXPECT_NEAR(g.facet_normals().row(j).norm(), 1.0, 1e-12);
    const VectorX s = g.primitive_wrenches() * g.facet_normals().row(j).transpose();
    EXPECT_LE(s.maxCoeff(), g.facet_offsets()[j] + kHull);
    EXPECT_NEAR(std::max(s.maxCoeff(), 0.0), g.facet_offsets()[j], kHull);
  }
  // The cube grasp is symmetric under x -> -x, so pushing either way costs the same.
  Wrench a = Wrench::Zero(), b = Wrench::Zero();
  a[0] = 1.0;
  b[0] = -1.0;
  EXPECT_NEAR(gauge_of(g, a), gauge_of(g, b), kHull);
  EXPECT_EQ(gauge_of(g, Wrench::Zero()), 0.0);
}

TEST(GraspWrenchSpace, FrictionlessCubeHasForceRankThreeAndAnalyticGauges) {
  // mu = 0 and normals through the centre: only forces, rank 3. A unit push along x needs one
  // unit normal force; along (1, 1, 0) it needs two, so L1 gives 2 and L-infinity 1.
  const ContactSet c = cube_faces(0.05, 0.0);
  const GraspWrenchSpace l1(c);
  GwsOptions inf_options;
  inf_options.norm = Norm::LInf;
  inf_options.cone_edges = 3;
  const GraspWrenchSpace linf(c, inf_options);
  for (const GraspWrenchSpace* g : {&l1, &linf}) {
    EXPECT_EQ(g->rank(), 3);
    EXPECT_FALSE(g->force_closure());
    EXPECT_EQ(g->epsilon(), 0.0);
    EXPECT_EQ(g->volume(), 0.0);
  }
  Wrench x = Wrench::Zero(), xy = Wrench::Zero(), torque = Wrench::Zero();
  x[0] = -3.0;   // disturbance -x: the grasp must push +x
  xy << -1.0, -1.0, 0, 0, 0, 0;
  torque[3] = 0.1;
  EXPECT_NEAR(gauge_of(l1, x), 3.0, kHull);
  EXPECT_NEAR(gauge_of(l1, xy), 2.0, kHull);
  EXPECT_NEAR(gauge_of(linf, xy), 1.0, kHull);
  EXPECT_EQ(gauge_of(l1, torque), kInf);  // torque is out of the span
}

TEST(GraspWrenchSpace, AntipodalPinchHasRankFiveAndAnalyticGauge) {
  // Two contacts at (+-a, 0, 0) pushing inward with friction mu: a hard-finger pinch cannot
  // resist torque about the line through the contacts (rank 5). A lateral force F along y needs
  // each finger to carry F / 2 of friction, so normal forces of F / (2 mu) each: gamma = F / mu.
  const double a = 0.03, mu = 0.5;
  Points p(2, 3), n(2, 3), t(2, 3);
  p << -a, 0, 0, a, 0, 0;
  n << 1, 0, 0, -1, 0, 0;
  t << 0, 1, 0, 0, 1, 0;
  const GraspWrenchSpace g(ContactSet::make(p, n, VectorX::Constant(1, mu), t));
  EXPECT_EQ(g.rank(), 5);
  EXPECT_FALSE(g.force_closure());
  Wrench lateral = Wrench::Zero(), twist = Wrench::Zero();
  lateral[1] = -1.0;
  twist[3] = 0.01;
  EXPECT_NEAR(gauge_of(g, lateral), 1.0 / mu, kHull);
  EXPECT_EQ(gauge_of(g, twist), kInf);
}

TEST(GraspWrenchSpace, SingleFrictionlessContactIsASegment) {
  Points p(1, 3), n(1, 3);
  p << 0.0, 0.0, 0.02;
  n << 0.0, 0.0, -1.0;
  const GraspWrenchSpace g(ContactSet::make(p, n, VectorX::Constant(1, 0.0)));
  EXPECT_EQ(g.rank(), 1);
  Wrench w = Wrench::Zero();
  w[2] = 2.5;  // the contact can push -z with any normal force: gamma = 2.5
  EXPECT_NEAR(gauge_of(g, w), 2.5, kTight);
  EXPECT_EQ(gauge_of(g, -w), kInf);  // cannot pull
}

TEST(GraspWrenchSpace, DegenerateSetsAreResultsNotErrors) {
  std::mt19937 rng(7);
  // duplicate points, collinear points, one contact with friction
  Points p(3, 3), n(3, 3);
  p << 0, 0, 0.01, 0, 0, 0.01, 0, 0, 0.01;
  n << 0, 0, -1, 0, 0, -1, 0, 0, -1;
  const GraspWrenchSpace dup(ContactSet::make(p, n, VectorX::Ones(1)));
  EXPECT_EQ(dup.rank(), 3);
  EXPECT_FALSE(dup.force_closure());
  p << 0, 0, 0.01, 0, 0, 0.02, 0, 0, 0.03;
  n << 1, 0, 0, -1, 0, 0, 1, 0, 0;
  const GraspWrenchSpace collinear(ContactSet::make(p, n, VectorX::Ones(1)));
  EXPECT_LT(collinear.rank(), 6);
  EXPECT_EQ(collinear.volume(), 0.0);
  const GraspWrenchSpace one(testing::random_contacts(rng, 1));
  EXPECT_EQ(one.rank(), 3);
  const Wrenches w = testing::random_wrenches(rng, 50);
  for (const GraspWrenchSpace* g : {&dup, &collinear, &one}) {
    const VectorX gamma = gauge(*g, Disturbances(w));
    EXPECT_TRUE(((gamma.array() >= 0.0)).all());
  }
}

TEST(GraspWrenchSpace, EpsilonAndGaugeInvariantUnderRigidMotion) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const ContactSet c = testing::random_contacts(rng, 4);
    const Eigen::Matrix3d R = testing::random_rotation(rng);
    const Vec3 shift(0.3, -0.2, 0.1), center(0.01, 0.0, -0.02);
    const Points p2 = (c.points * R.transpose()).rowwise() + shift.transpose();
    const ContactSet moved =
        ContactSet::make(p2, c.normals * R.transpose(), c.friction, c.tangents * R.transpose());
    GwsOptions o1, o2;
    o1.center = center;
    o2.center = R * center + shift;
    o1.torque_scale = o2.torque_scale = 0.07;
    const GraspWrenchSpace g1(c, o1), g2(moved, o2);
    EXPECT_NEAR(g1.epsilon(), g2.epsilon(), kHull);
    EXPECT_NEAR(g1.volume(), g2.volume(), kHull * std::max(1.0, g1.volume()));
    const Wrenches w = testing::random_wrenches(rng, 200, 0.3);
    Wrenches w2(w.rows(), 6);
    w2.leftCols<3>() = w.leftCols<3>() * R.transpose();   // forces rotate
    w2.rightCols<3>() = w.rightCols<3>() * R.transpose();  // torques about the moved centre too
    const VectorX a = gauge(g1, Disturbances(w)), b = gauge(g2, Disturbances(w2));
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      if (std::isinf(a[i])) {
        EXPECT_TRUE(std::isinf(b[i]));
      } else {
        EXPECT_NEAR(a[i], b[i], 1e-6 * std::max(1.0, a[i]));
      }
    }
  }
}

TEST(GraspWrenchSpace, GaugeScalesLinearly) {
  std::mt19937 rng(3);
  const GraspWrenchSpace g(testing::random_contacts(rng, 5));
  const Wrenches w = testing::random_wrenches(rng, 100);
  const VectorX a = gauge(g, Disturbances(w));
  for (double s : {0.5, 2.0, 37.0}) {
    const VectorX b = gauge(g, Disturbances(s * w));
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      if (std::isinf(a[i]))
        EXPECT_TRUE(std::isinf(b[i]));
      else
        EXPECT_NEAR(b[i], s * a[i], 1e-10 * std::max(1.0, s * a[i]));
    }
  }
}

TEST(GraspWrenchSpace, TorqueScaleChangesEpsilonButNotGauge) {
  std::mt19937 rng(5);
  const ContactSet c = testing::random_contacts(rng, 4);
  GwsOptions a, b;
  a.torque_scale = 0.05;
  b.torque_scale = 0.5;
  const GraspWrenchSpace ga(c, a), gb(c, b);
  EXPECT_NE(ga.epsilon(), gb.epsilon());
  const Wrenches w = testing::random_wrenches(rng, 100);
  const VectorX x = gauge(ga, Disturbances(w)), y = gauge(gb, Disturbances(w));
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i])) EXPECT_NEAR(x[i], y[i], 1e-7 * std::max(1.0, x[i]));
}

TEST(GraspWrenchSpace, LInfinityContainsL1AndIsRefusedWhenTooLarge) {
  std::mt19937 rng(9);
  const ContactSet c = testing::random_contacts(rng, 3);
  GwsOptions inf;
  inf.norm = Norm::LInf;
  const GraspWrenchSpace l1(c), linf(c, inf);
  EXPECT_GE(linf.volume(), l1.volume());
  EXPECT_GE(linf.epsilon(), l1.epsilon() - kHull);
  const Wrenches w = testing::random_wrenches(rng, 100);
  const VectorX a = gauge(l1, Disturbances(w)), b = gauge(linf, Disturbances(w));
  for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_LE(b[i], a[i] + 1e-9 * std::max(1.0, b[i]));
  GwsOptions huge = inf;
  huge.max_minkowski_points = 1000;
  EXPECT_THROW(GraspWrenchSpace(testing::random_contacts(rng, 4), huge), InvalidArgument);
}

TEST(GraspWrenchSpace, BadOptionsAreRefused) {
  std::mt19937 rng(1);
  const ContactSet c = testing::random_contacts(rng, 3);
  GwsOptions o;
  o.cone_edges = 2;
  EXPECT_THROW(GraspWrenchSpace(c, o), InvalidArgument);
  o = GwsOptions();
  o.torque_scale = -1.0;
  EXPECT_THROW(GraspWrenchSpace(c, o), InvalidArgument);
  o = GwsOptions();
  o.center = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW(GraspWrenchSpace(c, o), InvalidArgument);
}

}  // namespace
}  // namespace taskwrench
