// The execution protocol, once, for every physics engine.
//
// Everything that decides a trial lives here, independent of the simulator: the request checks,
// the run's setup (preopened start, closing rates, torque limits, object mass, friction, the
// perturbed placement), the palm clearance, the phases (close until the fingers stall, settle
// under the weight, the disturbance sequence), the worm-gear ratchet / backdrivable drive, the
// disturbance schedule (which sample acts at time t), the slip judgement with its failure phase,
// and the seeded perturbations of the trials. A physics engine only has to implement the small
// ExecutionBackend interface below: Bullet does in C++ (execution.hpp's execute_grasp), MuJoCo in
// Python (taskwrench.simulators.mujoco_backend), driven by this same run_protocol through the
// bindings. The header comment of execution.hpp tells the protocol's story and its reasons.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <taskwrench/batch.hpp>
#include <taskwrench/execution.hpp>
#include <taskwrench/hand_model.hpp>
#include <taskwrench/types.hpp>
#include <vector>

namespace taskwrench {

/// The protocol's fixed numbers (one definition; the bindings expose them read-only).
namespace protocol {
/// A closing joint has stalled when it moved less than this fraction of its free closing speed
/// times kStallTime over the last kStallTime (s); the fingers have, when every closing joint has.
inline constexpr double kStallFraction = 0.02;
inline constexpr double kStallTime = 0.02;
/// Bandwidth (1/s) of the velocity servo that holds a backdrivable hand's holding joints (the
/// spread) at their grasp value: velocity target = gain x error, clamped at closing_speed.
inline constexpr double kHoldServoGain = 50.0;
/// Passes of the palm clearance (one shift along the deepest palm contact's normal can leave a
/// shallower one); the depth below which the object counts as clear is tol::kPalmClear.
inline constexpr int kPalmClearPasses = 8;
/// kg and kg m^2: the mass and inertia floor of a moving hand link (a link without geometry
/// still needs a finite mass for the dynamics).
inline constexpr double kMinLinkMass = 0.005;
inline constexpr double kMinLinkInertia = 1e-7;
/// N: a link pressing on the object with less than this counts as not touching it (diagnosis).
inline constexpr double kMinLinkContactForce = 0.05;
/// The failure phases of ExecutionResult::failure, in the protocol's order: the one list every
/// report counts by (a trial fails in at most one).
inline constexpr const char* kFailurePhases[] = {"closing", "settle", "disturbance"};
}  // namespace protocol

/// What the protocol decides for one run before any physics: the backend builds its scene from it.
struct ExecutionSetup {
  ExecutionGrasp grasp;          ///< wrist pose (object frame = world) and planned joint values
  VectorX start_joints;          ///< (n_joints,) preopened by `preopen` along the closing rate, clamped
  VectorX closing_rates;         ///< (n_joints,) closing rate per joint (0: holding or fixed)
  VectorX torque_limits;         ///< (n_joints,) N m (N prismatic); 0 for fixed joints
  /// (n_joints,) the joint is locked at its grasp value for the whole run: a holding joint
  /// (rate 0) of a non-backdrivable hand, like the Barrett's spread behind its worm gear.
  std::vector<bool> locked;
  /// (n_joints,) the range of every moving joint's limit: its model range widened to hold the
  /// start value, or [-1e6, 1e6] for a joint without finite limits (the ratchet narrows it).
  VectorX range_lower, range_upper;
  double friction = 1.0;         ///< mu as used (request.friction x perturbation.friction_scale)
  double object_mass = 0.0;      ///< kg
  /// Where the object starts in the world: the planned pose (the identity) turned by the
  /// perturbation about the COM (object_rotation) and its COM moved to object_com.
  Eigen::Matrix3d object_rotation = Eigen::Matrix3d::Identity();
  Vec3 object_com = Vec3::Zero();
  Perturbation perturbation;
};

/// The closing rate of every joint (n_joints,): the fingers' closing rates for actuated joints,
/// multiplier x the leader's rate for mimic joints (the Barrett distal closes at 1/3 of the
/// proximal until the proximal stalls and it goes on alone: the clutch), 0 for joints that only
/// hold (the spread) and fixed joints.
VectorX closing_rates(const HandModel& hand);

/// kg: the object's mass in a run, request.object_density x its volume, or (density 0) the
/// PlanningObject's own mass.
double execution_object_mass(const PlanningObject& object, const ExecutionRequest& request);

/// Checks the inputs (InvalidArgument naming the argument) and decides the run's setup.
ExecutionSetup execution_setup(const HandModel& hand, const PlanningObject& object,
                               const ExecutionGrasp& grasp, const ExecutionRequest& request,
                               const Perturbation& perturbation);

/// What the object does in a phase.
struct ObjectRegime {
  bool held = false;     ///< pinned where it is (static), else a free rigid body
  bool weight = false;   ///< the world's gravity acts on it
  double damping = 0.0;  ///< fraction of its velocity lost per second, in [0, 1]
};

/// The object's COM and orientation in the world (the object frame's axes as columns).
struct ObjectPose {
  Vec3 com = Vec3::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

/// The deepest overlap between the object and the fixed palm: depth (m, 0 if none) and the unit
/// direction in which the object must move to get out.
struct PalmOverlap {
  double depth = 0.0;
  Vec3 direction = Vec3::Zero();
};

/// One hand link touching the object after closing (for the drop diagnosis).
struct LinkContact {
  std::string link;
  double force = 0.0;  ///< N, summed normal force
  int points = 0;      ///< contact points
};

/// A physics engine behind the protocol. The protocol calls, per step: joint_positions(), then
/// command_joints() (and apply_object_wrench() in the disturbance phase), then step(), then
/// object_pose(). A backend owns its scene, built from an ExecutionSetup.
class ExecutionBackend {
 public:
  virtual ~ExecutionBackend() = default;
  /// s, the fixed step of the engine (> 0).
  virtual double step_size() const = 0;
  /// (n_joints,) the hand's joint values now, HandModel::joints order (fixed and locked joints
  /// may report their grasp value).
  virtual VectorX joint_positions() = 0;
  /// For the next step, per joint (n_joints,): a velocity target (the joint's motor pushes toward
  /// it with at most its torque limit) and the joint's allowed range [lower, upper] (the ratchet
  /// narrows it). Fixed and locked joints are to be ignored.
  virtual void command_joints(const VectorX& velocity, const VectorX& lower, const VectorX& upper) = 0;
  /// The object's regime from now on (phase changes only).
  virtual void set_object_regime(const ObjectRegime& regime) = 0;
  /// An external force (N) at the COM and torque (N m), world frame, for the next step only.
  virtual void apply_object_wrench(const Vec3& force, const Vec3& torque) = 0;
  virtual void step() = 0;
  virtual ObjectPose object_pose() = 0;
  /// Before the first step: the palm overlap now, and a rigid shift of the object (m, world).
  virtual PalmOverlap palm_overlap() = 0;
  virtual void translate_object(const Vec3& shift) = 0;
  /// The hand links touching the object now (only needed by closing_diagnosis).
  virtual std::vector<LinkContact> link_contacts() = 0;
  /// One snapshot slot (the coverage protocol, coverage_protocol.hpp: close and settle once,
  /// then every hold from the same state). save_state() keeps the whole dynamic state now (hand
  /// joints, the object's pose and velocities, the object's regime); restore_state() returns to
  /// it such that two runs from one snapshot repeat bit for bit (engines with contact caches
  /// rebuild them). The defaults throw InvalidArgument: a backend without snapshots cannot run
  /// the coverage protocol.
  virtual void save_state();
  virtual void restore_state();
};

/// The state when the fingers have closed (phase 1 only): to say why a grasp dropped.
struct ClosingState {
  std::vector<LinkContact> links;
  double close_slip_distance = 0.0, close_slip_angle = 0.0;  ///< m, rad
  double close_duration = 0.0;                                ///< s
  /// rad (m for prismatic): the most a ratcheted closing joint stood open past its ratchet while
  /// closing (the worm gear allows none; what the engine let through). 0 when backdrivable.
  double ratchet_reopening = 0.0;
  double weight = 0.0;                                        ///< N, object mass x |gravity|
};

/// One run of the protocol on a backend built from `setup` (see execution.hpp for the phases).
/// `disturbances`: (K >= 1, 6), N and N m, object frame, about the COM. `progress` (optional)
/// may cancel (taskwrench::Cancelled), checked every step.
ExecutionResult run_protocol(ExecutionBackend& backend, const HandModel& hand,
                             const ExecutionSetup& setup,
                             const Eigen::Ref<const Wrenches>& disturbances,
                             const ExecutionRequest& request, Progress* progress = nullptr);

/// Phase 1 only, then the contacts: what closing_diagnosis reports.
ClosingState run_closing(ExecutionBackend& backend, const HandModel& hand,
                         const ExecutionSetup& setup, const ExecutionRequest& request,
                         Progress* progress = nullptr);

/// Phase 1 in Bullet, then the hand links touching the object: the Bullet side of the drop
/// diagnosis (MuJoCo's is taskwrench.simulators.mujoco_backend.closing_diagnosis, through
/// run_closing too).
ClosingState closing_state(const HandModel& hand, const PlanningObject& object,
                           const ExecutionGrasp& grasp, const ExecutionRequest& request = {},
                           const Perturbation& perturbation = {});

/// The MuJoCo scene's own settings (the protocol's are ExecutionRequest's): defined here, once,
/// so that every caller reads one set of defaults; the scene that uses them is Python's
/// (taskwrench.simulators.mujoco_scene, whose docstring says why each value).
struct MujocoSettings {
  double internal_step = 1e-3;   ///< s, MuJoCo's fixed step (implicitfast), > 0
  int condim = 3;                ///< 3 (sliding friction) or 4 (and torsional)
  double torsional = 0.005;      ///< m: torsional friction = this x mu with condim 4, > 0
  double impratio = 10.0;        ///< frictional / normal impedance of elliptic cones, > 0
  double solref_time = 0.004;    ///< s, contact time constant, > 0
  int solver_iterations = 100;   ///< Newton iterations, >= 1
  int noslip_iterations = 10;    ///< noslip passes against soft-friction creep, >= 0
  double armature = 1e-3;        ///< kg m^2 reflected motor inertia per hand joint, > 0
  std::string object_collision = "hull";  ///< "hull" or "coacd" (convex decomposition)
  double coacd_threshold = 0.05; ///< CoACD concavity threshold, in (0, 1]

  /// Throws InvalidArgument naming the first bad field ("settings.<field>").
  void validate() const;
};

/// The perturbations of a trial request, one per trial, with each trial's seed.
std::vector<std::pair<Perturbation, std::uint64_t>> trial_perturbations(const TrialRequest& request);

}  // namespace taskwrench
