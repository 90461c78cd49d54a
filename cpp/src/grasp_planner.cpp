#include <taskwrench/grasp_planner.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <taskwrench/errors.hpp>
#include <taskwrench/grasp_wrench_space.hpp>

#include "check.hpp"
#include "gauge_kernel.hpp"
#include "hand_scene.hpp"
#include "parallel.hpp"

namespace taskwrench {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A closing finger that has not touched after this many advancement steps stops where it is
// (grazing motions slow conservative advancement down; the finger then counts as not touching).
constexpr int kMaxSteps = 60;
// Within this distance of the object's hull (m), finger distances are measured exactly.
constexpr double kExactWithin = 3e-3;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Points vertex_normals(const TriangleMesh& mesh) {
  Points normals = Points::Zero(mesh.vertices.rows(), 3);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Vec3 a = mesh.vertices.row(mesh.triangles(t, 0)).transpose();
    const Vec3 b = mesh.vertices.row(mesh.triangles(t, 1)).transpose();
    const Vec3 c = mesh.vertices.row(mesh.triangles(t, 2)).transpose();
    const Vec3 area_normal = (b - a).cross(c - a);  // length = twice the area: area weighting
    for (int k = 0; k < 3; ++k) normals.row(mesh.triangles(t, k)) += area_normal.transpose();
  }
  for (Eigen::Index v = 0; v < normals.rows(); ++v) {
    const double length = normals.row(v).norm();
    if (length > 0) normals.row(v) /= length;
  }
  return normals;
}

// Hand facts the auto-grasp needs, derived once per hand.
struct HandFacts {
  int thumb_finger = -1;                 // index into hand.fingers, -1 if the thumb is none
  std::set<int> thumb_links;             // links of the thumb chain
  std::set<int> fingertip_links;         // last link with collision shapes of each finger
  const GraspType* grasp_type = nullptr;
};

HandFacts hand_facts(const HandModel& hand, const PlanRequest& request) {
  HandFacts f;
  for (std::size_t i = 0; i < hand.fingers.size(); ++i) {
    const Finger& finger = hand.fingers[i];
    if (finger.tip_link == hand.thumb.tip_link) f.thumb_finger = static_cast<int>(i);
    for (auto it = finger.links.rbegin(); it != finger.links.rend(); ++it)
      if (!hand.links[static_cast<std::size_t>(*it)].collisions.empty()) {
        f.fingertip_links.insert(*it);
        break;
      }
  }
  for (int j : hand.thumb.joints) f.thumb_links.insert(hand.joints[static_cast<std::size_t>(j)].child_link);
  if (f.thumb_finger >= 0)
    for (int l : hand.fingers[static_cast<std::size_t>(f.thumb_finger)].links) f.thumb_links.insert(l);
  if (!request.grasp_type.empty()) {
    for (const GraspType& g : hand.grasp_types)
      if (g.name == request.grasp_type) f.grasp_type = &g;
    if (!f.grasp_type) {
      std::string known;
      for (const GraspType& g : hand.grasp_types) known += (known.empty() ? "" : ", ") + g.name;
      detail::fail("grasp_type: expected one of the hand's grasp types (", known, "), got '",
                   request.grasp_type, "'");
    }
  }
  return f;
}

void check_request(const HandModel& hand, const PlanRequest& r) {
  if (r.ks.empty()) detail::fail("k: expected at least one scale, got none");
  for (double k : r.ks) check_scale(k);
  detail::require_positive(r.site_spacing, "site_spacing");
  if (r.pitches.empty()) detail::fail("pitches: expected at least one pitch, got none");
  for (double p : r.pitches)
    if (!std::isfinite(p)) detail::fail("pitches: expected finite angles, got ", p);
  for (std::size_t i = 0; i < r.preshapes.size(); ++i) {
    if (r.preshapes[i].size() != hand.n_dofs())
      detail::fail("preshapes[", i, "]: expected ", hand.n_dofs(), " values (the hand's DOFs), got ",
                   r.preshapes[i].size());
    detail::require_finite(r.preshapes[i], "preshapes");
  }
  if (!(std::isfinite(r.friction) && r.friction >= 0))
    detail::fail("friction: expected a finite mu >= 0, got ", r.friction);
  if (r.cone_edges < 3) detail::fail("cone_edges: expected an integer >= 3, got ", r.cone_edges);
  detail::require_positive(r.max_penetration, "max_penetration");
  detail::require_positive(r.contact_distance, "contact_distance");
  detail::require_positive(r.closing_tolerance, "closing_tolerance");
  resolve_threads(r.threads);
}

std::vector<VectorX> effective_preshapes(const HandModel& hand, const PlanRequest& r,
                                         const HandFacts& facts) {
  if (!r.preshapes.empty()) return r.preshapes;
  VectorX q = VectorX::Zero(hand.n_dofs());
  if (facts.grasp_type && facts.grasp_type->preshape.size() == hand.n_dofs())
    q = facts.grasp_type->preshape;
  return {clamp_to_limits(hand, q)};
}

// A rigid patch contact (a finger face on a flat or ruled piece of the object) arrives as many
// points with one normal. With the L1 budget the wrenches of forces spread over the patch are
// exactly the hull of those at the patch's corners (the wrench of a fixed force is affine in its
// point), so only the corners matter: per normal cluster we keep the two ends of a segment, or
// the vertices of the points' hull in the contact plane (at most kMaxCorners).
constexpr int kMaxCorners = 6;
constexpr double kPatchMergeRadius = 1e-3;
constexpr double kPatchAngle = 10.0 * M_PI / 180.0;

LinkContacts patch_corners(const LinkContacts& in) {
  if (in.size() <= 2) return in;
  std::vector<int> cluster(static_cast<std::size_t>(in.size()), -1);
  std::vector<Vec3> seeds;
  for (Eigen::Index i = 0; i < in.size(); ++i) {
    const Vec3 n = in.normals.row(i).transpose();
    for (std::size_t c = 0; c < seeds.size() && cluster[i] < 0; ++c)
      if (n.dot(seeds[c]) >= std::cos(kPatchAngle)) cluster[i] = static_cast<int>(c);
    if (cluster[i] < 0) {
      cluster[i] = static_cast<int>(seeds.size());
      seeds.push_back(n);
    }
  }
  std::vector<Eigen::Index> keep;
  for (std::size_t c = 0; c < seeds.size(); ++c) {
    std::vector<Eigen::Index> members;
    for (Eigen::Index i = 0; i < in.size(); ++i)
      if (cluster[i] == static_cast<int>(c)) members.push_back(i);
    if (members.size() <= 2) {
      keep.insert(keep.end(), members.begin(), members.end());
      continue;
    }
    // Coordinates in the contact plane (tangent basis of the seed normal).
    const Vec3 n = seeds[c];
    Eigen::Index axis;
    n.cwiseAbs().minCoeff(&axis);
    const Vec3 u = n.cross(Vec3::Unit(axis)).normalized(), v = n.cross(u);
    std::vector<std::pair<Eigen::Vector2d, Eigen::Index>> pts;
    for (Eigen::Index i : members) {
      const Vec3 p = in.points.row(i).transpose();
      pts.push_back({Eigen::Vector2d(p.dot(u), p.dot(v)), i});
    }
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
      return a.first.x() < b.first.x() || (a.first.x() == b.first.x() && a.first.y() < b.first.y());
    });
    // Andrew's monotone chain; collinear points drop out, so a segment keeps its two ends.
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    };
    std::vector<std::pair<Eigen::Vector2d, Eigen::Index>> hull(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      while (k >= 2 && cross(hull[k - 2].first, hull[k - 1].first, pts[i].first) <= 1e-12) --k;
      hull[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
      while (k >= t && cross(hull[k - 2].first, hull[k - 1].first, pts[i].first) <= 1e-12) --k;
      hull[k++] = pts[i];
    }
    hull.resize(k > 1 ? k - 1 : k);
    // Too many corners: keep an evenly spaced subset (the patch is then slightly under-covered).
    const std::size_t count = hull.size();
    const std::size_t take = std::min<std::size_t>(count, kMaxCorners);
    for (std::size_t j = 0; j < take; ++j) keep.push_back(hull[j * count / take].second);
  }
  std::sort(keep.begin(), keep.end());
  LinkContacts out;
  out.link = in.link;
  const Eigen::Index m = static_cast<Eigen::Index>(keep.size());
  out.points.resize(m, 3);
  out.normals.resize(m, 3);
  out.depths.resize(m);
  out.merged.resize(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    out.points.row(j) = in.points.row(keep[j]);
    out.normals.row(j) = in.normals.row(keep[j]);
    out.depths[j] = in.depths[keep[j]];
    out.merged[j] = in.merged[keep[j]];
  }
  return out;
}

// The per-worker engine: a scene of the hand on the shared object mesh.
class Grasper {
 public:
  Grasper(const HandModel& hand, const PlanningObject& object, const PlanRequest& request,
          const HandFacts& facts, const std::vector<VectorX>& preshapes)
      : hand_(hand), object_(object), request_(request), facts_(facts), preshapes_(preshapes),
        scene_(hand, object.collision) {}

  AutoGrasp run(const GraspCandidate& c) {
    AutoGrasp out;
    const Vec3 site = object_.mesh.vertices.row(c.vertex).transpose();
    const Vec3 inward = -object_.vertex_normals.row(c.vertex).transpose();
    Vec3 z = c.direction - inward * inward.dot(c.direction);
    if (z.norm() < 1e-6) {
      out.rejection = Rejection::BadPlacement;
      return out;
    }
    z.normalize();
    const Vec3 y = z.cross(inward);
    Eigen::Matrix3d frame;
    frame << inward, y, z;
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = frame * Eigen::AngleAxisd(c.pitch, Vec3::UnitY()).toRotationMatrix();
    target.translation() = site;

    const VectorX q0 = clamp_to_limits(hand_, preshapes_[static_cast<std::size_t>(c.preshape)]);
    out.wrist = root_pose_for_thumb(hand_, q0, target);
    out.dofs = q0;
    out.joints = joint_positions(hand_, q0);
    scene_.set_joints(out.wrist, out.joints);
    if (scene_.scene().any_penetration(request_.max_penetration)) {
      out.rejection = Rejection::HandCollides;
      return out;
    }
    for (std::size_t f = 0; f < hand_.fingers.size(); ++f)
      if (static_cast<int>(f) != facts_.thumb_finger) close_finger(hand_.fingers[f], out);
    scene_.set_joints(out.wrist, out.joints);

    ContactRequest cr;
    cr.max_distance = request_.contact_distance;
    // A small merge radius keeps the ends of each contact patch; patch_corners then reduces the
    // patch to its corners, which is exact for the UGWS (see there).
    cr.merge_radius = kPatchMergeRadius;
    const std::vector<LinkContacts> per_shape = scene_.scene().contacts(cr);
    out.contacts.assign(hand_.links.size(), LinkContacts());
    for (std::size_t s = 0; s < per_shape.size(); ++s) {
      const int link = scene_.link_of_shape(static_cast<int>(s));
      LinkContacts& into = out.contacts[static_cast<std::size_t>(link)];
      into.link = link;
      const LinkContacts& from = per_shape[s];
      if (from.empty()) continue;
      const Eigen::Index n0 = into.size(), n = n0 + from.size();
      into.points.conservativeResize(n, 3);
      into.normals.conservativeResize(n, 3);
      into.depths.conservativeResize(n);
      into.merged.conservativeResize(n);
      into.points.bottomRows(from.size()) = from.points;
      into.normals.bottomRows(from.size()) = from.normals;
      into.depths.tail(from.size()) = from.depths;
      into.merged.tail(from.size()) = from.merged;
    }
    for (LinkContacts& lc : out.contacts) lc = patch_corners(lc);
    return out;
  }

 private:
  // Moves the finger along `path` (t in [0, t_max] -> every joint value) until one of `shapes`
  // is within the closing tolerance. Conservative advancement: no point of the moving links
  // travels faster than reach * spin per unit t, so a step of distance / (reach * spin) cannot
  // pass through the object. Returns the stop parameter and the shape that stopped it (-1: none).
  template <typename Path>
  std::pair<double, int> advance(const Path& path, double t_max, const std::vector<int>& shapes,
                                 double reach, double spin, const Eigen::Isometry3d& wrist) {
    auto nearest = [&](double t, int* which) {
      scene_.set_joints(wrist, path(t));
      double best = kInf;
      for (int s : shapes) {
        // Far from the object's hull, the hull distance is a safe (lower-bound) step size; near
        // it, the exact distance decides when the finger stops.
        double d = scene_.scene().hull_distance(s);
        if (d <= kExactWithin) d = scene_.scene().distance(s);
        if (d < best) {
          best = d;
          *which = s;
        }
      }
      return best;
    };
    int which = -1;
    double t = 0.0;
    double d = nearest(t, &which);
    const double speed = std::max(reach * spin, 1e-9);
    for (int step = 0; step < kMaxSteps && d > request_.closing_tolerance && t < t_max; ++step) {
      const double dt = std::max(d / speed, 1e-6 * t_max);
      t = std::min(t_max, t + dt);
      d = nearest(t, &which);
    }
    return {t, d <= request_.closing_tolerance ? which : -1};
  }

  // Largest distance from a joint's axis point to a point of `shapes` now: the lever arm bound.
  double reach_from(int joint, const std::vector<int>& shapes, const Eigen::Isometry3d& wrist,
                    const VectorX& joints) {
    const std::vector<Eigen::Isometry3d> poses = link_poses_from_joints(hand_, joints, wrist);
    const Joint& j = hand_.joints[static_cast<std::size_t>(joint)];
    const Vec3 pivot = (poses[static_cast<std::size_t>(j.child_link)]).translation();
    double reach = 0.0;
    for (int s : shapes) {
      const Eigen::Isometry3d& pose = scene_.scene().link_pose(s);
      const CollisionShape& shape = shape_of(s);
      const double extent = shape.type == ShapeType::ConvexMesh
                                ? shape.points.rowwise().norm().maxCoeff()
                            : shape.type == ShapeType::Capsule ? shape.size[0] + 0.5 * shape.size[1]
                                                               : shape.size.norm();
      reach = std::max(reach, (pose.translation() - pivot).norm() + extent);
    }
    return reach;
  }

  const CollisionShape& shape_of(int s) {
    const int link = scene_.link_of_shape(s);
    const std::vector<int>& ids = scene_.shapes_of_link(link);
    const auto k = std::find(ids.begin(), ids.end(), s) - ids.begin();
    return hand_.links[static_cast<std::size_t>(link)].collisions[static_cast<std::size_t>(k)];
  }

  std::vector<int> shapes_of(const std::vector<int>& links) {
    std::vector<int> shapes;
    for (int l : links)
      for (int s : scene_.shapes_of_link(l)) shapes.push_back(s);
    return shapes;
  }

  void close_finger(const Finger& finger, AutoGrasp& g) {
    const VectorX& rate = finger.closing;
    if (rate.size() != hand_.n_dofs() || rate.cwiseAbs().maxCoeff() == 0.0) return;
    const VectorX lower = hand_.lower_limits(), upper = hand_.upper_limits();
    double t_max = kInf;
    for (int d = 0; d < hand_.n_dofs(); ++d) {
      if (rate[d] > 0) t_max = std::min(t_max, (upper[d] - g.dofs[d]) / rate[d]);
      if (rate[d] < 0) t_max = std::min(t_max, (lower[d] - g.dofs[d]) / rate[d]);
    }
    if (!(t_max > 0) || !std::isfinite(t_max)) return;
    const std::vector<int> shapes = shapes_of(finger.links);
    if (shapes.empty()) return;
    // Joint speeds per unit t (mimic multipliers included): joint_positions is affine in q.
    const VectorX speeds =
        (joint_positions(hand_, VectorX(g.dofs + rate)) - joint_positions(hand_, g.dofs)).cwiseAbs();
    int first_moving = -1;
    double spin = 0.0;
    for (std::size_t j = 0; j < hand_.joints.size(); ++j)
      if (speeds[static_cast<Eigen::Index>(j)] > 0) {
        if (first_moving < 0) first_moving = static_cast<int>(j);
        spin += speeds[static_cast<Eigen::Index>(j)];
      }
    if (first_moving < 0) return;
    const double reach = reach_from(first_moving, shapes, g.wrist, g.joints);
    const VectorX q0 = g.dofs;
    auto path = [&](double t) { return joint_positions(hand_, VectorX(q0 + t * rate)); };
    const auto [t_stop, stopper] = advance(path, t_max, shapes, reach, spin, g.wrist);
    g.dofs = q0 + t_stop * rate;
    g.joints = joint_positions(hand_, g.dofs);

    // The Barrett clutch: a proximal link stopped by contact lets its distal joint close alone.
    if (stopper < 0) return;
    const int stopped_link = scene_.link_of_shape(stopper);
    for (const ClutchPair& pair : hand_.clutch.pairs) {
      const Joint& distal = hand_.joints[static_cast<std::size_t>(pair.distal_joint)];
      const Joint& proximal = hand_.joints[static_cast<std::size_t>(pair.proximal_joint)];
      if (proximal.dof < 0 || rate[proximal.dof] == 0.0) continue;
      if (stopped_link != proximal.child_link) continue;
      const auto from = std::find(finger.links.begin(), finger.links.end(), distal.child_link);
      if (from == finger.links.end()) continue;
      const std::vector<int> distal_shapes = shapes_of(std::vector<int>(from, finger.links.end()));
      const double limit = std::min(hand_.clutch.distal_limit, distal.upper);
      const double start = g.joints[pair.distal_joint];
      if (distal_shapes.empty() || !(limit > start)) continue;
      const VectorX base = g.joints;
      auto distal_path = [&](double t) {
        VectorX j = base;
        j[pair.distal_joint] = start + t;
        return j;
      };
      const double distal_reach = reach_from(pair.distal_joint, distal_shapes, g.wrist, base);
      const auto [t2, unused] =
          advance(distal_path, limit - start, distal_shapes, distal_reach, 1.0, g.wrist);
      (void)unused;
      g.joints[pair.distal_joint] = start + t2;
    }
  }

  const HandModel& hand_;
  const PlanningObject& object_;
  const PlanRequest& request_;
  const HandFacts& facts_;
  const std::vector<VectorX>& preshapes_;
  detail::HandScene scene_;
};

// ----------------------------------------------------------------------------- ranking
// The goodness of a grasp for an objective, compared lexicographically (larger is better), then
// by the lower candidate index. Ties on the objective (many grasps cover all of a small task)
// are broken by the other metrics; python/taskwrench/planning/search.py::_sort_key is the same.
using RankKey = std::array<double, 3>;

RankKey rank_key(Objective o, double q, double k_m, double epsilon, double volume) {
  const double small_km = -k_m;  // an infinite k_m ranks last
  switch (o) {
    case Objective::Coverage: return {q, small_km, epsilon};
    case Objective::Epsilon: return {epsilon, q, small_km};
    case Objective::Volume: return {volume, q, epsilon};
    case Objective::Km: return {small_km, q, epsilon};
  }
  return {q, small_km, epsilon};
}

RankKey rank_key(Objective o, const GraspResult& r) {
  return rank_key(o, r.coverage[0], r.k_m, r.epsilon, r.volume);
}

// Whether (a, ia) ranks strictly before (b, ib).
bool ranks_before(const RankKey& a, std::size_t ia, const RankKey& b, std::size_t ib) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return a[i] > b[i];
  return ia < ib;
}

// ----------------------------------------------------------------------------- screening
// Certified bounds on a grasp's metrics without its hull. The UGWS (the hull of the origin and
// the primitive wrenches p_j, scaled space) lies in every half-space {y : d . y <= h(d)} with
// h(d) = max(0, max_j d . p_j), so for unit directions d:
//   gauge(x) >= max_d (d . S x) / h(d)     (x = -w physical, S = diag(1, 1, 1, 1/rho, ...)),
//   Q(k) <= share of those lower bounds <= k,  k_m >= their maximum,  epsilon <= min_d h(d).
// Safety margins: the planner's hulls are joggled (Qhull's QJ moves each coordinate by up to
// ~4e-11 relative by default, x10 per repeated precision error), so h gets + 1e-6 * max|p_j|,
// which covers the joggle up to four such escalations; k, k_m and epsilon get a relative 1e-6
// (far above rounding). A point set that needs more joggle than that has metrics that are
// artefacts of the joggle at the 1e-6 level anyway. A grasp whose best possible rank key still ranks after the current N-th grasp
// cannot be in the top N and is not hulled (RankKey order: each true component <= its bound
// implies the true key ranks no earlier than the bound key).
// A grasp's best possible rank key: rank_key of (Q upper, k_m lower, epsilon upper, volume +inf).
using Bounds = RankKey;

// splitmix64 -> uniform in (0, 1): fully specified, so every platform draws the same directions.
double uniform01(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

// The 12 signed axes and then `random` directions uniform on the 5-sphere (Gaussian, Box-Muller).
Wrenches screen_directions(int random, std::uint64_t seed) {
  Wrenches d = Wrenches::Zero(12 + random, 6);
  for (int i = 0; i < 6; ++i) {
    d(2 * i, i) = 1.0;
    d(2 * i + 1, i) = -1.0;
  }
  std::uint64_t state = seed;
  for (int r = 12; r < d.rows(); ++r) {
    for (int c = 0; c < 6; c += 2) {
      const double radius = std::sqrt(-2.0 * std::log(uniform01(state)));
      const double angle = 2.0 * M_PI * uniform01(state);
      d(r, c) = radius * std::cos(angle);
      d(r, c + 1) = radius * std::sin(angle);
    }
    d.row(r).normalize();
  }
  return d;
}

class Screen {
 public:
  // Directions: a coarse set for every valid grasp (it orders the grasps, best bound first) and
  // a fine one for the grasps the coarse bound could not rule out. Sizes from measurement on
  // the bundled pencil (bench_plan): 256 coarse directions leave ~12 % of the grasps to the fine
  // bound, 2,048 fine ones ~7 % to Qhull; each bound costs ~0.8 us per direction at L = 5,000.
  static constexpr int kCoarse = 256 - 12, kFine = 2048 - 12;

  Screen(const Disturbances& task, Objective objective, double k0, double torque_scale)
      : task_(task), objective_(objective), k0_(k0), rho_(torque_scale),
        coarse_(screen_directions(kCoarse, 1)), fine_(screen_directions(kFine, 2)) {}

  Bounds coarse(const Wrenches& primitives) const { return bound(coarse_, primitives); }
  Bounds fine(const Wrenches& primitives) const { return bound(fine_, primitives); }

 private:
  // min over unit d of h(d) is epsilon itself (the inscribed radius about the origin), so any d
  // bounds it from above and a local descent from the best sampled direction (and the principal
  // axes of the primitives, where a flat UGWS is thin) tightens the bound. Projected subgradient
  // steps on the active support point, halving the step when h does not decrease.
  static double thinnest_support(const Wrenches& dirs, const VectorX& support, const Wrenches& p) {
    auto h = [&](const Wrench& d) { return std::max(0.0, (p * d).maxCoeff()); };
    Eigen::Index best_row;
    double best = support.minCoeff(&best_row);
    Wrench d = dirs.row(best_row).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> axes(p.transpose() * p);
    for (int k = 0; k < 6; ++k)
      for (const double sign : {1.0, -1.0}) {
        const Wrench a = sign * axes.eigenvectors().col(k);
        const double ha = h(a);
        if (ha < best) best = ha, d = a;
      }
    double step = 0.5;
    for (int it = 0; it < 40 && best > 0.0 && step > 1e-4; ++it) {
      Eigen::Index j;
      (p * d).maxCoeff(&j);
      const Wrench pj = p.row(j).transpose();
      Wrench next = d - step * (pj - d.dot(pj) * d) / std::max(pj.norm(), 1e-300);
      next.normalize();
      const double hn = h(next);
      if (hn < best) {
        best = hn;
        d = next;
      } else {
        step *= 0.5;
      }
    }
    return best;
  }

  Bounds bound(const Wrenches& dirs, const Wrenches& p) const {
    const Eigen::Index m = dirs.rows();
    const VectorX support = (dirs * p.transpose()).rowwise().maxCoeff().cwiseMax(0.0);
    const double pad = 1e-6 * p.cwiseAbs().maxCoeff();
    // Rows S d / h(d): the gauge-kernel layout of an outer polytope in physical units.
    Wrenches rows(m, 6);
    double eps_ub = kInf;
    for (Eigen::Index i = 0; i < m; ++i) {
      const double h = support[i] + pad;
      eps_ub = std::min(eps_ub, h);
      for (int c = 0; c < 6; ++c) rows(i, c) = dirs(i, c) * (c < 3 ? 1.0 : 1.0 / rho_) / h;
    }
    if (objective_ == Objective::Epsilon) eps_ub = std::min(eps_ub, thinnest_support(dirs, support, p) + pad);
    const Eigen::Index padded = task_.padded_size();
    thread_local std::vector<double> lower;
    lower.assign(static_cast<std::size_t>(padded), 0.0);
    const double* x[6];
    for (int c = 0; c < 6; ++c) x[c] = task_.negated(c);
    detail::max_dot(x, padded, rows.data(), m, lower.data());

    const Eigen::Index count = task_.size();
    const double k_cut = k0_ * (1.0 + 1e-6);
    const VectorX& w = task_.weights();
    double km = 0.0, covered = 0.0;
    for (Eigen::Index i = 0; i < count; ++i) {
      const double g = lower[static_cast<std::size_t>(i)];
      km = std::max(km, g);
      if (g <= k_cut) covered += w.size() ? w[i] : 1.0;
    }
    // Unweighted, Q is (count covered) / L exactly as CoverageCurve computes it, so the bound
    // compares exactly; weighted sums are summed in another order, hence the margin.
    const double q_up = w.size() ? std::min(1.0, covered / w.sum() + 1e-12)
                                 : covered / static_cast<double>(count);
    return rank_key(objective_, q_up, km * (1.0 - 1e-6), eps_ub * (1.0 + 1e-6), kInf);
  }

  const Disturbances& task_;
  Objective objective_;
  double k0_, rho_;
  Wrenches coarse_, fine_;
};

// The objective's value (higher is better; -k_m for Km): the first component of the rank key.
double objective_score(Objective o, const GraspResult& r) { return rank_key(o, r)[0]; }

}  // namespace

const char* rejection_name(Rejection r) {
  switch (r) {
    case Rejection::None: return "none";
    case Rejection::HandCollides: return "hand_collides";
    case Rejection::ThumbNoContact: return "thumb_no_contact";
    case Rejection::FewContacts: return "few_contacts";
    case Rejection::GraspType: return "grasp_type";
    case Rejection::BadPlacement: return "bad_placement";
    case Rejection::HullFailed: return "hull_failed";
    case Rejection::Count: break;
  }
  return "unknown";
}

PlanningObject make_planning_object(const TriangleMesh& mesh, const ThumbRegions& regions,
                                    double density) {
  PlanningObject o;
  o.mesh = mesh;
  o.mass = mass_properties(mesh, density);
  o.regions = regions;
  o.vertex_normals = vertex_normals(mesh);
  o.collision = CollisionMesh::make(mesh.vertices, mesh.triangles);
  for (const ThumbRegion& r : regions.regions)
    for (int v : r.vertices)
      if (v < 0 || v >= mesh.vertices.rows())
        detail::fail("regions: vertex ", v, " of region '", r.name, "' is not a vertex of the mesh (",
                     mesh.vertices.rows(), " vertices)");
  return o;
}

std::vector<GraspCandidate> enumerate_candidates(const PlanningObject& object,
                                                 const PlanRequest& request) {
  detail::require_positive(request.site_spacing, "site_spacing");
  const std::size_t preshapes = std::max<std::size_t>(1, request.preshapes.size());
  std::vector<GraspCandidate> out;
  for (const ThumbRegion& region : object.regions.regions) {
    // One site per occupied grid cell: the vertex nearest the cell's centre (ties: lower index).
    std::map<std::tuple<long, long, long>, std::pair<double, int>> cells;
    for (int v : region.vertices) {
      const Vec3 p = object.mesh.vertices.row(v).transpose() / request.site_spacing;
      const std::tuple<long, long, long> key(static_cast<long>(std::floor(p[0])),
                                             static_cast<long>(std::floor(p[1])),
                                             static_cast<long>(std::floor(p[2])));
      const Vec3 centre(std::get<0>(key) + 0.5, std::get<1>(key) + 0.5, std::get<2>(key) + 0.5);
      const double d = (p - centre).norm();
      auto it = cells.find(key);
      if (it == cells.end() || d < it->second.first ||
          (d == it->second.first && v < it->second.second))
        cells[key] = {d, v};
    }
    std::vector<int> sites;
    for (const auto& cell : cells) sites.push_back(cell.second.second);
    std::sort(sites.begin(), sites.end());
    for (int v : sites)
      for (Eigen::Index d = 0; d < region.directions.rows(); ++d)
        for (double pitch : request.pitches)
          for (std::size_t s = 0; s < preshapes; ++s) {
            GraspCandidate c;
            c.vertex = v;
            c.direction = region.directions.row(d).transpose();
            c.pitch = pitch;
            c.preshape = static_cast<int>(s);
            out.push_back(c);
          }
  }
  if (request.max_candidates > 0 && out.size() > request.max_candidates) {
    // Seeded Fisher-Yates (our own, so every platform draws the same subset), order kept.
    std::mt19937_64 rng(request.seed);
    std::vector<std::size_t> index(out.size());
    for (std::size_t i = 0; i < index.size(); ++i) index[i] = i;
    for (std::size_t i = 0; i < request.max_candidates; ++i) {
      const std::size_t j = i + static_cast<std::size_t>(rng() % (index.size() - i));
      std::swap(index[i], index[j]);
    }
    index.resize(request.max_candidates);
    std::sort(index.begin(), index.end());
    std::vector<GraspCandidate> subset;
    for (std::size_t i : index) subset.push_back(out[i]);
    out.swap(subset);
  }
  return out;
}

AutoGrasp auto_grasp(const HandModel& hand, const PlanningObject& object,
                     const PlanRequest& request, const GraspCandidate& candidate) {
  check_request(hand, request);
  const HandFacts facts = hand_facts(hand, request);
  const std::vector<VectorX> preshapes = effective_preshapes(hand, request, facts);
  if (candidate.preshape < 0 || candidate.preshape >= static_cast<int>(preshapes.size()))
    detail::fail("candidate.preshape: expected an index below ", preshapes.size(), ", got ",
                 candidate.preshape);
  if (candidate.vertex < 0 || candidate.vertex >= object.mesh.vertices.rows())
    detail::fail("candidate.vertex: expected an index below ", object.mesh.vertices.rows(),
                 ", got ", candidate.vertex);
  Grasper grasper(hand, object, request, facts, preshapes);
  return grasper.run(candidate);
}

PlanResult evaluate_candidates(const HandModel& hand, const PlanningObject& object,
                               const Disturbances& task, const PlanRequest& request,
                               const std::vector<GraspCandidate>& candidates,
                               Progress* progress) {
  check_request(hand, request);
  const HandFacts facts = hand_facts(hand, request);
  const std::vector<VectorX> preshapes = effective_preshapes(hand, request, facts);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const GraspCandidate& c = candidates[i];
    if (c.vertex < 0 || c.vertex >= object.mesh.vertices.rows() || c.preshape < 0 ||
        c.preshape >= static_cast<int>(preshapes.size()) || !std::isfinite(c.pitch) ||
        !c.direction.allFinite())
      detail::fail("candidates[", i, "]: expected a vertex below ", object.mesh.vertices.rows(),
                   ", a preshape below ", preshapes.size(), " and finite pitch and direction");
  }

  PlanResult result;
  result.candidates = candidates.size();
  result.rejected.assign(static_cast<std::size_t>(Rejection::Count), 0);
  result.torque_scale = object.torque_scale();
  result.seed = request.seed;
  result.threads = std::max(1, std::min<int>(resolve_threads(request.threads),
                                             static_cast<int>(std::max<std::size_t>(1, candidates.size()))));
  if (candidates.empty()) return result;

  GwsOptions gws_options;
  gws_options.center = object.center();
  gws_options.torque_scale = object.torque_scale();
  gws_options.cone_edges = request.cone_edges;
  // Thousands of hulls of 7-10 contacts: the joggled hull is twice as fast and its facets are
  // within ~1e-8 of the exact ones, far below anything that changes a ranking.
  gws_options.joggle = true;
  const VectorX ks = Eigen::Map<const VectorX>(request.ks.data(),
                                               static_cast<Eigen::Index>(request.ks.size()));

  // A valid grasp before its hull: everything but the metrics.
  struct Pending {
    GraspResult grasp;
    Wrenches primitives;
    Bounds bounds;
    bool valid = false;
  };
  struct Worker {
    std::optional<Grasper> grasper;
    std::vector<GraspResult> valid;
    std::vector<std::size_t> rejected = std::vector<std::size_t>(static_cast<std::size_t>(Rejection::Count), 0);
    std::size_t evaluated = 0, screened = 0;
    double contact = 0, screen = 0, hull = 0, coverage = 0;
  };
  std::vector<Worker> workers(static_cast<std::size_t>(result.threads));

  // Places the hand, closes it and checks the contacts; false if the candidate is rejected.
  auto sample = [&](Worker& me, std::size_t item, GraspResult& r) {
    ++me.evaluated;
    const auto start = Clock::now();
    AutoGrasp g = me.grasper->run(candidates[item]);
    if (g.rejection == Rejection::None) {
      // Links touching, not points: one link's patch gives several corner points, and a thumb
      // touching alone is no grasp however many corners its patch has.
      Eigen::Index n = 0;
      int links_touching = 0;
      bool thumb = false, palm = false, tips_only = true;
      for (const LinkContacts& lc : g.contacts) {
        if (lc.empty()) continue;
        n += lc.size();
        ++links_touching;
        thumb = thumb || facts.thumb_links.count(lc.link) > 0;
        palm = palm || lc.link == hand.palm_link;
        tips_only = tips_only && facts.fingertip_links.count(lc.link) > 0;
      }
      if (!thumb) g.rejection = Rejection::ThumbNoContact;
      else if (links_touching < 2) g.rejection = Rejection::FewContacts;
      else if (facts.grasp_type && ((facts.grasp_type->palm_contact && !palm) ||
                                    (facts.grasp_type->fingertips_only && !tips_only)))
        g.rejection = Rejection::GraspType;
      else {
        Points p(n, 3), nrm(n, 3);
        r.contact_depths.resize(n);
        Eigen::Index k = 0;
        for (const LinkContacts& lc : g.contacts)
          for (Eigen::Index i = 0; i < lc.size(); ++i, ++k) {
            p.row(k) = lc.points.row(i);
            nrm.row(k) = lc.normals.row(i);
            r.contact_depths[k] = lc.depths[i];
            r.contact_links.push_back(lc.link);
          }
        r.contacts = ContactSet::make(p, nrm, VectorX::Constant(1, request.friction));
      }
    }
    me.contact += seconds_since(start);
    if (g.rejection != Rejection::None) {
      ++me.rejected[static_cast<std::size_t>(g.rejection)];
      return false;
    }
    r.candidate_index = item;
    r.candidate = candidates[item];
    r.wrist = g.wrist;
    r.dofs = g.dofs;
    r.joints = g.joints;
    return true;
  };

  // Hull and coverage: every metric. False if Qhull fails (the candidate is then rejected).
  auto score = [&](Worker& me, GraspResult& r) {
    auto start = Clock::now();
    std::optional<GraspWrenchSpace> gws;
    try {
      gws.emplace(r.contacts, gws_options);
    } catch (const QhullError&) {
      ++me.rejected[static_cast<std::size_t>(Rejection::HullFailed)];
      me.hull += seconds_since(start);
      return false;
    }
    me.hull += seconds_since(start);
    start = Clock::now();
    const CoverageCurve curve(*gws, task);
    r.coverage = curve.coverage(ks);
    r.k_m = curve.k_m();
    me.coverage += seconds_since(start);
    r.epsilon = gws->epsilon();
    r.volume = gws->volume();
    r.force_closure = gws->force_closure();
    r.rank = gws->rank();
    r.score = objective_score(request.objective, r);
    return true;
  };

  auto worker_for = [&](int w) -> Worker& {
    Worker& me = workers[static_cast<std::size_t>(w)];
    if (!me.grasper) me.grasper.emplace(hand, object, request, facts, preshapes);
    return me;
  };

  std::size_t undecided = 0;  // valid grasps neither scored nor screened (cancelled)
  const bool screening = request.screen && request.top > 0 && request.objective != Objective::Volume;
  if (!screening) {
    detail::parallel_for(candidates.size(), result.threads, progress, [&](int w, std::size_t item) {
      Worker& me = worker_for(w);
      GraspResult r;
      if (sample(me, item, r) && score(me, r)) me.valid.push_back(std::move(r));
    });
  } else {
    // Branch and bound, chunk by chunk (so that Ctrl-C loses at most one chunk): sample every
    // candidate of the chunk and bound it coarsely; then score the valid ones best bound first,
    // skipping those whose bound ranks after the current N-th grasp. progress->done counts
    // candidates whose outcome is final (rejected, screened or scored).
    const Screen screen(task, request.objective, request.ks[0], object.torque_scale());
    std::vector<GraspResult> top;  // best first, at most request.top
    std::mutex top_mutex;
    auto cannot_rank = [&](const Bounds& b, std::size_t index) {
      std::lock_guard<std::mutex> lock(top_mutex);
      if (top.size() < request.top) return false;
      const GraspResult& last = top.back();
      return ranks_before(rank_key(request.objective, last), last.candidate_index, b, index);
    };
    const std::size_t chunk = std::max<std::size_t>(256, 64 * static_cast<std::size_t>(result.threads));
    std::vector<Pending> pending;
    std::atomic<std::size_t> decided{0};  // valid grasps of this chunk scored or screened
    for (std::size_t first = 0; first < candidates.size(); first += chunk) {
      if (progress && progress->cancel.load()) break;
      const std::size_t count = std::min(chunk, candidates.size() - first);
      pending.assign(count, Pending());
      detail::parallel_for(count, result.threads, progress, [&](int w, std::size_t i) {
        Worker& me = worker_for(w);
        Pending& p = pending[i];
        p.valid = sample(me, first + i, p.grasp);
        if (!p.valid) {
          if (progress) progress->done.fetch_add(1, std::memory_order_relaxed);
          return;
        }
        const auto start = Clock::now();
        p.primitives = primitive_wrenches(p.grasp.contacts, gws_options.center,
                                          *gws_options.torque_scale, request.cone_edges);
        p.bounds = screen.coarse(p.primitives);
        me.screen += seconds_since(start);
      }, false);
      std::vector<std::size_t> order;
      for (std::size_t i = 0; i < count; ++i)
        if (pending[i].valid) order.push_back(i);
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return ranks_before(pending[a].bounds, first + a, pending[b].bounds, first + b);
      });
      detail::parallel_for(order.size(), result.threads, progress, [&](int w, std::size_t j) {
        Worker& me = worker_for(w);
        Pending& p = pending[order[j]];
        const std::size_t index = p.grasp.candidate_index;
        bool skip = cannot_rank(p.bounds, index);
        if (!skip) {
          const auto start = Clock::now();
          const Bounds fine = screen.fine(p.primitives);
          me.screen += seconds_since(start);
          skip = cannot_rank(fine, index);
        }
        if (skip) {
          ++me.screened;
        } else if (score(me, p.grasp)) {
          std::lock_guard<std::mutex> lock(top_mutex);
          const RankKey key = rank_key(request.objective, p.grasp);
          auto at = std::find_if(top.begin(), top.end(), [&](const GraspResult& g) {
            return ranks_before(key, index, rank_key(request.objective, g), g.candidate_index);
          });
          if (static_cast<std::size_t>(at - top.begin()) < request.top) {
            top.insert(at, std::move(p.grasp));
            if (top.size() > request.top) top.pop_back();
          }
        }
        decided.fetch_add(1, std::memory_order_relaxed);
        if (progress) progress->done.fetch_add(1, std::memory_order_relaxed);
      }, false);
      undecided += order.size() - decided.exchange(0);
    }
    result.grasps = std::move(top);
  }

  for (Worker& w : workers) {
    result.evaluated += w.evaluated;
    result.screened += w.screened;
    for (std::size_t i = 0; i < w.rejected.size(); ++i) result.rejected[i] += w.rejected[i];
    result.contact_seconds += w.contact;
    result.screen_seconds += w.screen;
    result.hull_seconds += w.hull;
    result.coverage_seconds += w.coverage;
    for (GraspResult& r : w.valid) result.grasps.push_back(std::move(r));
  }
  std::size_t rejected = 0;
  for (std::size_t i = 1; i < result.rejected.size(); ++i) rejected += result.rejected[i];
  result.valid = result.evaluated - rejected;  // scored and screened
  result.cancelled = progress && progress->cancel.load() &&
                     (result.evaluated < candidates.size() || undecided > 0);
  std::sort(result.grasps.begin(), result.grasps.end(),
            [&](const GraspResult& a, const GraspResult& b) {
              return ranks_before(rank_key(request.objective, a), a.candidate_index,
                                  rank_key(request.objective, b), b.candidate_index);
            });
  if (request.top > 0 && result.grasps.size() > request.top) result.grasps.resize(request.top);
  return result;
}

PlanResult plan_grasps(const HandModel& hand, const PlanningObject& object,
                       const Disturbances& task, const PlanRequest& request, Progress* progress) {
  return evaluate_candidates(hand, object, task, request, enumerate_candidates(object, request),
                             progress);
}

}  // namespace taskwrench
