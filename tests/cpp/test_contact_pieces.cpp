// The contact pieces Bullet's hand links are cut into (cpp/src/contact_pieces.hpp): their union
// is the link shape, checked point by point against the shape's own inside test (capsule: the
// distance to its segment; box: its extents; hull: Qhull's facets of the input points), and the
// pieces follow the one-piece-per-thickness rule.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "contact_pieces.hpp"
#include "hull3d.hpp"

namespace taskwrench {
namespace {

using detail::contact_pieces;
using detail::ShapePiece;

// Qhull's facets (a point on each, its outward normal) per point set, by address: cleared by
// every expect_union_is_shape, while its shapes are alive.
std::map<const double*, std::vector<std::pair<Vec3, Vec3>>> hull_planes;

// Whether x (shape frame) lies in the convex hull of `points`, to `tol` m.
bool in_hull(const Points& points, const Vec3& x, double tol) {
  auto [it, fresh] = hull_planes.try_emplace(points.data());
  if (fresh) {
    const detail::Hull3d hull = detail::convex_hull_3d(points);
    EXPECT_TRUE(hull.ok) << hull.message;
    for (Eigen::Index f = 0; f < hull.triangles.rows(); ++f) {
      const Vec3 a = points.row(hull.triangles(f, 0)).transpose();
      const Vec3 b = points.row(hull.triangles(f, 1)).transpose();
      const Vec3 c = points.row(hull.triangles(f, 2)).transpose();
      it->second.emplace_back(a, (b - a).cross(c - a).normalized());
    }
  }
  for (const auto& [a, n] : it->second)
    if (n.dot(x - a) > tol) return false;
  return true;
}

// Signed inside test of a shape in its own frame (true: inside or within tol of the surface).
bool inside(const Shape& s, const Vec3& x, double tol) {
  const Vec3& h = s.half_sizes;
  switch (s.type) {
    case ShapeType::Capsule: {
      const double z = std::clamp(x.z(), -h.y(), h.y());
      return (x - Vec3(0, 0, z)).norm() <= h.x() + tol;
    }
    case ShapeType::Box:
      return (x.cwiseAbs() - h).maxCoeff() <= tol;
    case ShapeType::ConvexHull:
      return in_hull(s.points, x, tol);
    default:
      ADD_FAILURE() << "no inside test for " << shape_type_name(s.type);
      return false;
  }
}

bool in_some_piece(const std::vector<ShapePiece>& pieces, const Vec3& x, double tol) {
  for (const ShapePiece& p : pieces)
    if (inside(p.shape, p.pose.inverse() * x, tol)) return true;
  return false;
}

// Every sampled point of the bounding box is in the shape exactly when it is in a piece (away
// from the surface by more than `tol`, where rounding may decide either way).
void expect_union_is_shape(const Shape& shape, const std::vector<ShapePiece>& pieces,
                           const Vec3& half_box, double tol) {
  hull_planes.clear();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int in = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 x(half_box.x() * u(rng), half_box.y() * u(rng), half_box.z() * u(rng));
    if (inside(shape, x, -tol)) {  // well inside the shape: in a piece
      ++in;
      EXPECT_TRUE(in_some_piece(pieces, x, 0.0)) << x.transpose();
    } else if (!inside(shape, x, tol)) {  // well outside: in no piece
      EXPECT_FALSE(in_some_piece(pieces, x, 0.0)) << x.transpose();
    }
  }
  EXPECT_GT(in, 400);  // the sample reached inside the shape
}

TEST(ExecContactPieces, CapsuleIsCutIntoCollinearCapsulesOnePerRadius) {
  // The Barrett's distal link: radius 8 mm, 34 mm between the cap centres: 4 pieces.
  const Shape cap = Shape::capsule(0.008, 0.017);
  const auto pieces = contact_pieces(cap, 4, 0.0);
  ASSERT_EQ(pieces.size(), 4u);
  for (const ShapePiece& p : pieces) {
    EXPECT_EQ(p.shape.type, ShapeType::Capsule);
    EXPECT_DOUBLE_EQ(p.shape.half_sizes.x(), 0.008);
    EXPECT_NEAR(p.shape.half_sizes.y(), 0.017 / 4, 1e-15);
  }
  expect_union_is_shape(cap, pieces, Vec3(0.01, 0.01, 0.027), 1e-9);
  // The cap is capped: a 52 mm link would give 5 but at most 4 are made; 1 keeps it whole.
  EXPECT_EQ(contact_pieces(Shape::capsule(0.009, 0.026), 4, 0.0).size(), 4u);
  EXPECT_EQ(contact_pieces(cap, 1, 0.0).size(), 1u);
  // A capsule shorter than its radius stays whole (the Shadow's 9 mm middle phalanx).
  EXPECT_EQ(contact_pieces(Shape::capsule(0.008, 0.0045), 4, 0.0).size(), 1u);
}

TEST(ExecContactPieces, BoxIsTiledWithPiecesGrownAcrossInnerCutsByTheMargin) {
  // The box Barrett's palm, 84 x 24 x 88 mm: 3 x 1 x 3 pieces.
  const Shape box = Shape::box(Vec3(0.042, 0.012, 0.044));
  const double margin = 1e-3;
  const auto pieces = contact_pieces(box, 4, margin);
  ASSERT_EQ(pieces.size(), 9u);
  for (const ShapePiece& p : pieces) {
    // Within the box, and grown past each inner cut by the margin.
    const Vec3 lo = p.pose.translation() - p.shape.half_sizes;
    const Vec3 hi = p.pose.translation() + p.shape.half_sizes;
    EXPECT_GE(lo.x(), -0.042 - 1e-15);
    EXPECT_LE(hi.x(), 0.042 + 1e-15);
    EXPECT_NEAR(p.shape.half_sizes.y(), 0.012, 1e-15);
    if (lo.x() > -0.042 + 1e-12) {  // an inner cut at a multiple of 28 mm, less the margin
      const double cuts = (lo.x() + 0.042 + margin) / 0.028;
      EXPECT_NEAR(cuts, std::round(cuts), 1e-9);
    }
  }
  expect_union_is_shape(box, pieces, Vec3(0.05, 0.02, 0.05), 1e-9);
}

TEST(ExecContactPieces, HullIsClippedToSlabsWhoseUnionIsTheHull) {
  // An irregular prism 80 x 20 x 60 mm (a palm plate): a stadium-like outline, two layers.
  Points pts(16, 3);
  for (int i = 0; i < 8; ++i) {
    const double t = 2.0 * M_PI * i / 8.0;
    const Vec3 p(0.04 * std::cos(t), 0.0, 0.03 * std::sin(t) + 0.002 * std::cos(3 * t));
    pts.row(i) = (p + Vec3(0, -0.01, 0)).transpose();
    pts.row(i + 8) = (p + Vec3(0.001, 0.01, 0)).transpose();
  }
  const Shape hull = Shape::convex_hull(pts);
  const auto pieces = contact_pieces(hull, 4, 0.0);
  EXPECT_GE(pieces.size(), 6u);  // 4 x 1 x 3 slabs of the 80 x 20 x 60 bounding box
  EXPECT_LE(pieces.size(), 12u);
  for (const ShapePiece& p : pieces) EXPECT_EQ(p.shape.type, ShapeType::ConvexHull);
  expect_union_is_shape(hull, pieces, Vec3(0.045, 0.015, 0.035), 1e-9);
}

TEST(ExecContactPieces, SpheresAndCylindersStayWhole) {
  EXPECT_EQ(contact_pieces(Shape::sphere(0.01), 4, 0.0).size(), 1u);
  EXPECT_EQ(contact_pieces(Shape::cylinder(0.009, 0.01), 4, 0.0).size(), 1u);
}

}  // namespace
}  // namespace taskwrench
