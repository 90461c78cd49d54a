// The reduction of a rigid contact patch to its corners (a private planner routine): it must
// keep every extreme point whatever the input order and the last bits of the coordinates.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "planner_contacts.hpp"

namespace taskwrench {
namespace {

using detail::patch_corners;

// A patch of one normal from rows of points (m).
ShapeContacts patch(const std::vector<Vec3>& points, const Vec3& normal) {
  ShapeContacts c;
  const Eigen::Index n = static_cast<Eigen::Index>(points.size());
  c.points.resize(n, 3);
  c.normals.resize(n, 3);
  c.depths = VectorX::Zero(n);
  c.merged = Eigen::VectorXi::Ones(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    c.points.row(i) = points[static_cast<std::size_t>(i)].transpose();
    c.normals.row(i) = normal.transpose();
  }
  return c;
}

// Which of `points` the reduction kept: each output row must be one input row, bit for bit
// (the routine decides on snapped coordinates but returns the original points).
std::set<int> kept_ids(const ShapeContacts& out, const std::vector<Vec3>& points) {
  std::set<int> ids;
  for (Eigen::Index j = 0; j < out.size(); ++j) {
    int found = -1;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (out.points.row(j) == points[i].transpose()) found = static_cast<int>(i);
    EXPECT_GE(found, 0) << "output row " << j << " is not an input point";
    ids.insert(found);
  }
  return ids;
}

// The same points, shuffled and moved by up to `noise` (m) per coordinate; `order[k]` is the
// original index of row k.
std::vector<Vec3> shuffled(const std::vector<Vec3>& points, double noise, std::mt19937& rng,
                           std::vector<int>& order) {
  order.resize(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::uniform_real_distribution<double> jitter(-noise, noise);
  std::vector<Vec3> out;
  for (int i : order) out.push_back(points[static_cast<std::size_t>(i)] +
                                    Vec3(jitter(rng), jitter(rng), jitter(rng)));
  return out;
}

std::set<int> original_ids(const std::set<int>& ids, const std::vector<int>& order) {
  std::set<int> out;
  for (int k : ids) out.insert(order[static_cast<std::size_t>(k)]);
  return out;
}

// Independent reference: the vertices of the 2-D convex hull by brute force. A point is a
// vertex unless it lies in a closed triangle of three other points (general position: no three
// generated points are collinear within anything near the tolerances under test).
std::set<int> brute_force_hull(const std::vector<Eigen::Vector2d>& q) {
  auto orient = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  const int n = static_cast<int>(q.size());
  std::set<int> vertices;
  for (int p = 0; p < n; ++p) {
    bool inside = false;
    for (int a = 0; a < n && !inside; ++a)
      for (int b = a + 1; b < n && !inside; ++b)
        for (int c = b + 1; c < n && !inside; ++c) {
          if (a == p || b == p || c == p) continue;
          const double s = orient(q[a], q[b], q[c]);
          const double d1 = orient(q[a], q[b], q[p]) * s, d2 = orient(q[b], q[c], q[p]) * s,
                       d3 = orient(q[c], q[a], q[p]) * s;
          inside = d1 >= 0 && d2 >= 0 && d3 >= 0;
        }
    if (!inside) vertices.insert(p);
  }
  return vertices;
}

TEST(PlannerPatchCorners, LineContactKeepsBothEndsInAnyOrderAndUnderNoise) {
  // A finger link flush along an edge along x, on a face whose normal has its smallest
  // component along x (the case where a fixed tangent frame put every point at one u), and the
  // same along a direction in general position.
  const std::vector<double> along = {-0.020, -0.01087, 0.0, 0.00333, -0.0155, 0.0071, -0.0042};
  const Vec3 origin(0.031, -0.012, 0.047);
  const std::vector<std::pair<Vec3, Vec3>> cases = {
      {Vec3(1, 0, 0), Vec3(0, 0.6, 0.8)},
      {Vec3(0.48, -0.6, 0.64), Vec3(0.6, 0.8, 0.3).normalized()}};
  std::mt19937 rng(7);
  for (const auto& [direction, normal] : cases) {
    ASSERT_NEAR(direction.dot(normal), 0.0, 1e-15);
    std::vector<Vec3> points;
    for (double s : along) points.push_back(origin + s * direction);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<int> order;
      const std::vector<Vec3> moved = shuffled(points, 1e-15, rng, order);
      const std::set<int> kept =
          original_ids(kept_ids(patch_corners(patch(moved, normal)), moved), order);
      // The ends are -20 mm and +7.1 mm.
      EXPECT_EQ(kept, (std::set<int>{0, 5})) << "trial " << trial << ", direction "
                                              << direction.transpose();
    }
  }
}

TEST(PlannerPatchCorners, RandomPatchesKeepEveryHullVertex) {
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int patch_index = 0; patch_index < 12; ++patch_index) {
    Vec3 normal(gauss(rng), gauss(rng), gauss(rng));
    if (patch_index == 0) normal = Vec3(0, 0, 1);  // an axis normal: the tangent frame is exact
    normal.normalize();
    // In-plane axes built here, not the routine's: any orthonormal pair of the plane.
    const Vec3 a = normal.unitOrthogonal(), b = normal.cross(a);
    const Vec3 origin(0.1 * unit(rng), 0.1 * unit(rng), 0.1 * unit(rng));
    const int n = 8 + patch_index * 3;
    std::vector<Eigen::Vector2d> q;
    for (int i = 0; i < n; ++i) q.emplace_back(0.02 * unit(rng), 0.008 * unit(rng));
    std::vector<Vec3> points;
    for (const auto& p : q) points.push_back(origin + p.x() * a + p.y() * b);
    const std::set<int> reference = brute_force_hull(q);
    ASSERT_GE(reference.size(), 3u);
    EXPECT_EQ(kept_ids(patch_corners(patch(points, normal)), points), reference)
        << "patch " << patch_index;
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<int> order;
      const std::vector<Vec3> moved = shuffled(points, 1e-15, rng, order);
      const ShapeContacts out = patch_corners(patch(moved, normal));
      EXPECT_EQ(original_ids(kept_ids(out, moved), order), reference)
          << "patch " << patch_index << ", trial " << trial;
    }
  }
}

TEST(PlannerPatchCorners, LatticeKeepsCornersOfEdgesAcrossTheSortAxis) {
  // A 5 x 3 lattice, 4 mm pitch: every edge is parallel or perpendicular to the major axis, so
  // the sort meets exact ties; only the four corners are vertices.
  for (const Vec3& normal : {Vec3(0, 0, 1), Vec3(0.36, 0.48, 0.8)}) {
    const Vec3 a = normal.unitOrthogonal(), b = normal.cross(a);
    std::vector<Vec3> points;
    std::set<int> corners;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 3; ++j) {
        if ((i == 0 || i == 4) && (j == 0 || j == 2))
          corners.insert(static_cast<int>(points.size()));
        points.push_back(Vec3(0.05, 0.02, -0.03) + 0.004 * i * a + 0.004 * j * b);
      }
    std::mt19937 rng(3);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<int> order;
      const std::vector<Vec3> moved = shuffled(points, 1e-15, rng, order);
      EXPECT_EQ(original_ids(kept_ids(patch_corners(patch(moved, normal)), moved), order), corners)
          << "normal " << normal.transpose() << ", trial " << trial;
    }
  }
}

TEST(PlannerPatchCorners, SeparateNormalsAreSeparatePatches) {
  // Two faces of an edge (normals 90 degrees apart) reduce independently: the three collinear
  // points of each keep their two ends.
  std::vector<Vec3> points;
  Points normals(6, 3);
  for (int i = 0; i < 6; ++i) {
    points.push_back(Vec3(0.01 * (i % 3), i < 3 ? 0.0 : 0.005, 0.0));
    normals.row(i) = (i < 3 ? Vec3(0, 0, 1) : Vec3(0, 1, 0)).transpose();
  }
  ShapeContacts in = patch(points, Vec3(0, 0, 1));
  in.normals = normals;
  EXPECT_EQ(kept_ids(patch_corners(in), points), (std::set<int>{0, 2, 3, 5}));
}

TEST(PlannerPatchCorners, NormalClustersDoNotDependOnTheInputOrder) {
  // Three collinear triples whose normals are 7 degrees apart in a chain (0, 7, 14 degrees about
  // x): seeded by the first row, the middle normal either joins the first (and the third stands
  // alone) or takes both. Seeded by the rows' own keys, every order gives one answer, row for
  // row.
  const double step = 7.0 * M_PI / 180.0;
  std::vector<Vec3> points;
  Points normals(9, 3);
  for (int g = 0; g < 3; ++g)
    for (int i = 0; i < 3; ++i) {
      points.push_back(Vec3(0.01 * i, 0.004 * g, 0.001 * g * i));
      normals.row(3 * g + i) << 0.0, std::sin(g * step), std::cos(g * step);
    }
  auto reduce = [&](const std::vector<int>& order) {
    ShapeContacts in = patch(std::vector<Vec3>(9, Vec3::Zero()), Vec3::UnitZ());
    for (int k = 0; k < 9; ++k) {
      in.points.row(k) = points[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])].transpose();
      in.normals.row(k) = normals.row(order[static_cast<std::size_t>(k)]);
      in.depths[k] = 1e-4 * (order[static_cast<std::size_t>(k)] % 2);  // ties and non-ties
    }
    return patch_corners(in);
  };
  std::vector<int> order(9);
  std::iota(order.begin(), order.end(), 0);
  const ShapeContacts reference = reduce(order);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    std::shuffle(order.begin(), order.end(), rng);
    const ShapeContacts out = reduce(order);
    ASSERT_EQ(out.size(), reference.size()) << "trial " << trial;
    EXPECT_EQ(out.points, reference.points) << "trial " << trial;
    EXPECT_EQ(out.normals, reference.normals) << "trial " << trial;
    EXPECT_EQ(out.depths, reference.depths) << "trial " << trial;
  }
}

}  // namespace
}  // namespace taskwrench
