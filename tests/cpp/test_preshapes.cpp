#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <taskwrench/errors.hpp>
#include <taskwrench/grasp_planner.hpp>
#include <taskwrench/preshapes.hpp>

#include "planning_support.hpp"

namespace taskwrench {
namespace {

const std::string kAssets = TASKWRENCH_ASSETS_DIR;

// FACTS.md: the Barrett spread runs 0 to 180 degrees; F3 (the thumb) flexes 0 to 140 degrees and
// its preset values are 0.2, 0.375 and 0.55 of that range: 0.49, 0.92, 1.34 rad.
TEST(PlannerPreshapes, BarrettGridIsSpreadTimesThumb) {
  const HandModel hand = load_hand(kAssets + "/hands/barrett_bh8_280.urdf");
  const int spread = hand.dof_index("f1_spread_joint"), thumb = hand.dof_index("f3_prox_joint");
  EXPECT_EQ(free_dofs(hand), std::vector<int>{spread});
  EXPECT_EQ(thumb_dofs(hand), std::vector<int>{thumb});
  EXPECT_EQ(preshape_grid_size(hand), 9u);
  const MatrixXr q = default_preshapes(hand);
  ASSERT_EQ(q.rows(), 9);
  const double spreads[3] = {0.0, M_PI / 2, M_PI}, thumbs[3] = {0.49, 0.92, 1.34};
  for (int r = 0; r < 9; ++r) {
    EXPECT_NEAR(q(r, spread), spreads[r / 3], 1e-9) << r;
    EXPECT_NEAR(q(r, thumb), thumbs[r % 3], 5e-3) << r;
    for (int d = 0; d < hand.n_dofs(); ++d)
      if (d != spread && d != thumb) EXPECT_EQ(q(r, d), 0.0) << "closing DOFs start open";
  }
}

TEST(PlannerPreshapes, AnEmptyRequestSearchesTheDefaultGrid) {
  const HandModel hand = load_hand(kAssets + "/hands/barrett_bh8_280.urdf");
  const TriangleMesh mesh = testing::cylinder(0.02, 0.2, 16, 5);
  const PlanningObject object = make_planning_object(mesh, unconstrained_thumb_regions(mesh));
  const Disturbances task(Wrenches::Ones(4, 6));
  PlanRequest empty;
  empty.ks = {1.0};
  empty.k = 1.0;
  empty.site_spacing = 0.1;
  empty.pitches = {0.0};
  empty.max_candidates = 12;
  empty.seed = 3;
  empty.threads = 1;
  PlanRequest given = empty;
  const MatrixXr rows = default_preshapes(hand);
  for (Eigen::Index r = 0; r < rows.rows(); ++r) given.preshapes.push_back(rows.row(r).transpose());
  const PlanResult a = plan_grasps(hand, object, task, empty);
  const PlanResult b = plan_grasps(hand, object, task, given);
  ASSERT_EQ(a.candidates, b.candidates);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].candidate_index, b.grasps[i].candidate_index);
    EXPECT_EQ(a.grasps[i].q, b.grasps[i].q);
    EXPECT_EQ(a.grasps[i].dofs, b.grasps[i].dofs);
  }
  // The whole grid (no subset) spans the nine preshapes, not one.
  given.max_candidates = 0;
  std::set<int> used;
  for (const GraspCandidate& c : enumerate_candidates(object, given)) used.insert(c.preshape);
  EXPECT_EQ(used.size(), 9u);
}

TEST(PlannerPreshapes, BadOptionsAreRefused) {
  const HandModel hand = load_hand(kAssets + "/hands/barrett_bh8_280.urdf");
  PreshapeOptions o;
  o.n_free = 0;
  EXPECT_THROW(default_preshapes(hand, o), InvalidArgument);
  o = {};
  o.synergy_range = {1.0, -1.0};
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.thumb_values = std::vector<double>{};
  EXPECT_THROW(o.validate(), InvalidArgument);
  EXPECT_THROW(scrambled_halton(4, 0, 0), InvalidArgument);
}

// Digit permutations keep the Halton stratification: the first b^m points of a base-b dimension
// fall one in each interval of length b^-m.
TEST(PlannerPreshapes, ScrambledHaltonStratifiesEveryDimension) {
  const MatrixXr x = scrambled_halton(125, 3, 11);
  const int bases[3] = {2, 3, 5}, counts[3] = {64, 81, 125};
  for (int j = 0; j < 3; ++j) {
    std::set<long> cells;
    for (int i = 0; i < counts[j]; ++i) {
      ASSERT_GE(x(i, j), 0.0);
      ASSERT_LT(x(i, j), 1.0);
      cells.insert(static_cast<long>(std::floor(x(i, j) * counts[j])));
    }
    EXPECT_EQ(cells.size(), static_cast<std::size_t>(counts[j])) << "base " << bases[j];
  }
  EXPECT_EQ(x, scrambled_halton(125, 3, 11));
  EXPECT_NE(x, scrambled_halton(125, 3, 12));
}

}  // namespace
}  // namespace taskwrench
