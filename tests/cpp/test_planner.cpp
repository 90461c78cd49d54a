#include <gtest/gtest.h>

#include <cmath>
#include <taskwrench/errors.hpp>
#include <taskwrench/grasp_planner.hpp>

#include "planning_support.hpp"

namespace taskwrench {
namespace {

const std::string kAssets = TASKWRENCH_ASSETS_DIR;
using testing::cylinder;

struct Barrett {
  HandModel hand = load_hand(kAssets + "/hands/barrett_bh8_280.urdf");
  VectorX preshape(double spread, double thumb) const {
    VectorX q = VectorX::Zero(hand.n_dofs());
    q[hand.dof_index("f1_spread_joint")] = spread;
    q[hand.dof_index("f3_prox_joint")] = thumb;
    return q;
  }
};

TEST(Planner, AutoGraspOnACentredCylinderIsSymmetric) {
  const Barrett b;
  const TriangleMesh mesh = cylinder(0.02, 0.2);
  const PlanningObject object = make_planning_object(mesh, unconstrained_thumb_regions(mesh));
  PlanRequest request;
  request.ks = {1.0};
  request.preshapes = {b.preshape(0.0, 0.3)};
  GraspCandidate c;
  c.vertex = 10 * 64;  // ring 10 is z = 0; column 0 is angle 0: the vertex (r, 0, 0)
  ASSERT_TRUE(mesh.vertices.row(c.vertex).isApprox(Eigen::RowVector3d(0.02, 0, 0)));
  c.direction = Vec3::UnitY();
  const AutoGrasp g = auto_grasp(b.hand, object, request, c);
  ASSERT_EQ(g.rejection, Rejection::None);
  // F1 and F2 close identically: the grasp is mirror-symmetric about the plane z = 0, which holds
  // the thumb contact and is the thumb's bending plane.
  EXPECT_NEAR(g.dofs[b.hand.dof_index("f1_prox_joint")], g.dofs[b.hand.dof_index("f2_prox_joint")],
              1e-6);
  auto points_of = [&](const std::string& link) {
    const ShapeContacts& lc = g.contacts[static_cast<std::size_t>(b.hand.link_index(link))];
    EXPECT_FALSE(lc.empty()) << link;
    for (Eigen::Index i = 0; i < lc.size(); ++i) {
      // On the surface, normals pointing in (radially, on the side of the cylinder).
      const Vec3 p = lc.points.row(i).transpose(), n = lc.normals.row(i).transpose();
      EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.02, 5e-4);
      EXPECT_LT(n.dot(Vec3(p.x(), p.y(), 0).normalized()), -0.99);
    }
    return Points(lc.points);
  };
  const Points f1 = points_of("f1_dist_link");
  Points f2 = points_of("f2_dist_link");
  points_of("f3_dist_link");
  // The distal boxes are 18 mm wide and centred on their fingers at palm x = +-25 mm, which the
  // thumb frame maps onto the cylinder's axis: each finger's contacts lie on its own mirrored
  // footprint. (Within a flat face-on-facet patch Bullet's per-triangle points are arbitrary, so
  // points are compared with the footprints, not with each other.)
  const double slack = 1e-3;
  for (Eigen::Index i = 0; i < f1.rows(); ++i) {
    EXPECT_GE(-f1(i, 2), 0.016 - slack);
    EXPECT_LE(-f1(i, 2), 0.034 + slack);
  }
  for (Eigen::Index i = 0; i < f2.rows(); ++i) {
    EXPECT_GE(f2(i, 2), 0.016 - slack);
    EXPECT_LE(f2(i, 2), 0.034 + slack);
  }
  // Both fingers touch the same line of the cylinder (mirrored across z = 0).
  const Eigen::RowVector2d xy1 = f1.leftCols<2>().colwise().mean(), xy2 = f2.leftCols<2>().colwise().mean();
  EXPECT_LT((xy1 - xy2).norm(), 1e-3);
}

TEST(Planner, ResultsDoNotDependOnTheThreadCount) {
  const Barrett b;
  const TriangleMesh mesh = load_mesh(kAssets + "/objects/pencil.ply");
  const PlanningObject object =
      make_planning_object(mesh, load_thumb_regions(mesh, kAssets + "/objects/pencil.regions.json"));
  Wrenches w(300, 6);
  for (int i = 0; i < 300; ++i) {
    const Vec3 f(0.1 * std::sin(i), 0.4 + 0.2 * std::cos(3 * i), 1.0 + 0.5 * std::sin(7 * i));
    const Vec3 r = Vec3(0, 0, -0.0875) - object.center();
    w.row(i) << f.transpose(), r.cross(f).transpose();
  }
  const Disturbances task(w);
  PlanRequest request;
  request.k = 2.0;
  request.ks = {4.0};
  request.site_spacing = 0.03;
  request.pitches = {-0.2, 0.0, 0.2};
  request.preshapes = {b.preshape(0.0, 0.3), b.preshape(0.8, 0.5)};
  request.top = 0;
  request.max_candidates = 250;
  request.seed = 3;
  request.threads = 1;
  const PlanResult one = plan_grasps(b.hand, object, task, request);
  request.threads = 2;
  const PlanResult two = plan_grasps(b.hand, object, task, request);
  ASSERT_GT(one.valid, 0u);
  ASSERT_EQ(one.grasps.size(), two.grasps.size());
  EXPECT_EQ(one.rejected, two.rejected);
  for (std::size_t i = 0; i < one.grasps.size(); ++i) {
    EXPECT_EQ(one.grasps[i].candidate_index, two.grasps[i].candidate_index);
    EXPECT_EQ(one.grasps[i].score, two.grasps[i].score);
    EXPECT_TRUE(one.grasps[i].joints == two.grasps[i].joints);
  }
  // Ranked best first by the objective (Q at k), ties by candidate order.
  for (std::size_t i = 1; i < one.grasps.size(); ++i)
    EXPECT_GE(one.grasps[i - 1].score, one.grasps[i].score);
  std::size_t accounted = one.valid;
  for (std::size_t n : one.rejected) accounted += n;
  EXPECT_EQ(accounted, one.candidates);
}

// Branch and bound must not change the top N: compare with the full search (every grasp
// hulled), for each objective it screens, unweighted and weighted, with 1 and 2 threads.
TEST(Planner, ScreeningKeepsTheExactTopGrasps) {
  const Barrett b;
  const TriangleMesh mesh = load_mesh(kAssets + "/objects/pencil.ply");
  const PlanningObject object =
      make_planning_object(mesh, load_thumb_regions(mesh, kAssets + "/objects/pencil.regions.json"));
  Wrenches w(400, 6);
  VectorX weights(400);
  for (int i = 0; i < 400; ++i) {
    const Vec3 f(0.3 * std::sin(i), 0.5 + 0.4 * std::cos(3 * i), 1.2 + 0.8 * std::sin(7 * i));
    const Vec3 r = Vec3(0, 0, -0.0875 + 0.01 * std::cos(5 * i)) - object.center();
    w.row(i) << f.transpose(), r.cross(f).transpose();
    weights[i] = 0.5 + 0.5 * std::abs(std::sin(11 * i));
  }
  PlanRequest request;
  request.k = 1.5;
  request.ks = {3.0};
  request.site_spacing = 0.01;
  request.pitches = {-0.2, 0.0, 0.2};
  request.preshapes = {b.preshape(0.0, 0.3), b.preshape(0.8, 0.5)};
  request.max_candidates = 300;
  request.seed = 5;
  const std::size_t n_top = 8;
  std::size_t screened_coverage = 0;
  for (const bool weighted : {false, true}) {
    const Disturbances task = weighted ? Disturbances(w, weights) : Disturbances(w);
    for (const Objective objective : {Objective::Coverage, Objective::Epsilon, Objective::Km}) {
      SCOPED_TRACE(std::string(weighted ? "weighted " : "") + "objective " +
                   std::to_string(static_cast<int>(objective)));
      request.objective = objective;
      request.screen = false;
      request.top = 0;
      request.threads = 2;
      const PlanResult full = plan_grasps(b.hand, object, task, request);
      ASSERT_GT(full.grasps.size(), 3 * n_top);
      EXPECT_EQ(full.screened, 0u);
      request.screen = true;
      request.top = n_top;
      for (const int threads : {1, 2}) {
        request.threads = threads;
        const PlanResult fast = plan_grasps(b.hand, object, task, request);
        EXPECT_EQ(fast.valid, full.valid);
        ASSERT_EQ(fast.grasps.size(), n_top);
        for (std::size_t i = 0; i < n_top; ++i) {
          EXPECT_EQ(fast.grasps[i].candidate_index, full.grasps[i].candidate_index) << "rank " << i;
          EXPECT_EQ(fast.grasps[i].q, full.grasps[i].q);
          EXPECT_EQ(fast.grasps[i].coverage, full.grasps[i].coverage);
          EXPECT_EQ(fast.grasps[i].epsilon, full.grasps[i].epsilon);
          EXPECT_EQ(fast.grasps[i].k_m, full.grasps[i].k_m);
        }
        if (objective == Objective::Coverage) screened_coverage += fast.screened;
      }
    }
  }
  // The bound did prune (otherwise the comparison above proves nothing about it).
  EXPECT_GT(screened_coverage, 0u);
}

TEST(Planner, CandidatesThinSitesAndSubsetsRepeat) {
  const TriangleMesh mesh = cylinder(0.02, 0.2);
  const PlanningObject object = make_planning_object(mesh, unconstrained_thumb_regions(mesh));
  PlanRequest request;
  request.ks = {1.0};
  request.site_spacing = 0.05;
  request.pitches = {0.0, 0.3};
  const auto all = enumerate_candidates(object, request);
  // Sites: one per occupied 5 cm cell; each with 6 directions x 2 pitches x 1 preshape.
  EXPECT_EQ(all.size() % 12, 0u);
  EXPECT_LT(all.size() / 12, mesh.vertices.rows() / 10);
  request.max_candidates = 20;
  request.seed = 7;
  const auto a = enumerate_candidates(object, request), b = enumerate_candidates(object, request);
  ASSERT_EQ(a.size(), 20u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].vertex, b[i].vertex);
  request.seed = 8;
  const auto c = enumerate_candidates(object, request);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) differs = differs || a[i].vertex != c[i].vertex || a[i].pitch != c[i].pitch;
  EXPECT_TRUE(differs);
}

TEST(Planner, BadRequestsAreRefused) {
  const Barrett b;
  const TriangleMesh mesh = cylinder(0.02, 0.2, 16, 5);
  const PlanningObject object = make_planning_object(mesh, unconstrained_thumb_regions(mesh));
  const Disturbances task(Wrenches::Ones(3, 6));
  PlanRequest r;
  r.ks = {0.0};
  EXPECT_THROW(plan_grasps(b.hand, object, task, r), InvalidArgument);
  r.ks = {};
  r.k = 0.0;
  EXPECT_THROW(plan_grasps(b.hand, object, task, r), InvalidArgument);
  r.k.reset();
  r.friction = 0.0;  // mu > 0, as everywhere else
  EXPECT_THROW(r.validate(), InvalidArgument);
  r.friction = 1.0;
  r.grasp_type = "pinch";
  EXPECT_THROW(plan_grasps(b.hand, object, task, r), InvalidArgument);
  r.grasp_type = "";
  r.preshapes = {VectorX::Zero(2)};
  EXPECT_THROW(plan_grasps(b.hand, object, task, r), InvalidArgument);
  r.preshapes = {};
  r.site_spacing = -1.0;
  EXPECT_THROW(plan_grasps(b.hand, object, task, r), InvalidArgument);
}

// Robust ranking's object motions: as many as asked, within both scales, about the COM, drawn
// from the seed alone (the same for every grasp and any other field of the request).
TEST(Planner, RobustPerturbationsStayWithinTheirScalesAndRepeat) {
  const TriangleMesh mesh = cylinder(0.02, 0.2);
  const PlanningObject object = make_planning_object(mesh, unconstrained_thumb_regions(mesh));
  PlanRequest request;
  request.robust_samples = 64;
  request.robust_position = 0.002;
  request.robust_angle = 0.05;
  request.seed = 7;
  const std::vector<Eigen::Isometry3d> a = robust_perturbations(object, request);
  ASSERT_EQ(a.size(), 64u);
  const Vec3 c = object.center();
  double largest_angle = 0, largest_shift = 0;
  for (const Eigen::Isometry3d& m : a) {
    EXPECT_NEAR((m.linear().transpose() * m.linear() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
    EXPECT_NEAR(m.linear().determinant(), 1.0, 1e-12);
    const double angle = Eigen::AngleAxisd(m.linear()).angle();
    const double shift = (m * c - c).norm();  // the COM moves by the translation alone
    EXPECT_LE(angle, request.robust_angle + 1e-12);
    EXPECT_LE(shift, request.robust_position + 1e-15);
    largest_angle = std::max(largest_angle, angle);
    largest_shift = std::max(largest_shift, shift);
  }
  // Uniform in the ball and in the angle: 64 draws come near both bounds.
  EXPECT_GT(largest_angle, 0.8 * request.robust_angle);
  EXPECT_GT(largest_shift, 0.8 * request.robust_position);
  PlanRequest other = request;
  other.top = 3;
  other.max_candidates = 5;
  other.objective = Objective::RobustFc;
  const std::vector<Eigen::Isometry3d> b = robust_perturbations(object, other);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].isApprox(b[i], 0.0));
  other.seed = 8;
  EXPECT_FALSE(robust_perturbations(object, other)[0].isApprox(a[0], 1e-9));
  request.robust_position = request.robust_angle = 0.0;
  for (const Eigen::Isometry3d& m : robust_perturbations(object, request))
    EXPECT_TRUE(m.isApprox(Eigen::Isometry3d::Identity(), 0.0));
}

TEST(Planner, RobustFieldsAreValidatedByName) {
  auto refused = [](auto change, const std::string& field) {
    PlanRequest r;
    r.robust_samples = 4;
    change(r);
    try {
      r.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(field + ":", 0), 0u) << e.what();
    }
  };
  refused([](PlanRequest& r) { r.robust_samples = -1; }, "robust_samples");
  refused([](PlanRequest& r) { r.robust_position = -1e-3; }, "robust_position");
  refused([](PlanRequest& r) { r.robust_angle = 4.0; }, "robust_angle");
  refused([](PlanRequest& r) { r.robust_quantile = -0.1; }, "robust_quantile");
  refused([](PlanRequest& r) { r.robust_pool = 0; }, "robust_pool");
  refused([](PlanRequest& r) { r.robust_samples = 0; r.objective = Objective::RobustQ; },
          "objective");
  EXPECT_EQ(parse_objective("robust_q_p10"), Objective::RobustQP10);
  EXPECT_STREQ(objective_name(Objective::RobustFc), "robust_fc");
}

}  // namespace
}  // namespace taskwrench
