#include <gtest/gtest.h>

#include <taskwrench/batch.hpp>
#include <taskwrench/errors.hpp>

#include "test_support.hpp"

namespace taskwrench {
namespace {

std::vector<ContactSet> random_sets(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<ContactSet> sets;
  for (int g = 0; g < count; ++g) sets.push_back(testing::random_contacts(rng, 2 + g % 4));
  return sets;
}

TEST(Batch, MatchesOneGraspAtATimeAndIgnoresThreadCount) {
  const std::vector<ContactSet> sets = random_sets(40, 17);
  std::mt19937 rng(18);
  const Disturbances d(testing::random_wrenches(rng, 500));
  BatchOptions options;
  options.ks = {0.5, 1.0, 4.0};
  options.gws.torque_scale = 0.05;
  options.threads = 1;
  const BatchResult one = evaluate_grasps(sets, d, options);
  options.threads = 2;
  const BatchResult two = evaluate_grasps(sets, d, options);
  EXPECT_EQ(two.threads, 2);
  EXPECT_TRUE(one.coverage == two.coverage);  // bitwise: each grasp is computed the same way
  EXPECT_TRUE(one.epsilon == two.epsilon);
  EXPECT_TRUE(one.k_m == two.k_m);
  EXPECT_EQ(one.force_closure, two.force_closure);
  for (std::size_t g = 0; g < sets.size(); ++g) {
    const GraspWrenchSpace gws(sets[g], options.gws);
    const CoverageCurve curve(gws, d);
    for (int k = 0; k < 3; ++k)
      EXPECT_DOUBLE_EQ(one.coverage(g, k), curve.coverage(options.ks[k]));
    EXPECT_DOUBLE_EQ(one.epsilon[g], gws.epsilon());
    EXPECT_EQ(one.force_closure[g] != 0, gws.force_closure());
  }
}

TEST(Batch, DefaultTorqueScaleIsSharedAcrossTheBatch) {
  const std::vector<ContactSet> sets = random_sets(5, 2);
  std::mt19937 rng(3);
  const Disturbances d(testing::random_wrenches(rng, 10));
  BatchOptions options;
  options.ks = {1.0};
  const BatchResult r = evaluate_grasps(sets, d, options);
  double rho = 0.0;
  for (const ContactSet& s : sets) rho = std::max(rho, default_torque_scale(s, Vec3::Zero()));
  EXPECT_DOUBLE_EQ(r.torque_scale, rho);
}

TEST(Batch, CancelledAndBadRequestsRaise) {
  const std::vector<ContactSet> sets = random_sets(20, 4);
  std::mt19937 rng(5);
  const Disturbances d(testing::random_wrenches(rng, 10));
  BatchOptions options;
  options.ks = {1.0};
  Progress progress;
  progress.cancel = true;
  EXPECT_THROW(evaluate_grasps(sets, d, options, &progress), Cancelled);
  options.ks = {0.0};
  EXPECT_THROW(evaluate_grasps(sets, d, options), InvalidArgument);
  options.ks = {};
  EXPECT_THROW(evaluate_grasps(sets, d, options), InvalidArgument);
  options.ks = {1.0};
  EXPECT_THROW(evaluate_grasps({}, d, options), InvalidArgument);
  options.threads = -1;
  EXPECT_THROW(evaluate_grasps(sets, d, options), InvalidArgument);
}

}  // namespace
}  // namespace taskwrench
