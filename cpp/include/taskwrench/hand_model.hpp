// A robot hand read from a URDF (urdfdom) plus a JSON sidecar with what the planner needs and URDF
// cannot say (thumb chain, fingertips, palm, closing directions, grasp types, synergies, clutch),
// and its forward kinematics. No urdfdom type appears here. The model is immutable once loaded:
// loading is in src/hand_urdf.cpp and src/hand_sidecar.cpp, the kinematics (free functions over
// a const model, with an optional KinematicsWorkspace for scratch) in src/hand_kinematics.cpp.
//
// Sidecar format ("hand.json"; every joint and link must exist in the URDF):
//   {
//     "format": "taskwrench.hand/1",                                     (optional)
//     "palm_link": "palm",
//     "thumb": { "tip_link": "f3_tip",          the chain runs from palm_link to tip_link
//                "contact_point": [x, y, z],    pad point in the tip link frame, m (default 0)
//                "contact_normal": [x, y, z],   pad's outward normal, tip link frame
//                "pointing": [x, y, z] },       where the thumb points, tip link frame
//     "fingers": [ { "name": "f1", "tip_link": "f1_tip",
//                    "closing": { "f1_prox_joint": 1.0 } } ],   actuated joint -> closing rate
//     "grasp_types": { "power": { "palm_contact": true },
//                      "precision": { "fingertips_only": true, "preshape": { "j": 0.2 } } },
//     "synergies": { "joints": [names], "mean": [..], "basis": [[..], [..]], "note": "..." },
//     "clutch": { "pairs": [ { "proximal": "a", "distal": "b" } ], "ratio": 0.333,
//                 "distal_limit": 0.84, "note": "..." },
//     "couplings": { "b": { "follows": "a", "ratio": 0.333, "offset": 0 } },
//                  joint b = ratio * a + offset, exactly like a URDF <mimic> tag on b (which the
//                  model may then lack); the clutch works on either
//     "urdf": "hand.urdf", "mjcf_body": "palm"      (optional: the model file and, for MJCF,
//                                                    the body the hand hangs from)
//   }
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <map>
#include <string>
#include <taskwrench/shape.hpp>
#include <taskwrench/types.hpp>
#include <vector>

namespace taskwrench {

enum class JointType { Revolute, Continuous, Prismatic, Fixed };

struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;  ///< index into HandModel::links
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< child frame at q = 0, in parent
  Vec3 axis = Vec3::UnitX();  ///< unit, in the joint (child) frame
  double lower = -std::numeric_limits<double>::infinity();  ///< rad or m; +-inf if continuous
  double upper = std::numeric_limits<double>::infinity();
  double effort = 0.0;    ///< N m or N, from the URDF limit (0 if absent)
  double velocity = 0.0;  ///< rad/s or m/s
  /// Index into the actuated vector q, or -1 for fixed and mimic joints.
  int dof = -1;
  /// Mimic coupling: value = multiplier * value(mimic_joint) + offset. -1 when not a mimic.
  int mimic_joint = -1;  ///< index into HandModel::joints (resolved to an actuated joint)
  double multiplier = 1.0;
  double offset = 0.0;
};

/// One collision shape of a link: the shape (box, sphere, cylinder, capsule or convex hull, sizes
/// as in shape.hpp), where it sits on the link and, for a mesh, where it came from.
struct LinkCollision {
  /// A mesh becomes a ConvexHull of its (simplified) hull vertices, mesh scale applied; see
  /// HullOptions.
  Shape shape;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape frame in the link frame
  std::string mesh_file;  ///< a mesh's resolved file (empty for primitives)
  /// A mesh's hull: how far (m) the mesh's full hull reaches outside `shape.points`' hull (0 if
  /// whole).
  double hull_deviation = 0.0;
};

/// How mesh collision shapes are reduced: the convex hull, then at most max_vertices of its
/// vertices chosen greedily (farthest first) until every hull vertex is within tolerance of
/// their hull. A hand link's GJK cost grows with its vertex count, and hulls of CAD meshes have
/// hundreds; 48 vertices keep a rounded link within about 0.1 mm.
struct HullOptions {
  int max_vertices = 48;     ///< >= 4
  double tolerance = 0.5e-3;  ///< m, > 0
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< index into HandModel::joints; -1 for the root
  std::vector<LinkCollision> collisions;
};

/// The thumb as the planner uses it (paper section 2.6): the tip is placed on an object vertex.
struct ThumbChain {
  int tip_link = -1;
  std::vector<int> joints;  ///< joints from the palm link to the tip link, palm first
  Vec3 contact_point = Vec3::Zero();       ///< tip link frame, m
  Vec3 contact_normal = Vec3::UnitX();     ///< unit, tip link frame: out of the pad
  Vec3 pointing = Vec3::UnitZ();           ///< unit, tip link frame, orthogonal to contact_normal
};

struct Finger {
  std::string name;
  int tip_link = -1;
  std::vector<int> links;    ///< links from the palm (exclusive) to the tip (inclusive)
  VectorX closing;           ///< (n_dofs,) closing rate per actuated DOF (0 for others)
};

struct GraspType {
  std::string name;
  bool palm_contact = false;     ///< power grasp: the palm must touch
  bool fingertips_only = false;  ///< precision grasp: only fingertip links may touch
  /// (n_dofs,) the sidecar's posture for this type (zeros unless given). Recorded, not a planner
  /// default: a request without preshapes searches default_preshapes (preshapes.hpp).
  VectorX preshape;
};

/// A linear posture subspace: q = clamp(mean + basis^T c). Rows of `basis` are synergies.
struct Synergies {
  VectorX mean;    ///< (n_dofs,)
  MatrixXr basis;  ///< (k, n_dofs); 0 rows if the hand has none
  std::string note;
};

/// The Barrett clutch (TorqueSwitch): the coupled distal joint keeps closing after the proximal
/// link stops on contact. Recorded here for the auto-grasp; FK itself follows the mimic coupling.
struct ClutchPair {
  int proximal_joint = -1;  ///< index into joints (actuated)
  int distal_joint = -1;    ///< index into joints (a mimic of proximal_joint)
};
struct Clutch {
  std::vector<ClutchPair> pairs;
  double ratio = 0.0;         ///< distal / proximal while coupled
  double distal_limit = 0.0;  ///< rad
  std::string note;
};

/// A hand's tree as a model file gives it, before couplings are resolved and DOFs numbered:
/// what the URDF parser and the MJCF reader (Python, through the bindings) both produce.
/// links[0] is the root; links come parents first and each joint's child_link is a link whose
/// parent_joint is that joint. Joint::dof and Joint::mimic_joint are ignored (build_hand sets
/// them); mimics[j] names joint j's leader ("" when it is no mimic).
struct MimicSpec {
  std::string leader;
  double multiplier = 1.0;
  double offset = 0.0;
};
struct HandDescription {
  std::string name;
  std::string source;  ///< the model file, for messages
  std::vector<Link> links;
  std::vector<Joint> joints;
  std::vector<MimicSpec> mimics;  ///< one per joint (may be empty: no mimics)
};

struct HandModel {
  std::string name;         ///< the URDF robot name
  std::string urdf_path;
  std::string sidecar_path;
  std::vector<Link> links;    ///< root first, then parents before children
  std::vector<Joint> joints;  ///< depth-first: a joint comes after its parent link's joint
  std::vector<int> dof_joints;  ///< dof_joints[d] = index of the joint that actuated DOF d drives
  int root_link = 0;
  int palm_link = -1;
  ThumbChain thumb;
  std::vector<Finger> fingers;
  std::vector<GraspType> grasp_types;
  Synergies synergies;
  Clutch clutch;

  int n_dofs() const { return static_cast<int>(dof_joints.size()); }
  /// Index of a link / joint by name, or -1.
  int link_index(const std::string& name) const;
  int joint_index(const std::string& name) const;
  /// Index of the actuated DOF driven by joint `name`; throws InvalidArgument if it is not one.
  int dof_index(const std::string& name) const;
  /// Lower and upper limits of the actuated DOFs, (n_dofs,).
  VectorX lower_limits() const;
  VectorX upper_limits() const;
};

/// Loads a hand. `sidecar_path` empty: `<urdf without .urdf>.hand.json` next to the URDF.
/// Actuated DOFs are the non-fixed, non-mimic joints, numbered depth-first from the root, children
/// in the order of their joint names (urdfdom does not keep file order).
/// Mesh collision geometry is loaded with assimp (relative paths from the URDF's folder, file://,
/// and package://<pkg>/<rest> searched under `package_dirs` and the URDF's ancestors) and reduced
/// to its convex hull's vertices.
/// Throws InvalidArgument naming the URDF or sidecar on: a file that does not parse (urdfdom's own
/// message is included, e.g. a joint naming a missing link), a mimic of an unknown or fixed joint
/// or a mimic cycle (except a cycle of the model's own mimics that composes to the identity: a
/// closed linkage written both ways, one DOF, its first joint actuated), a missing thumb chain
/// (no "thumb", or its tip not below the palm link), any unknown link or joint name in the
/// sidecar, a mesh that does not load.
HandModel load_hand(const std::string& urdf_path, const std::string& sidecar_path = "",
                    const std::vector<std::string>& package_dirs = {},
                    const HullOptions& hulls = {});

/// A URDF's tree and shapes as they are (no sidecar read): what load_hand parses first.
/// Throws as load_hand does for the URDF itself.
HandDescription parse_urdf(const std::string& urdf_path,
                           const std::vector<std::string>& package_dirs = {});

/// A hand from a description and a sidecar. The sidecar's "couplings" join the model's mimics
/// before the DOFs are numbered; then the rest of the sidecar is read as load_hand does.
/// `sidecar_path` empty: a kinematics-only model (no palm, thumb or fingers: palm_link and
/// thumb.tip_link are -1), for drafting a sidecar. Mesh shapes with more than
/// hulls.max_vertices points are simplified (HullOptions).
/// Throws InvalidArgument naming the source or sidecar on: a malformed tree (indices, order), a
/// shape check_shape refuses or that is not convex, a non-finite shape origin, the mimic errors of load_hand, a coupling naming an unknown or
/// fixed joint, a coupling on a joint that already mimics another in the model, a coupling
/// cycle, and every sidecar error of load_hand. A clutch pair whose distal joint is not coupled
/// to its proximal one is refused with both fixes: a mimic in the model or a coupling in the
/// sidecar.
HandModel build_hand(const HandDescription& description, const std::string& sidecar_path,
                     const HullOptions& hulls = {});

/// Values of every joint (joints.size()) for actuated values q (n_dofs): mimic joints follow
/// their leader, fixed joints are 0. Throws InvalidArgument if q has the wrong size or is not
/// finite. Limits are not enforced here (see clamp_to_limits).
VectorX joint_positions(const HandModel& hand, const Eigen::Ref<const VectorX>& q);

/// q clamped into the joint limits.
VectorX clamp_to_limits(const HandModel& hand, const Eigen::Ref<const VectorX>& q);

/// World pose of every link (links.size()) for actuated values q, the root link at `root_pose`.
std::vector<Eigen::Isometry3d> link_poses(
    const HandModel& hand, const Eigen::Ref<const VectorX>& q,
    const Eigen::Isometry3d& root_pose = Eigen::Isometry3d::Identity());

/// The same from values of EVERY joint (as joint_positions returns), so a caller may break a
/// coupling, e.g. the Barrett clutch moving a distal joint on its own.
std::vector<Eigen::Isometry3d> link_poses_from_joints(
    const HandModel& hand, const Eigen::Ref<const VectorX>& joint_values,
    const Eigen::Isometry3d& root_pose = Eigen::Isometry3d::Identity());

/// Per-call scratch of the kinematics, kept by the caller so that a loop of forward kinematics
/// (the planner's finger closing) allocates once. The HandModel stays immutable and may be shared
/// between threads; a workspace may not: one per thread.
struct KinematicsWorkspace {
  std::vector<Eigen::Isometry3d> link_poses;  ///< world pose of every link after the last call
};

/// link_poses_from_joints into workspace.link_poses (sized on the first call, then reused);
/// returns that vector. Same values and checks as the allocating form.
const std::vector<Eigen::Isometry3d>& link_poses_from_joints(
    const HandModel& hand, const Eigen::Ref<const VectorX>& joint_values,
    const Eigen::Isometry3d& root_pose, KinematicsWorkspace& workspace);

/// Pose of the thumb contact frame in the tip link: origin at thumb.contact_point, x along
/// thumb.contact_normal (out of the pad), z along thumb.pointing, y = z cross x.
Eigen::Isometry3d thumb_contact_frame(const HandModel& hand);

/// The root (wrist) pose that puts the thumb contact frame at `thumb_frame_world` for actuated
/// values q: root = thumb_frame_world * (FK_root->thumb frame)^-1 (paper 2.6: the wrist follows
/// the thumb). Use link_poses(hand, q, root) to place the rest of the hand.
Eigen::Isometry3d root_pose_for_thumb(const HandModel& hand, const Eigen::Ref<const VectorX>& q,
                                      const Eigen::Isometry3d& thumb_frame_world);

/// The same for any link: the root pose that puts link `link` at `link_world`.
Eigen::Isometry3d root_pose_for_link(const HandModel& hand, const Eigen::Ref<const VectorX>& q,
                                     int link, const Eigen::Isometry3d& link_world);

/// Posture from synergy coefficients (size = synergies.basis.rows()), clamped to the limits.
/// Throws InvalidArgument if the hand has no synergies or the size is wrong.
VectorX synergy_posture(const HandModel& hand, const Eigen::Ref<const VectorX>& coefficients);

}  // namespace taskwrench
