#include <gtest/gtest.h>

#include <limits>
#include <taskwrench/coverage.hpp>
#include <taskwrench/errors.hpp>
#include <taskwrench/task_metrics.hpp>

#include "test_support.hpp"

namespace taskwrench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Coverage, CurveIsTheWeightedEmpiricalDistributionOfTheGauge) {
  VectorX gamma(5), weights(5);
  gamma << 3.0, 1.0, kInf, 2.0, 1.0;
  weights << 1.0, 2.0, 1.0, 0.0, 4.0;
  const CoverageCurve plain(gamma, VectorX());
  EXPECT_DOUBLE_EQ(plain.coverage(0.5), 0.0);
  EXPECT_DOUBLE_EQ(plain.coverage(1.0), 0.4);  // gamma <= k counts
  EXPECT_DOUBLE_EQ(plain.coverage(2.5), 0.6);
  EXPECT_DOUBLE_EQ(plain.coverage(1e9), 0.8);  // the infinite one never counts
  EXPECT_EQ(plain.k_m(), kInf);
  const CoverageCurve weighted(gamma, weights);
  EXPECT_DOUBLE_EQ(weighted.coverage(1.0), 6.0 / 8.0);
  EXPECT_DOUBLE_EQ(weighted.coverage(2.0), 6.0 / 8.0);
  EXPECT_DOUBLE_EQ(weighted.coverage(3.0), 7.0 / 8.0);
  EXPECT_THROW(plain.coverage(0.0), InvalidArgument);
  EXPECT_THROW(plain.coverage(std::nan("")), InvalidArgument);
}

TEST(Coverage, QIsMonotoneInKAndReachesOneAtKm) {
  std::mt19937 rng(21);
  const GraspWrenchSpace g(testing::random_contacts(rng, 5, 0.8));
  ASSERT_TRUE(g.force_closure());
  const Disturbances d(testing::random_wrenches(rng, 2000));
  const CoverageCurve curve(g, d);
  double previous = 0.0;
  for (double k = 0.05; k < 2.0 * curve.k_m(); k *= 1.2) {
    const double q = curve.coverage(k);
    EXPECT_GE(q, previous);
    previous = q;
  }
  EXPECT_DOUBLE_EQ(curve.coverage(curve.k_m()), 1.0);
  EXPECT_LT(curve.coverage(0.999 * curve.k_m()), 1.0);
  EXPECT_DOUBLE_EQ(coverage(g, d, 0.7), curve.coverage(0.7));
}

TEST(Coverage, SelectKIsEquationTen) {
  Wrenches w(2, 6);
  w << 3, 4, 0, 1, 1, 1, 0, 0, 1, 9, 9, 9;  // |f| = 5 and 1; torques do not count
  const Disturbances d(w);
  EXPECT_DOUBLE_EQ(select_k(d, 20.0), 5.0);
  EXPECT_DOUBLE_EQ(select_k(d, 2.0), 2.0);
  EXPECT_THROW(select_k(d, 0.0), InvalidArgument);
}

TEST(Coverage, DisturbancesRefuseBadInput) {
  EXPECT_THROW(Disturbances(Wrenches(0, 6)), InvalidArgument);
  Wrenches w = Wrenches::Zero(3, 6);
  w(1, 4) = kInf;
  EXPECT_THROW(Disturbances{w}, InvalidArgument);
  w(1, 4) = 0.0;
  EXPECT_THROW(Disturbances(w, VectorX::Constant(3, -1.0)), InvalidArgument);
  EXPECT_THROW(Disturbances(w, VectorX::Zero(3)), InvalidArgument);
  EXPECT_THROW(Disturbances(w, VectorX::Ones(2)), InvalidArgument);
}

TEST(TaskMetrics, BallEllipsoidAndPolytopeAgreeWithTheGauge) {
  std::mt19937 rng(4);
  const GraspWrenchSpace g(testing::random_contacts(rng, 5, 0.8));
  ASSERT_TRUE(g.force_closure());
  EXPECT_NEAR(km_ball(g, 2.0), 2.0 / g.epsilon(), 1e-12);
  // A zero-size ellipsoid is its centre.
  Wrench c;
  c << 0.3, -0.2, 0.5, 0.01, 0.0, -0.02;
  Wrenches one = c.transpose();
  const double at_center = gauge(g, Disturbances(one))[0];
  EXPECT_NEAR(km_ellipsoid(g, c, Mat6::Zero()), at_center, 1e-9);
  // A real ellipsoid needs at least as much as any point of it, sampled on its boundary.
  Mat6 shape = Mat6::Zero();
  shape.diagonal() << 0.04, 0.01, 0.09, 1e-4, 4e-4, 1e-4;
  const double km = km_ellipsoid(g, c, shape);
  Wrenches boundary = testing::random_wrenches(rng, 500);
  for (Eigen::Index i = 0; i < boundary.rows(); ++i) {
    Wrench u = boundary.row(i).transpose();
    u /= std::sqrt(u.dot(shape.inverse() * u));
    boundary.row(i) = (c + u).transpose();
  }
  const VectorX gb = gauge(g, Disturbances(boundary));
  EXPECT_LE(gb.maxCoeff(), km + 1e-9);
  EXPECT_GT(gb.maxCoeff(), 0.8 * km);  // and the sampled boundary gets close to it
  // A polytope's k_m is its worst vertex.
  EXPECT_DOUBLE_EQ(km_polytope(g, boundary), gb.maxCoeff());
  Mat6 bad = Mat6::Zero();
  bad(0, 0) = -1.0;
  EXPECT_THROW(km_ellipsoid(g, c, bad), InvalidArgument);
}

}  // namespace
}  // namespace taskwrench
