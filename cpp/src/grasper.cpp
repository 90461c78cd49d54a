#include "grasper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "check.hpp"
#include "planner_contacts.hpp"
#include "tolerances.hpp"

namespace taskwrench {
namespace detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A closing finger that has not touched after this many advancement steps stops where it is
// (grazing motions slow conservative advancement down; the finger then counts as not touching).
constexpr int kMaxSteps = 60;
// Within this distance of the object's hull (m), finger distances are measured exactly.
constexpr double kExactWithin = 3e-3;
// Slack of the early-out bounds (m): covers the margins the hull distance corrects for (0.5 mm
// each side) and GJK's tolerance, so a skipped shape is never one the full scan would pick.
constexpr double kBoundSlack = 1.5e-3;

}  // namespace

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
      fail("grasp_type: expected one of the hand's grasp types (", known, "), got '",
                   request.grasp_type, "'");
    }
  }
  return f;
}

// The request's own checks, then those against the hand (the grasp type is hand_facts').
void check_request(const HandModel& hand, const PlanRequest& r) {
  r.validate();
  for (std::size_t i = 0; i < r.preshapes.size(); ++i)
    if (r.preshapes[i].size() != hand.n_dofs())
      fail("preshapes[", i, "]: expected ", hand.n_dofs(), " values (the hand's DOFs), got ",
           r.preshapes[i].size());
}

Grasper::Grasper(const HandModel& hand, const PlanningObject& object, const PlanRequest& request,
                 const HandFacts& facts, const std::vector<VectorX>& preshapes)
    : hand_(hand), object_(object), request_(request), facts_(facts), preshapes_(preshapes),
      scene_(hand, object.collision) {
  extent_.assign(static_cast<std::size_t>(scene_.num_shapes()), 0.0);
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    const std::vector<int>& ids = scene_.shapes_of_link(static_cast<int>(l));
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const Shape& shape = hand.links[l].collisions[k].shape;
      const Vec3& h = shape.half_sizes;
      // Upper bounds on the distance from the shape's origin to its points: loose for boxes (the
      // full diagonal) and cylinders, and kept so, since the advancement steps (and so the
      // plans) depend on them.
      extent_[static_cast<std::size_t>(ids[k])] =
          shape.type == ShapeType::ConvexHull ? shape.points.rowwise().norm().maxCoeff()
          : shape.type == ShapeType::Capsule  ? h[0] + h[1]
          : shape.type == ShapeType::Box      ? (2.0 * h).norm()
                                              : Vec3(h[0], 2.0 * h[1], 0.0).norm();
    }
  }
  for (const Finger& finger : hand.fingers) finger_shapes_.push_back(shapes_of(finger.links));
  const Points& v = object.mesh.vertices;
  if (v.rows() > 0) {
    object_centre_ = 0.5 * (v.colwise().minCoeff() + v.colwise().maxCoeff()).transpose();
    object_radius_ = (v.rowwise() - object_centre_.transpose()).rowwise().norm().maxCoeff();
  }
  bound_.assign(extent_.size(), -kInf);
  bound_t_.assign(extent_.size(), 0.0);
}

bool Grasper::thumb_target(const GraspCandidate& c, Eigen::Isometry3d& target) const {
  const Vec3 site = object_.mesh.vertices.row(c.vertex).transpose();
  const Vec3 inward = -object_.vertex_normals.row(c.vertex).transpose();
  Vec3 z = c.direction - inward * inward.dot(c.direction);
  if (z.norm() < tol::kDegenerateDirection) return false;
  z.normalize();
  const Vec3 y = z.cross(inward);
  Eigen::Matrix3d frame;
  frame << inward, y, z;
  target = Eigen::Isometry3d::Identity();
  target.linear() = frame * Eigen::AngleAxisd(c.pitch, Vec3::UnitY()).toRotationMatrix();
  target.translation() = site;
  return true;
}

AutoGrasp Grasper::run(const GraspCandidate& c) {
  Eigen::Isometry3d target;
  if (!thumb_target(c, target)) {
    AutoGrasp out;
    out.rejection = Rejection::BadPlacement;
    return out;
  }
  return close_at(c, target);
}

namespace {

// The parameter t of the mesh surface point on the line origin + t * axis nearest the origin
// (|t| smallest, either side), if the line meets the mesh within |t| <= reach. Moller-Trumbore
// per triangle, with a small slack on the barycentric test so that a line through a vertex or
// an edge (the nominal thumb sits on a vertex) is not lost to rounding.
std::optional<double> surface_along(const TriangleMesh& mesh, const Vec3& origin, const Vec3& axis,
                                    double reach) {
  constexpr double kSlack = 1e-9;
  std::optional<double> best;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Vec3 a = mesh.vertices.row(mesh.triangles(t, 0)).transpose();
    const Vec3 e1 = mesh.vertices.row(mesh.triangles(t, 1)).transpose() - a;
    const Vec3 e2 = mesh.vertices.row(mesh.triangles(t, 2)).transpose() - a;
    const Vec3 p = axis.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300) continue;
    const double inv = 1.0 / det;
    const Vec3 s = origin - a;
    const double u = s.dot(p) * inv;
    if (u < -kSlack || u > 1.0 + kSlack) continue;
    const Vec3 q = s.cross(e1);
    const double v = axis.dot(q) * inv;
    if (v < -kSlack || u + v > 1.0 + kSlack) continue;
    const double along = e2.dot(q) * inv;
    if (std::abs(along) <= reach && (!best || std::abs(along) < std::abs(*best))) best = along;
  }
  return best;
}

}  // namespace

AutoGrasp Grasper::run_moved(const GraspCandidate& c, const Eigen::Isometry3d& motion) {
  Eigen::Isometry3d target;
  if (!thumb_target(c, target)) {
    AutoGrasp out;
    out.rejection = Rejection::BadPlacement;
    return out;
  }
  target = motion.inverse(Eigen::Isometry) * target;
  // The approach: the pad's x axis points into the object. Far enough for any motion of the
  // object's surface point under the thumb (the translation plus the rotation's sweep).
  const Vec3 axis = target.linear().col(0);
  const double reach =
      2.0 * (motion.translation().norm() +
             Eigen::AngleAxisd(motion.linear()).angle() *
                 (object_.mass.max_radius > 0 ? object_.mass.max_radius : 1.0)) +
      1e-6;
  const std::optional<double> along = surface_along(object_.mesh, target.translation(), axis, reach);
  if (!along) {
    AutoGrasp out;
    out.rejection = Rejection::ThumbNoContact;
    return out;
  }
  target.translation() += *along * axis;
  return close_at(c, target);
}

AutoGrasp Grasper::close_at(const GraspCandidate& c, const Eigen::Isometry3d& target) {
  AutoGrasp out;
  target_ = target;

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
  const std::vector<ShapeContacts> per_shape = scene_.scene().contacts(cr);
  out.contacts.assign(hand_.links.size(), ShapeContacts());
  for (std::size_t s = 0; s < per_shape.size(); ++s) {
    const int link = scene_.link_of_shape(static_cast<int>(s));
    ShapeContacts& into = out.contacts[static_cast<std::size_t>(link)];
    const ShapeContacts& from = per_shape[s];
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
  for (ShapeContacts& lc : out.contacts) lc = patch_corners(lc);
  return out;
}

// Moves the finger along `path` (t in [0, t_max] -> every joint value), the root at
// `wrist_of(t)`, until one of `shapes` is within the closing tolerance. Conservative advancement: no point of the moving links
// travels faster than reach * spin per unit t, so a step of distance / (reach * spin) cannot
// pass through the object. Returns the stop parameter and the shape that stopped it (-1: none).
template <typename Path, typename Wrist>
std::pair<double, int> Grasper::advance(const Path& path, const Wrist& wrist_of, double t_max,
                                        const std::vector<int>& shapes, double reach,
                                        double spin) {
  const double speed = std::max(reach * spin, tol::kMinAdvanceSpeed);
  for (int s : shapes) bound_[static_cast<std::size_t>(s)] = -kInf;
  // Early-outs, in the order of their cost: a shape whose lower bound exceeds the nearest
  // distance found so far cannot be the nearest, so its GJK queries are skipped. Bounds: the
  // last measured distance less the most any point of the finger can have travelled since
  // (speed per unit t), and the gap between the shape's bounding sphere and the object's.
  // Shapes are visited in their fixed order and skipped only on a strict inequality, so the
  // nearest shape, its distance and the stop are exactly those without the early-outs.
  auto nearest = [&](double t, int* which) {
    scene_.set_joints(wrist_of(t), path(t));
    double best = kInf;
    for (int s : shapes) {
      const auto i = static_cast<std::size_t>(s);
      const double travelled = bound_[i] - speed * (t - bound_t_[i]) - kBoundSlack;
      if (travelled > best) continue;
      const double sphere = (scene_.scene().pose(s).translation() - object_centre_).norm() -
                            extent_[i] - object_radius_ - kBoundSlack;
      if (sphere > best) continue;
      // Far from the object's hull, the hull distance is a safe (lower-bound) step size; near
      // it, the exact distance decides when the finger stops. The hull distance is the bound
      // kept: the distance a later step reads is never below it less the travel.
      double d = scene_.scene().hull_distance(s);
      bound_[i] = d;
      bound_t_[i] = t;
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
  for (int step = 0; step < kMaxSteps && d > request_.closing_tolerance && t < t_max; ++step) {
    const double dt = std::max(d / speed, tol::kMinAdvanceStep * t_max);
    t = std::min(t_max, t + dt);
    d = nearest(t, &which);
  }
  return {t, d <= request_.closing_tolerance ? which : -1};
}

// Largest distance from a joint's axis point to a point of `shapes` now: the lever arm bound.
double Grasper::reach_from(int joint, const std::vector<int>& shapes,
                           const Eigen::Isometry3d& wrist, const VectorX& joints) {
  const std::vector<Eigen::Isometry3d>& poses =
      link_poses_from_joints(hand_, joints, wrist, kinematics_);
  const Joint& j = hand_.joints[static_cast<std::size_t>(joint)];
  const Vec3 pivot = (poses[static_cast<std::size_t>(j.child_link)]).translation();
  double reach = 0.0;
  for (int s : shapes)
    reach = std::max(reach, (scene_.scene().pose(s).translation() - pivot).norm() +
                                extent_[static_cast<std::size_t>(s)]);
  return reach;
}

std::vector<int> Grasper::shapes_of(const std::vector<int>& links) {
  std::vector<int> shapes;
  for (int l : links)
    for (int s : scene_.shapes_of_link(l)) shapes.push_back(s);
  return shapes;
}

void Grasper::close_finger(const Finger& finger, AutoGrasp& g) {
  const VectorX& rate = finger.closing;
  if (rate.size() != hand_.n_dofs() || rate.cwiseAbs().maxCoeff() == 0.0) return;
  const VectorX lower = hand_.lower_limits(), upper = hand_.upper_limits();
  double t_max = kInf;
  for (int d = 0; d < hand_.n_dofs(); ++d) {
    if (rate[d] > 0) t_max = std::min(t_max, (upper[d] - g.dofs[d]) / rate[d]);
    if (rate[d] < 0) t_max = std::min(t_max, (lower[d] - g.dofs[d]) / rate[d]);
  }
  if (!(t_max > 0) || !std::isfinite(t_max)) return;
  const std::vector<int>& shapes =
      finger_shapes_[static_cast<std::size_t>(&finger - hand_.fingers.data())];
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
  double reach = reach_from(first_moving, shapes, g.wrist, g.joints);
  const VectorX q0 = g.dofs;
  auto path = [&](double t) { return joint_positions(hand_, VectorX(q0 + t * rate)); };
  // A finger whose closing also moves the thumb (a parallel gripper's jaws on one motor): the
  // wrist follows so that the thumb's pad stays on its site, as an arm centring the gripper
  // does.
  bool moves_thumb = false;
  for (int j : hand_.thumb.joints) moves_thumb = moves_thumb || speeds[j] > 0;
  const Eigen::Isometry3d wrist0 = g.wrist;
  auto fixed_wrist = [&](double) { return wrist0; };
  auto following = [&](double t) {
    return root_pose_for_thumb(hand_, VectorX(q0 + t * rate), target_);
  };
  std::pair<double, int> stop;
  if (moves_thumb) {
    // Relative to the thumb's pad (fixed on the object), a finger point moves by the joints
    // between the pad and it: the thumb chain's and the finger's own. Their summed speeds times
    // the largest lever from any of them bound its speed.
    double chain_spin = 0.0;
    std::vector<int> chain_joints(hand_.thumb.joints.begin(), hand_.thumb.joints.end());
    for (int l : finger.links) chain_joints.push_back(hand_.links[static_cast<std::size_t>(l)].parent_joint);
    std::sort(chain_joints.begin(), chain_joints.end());
    chain_joints.erase(std::unique(chain_joints.begin(), chain_joints.end()), chain_joints.end());
    reach = 0.0;
    for (int j : chain_joints) {
      if (j < 0 || !(speeds[j] > 0)) continue;
      chain_spin += speeds[j];
      reach = std::max(reach, reach_from(j, shapes, g.wrist, g.joints));
    }
    stop = advance(path, following, t_max, shapes, reach, chain_spin);
  } else {
    stop = advance(path, fixed_wrist, t_max, shapes, reach, spin);
  }
  const auto [t_stop, stopper] = stop;
  g.dofs = q0 + t_stop * rate;
  g.joints = joint_positions(hand_, g.dofs);
  if (moves_thumb) g.wrist = following(t_stop);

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
    const Eigen::Isometry3d wrist = g.wrist;
    const auto [t2, unused] = advance(
        distal_path, [&](double) { return wrist; }, limit - start, distal_shapes, distal_reach,
        1.0);
    (void)unused;
    g.joints[pair.distal_joint] = start + t2;
  }
}

}  // namespace detail

AutoGrasp auto_grasp(const HandModel& hand, const PlanningObject& object,
                     const PlanRequest& request, const GraspCandidate& candidate) {
  detail::check_request(hand, request);
  const detail::HandFacts facts = detail::hand_facts(hand, request);
  const std::vector<VectorX> preshapes = resolve_preshapes(hand, request);
  if (candidate.preshape < 0 || candidate.preshape >= static_cast<int>(preshapes.size()))
    detail::fail("candidate.preshape: expected an index below ", preshapes.size(), ", got ",
                 candidate.preshape);
  if (candidate.vertex < 0 || candidate.vertex >= object.mesh.vertices.rows())
    detail::fail("candidate.vertex: expected an index below ", object.mesh.vertices.rows(),
                 ", got ", candidate.vertex);
  detail::Grasper grasper(hand, object, request, facts, preshapes);
  return grasper.run(candidate);
}

}  // namespace taskwrench
