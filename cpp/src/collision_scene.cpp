// The narrowphase is ours: the BVH finds the triangles near a shape and Bullet's GJK/EPA pair
// detector measures the shape against each triangle. A btCollisionWorld would add nothing with one
// static object (the BVH is the broadphase), and its contactPairTest reports only points within
// the contact threshold, in an A/B order that can swap, with margins baked in. Measuring each pair
// ourselves keeps the roles fixed (shape = A, triangle = B), gives distances at any range, and lets
// us correct margins and ghost normals (see collision_scene.hpp).
#include <BulletCollision/CollisionShapes/btTriangleShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "collision_detail.hpp"  // first: check.hpp expects Eigen already included
#include "bullet_shape.hpp"
#include "check.hpp"
#include "contact_order.hpp"
#include "tolerances.hpp"

namespace taskwrench {

namespace {

using detail::fail;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
using detail::tol::kHullBoundSlack;
// The box bound is exact geometry; GJK's answers are within about 1e-6 m of it, so a triangle is
// skipped only when its bound clears the threshold by more than this (m): a skipped triangle is
// never one GJK would have reported.
constexpr double kBoxBoundSlack = 1e-5;

struct ShapeData {
  std::unique_ptr<btConvexShape> shape;
  double inner = 0.0;  // margin inside the true surface (boxes, cylinders, spheres, capsules)
  double outer = 0.0;  // margin outside the true surface (hulls): subtracted from distances
  Vec3 centre = Vec3::Zero();  // shape frame: the point used for the inside test
  // The true shape's bounding box in the shape frame: with a triangle's box in the same frame it
  // bounds the shape-triangle distance from below for a few flops, so GJK runs only on the
  // triangles that can matter (the early-out every query below takes first).
  Vec3 box_centre = Vec3::Zero();
  Vec3 box_half = Vec3::Zero();
  // Shape-frame points whose convex hull, grown by a ball, is the true shape: a box's corners, a
  // hull's points, a capsule's cap centres. The feature facing the object is read from them
  // (flush_feature). Empty for a sphere (always a point contact) and a cylinder: GJK on its
  // curved core stops with normals up to ~0.1 rad off a flush side (measured), too far to tell a
  // flush side from a tilted one, so a cylinder keeps Bullet's point.
  Points core = Points(0, 3);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  btTransform transform = btTransform::getIdentity();
};

// One shape-triangle measurement, in true geometry (margins removed).
struct Raw {
  Vec3 point;         // on the triangle
  Vec3 outward;       // unit object normal pointing from the surface towards the shape
  double signed_distance;
  int triangle;
};

struct Collector : btTriangleCallback {
  std::vector<int>& out;
  explicit Collector(std::vector<int>& o) : out(o) {}
  void processTriangle(btVector3*, int, int index) override { out.push_back(index); }
};

void require_rigid(const Eigen::Isometry3d& pose, const char* name) {
  detail::require_finite(pose.matrix(), name);
  const double error = (pose.linear().transpose() * pose.linear() - Eigen::Matrix3d::Identity())
                           .cwiseAbs()
                           .maxCoeff();
  if (error > detail::tol::kRigidRotation || pose.linear().determinant() < 0.0)
    fail(name, ": expected a rigid transform (orthonormal rotation, det +1), got a linear part ",
         "off by ", error, " with determinant ", pose.linear().determinant());
}


double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

// --- flush contacts ------------------------------------------------------------------------
// A flat finger face along an object edge (or on a face) touches a whole segment (or polygon),
// and GJK's single closest point may be any point of it: a rounding change moves it across the
// whole overlap. So where both bodies' features facing each other along the contact normal are
// more than a point (within tol::kFlushBand of flush), the contact is the overlap of the two
// features in the plane across the normal, reported by its vertices: both ends of a line
// contact, every corner of a face contact. Each vertex is a point of the triangle.

using Point2 = Eigen::Vector2d;

double cross2(const Point2& a, const Point2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Indices of the vertices of the convex hull of `points`, counter-clockwise; points within
// `band` of a hull edge's line are not vertices, so a nearly collinear set gives its two ends
// and a nearly coincident one a single index.
std::vector<int> hull2(const std::vector<Point2>& points, double band) {
  std::vector<int> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const Point2& p = points[static_cast<std::size_t>(a)];
    const Point2& q = points[static_cast<std::size_t>(b)];
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  });
  // Drop points within band of one already kept (in sort order), so coincident points count
  // once.
  std::vector<int> unique;
  for (int i : order) {
    bool seen = false;
    for (int j : unique)
      if ((points[static_cast<std::size_t>(i)] - points[static_cast<std::size_t>(j)]).norm() <= band)
        seen = true;
    if (!seen) unique.push_back(i);
  }
  if (unique.size() <= 2) return unique;
  // Andrew's monotone chain; the middle point a of o, a, b goes when it is within band of the
  // chord ob or right of it.
  auto flat = [&](int o, int a, int b) {
    const Point2& po = points[static_cast<std::size_t>(o)];
    const Point2 ob = points[static_cast<std::size_t>(b)] - po;
    return cross2(ob, points[static_cast<std::size_t>(a)] - po) >= -band * ob.norm();
  };
  std::vector<int> hull(2 * unique.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < unique.size(); ++i) {
    while (k >= 2 && flat(hull[k - 2], hull[k - 1], unique[i])) --k;
    hull[k++] = unique[i];
  }
  for (std::size_t i = unique.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && flat(hull[k - 2], hull[k - 1], unique[i])) --k;
    hull[k++] = unique[i];
  }
  hull.resize(k - 1);
  if (hull.size() == 2 && hull[0] == hull[1]) hull.resize(1);
  return hull;
}

// Clips the convex polygon (or segment, as two points) `subject` to the convex polygon `clip`
// (counter-clockwise, >= 3 vertices), Sutherland-Hodgman. A subject vertex within band outside
// an edge counts as inside (a subject edge along a clip edge is kept whatever the rounding); a
// subject edge that leaves the clip is cut where it crosses the true edge.
std::vector<Point2> clip_convex(std::vector<Point2> subject, const std::vector<Point2>& clip,
                                double band) {
  for (std::size_t e = 0; e < clip.size() && !subject.empty(); ++e) {
    const Point2& p = clip[e];
    const Point2 edge = clip[(e + 1) % clip.size()] - p;
    const double length = edge.norm();
    auto side = [&](const Point2& x) { return cross2(edge, x - p) / length; };  // > 0 inside
    std::vector<Point2> kept;
    for (std::size_t i = 0; i < subject.size(); ++i) {
      const Point2& a = subject[i];
      const Point2& b = subject[(i + 1) % subject.size()];
      const double sa = side(a), sb = side(b);
      const bool in_a = sa >= -band, in_b = sb >= -band;
      if (in_a) kept.push_back(a);
      // sa != sb here: one is at least -band, the other below it.
      if (in_a != in_b) kept.push_back(a + std::clamp(sa / (sa - sb), 0.0, 1.0) * (b - a));
    }
    subject = std::move(kept);
  }
  return subject;
}

}  // namespace

struct CollisionScene::Impl {
  std::shared_ptr<const CollisionMesh> mesh;
  std::vector<ShapeData> shapes;
  // Bullet's solvers keep state between calls: the reason a scene is not thread-safe.
  mutable btVoronoiSimplexSolver simplex;
  mutable btGjkEpaPenetrationDepthSolver epa;
  mutable std::vector<int> candidates;
  mutable std::vector<Raw> raws;
  mutable std::vector<Raw> expanded;
  mutable std::vector<Vec3> feature;

  const CollisionMesh::Impl& m() const { return *mesh->impl_; }

  const ShapeData& shape(int id) const {
    if (id < 0 || id >= static_cast<int>(shapes.size()))
      fail("shape: expected an id in [0, ", shapes.size(), "), got ", id);
    return shapes[static_cast<size_t>(id)];
  }

  // Triangles whose (conservative) BVH boxes meet the shape's box grown by `grow`.
  void gather(const ShapeData& l, double grow) const {
    candidates.clear();
    btVector3 lo, hi;
    l.shape->getAabb(l.transform, lo, hi);
    const btVector3 g(grow, grow, grow);
    lo -= g;
    hi += g;
    const CollisionMesh::Impl& mesh_impl = m();
    if ((from_bt(hi).array() < mesh_impl.aabb_min.array()).any() ||
        (from_bt(lo).array() > mesh_impl.aabb_max.array()).any())
      return;
    Collector collector(candidates);
    mesh_impl.shape->processAllTriangles(&collector, lo, hi);
  }

  bool covers_mesh(const ShapeData& l, double grow) const {
    btVector3 lo, hi;
    l.shape->getAabb(l.transform, lo, hi);
    return (from_bt(lo).array() - grow <= m().aabb_min.array()).all() &&
           (from_bt(hi).array() + grow >= m().aabb_max.array()).all();
  }

  // The point of the true shape surface furthest along direction (world frame).
  Vec3 support(const ShapeData& l, const Vec3& direction) const {
    const btVector3 local = l.transform.getBasis().transpose() * taskwrench::to_bt(direction);
    btVector3 s = l.shape->localGetSupportingVertexWithoutMargin(local);
    if (l.inner > 0.0 && local.length2() > 0.0) s += local.normalized() * l.inner;
    return from_bt(l.transform(s));
  }

  // Signed distance from a point to the true shape surface (< 0 inside).
  double point_distance(const ShapeData& l, const Vec3& p) const {
    btSphereShape point(0.0);
    btGjkPairDetector gjk(&point, l.shape.get(), &simplex, &epa);
    btGjkPairDetector::ClosestPointInput input;
    input.m_transformA = btTransform(btMatrix3x3::getIdentity(), taskwrench::to_bt(p));
    input.m_transformB = l.transform;
    btPointCollector result;
    gjk.getClosestPoints(input, result, nullptr);
    if (!result.m_hasResult) return 0.0;
    return result.m_distance + l.outer;
  }

  // How far the shape must move along +direction to release p (0 if p is outside it): the exit
  // distance of the ray p - s * direction from the shape, by bisection on point containment.
  double release_depth(const ShapeData& l, const Vec3& p, const Vec3& direction) const {
    if (point_distance(l, p) >= 0.0) return 0.0;
    double a = 0.0;
    double b = (support(l, direction) - support(l, -direction)).dot(direction) + detail::tol::kQuerySlack;
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (a + b);
      (point_distance(l, p - mid * direction) < 0.0 ? a : b) = mid;
    }
    return 0.5 * (a + b);
  }

  // A lower bound on the distance from the true shape to triangle t: the gap between the
  // shape's box and the triangle's box, both in the shape frame (each contains its geometry).
  double box_bound(const ShapeData& l, int t) const {
    const CollisionMesh::Impl& mesh_impl = m();
    const Eigen::Matrix3d rt = l.pose.linear().transpose();
    const Vec3 offset = rt * l.pose.translation() + l.box_centre;
    Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = rt * mesh_impl.vertex(t, k) - offset;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Vec3 gap = (lo - l.box_half).cwiseMax(-hi - l.box_half).cwiseMax(0.0);
    return gap.norm() - kBoxBoundSlack;
  }

  // Triangle t's corners sorted by their coordinates (winding dropped: GJK and the overlap need
  // only the set).
  std::array<Vec3, 3> canonical_corners(int t) const {
    const CollisionMesh::Impl& mesh_impl = m();
    std::array<Vec3, 3> v = {mesh_impl.vertex(t, 0), mesh_impl.vertex(t, 1), mesh_impl.vertex(t, 2)};
    std::sort(v.begin(), v.end(), [](const Vec3& a, const Vec3& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    return v;
  }

  // Measures the shape against one triangle. Returns false when Bullet gives no answer.
  bool measure(const ShapeData& l, int t, Raw& out) const {
    // GJK's answer depends on the order of the triangle's corners in its last digits (~1e-8 m
    // on a tilted face, measured); corners in a canonical order make it a function of the
    // triangle alone, however the mesh lists them.
    const std::array<Vec3, 3> v = canonical_corners(t);
    btTriangleShape triangle(taskwrench::to_bt(v[0]), taskwrench::to_bt(v[1]),
                             taskwrench::to_bt(v[2]));
    triangle.setMargin(collision::kObjectMargin);
    btGjkPairDetector gjk(l.shape.get(), &triangle, &simplex, &epa);
    btGjkPairDetector::ClosestPointInput input;
    input.m_transformA = l.transform;
    input.m_transformB = btTransform::getIdentity();
    btPointCollector result;
    gjk.getClosestPoints(input, result, nullptr);
    if (!result.m_hasResult) return false;
    // Bullet: normalOnB points from B (the triangle) towards A (the shape), pointInWorld lies on B
    // inflated by its margin, and distance = |pA - pB| (< 0 when penetrating) between inflated
    // shapes.
    Vec3 n = from_bt(result.m_normalOnBInWorld);
    const double length = n.norm();
    if (!(length > 0.5) || !std::isfinite(length)) return false;
    n /= length;
    out.outward = n;
    out.point = from_bt(result.m_pointInWorld) - collision::kObjectMargin * n;
    out.signed_distance = result.m_distance + collision::kObjectMargin + l.outer;
    out.triangle = t;
    return true;
  }

  // On a closed mesh, checks raw's normal against the face normals around the feature its point
  // lies on. Returns false for a non-penetrating point with a normal no face there can have (a
  // neighbour reports the true closest point); re-measures a penetrating one along the nearest
  // face normal.
  bool admit(const ShapeData& l, Raw& raw) const {
    const CollisionMesh::Impl& mesh_impl = m();
    if (!mesh_impl.closed) return true;
    const int t = raw.triangle;
    const Vec3 v[3] = {mesh_impl.vertex(t, 0), mesh_impl.vertex(t, 1), mesh_impl.vertex(t, 2)};
    const double scale = std::max({(v[1] - v[0]).norm(), (v[2] - v[1]).norm(), (v[0] - v[2]).norm()});
    const double feature_tol =
        detail::tol::kFeatureRelative * scale + detail::tol::kFeatureAbsolute;
    bool near_edge[3];
    int count = 0;
    for (int k = 0; k < 3; ++k) {
      near_edge[k] = distance_to_segment(raw.point, v[k], v[(k + 1) % 3]) <= feature_tol;
      count += near_edge[k];
    }
    int faces[64];
    int num_faces = 0;
    if (count == 0) {
      faces[num_faces++] = t;
    } else if (count == 1) {
      const int k = near_edge[0] ? 0 : (near_edge[1] ? 1 : 2);
      faces[num_faces++] = t;
      if (mesh_impl.neighbours[static_cast<size_t>(t)][static_cast<size_t>(k)] >= 0)
        faces[num_faces++] = mesh_impl.neighbours[static_cast<size_t>(t)][static_cast<size_t>(k)];
    } else {
      // Two (or, on a sliver, three) edges: the vertex they share, nearest to the point.
      int corner = 0;
      double best = kInf;
      for (int k = 0; k < 3; ++k) {
        const double d = (raw.point - v[k]).norm();
        if (d < best) best = d, corner = k;
      }
      const int vertex = mesh_impl.triangles(t, corner);
      for (int i = mesh_impl.vertex_offsets[static_cast<size_t>(vertex)];
           i < mesh_impl.vertex_offsets[static_cast<size_t>(vertex) + 1] && num_faces < 64; ++i)
        faces[num_faces++] = mesh_impl.vertex_faces[static_cast<size_t>(i)];
    }
    // The cone test: every face normal within the cone's own spread (+ slack) of the contact
    // normal. Exact for a face (the normal itself) and an edge (the arc between its two faces);
    // a slight superset of the true cone at a vertex.
    double min_pair = 1.0;
    for (int i = 0; i < num_faces; ++i)
      for (int j = i + 1; j < num_faces; ++j)
        min_pair = std::min(min_pair, Vec3(mesh_impl.normals.row(faces[i])).dot(mesh_impl.normals.row(faces[j])));
    const double spread = std::acos(std::clamp(min_pair, -1.0, 1.0)) + collision::kNormalConeSlack;
    const double cos_spread = std::cos(std::min(spread, kPi));
    bool admissible = true;
    int nearest = -1;
    double nearest_dot = -kInf;
    for (int i = 0; i < num_faces; ++i) {
      const Vec3 face_normal = mesh_impl.normals.row(faces[i]).transpose();
      if (face_normal.squaredNorm() == 0.0) continue;  // zero-area triangle: no opinion
      const double dot = raw.outward.dot(face_normal);
      if (dot < cos_spread) admissible = false;
      if (dot > nearest_dot) nearest_dot = dot, nearest = faces[i];
    }
    if (admissible || nearest < 0) return true;
    if (raw.signed_distance > 0.0) return false;
    raw.outward = mesh_impl.normals.row(nearest).transpose();
    raw.signed_distance = -release_depth(l, raw.point, raw.outward);
    return true;
  }

  // The shape's feature facing the object along `outward` (world frame): the points of its core
  // within band (m) of the lowest along outward (a corner, an edge's ends, a face's
  // corners). Empty for a sphere and a cylinder (see ShapeData::core).
  void flush_feature(const ShapeData& l, const Vec3& outward, std::vector<Vec3>& out,
                     double band) const {
    out.clear();
    double lowest = kInf;
    for (Eigen::Index i = 0; i < l.core.rows(); ++i)
      lowest = std::min(lowest, outward.dot(l.pose * Vec3(l.core.row(i).transpose())));
    for (Eigen::Index i = 0; i < l.core.rows(); ++i) {
      const Vec3 p = l.pose * Vec3(l.core.row(i).transpose());
      if (outward.dot(p) <= lowest + band) out.push_back(p);
    }
  }

  // The overlap of the triangle's and the shape's flush features (see "flush contacts" above),
  // as points of the triangle appended to `out`, each with raw's normal, distance and triangle.
  // Returns false (appending nothing) when the contact is a single point: a feature is a
  // vertex, or the overlap has shrunk to a point.
  bool overlap(const ShapeData& l, const Raw& raw, std::vector<Raw>& out) const {
    const double band = detail::tol::kFlushBand;
    const std::array<Vec3, 3> v = canonical_corners(raw.triangle);
    std::vector<Vec3> tri;
    std::vector<Vec3>& shape = feature;
    auto features = [&](const Vec3& n, double width) {
      const double highest = std::max({n.dot(v[0]), n.dot(v[1]), n.dot(v[2])});
      tri.clear();
      for (const Vec3& p : v)
        if (n.dot(p) >= highest - width) tri.push_back(p);
      flush_feature(l, n, shape, width);
    };
    // Bullet's normal near a flush contact is off by up to ~5e-5 rad (its stopping rule; it
    // changes with 1e-16 m of the pose), which over a 50 mm link is more than the band. So the
    // normal is replaced by the exact one of the flat feature it points to, the nearest of: the
    // triangle's normal, the normal of the shape's face, or (two parallel segments) Bullet's
    // normal made square to them; and the features are read again with it.
    Vec3 n = raw.outward;
    features(n, detail::tol::kFlushSearch);
    std::vector<Vec3> normals;
    const Vec3 face = (v[1] - v[0]).cross(v[2] - v[0]);
    if (face.norm() > 0.0) normals.push_back(face.normalized());
    if (shape.size() >= 3) {
      // The plane through the feature's widest triangle.
      std::size_t far1 = 0, far2 = 0;
      for (std::size_t i = 1; i < shape.size(); ++i)
        if ((shape[i] - shape[0]).norm() > (shape[far1] - shape[0]).norm()) far1 = i;
      const Vec3 d = shape[far1] - shape[0];
      double widest = 0.0;
      for (std::size_t i = 1; i < shape.size(); ++i) {
        const double w = d.cross(shape[i] - shape[0]).norm();
        if (w > widest) widest = w, far2 = i;
      }
      if (widest > 0.0) normals.push_back(d.cross(shape[far2] - shape[0]).normalized());
    }
    if (tri.size() == 2 && shape.size() == 2) {
      const Vec3 d = (tri[1] - tri[0]).normalized();
      const Vec3 square = n - n.dot(d) * d;
      if (square.norm() > 0.0) normals.push_back(square.normalized());
    }
    double best = std::cos(detail::tol::kFlushAngle);
    Vec3 chosen = n;
    for (Vec3 c : normals) {
      if (c.dot(n) < 0.0) c = -c;
      if (c.dot(n) > best) best = c.dot(n), chosen = c;
    }
    n = chosen;
    features(n, band);
    if (tri.empty() || shape.empty()) return false;
    // Coordinates across the normal.
    Eigen::Index axis;
    n.cwiseAbs().minCoeff(&axis);
    const Vec3 e1 = n.cross(Vec3::Unit(axis)).normalized(), e2 = n.cross(e1);
    auto flat = [&](const Vec3& p) { return Point2(e1.dot(p), e2.dot(p)); };
    std::vector<Point2> t2, s2;
    for (const Vec3& p : tri) t2.push_back(flat(p));
    for (const Vec3& p : shape) s2.push_back(flat(p));
    const std::vector<int> th = hull2(t2, band), sh = hull2(s2, band);
    std::vector<Point2> tp, sp;
    for (int i : th) tp.push_back(t2[static_cast<std::size_t>(i)]);
    for (int i : sh) sp.push_back(s2[static_cast<std::size_t>(i)]);
    // A vertex on a face: one point, but Bullet's is as noisy as its normal there; the exact one
    // is the vertex (of the triangle) or its foot on the triangle (of the shape).
    auto inside = [&](const Point2& q, const std::vector<Point2>& polygon) {
      for (std::size_t e = 0; e < polygon.size(); ++e) {
        const Point2 edge = polygon[(e + 1) % polygon.size()] - polygon[e];
        if (cross2(edge, q - polygon[e]) / edge.norm() < -band) return false;
      }
      return true;
    };
    if (tp.size() == 1 && sp.size() >= 3) {
      if (!inside(tp[0], sp)) return false;
      out.push_back({tri[static_cast<std::size_t>(th[0])], n, raw.signed_distance, raw.triangle});
      return true;
    }
    if (sp.size() == 1 && tp.size() >= 3) {
      if (!inside(sp[0], tp)) return false;
      const Vec3 plane = (v[1] - v[0]).cross(v[2] - v[0]);
      const Vec3& p = shape[static_cast<std::size_t>(sh[0])];
      out.push_back({p + (plane.dot(v[0] - p) / plane.dot(n)) * n, n, raw.signed_distance,
                     raw.triangle});
      return true;
    }
    if (tp.size() < 2 || sp.size() < 2) return false;
    std::vector<Point2> region;
    if (sp.size() >= 3) {
      region = clip_convex(tp, sp, band);
    } else if (tp.size() >= 3) {
      region = clip_convex(sp, tp, band);
    } else {
      // Two segments: an overlap only if they lie on one line (within band).
      const Point2 a = tp[0], d = tp[1] - tp[0];
      const double length = d.norm();
      for (const Point2& q : sp)
        if (std::abs(cross2(d, q - a)) / length > band) return false;
      double lo = (sp[0] - a).dot(d) / (length * length), hi = (sp[1] - a).dot(d) / (length * length);
      if (lo > hi) std::swap(lo, hi);
      lo = std::max(lo, 0.0);
      hi = std::min(hi, 1.0);
      if (!((hi - lo) * length > band)) return false;
      region = {a + lo * d, a + hi * d};
    }
    // Back onto the triangle: along its edge, or onto its plane.
    std::vector<Vec3> lifted;
    if (tp.size() == 2) {
      const Vec3 a = tri[static_cast<std::size_t>(th[0])], b = tri[static_cast<std::size_t>(th[1])];
      const Point2 d = tp[1] - tp[0];
      for (const Point2& q : region)
        lifted.push_back(a + std::clamp((q - tp[0]).dot(d) / d.squaredNorm(), 0.0, 1.0) * (b - a));
    } else {
      const Vec3 plane = (v[1] - v[0]).cross(v[2] - v[0]);
      const double along = plane.dot(n);
      if (!(std::abs(along) > 0.0)) return false;
      for (const Point2& q : region) {
        const Vec3 p = q.x() * e1 + q.y() * e2;
        lifted.push_back(p + (plane.dot(v[0] - p) / along) * n);
      }
    }
    // Vertices closer than band are one.
    const std::size_t start = out.size();
    for (const Vec3& p : lifted) {
      bool seen = false;
      for (std::size_t i = start; i < out.size(); ++i)
        if ((out[i].point - p).norm() <= band) seen = true;
      if (!seen) out.push_back({p, n, raw.signed_distance, raw.triangle});
    }
    if (out.size() - start < 2) {
      out.resize(start);
      return false;
    }
    return true;
  }

  // Every admitted triangle measurement within max_distance, into raws.
  void measure_all(const ShapeData& l, double max_distance) const {
    raws.clear();
    gather(l, std::max(max_distance, 0.0) + detail::tol::kQuerySlack);
    Raw raw;
    for (const int t : candidates)
      if (box_bound(l, t) <= max_distance && measure(l, t, raw) &&
          raw.signed_distance <= max_distance && admit(l, raw) &&
          raw.signed_distance <= max_distance)
        raws.push_back(raw);
  }

  double triangle_penetration(const ShapeData& l) const {
    measure_all(l, 0.0);
    double depth = 0.0;
    for (const Raw& r : raws) depth = std::max(depth, -r.signed_distance);
    return depth;
  }

  Vec3 world_centre(const ShapeData& l) const { return l.pose * l.centre; }

  // Smallest raw distance from the shape to any triangle (margins removed, no normal checks): the
  // exact separation of a shape that touches nothing. Grows the search box until the best
  // distance found lies inside it (then no triangle outside can be closer).
  Raw nearest(const ShapeData& l) const {
    Raw best{Vec3::Zero(), Vec3::UnitZ(), kInf, -1};
    for (double grow = 2e-3;; grow *= 4.0) {
      const bool all = covers_mesh(l, grow);
      if (all) {
        candidates.resize(static_cast<size_t>(m().triangles.rows()));
        for (size_t t = 0; t < candidates.size(); ++t) candidates[t] = static_cast<int>(t);
      } else {
        gather(l, grow);
      }
      Raw raw;
      for (const int t : candidates)
        if (box_bound(l, t) <= best.signed_distance && measure(l, t, raw) &&
            raw.signed_distance < best.signed_distance)
          best = raw;
      if (all || best.signed_distance <= grow) return best;
    }
  }
};

double ShapeContacts::max_depth() const { return depths.size() ? depths.maxCoeff() : -kInf; }

CollisionScene::CollisionScene(std::shared_ptr<const CollisionMesh> mesh)
    : impl_(std::make_unique<Impl>()) {
  if (!mesh) fail("mesh: expected a collision mesh, got null");
  impl_->mesh = std::move(mesh);
}

CollisionScene::CollisionScene(const Eigen::Ref<const Points>& vertices,
                               const Eigen::Ref<const TriangleIndices>& triangles)
    : CollisionScene(CollisionMesh::make(vertices, triangles)) {}

CollisionScene::~CollisionScene() = default;
CollisionScene::CollisionScene(CollisionScene&&) noexcept = default;
CollisionScene& CollisionScene::operator=(CollisionScene&&) noexcept = default;

const CollisionMesh& CollisionScene::mesh() const { return *impl_->mesh; }
std::shared_ptr<const CollisionMesh> CollisionScene::shared_mesh() const { return impl_->mesh; }
int CollisionScene::num_shapes() const { return static_cast<int>(impl_->shapes.size()); }

int CollisionScene::add_shape(const Shape& shape, const Eigen::Isometry3d& pose) {
  require_rigid(pose, "pose");
  check_shape(shape, "shape");
  if (!shape.convex())
    fail("shape: expected a convex shape, got a ", shape_type_name(shape.type));
  ShapeData l;
  const double margin = collision::kShapeMargin;
  const Vec3& h = shape.half_sizes;
  switch (shape.type) {
    case ShapeType::Box:
      // Kept inside the box: a margin larger than the smallest half extent would invert it.
      l.shape = detail::convex_bullet_shape(shape, std::min(margin, 0.5 * h.minCoeff()));
      l.inner = l.shape->getMargin();
      l.box_half = h;
      l.core.resize(8, 3);
      for (int i = 0; i < 8; ++i)
        l.core.row(i) << ((i & 1) ? h.x() : -h.x()), ((i & 2) ? h.y() : -h.y()),
            ((i & 4) ? h.z() : -h.z());
      break;
    case ShapeType::Sphere:
      l.shape = detail::convex_bullet_shape(shape, margin);
      l.inner = h.x();
      l.box_half = Vec3::Constant(h.x());
      break;
    case ShapeType::Cylinder:
      l.shape = detail::convex_bullet_shape(shape, std::min({margin, 0.5 * h.x(), 0.5 * h.y()}));
      l.inner = l.shape->getMargin();
      l.box_half = Vec3(h.x(), h.x(), h.y());
      break;
    case ShapeType::Capsule:
      l.shape = detail::convex_bullet_shape(shape, margin);
      l.inner = h.x();
      l.box_half = Vec3(h.x(), h.x(), h.y() + h.x());
      l.core.resize(2, 3);
      l.core << 0.0, 0.0, -h.y(), 0.0, 0.0, h.y();
      break;
    case ShapeType::ConvexHull: {
      l.shape = detail::convex_bullet_shape(shape, margin);  // outside: removed from distances
      l.outer = margin;
      l.centre = shape.points.colwise().mean().transpose();
      const Vec3 lo = shape.points.colwise().minCoeff().transpose();
      const Vec3 hi = shape.points.colwise().maxCoeff().transpose();
      l.box_centre = 0.5 * (lo + hi);
      l.box_half = 0.5 * (hi - lo);
      l.core = shape.points;
      break;
    }
    case ShapeType::Plane:
    case ShapeType::TriangleMesh:
      break;
  }
  l.pose = pose;
  l.transform = to_bt(pose);
  impl_->shapes.push_back(std::move(l));
  return num_shapes() - 1;
}

void CollisionScene::set_pose(int shape, const Eigen::Isometry3d& pose) {
  impl_->shape(shape);
  require_rigid(pose, "pose");
  ShapeData& l = impl_->shapes[static_cast<size_t>(shape)];
  l.pose = pose;
  l.transform = to_bt(pose);
}

const Eigen::Isometry3d& CollisionScene::pose(int shape) const { return impl_->shape(shape).pose; }

ShapeContacts CollisionScene::contacts(int shape, const ContactRequest& request) const {
  const ShapeData& l = impl_->shape(shape);
  if (!(std::isfinite(request.max_distance) && request.max_distance >= 0.0))
    fail("request.max_distance: expected a finite value >= 0, got ", request.max_distance);
  detail::require_positive(request.merge_radius, "request.merge_radius");
  if (!(request.merge_angle > 0.0 && request.merge_angle <= kPi))
    fail("request.merge_angle: expected radians in (0, pi], got ", request.merge_angle);

  impl_->measure_all(l, request.max_distance);
  // A flush contact stands for the vertices of its overlap, any other for Bullet's point.
  std::vector<Raw>& raws = impl_->expanded;
  raws.clear();
  for (const Raw& r : impl_->raws)
    if (!impl_->overlap(l, r, raws)) raws.push_back(r);
  // Visited in the order of their snapped keys (contact_order.hpp), not of the triangles: the
  // clusters depend on the set of points only.
  std::vector<std::pair<detail::ContactKey, std::size_t>> order;
  order.reserve(raws.size());
  for (std::size_t i = 0; i < raws.size(); ++i)
    order.push_back({detail::contact_key(-raws[i].signed_distance, raws[i].point, raws[i].outward), i});
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  struct Cluster {
    const Raw* seed;
    Vec3 point_sum, normal_sum;
    double depth;
    int count;
  };
  std::vector<Cluster> clusters;
  std::vector<std::size_t> home_of(raws.size());
  const double cos_angle = std::cos(request.merge_angle);
  for (const auto& [key, index] : order) {
    const Raw& r = raws[index];
    std::size_t home = clusters.size();
    for (std::size_t c = 0; c < clusters.size() && home == clusters.size(); ++c)
      if (r.outward.dot(clusters[c].seed->outward) >= cos_angle &&
          (r.point - clusters[c].seed->point).norm() <= request.merge_radius)
        home = c;
    if (home == clusters.size()) clusters.push_back({&r, Vec3::Zero(), Vec3::Zero(), -kInf, 0});
    Cluster& c = clusters[home];
    c.point_sum += r.point;
    c.normal_sum += r.outward;
    c.depth = std::max(c.depth, -r.signed_distance);
    ++c.count;
    home_of[index] = home;
  }
  ShapeContacts out;
  const auto k = static_cast<Eigen::Index>(clusters.size());
  out.points.resize(k, 3);
  out.normals.resize(k, 3);
  out.depths.resize(k);
  out.merged.resize(k);
  // Second pass: each cluster's member nearest its mean position stands for it, so the reported
  // point stays on the surface (a mean of points on a curved surface sinks below it). Ties go to
  // the first in key order.
  std::vector<const Raw*> central(clusters.size(), nullptr);
  std::vector<double> central_distance(clusters.size(), kInf);
  for (const auto& [key, index] : order) {
    const std::size_t i = home_of[index];
    const Cluster& c = clusters[i];
    const double d = (raws[index].point - c.point_sum / c.count).norm();
    if (d < central_distance[i]) central_distance[i] = d, central[i] = &raws[index];
  }
  for (Eigen::Index i = 0; i < k; ++i) {
    const Cluster& c = clusters[static_cast<size_t>(i)];
    out.points.row(i) = central[static_cast<size_t>(i)]->point.transpose();
    out.normals.row(i) = (-c.normal_sum.normalized()).transpose();  // inward
    out.depths(i) = c.depth;
    out.merged(i) = c.count;
  }
  return out;
}

std::vector<ShapeContacts> CollisionScene::contacts(const ContactRequest& request) const {
  std::vector<ShapeContacts> all;
  all.reserve(impl_->shapes.size());
  for (int i = 0; i < num_shapes(); ++i) all.push_back(contacts(i, request));
  return all;
}

double CollisionScene::penetration(int shape) const {
  const ShapeData& l = impl_->shape(shape);
  const double depth = impl_->triangle_penetration(l);
  const CollisionMesh::Impl& mesh_impl = impl_->m();
  if (!mesh_impl.closed || !mesh_impl.contains(impl_->world_centre(l))) return depth;
  if (impl_->raws.empty()) return std::max(depth, -closest(shape).distance);
  // The centre must leave the object before the shape can: a lower bound on the depth.
  ShapeData point;
  point.shape = std::make_unique<btSphereShape>(0.0);
  point.pose = Eigen::Isometry3d(Eigen::Translation3d(impl_->world_centre(l)));
  point.transform = to_bt(point.pose);
  return std::max(depth, impl_->nearest(point).signed_distance);
}

double CollisionScene::hull_distance(int shape) const {
  const ShapeData& l = impl_->shape(shape);
  btGjkPairDetector gjk(l.shape.get(), impl_->m().hull.get(), &impl_->simplex, &impl_->epa);
  btGjkPairDetector::ClosestPointInput input;
  input.m_transformA = l.transform;
  input.m_transformB = btTransform::getIdentity();
  btPointCollector result;
  gjk.getClosestPoints(input, result, nullptr);
  if (!result.m_hasResult) return 0.0;
  // GJK stops within a small tolerance of the true distance: keep the bound on the safe side.
  return result.m_distance + collision::kObjectMargin + l.outer - kHullBoundSlack;
}

bool CollisionScene::any_penetration(double tolerance) const {
  if (!(std::isfinite(tolerance) && tolerance >= 0.0))
    fail("tolerance: expected a finite value >= 0, got ", tolerance);
  for (int i = 0; i < num_shapes(); ++i) {
    // Apart from the object's hull: apart from the object.
    if (hull_distance(i) > 0.0) continue;
    // The solid's penetration is at least the deepest raw triangle depth (separating from the
    // solid separates from each of its triangles), so a deep raw reading settles it cheaply.
    const ShapeData& l = impl_->shape(i);
    impl_->gather(l, detail::tol::kQuerySlack);
    Raw raw;
    for (const int t : impl_->candidates)
      if (impl_->box_bound(l, t) <= 0.0 && impl_->measure(l, t, raw) &&
          -raw.signed_distance > tolerance)
        return true;
    if (penetration(i) > tolerance) return true;
  }
  return false;
}

ClosestPoints CollisionScene::closest(int shape) const {
  const ShapeData& l = impl_->shape(shape);
  ClosestPoints out;
  // The nearest raw triangle reading first: when it is positive no triangle penetrates, and the
  // penetration pass (which the closing fingers would pay at every advancement step) has nothing
  // to find.
  const Raw best = impl_->nearest(l);
  if (!(best.signed_distance > 0.0)) {
    impl_->measure_all(l, 0.0);
    if (!impl_->raws.empty()) {
      Raw deepest = impl_->raws.front();
      for (const Raw& r : impl_->raws)
        if (r.signed_distance < deepest.signed_distance) deepest = r;
      out.object_point = deepest.point;
      out.normal = -deepest.outward;
      out.distance = -penetration(shape);  // reuses raws: read them first
      return out;
    }
  }
  out.distance = best.signed_distance;
  out.object_point = best.point;
  out.normal = -best.outward;
  const CollisionMesh::Impl& mesh_impl = impl_->m();
  if (mesh_impl.closed && mesh_impl.contains(impl_->world_centre(l))) {
    // Wholly inside: the way out is from the shape towards the nearest surface point (-outward),
    // and the whole shape must pass that point.
    const Vec3 out_direction = -best.outward;
    const double width =
        (impl_->support(l, out_direction) - impl_->support(l, -out_direction)).dot(out_direction);
    out.distance = -(best.signed_distance + width);
    out.normal = best.outward;
  }
  return out;
}

double CollisionScene::distance(int shape) const { return closest(shape).distance; }

}  // namespace taskwrench
