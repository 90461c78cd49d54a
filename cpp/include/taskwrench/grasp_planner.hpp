// The thumb-constrained task-coverage grasp planner (paper section 2.6): candidates from thumb
// placements, auto-grasp with Bullet contacts, and every metric of each grasp, over threads.
//
// A candidate puts the thumb's contact frame on a painted object vertex: its x axis (out of the
// pad) points into the object along the inward vertex normal, its z axis (where the thumb points)
// along one of the region's allowed directions projected onto the tangent plane, then the frame
// is pitched by `pitch` about its y axis (z cross x) through the contact point. The wrist follows
// from the thumb's forward kinematics for the candidate's preshape; the other fingers then close.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <taskwrench/batch.hpp>
#include <taskwrench/collision_scene.hpp>
#include <taskwrench/contact.hpp>
#include <taskwrench/coverage.hpp>
#include <taskwrench/hand_model.hpp>
#include <taskwrench/mass_properties.hpp>
#include <taskwrench/mesh.hpp>
#include <taskwrench/preshapes.hpp>
#include <taskwrench/thumb_regions.hpp>
#include <vector>

namespace taskwrench {

/// An object ready for planning: mesh, mass properties, thumb regions, vertex normals and the
/// collision mesh (shared by every worker's scene). Immutable.
struct PlanningObject {
  TriangleMesh mesh;
  MassProperties mass;
  ThumbRegions regions;
  Points vertex_normals;  ///< (V, 3) unit outward normals (area-weighted face normals)
  std::shared_ptr<const CollisionMesh> collision;

  /// Torques are taken about the COM; the torque scale is the largest COM-to-surface distance.
  Vec3 center() const { return mass.center_of_mass; }
  double torque_scale() const { return mass.max_radius > 0 ? mass.max_radius : 1.0; }
};

/// Builds a PlanningObject (computes normals, mass properties at `density` kg/m^3, the BVH).
PlanningObject make_planning_object(const TriangleMesh& mesh, const ThumbRegions& regions,
                                    double density = kDefaultDensity);

/// What to rank grasps by. Every result carries every metric regardless. The robust objectives
/// (PlanRequest::robust_samples > 0) rank by the grasp's scores over perturbed object poses
/// (GraspResult::robust_q, robust_q_p10, robust_fc).
enum class Objective { Coverage, Epsilon, Volume, Km, RobustQ, RobustQP10, RobustFc, RobustEpsilon };

/// Every objective, in the order of their names' lists (errors, OBJECTIVES in Python).
inline constexpr Objective kObjectives[] = {
    Objective::Coverage, Objective::Epsilon,    Objective::Volume,   Objective::Km,
    Objective::RobustQ,  Objective::RobustQP10, Objective::RobustFc, Objective::RobustEpsilon};

/// Whether an objective ranks by the perturbation scores (re-closing, not the screen).
inline bool is_robust(Objective o) {
  return o == Objective::RobustQ || o == Objective::RobustQP10 || o == Objective::RobustFc ||
         o == Objective::RobustEpsilon;
}

/// Whether an objective ranks first by the closure gate (robust_fc > 0; rank_key says why):
/// robust_q and robust_q_p10. Their score is then the key's second component.
inline bool gated_by_closure(Objective o) {
  return o == Objective::RobustQ || o == Objective::RobustQP10;
}

/// The nominal objective whose best grasps a robust objective re-ranks: coverage for the robust
/// Q scores, epsilon for robust_epsilon (so that each arm re-ranks its own metric's best);
/// a nominal objective is its own.
inline Objective nominal_of(Objective o) {
  if (o == Objective::RobustEpsilon) return Objective::Epsilon;
  return is_robust(o) ? Objective::Coverage : o;
}

/// "coverage", "epsilon", "volume", "km", "robust_q", "robust_q_p10", "robust_fc" or
/// "robust_epsilon".
const char* objective_name(Objective objective);
/// The names of kObjectives, comma-separated (for error messages).
std::string objective_names();
/// The objective of a name (objective_name's, or "k_m"); throws InvalidArgument naming the field.
Objective parse_objective(const std::string& name);

/// Everything a search needs besides the hand, the object and the task. These defaults are the
/// defaults of every caller (the Python face reads them from here); validate() is the one check.
struct PlanRequest {
  /// What the ranking maximises (Km: the smallest k_m first).
  Objective objective = Objective::Coverage;
  /// Further objectives whose top lists one search also keeps (PlanResult::tops), without
  /// duplicates; `objective` may appear (it is always first). Empty: just `objective`. The
  /// screen keeps a grasp while it could still enter any of these top lists.
  std::vector<Objective> objectives;
  /// Contact-force scale k (N) of Q and of the objective, > 0. Unset: k0 = min(max_i ||f_i||,
  /// f_max) of the task (eq. 10).
  std::optional<double> k;
  /// The hand's largest contact force (N) for eq. 10, > 0 (Barrett BH8-280: 20 N, FACTS.md).
  double f_max = 20.0;
  /// Scales (N) of each grasp's Q-k curve, each > 0, used in ascending order. Empty: 40 evenly
  /// spaced scales from k/20 to 3 k.
  std::vector<double> ks;
  /// Name of a grasp type in the hand's sidecar ("power", "precision"), or "" for any.
  std::string grasp_type;
  /// Thumb sites: painted vertices thinned on a grid of this spacing (m, > 0): one vertex per
  /// occupied cell, the one nearest the cell's centre.
  double site_spacing = 0.01;
  /// Pitches (rad, finite, at least one) tried at every site and direction: -30, -15, 0, 15 and
  /// 30 degrees.
  std::vector<double> pitches = default_pitches();
  /// Preshapes (each n_dofs actuated values) tried at every site, direction and pitch: they carry
  /// the remaining hand DOFs (Barrett spread, Shadow synergy coefficients). Empty: the hand's
  /// default_preshapes (preshapes.hpp) with the default options and this request's seed (see
  /// resolve_preshapes); Python's default is the same function.
  std::vector<VectorX> preshapes;
  /// If > 0 and the grid holds more candidates, a seeded random subset of this many is taken.
  std::size_t max_candidates = 0;
  /// Seed of every random choice (the candidate subset); recorded in the result.
  std::uint64_t seed = 0;
  /// Coulomb coefficient of the resulting grasps' contacts (> 0; the paper's mu = 1).
  double friction = 1.0;
  /// Edges of each linearised friction cone, >= 3.
  int cone_edges = 8;
  /// A link deeper than this (m, > 0) in the object before closing rejects the candidate.
  double max_penetration = 1e-3;
  /// Links within this distance (m, > 0) of the object after closing count as touching: twice
  /// the closing tolerance (a link further away is not pressed on the object when the hand
  /// closes).
  double contact_distance = 4e-4;
  /// How close (m, > 0) a closing finger comes before it stops.
  double closing_tolerance = 2e-4;
  /// Results kept in full (best first); 0 keeps every valid grasp.
  std::size_t top = 10;
  /// Branch and bound (only when top > 0 and the objective is not Volume): before its hull is
  /// built, each valid grasp gets certified bounds on Q(k), k_m and epsilon from the support of
  /// its primitive wrenches in a fixed set of directions (no Qhull), and grasps whose bounds
  /// cannot reach the current top are not scored. The top grasps are exactly those of the full
  /// search, whatever the thread count; only the screened count may vary with threads.
  bool screen = true;
  /// Worker threads, >= 0; 0: one per hardware thread. Results do not depend on it.
  int threads = 0;

  /// Robust ranking: > 0 re-closes each kept grasp on this many seeded perturbations of the
  /// object pose (the same perturbations for every grasp: common random numbers) with the
  /// planner's own closing and contact reading (the hand stays at the planned wrist relative to
  /// the nominal pose, approaches along the thumb pad's axis until the pad meets the moved
  /// surface, and closes: Grasper::run_moved), and scores it by the mean and a low quantile of
  /// Q(k), the share of force-closure perturbations and the mean epsilon (GraspResult::robust_*).
  /// A perturbation
  /// whose hand collides before closing (max_penetration), whose thumb misses the object or
  /// which gives no grasp scores Q = 0 and no closure (PlanResult::robust_rejected). The task's
  /// disturbances stay in the object frame (a 3-degree tilt of gravity is ignored). 0: off (the
  /// search is exactly the nominal one). Re-closed are the grasps of the result's top lists
  /// and, when a robust objective is ranked, the best max(top, robust_pool) grasps by its
  /// nominal objective (nominal_of: coverage, or epsilon for robust_epsilon; the pool the robust
  /// objective ranks; exact from the screened search, so thread-independent).
  int robust_samples = 0;
  /// Largest object translation of a perturbation (m, finite, >= 0): uniform in a ball.
  double robust_position = 0.002;
  /// Largest object rotation of a perturbation about its COM (rad, in [0, pi]): angle uniform
  /// in [0, robust_angle] about a uniform axis. Default 3 degrees.
  double robust_angle = 3.0 * 3.14159265358979323846 / 180.0;
  /// Quantile of the perturbations' Q(k) reported as robust_q_p10, in [0, 1] (linear
  /// interpolation between order statistics, numpy's default).
  double robust_quantile = 0.1;
  /// With a robust objective, how many of the best grasps by its nominal objective it ranks
  /// (nominal_of; >= 1; at least
  /// `top` are used when top > 0; top = 0 ranks every valid grasp).
  std::size_t robust_pool = 20;

  /// Checks every field that does not depend on the hand (the planner also checks the preshape
  /// width and the grasp type against the hand). Throws InvalidArgument naming the field, what
  /// was expected and what came.
  void validate() const;

  /// `objective` first, then the other entries of `objectives` in their order.
  std::vector<Objective> ranked_objectives() const;

  /// -30, -15, 0, 15, 30 degrees in rad.
  static std::vector<double> default_pitches();
};

/// The preshapes a search on `hand` tries: the request's, or when it has none the hand's
/// default_preshapes(hand, options) with default options and options.seed = request.seed.
std::vector<VectorX> resolve_preshapes(const HandModel& hand, const PlanRequest& request);

/// The scales of a search: k of Q and of the objective, and the Q-k curve's scales.
struct PlanScales {
  double k = 0.0;            ///< N
  std::vector<double> ks;    ///< N, ascending
};

/// The request's k (k0 of eq. 10 from the task when unset) and curve scales (the default curve
/// when empty). Throws InvalidArgument when k0 is 0 (a task without force) and k is unset.
PlanScales resolve_scales(const PlanRequest& request, const Disturbances& task);

/// The goodness of a grasp for an objective, compared lexicographically, larger is better; ties
/// are broken by the lower candidate index (so a ranking never depends on the thread count). The
/// other metrics break ties on the objective (many grasps cover all of a small task); an
/// infinite k_m ranks last.
using RankKey = std::array<double, 3>;
/// The robust objectives break ties on the other robust scores, then on Q; their scores are
/// those of GraspResult (0 for a grasp not re-closed). robust_q and robust_q_p10 rank first by
/// whether the grasp stays force closure on any perturbation (robust_fc > 0): Q is partial
/// coverage and needs no closure (the paper's), so without this gate a grasp that never closes
/// ranked first (Table 1's plug: robust_q 0.264 at robust_fc 0 of 8, dropped in 20 of 20 trials
/// at closing in both simulators). robust_epsilon is 0 off closure, so it needs no gate.
inline RankKey rank_key(Objective objective, double q, double k_m, double epsilon, double volume,
                        double robust_q = 0.0, double robust_q_p10 = 0.0,
                        double robust_fc = 0.0, double robust_epsilon = 0.0) {
  const double small_km = -k_m;  // an infinite k_m ranks last
  RankKey key{q, small_km, epsilon};
  switch (objective) {
    case Objective::Coverage: break;
    case Objective::Epsilon: key = {epsilon, q, small_km}; break;
    case Objective::Volume: key = {volume, q, epsilon}; break;
    case Objective::Km: key = {small_km, q, epsilon}; break;
    case Objective::RobustQ: key = {robust_q, robust_fc, q}; break;
    case Objective::RobustQP10: key = {robust_q_p10, robust_q, q}; break;
    case Objective::RobustFc: key = {robust_fc, robust_q, q}; break;
    case Objective::RobustEpsilon: key = {robust_epsilon, robust_fc, epsilon}; break;
  }
  // The closure gate goes first and the key's last component drops off.
  if (gated_by_closure(objective)) key = {robust_fc > 0.0 ? 1.0 : 0.0, key[0], key[1]};
  return key;
}

/// The objective's value of a grasp (GraspResult::score; higher is better, -k_m for Km): the
/// first component of its rank key, the second for an objective gated by closure (the first is
/// the gate).
inline double objective_score(Objective objective, double q, double k_m, double epsilon,
                              double volume, double robust_q = 0.0, double robust_q_p10 = 0.0,
                              double robust_fc = 0.0, double robust_epsilon = 0.0) {
  return rank_key(objective, q, k_m, epsilon, volume, robust_q, robust_q_p10, robust_fc,
                  robust_epsilon)[gated_by_closure(objective) ? 1 : 0];
}

/// One candidate: a thumb site, a direction, a pitch and a preshape (indices into the request).
struct GraspCandidate {
  int vertex = -1;      ///< object vertex the thumb contact sits on
  Vec3 direction = Vec3::UnitZ();  ///< thumb direction before pitching (unit, object frame)
  double pitch = 0.0;   ///< rad
  int preshape = 0;     ///< index into PlanRequest::preshapes
};

/// Why a candidate gave no grasp.
enum class Rejection : int {
  None = 0,
  HandCollides,    ///< a link penetrates the object before closing
  ThumbNoContact,  ///< the thumb does not touch after closing
  FewContacts,     ///< fewer than 2 hand links touch the object (the thumb alone is no grasp)
  GraspType,       ///< the requested grasp type is not met
  BadPlacement,    ///< the direction is parallel to the vertex normal
  HullFailed,      ///< Qhull failed on the contacts (its message is not kept per candidate)
  Count
};
const char* rejection_name(Rejection r);

/// A planned grasp with every metric.
struct GraspResult {
  std::size_t candidate_index = 0;
  GraspCandidate candidate;
  Eigen::Isometry3d wrist = Eigen::Isometry3d::Identity();  ///< root link pose, object frame
  VectorX dofs;            ///< (n_dofs,) actuated values after closing
  VectorX joints;          ///< (n_joints,) every joint after closing (the clutch may break mimics)
  ContactSet contacts;     ///< contacts on the object, inward normals
  std::vector<int> contact_links;  ///< hand link of each contact
  VectorX contact_depths;  ///< (n,) m, > 0 penetrating
  /// m: the clearance of the least engaged touching link. Each touching link's clearance is the
  /// signed distance of its nearest contact (-its largest depth; negative = penetrating); the
  /// margin is the largest over the links. Near contact_distance, some link only grazes the
  /// object (a contact that a small pose error loses); <= 0, every link touches or presses.
  double contact_margin = 0.0;
  double q = 0.0;          ///< Q at PlanResult::k (eq. 9)
  VectorX coverage;        ///< Q at each of PlanResult::ks (the Q-k curve)
  double epsilon = 0.0;    ///< Ferrari-Canny epsilon (L1 UGWS, scaled space); 0 without closure
  double volume = 0.0;     ///< UGWS volume in the scaled space [f, tau / rho]
  double k_m = 0.0;        ///< N (eq. 6); +inf when some disturbance is never covered
  bool force_closure = false;
  int rank = 0;            ///< rank of the UGWS (6 unless degenerate)
  double score = 0.0;      ///< the objective's value (higher is better; -k_m for Km)
  /// Perturbations this grasp was re-closed on (PlanRequest::robust_samples; 0: not re-closed,
  /// and the robust scores below are 0).
  int robust_samples = 0;
  double robust_q = 0.0;      ///< mean of Q(k) over the perturbations
  double robust_q_p10 = 0.0;  ///< the robust_quantile of Q(k) over the perturbations
  double robust_fc = 0.0;     ///< share of the perturbations that are force closure, [0, 1]
  /// mean of epsilon over the perturbations (0 where not force closure or invalid): the robust
  /// score of the epsilon arm, beside robust_q of the coverage arm
  double robust_epsilon = 0.0;
  /// (robust_samples,) Q(k) of each perturbation (0 where the re-closed grasp is invalid: the
  /// hand collides, the thumb misses, fewer than two links touch, Qhull fails).
  VectorX robust_qs;
};

/// The outcome of a search.
struct PlanResult {
  std::vector<GraspResult> grasps;  ///< best first, at most request.top (all if 0)
  /// PlanRequest::ranked_objectives(): the objective of each list of `tops`.
  std::vector<Objective> objectives;
  /// Per objective of `objectives`, its grasps best first (at most request.top, all if 0), each
  /// with the score of that objective; tops[0] is `grasps`.
  std::vector<std::vector<GraspResult>> tops;
  std::size_t candidates = 0;       ///< candidates in the search space
  std::size_t evaluated = 0;        ///< candidates processed (less than candidates if cancelled)
  std::size_t valid = 0;            ///< candidates that gave a grasp (scored or screened)
  std::size_t screened = 0;         ///< valid grasps ranked out by their bounds, never hulled
  std::vector<std::size_t> rejected;  ///< count per Rejection
  /// Seconds summed over workers: placing and closing the hand and reading contacts; the
  /// screening bounds; building the hulls; the gauge and Q.
  double contact_seconds = 0.0, screen_seconds = 0.0, hull_seconds = 0.0, coverage_seconds = 0.0;
  /// Robust ranking: grasps re-closed (each on PlanRequest::robust_samples perturbations) and
  /// the seconds spent on it summed over workers (closing, contacts, hulls, Q).
  std::size_t robust_grasps = 0;
  double robust_seconds = 0.0;
  /// Robust ranking: per Rejection, the perturbations whose re-closed grasp it rejected (each
  /// such perturbation scores Q = 0 and no force closure); robust_rejected[0] counts the valid.
  std::vector<std::size_t> robust_rejected;
  double torque_scale = 0.0;        ///< rho (m) of every hull
  double k = 0.0;                   ///< N: the k of GraspResult::q
  std::vector<double> ks;           ///< N: the scales of GraspResult::coverage
  int threads = 1;
  bool cancelled = false;
  std::uint64_t seed = 0;
};

/// The candidates of a request on an object (in a fixed order: region, site, direction, pitch,
/// preshape), after the optional seeded subset. Without a hand, empty preshapes count as one:
/// plan_grasps resolves the hand's default preshapes first (resolve_preshapes).
std::vector<GraspCandidate> enumerate_candidates(const PlanningObject& object,
                                                 const PlanRequest& request);

/// Evaluates `candidates` and ranks the grasps. Results do not depend on the thread count.
/// progress->total is the number of candidates, progress->done counts those processed; a set
/// progress->cancel stops early and returns the best so far (cancelled = true). Throws
/// InvalidArgument for a request that fails PlanRequest::validate() or does not fit the hand.
PlanResult evaluate_candidates(const HandModel& hand, const PlanningObject& object,
                               const Disturbances& task, const PlanRequest& request,
                               const std::vector<GraspCandidate>& candidates,
                               Progress* progress = nullptr);

/// enumerate_candidates then evaluate_candidates: the exhaustive search of the paper.
PlanResult plan_grasps(const HandModel& hand, const PlanningObject& object,
                       const Disturbances& task, const PlanRequest& request,
                       Progress* progress = nullptr);

/// Auto-grasp on its own, for one candidate (used by the planner; exposed for tests and views).
/// Returns false (and sets *why) when the candidate is rejected before metrics.
struct AutoGrasp {
  Eigen::Isometry3d wrist = Eigen::Isometry3d::Identity();
  VectorX dofs, joints;
  /// Indexed by hand link: the contacts of all its shapes (empty for links not touching).
  std::vector<ShapeContacts> contacts;
  Rejection rejection = Rejection::None;
};
AutoGrasp auto_grasp(const HandModel& hand, const PlanningObject& object,
                     const PlanRequest& request, const GraspCandidate& candidate);

/// The object motions of robust ranking: `request.robust_samples` seeded rigid motions
/// (object frame, x -> R (x - c) + c + t about the COM c), drawn from request.seed alone.
std::vector<Eigen::Isometry3d> robust_perturbations(const PlanningObject& object,
                                                    const PlanRequest& request);

}  // namespace taskwrench
