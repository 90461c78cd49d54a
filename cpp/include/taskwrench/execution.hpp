// Simulated task execution (the Table 1 analogue of paper sec. 3.2): the hand
// executes a planned grasp in Bullet dynamics and a disturbance sequence is applied to the object.
// The protocol below is defined once, engine-independent, in execution_protocol.hpp (Bullet and
// MuJoCo are its backends); this header keeps its requests and results and the Bullet entry
// points, and tells the protocol's story with its reasons.
//
// The scene, per run (one fresh Bullet world per call, so runs are deterministic and independent):
// - World frame = the object's NOMINAL frame (the frame its mesh, the grasp and the disturbances
//   are written in). Gravity is given in that frame (ExecutionRequest::gravity), so a caller
//   chooses how the task holds the tool.
// - The hand is one btMultiBody with a FIXED base: the root link (the wrist) sits at grasp.wrist
//   and never moves (the arm holds it). Reduced coordinates, not btHingeConstraints between
//   rigid bodies: finger links weigh tens of grams and squeeze an object of up to a kilogram, and
//   maximal-coordinate hinges let such chains drift apart under load (mass ratios), while a
//   Featherstone chain cannot separate at its joints. It is also how pyBullet runs URDF robots.
//   Links joined by fixed joints are merged into one body. Collision shapes are the URDF
//   primitives. Link masses: ExecutionRequest::link_density times the shapes' volume (COM and
//   inertia from the shapes' bounding box), self-collision off.
// - Every moving joint has a velocity motor (btMultiBodyJointMotor) whose impulse is clamped to
//   torque_limit * h, so a joint that closes a finger (closing rate != 0, and its mimics, at
//   multiplier x the leader's speed) moves "closed further" at closing_speed until contact stalls
//   it and then squeezes with exactly its torque limit. Mimic couplings are not enforced as
//   constraints: once the proximal link stalls the distal joint closes on alone, which is the
//   Barrett clutch (TorqueSwitch) breaking away. The Barrett's joints are worm-driven and do not
//   backdrive, so by default (backdrivable = false) a closing joint cannot reopen past the most
//   closed value it has reached (a ratchet on its limit constraint) and the spread is locked at
//   the grasp value: the squeeze is capped by the torque limit, the holding is not (the contact
//   forces needed to resist a disturbance can then exceed the preload, as on the real hand, and
//   slip comes from friction running out). With backdrivable = true the motors also resist
//   opening with at most their torque limit (a finger yields beyond 20 N) and the spread is a
//   torque-limited position servo; with two fingers opposing one equal thumb, such a hand pushes
//   a precision-held object towards the thumb.
//   Torque limit of a joint = fingertip_force * lever, lever = distance from the joint axis to
//   the origin of its finger's tip link with every joint at 0 (the straight finger, the longest
//   lever). For the Barrett BH8-280 and 20 N (FACTS.md: ~2 kg per finger): proximal 20 N x
//   (0.070 + 0.050) m = 2.4 N m, distal 20 N x 0.050 m = 1.0 N m, spread 20 N x 0.050 m = 1.0 N m
//   -- the URDF's own effort limits. The limits used are recorded in the result.
// - The object is one rigid body: the convex hull of its mesh vertices (btConvexHullShape, reduced
//   to the hull's vertices), with the PlanningObject's mass, COM and inertia (body frame = COM and
//   principal axes). A convex hull is exact for convex tools (pencil, cylinders, handles) and
//   fills concavities otherwise (a hammer's head-handle corner, a mouse's underside): good enough
//   for grasps on convex regions, which is where the thumb regions put them; documented limit.
//
// The protocol, at a fixed internal step h (default 0.5 ms):
// 1. Closing (close_time, then until the fingers stall, at most max_close_time): the object
//    starts at the grasp pose composed with the trial's perturbation (moved out of the palm if
//    the planner left it overlapping); the fingers start `preopen` rad more open than the grasp
//    and close onto it until they stall: after close_time the phase goes on while any closing
//    joint still moves (it ends at the first check, every 20 ms, where each moved less than 2 %
//    of its free closing speed times 20 ms), as a real hand's close command runs until its
//    fingers stop. Why not a
//    fixed time alone: after 0.25 s a finger whose planned contact only grazed a corner (the
//    planner counts links within 0.4 mm as touching) was still wrapping round the object when
//    its weight came on, and the pinch of the other two dropped it (every top-5 force-closure
//    plug drop in MuJoCo, 11 of 75 trials).
//    The phase's length is recorded (close_duration). The object is
//    FREE while they close: dynamic, with its own mass and inertia, but without gravity (the
//    support it stands on is not modelled) and with its velocity damped (closing_damping, this
//    phase only), so the fingers push it to where their squeezes balance and it comes to rest
//    there. Its drift during closing is recorded (close_slip_*) and judged against the
//    closing-drift thresholds (close_slip_distance, 10 mm; close_slip_angle, 15 deg): beyond
//    them the trial fails with phase "closing", since the executed grasp is not the planned one
//    (an Allegro grasp on a YCB hammer moved it 26-29 mm and 57-66 deg and still counted).
//    Why not a static object (hold_object_while_closing = true, the protocol before): a static
//    body cannot move, so the fingers' squeezes need not balance on it, and a link whose contact
//    normal passes near its own joint axis (e.g. a proximal link lying along a face) is not
//    limited by its torque: against a body that cannot give way the solver piled up forces of
//    1.7-2.3 kN there. At release those unbalanced forces kicked the object within one step (the
//    plug: 1.7 rad/s in the first 0.5 ms), contacts opened, the ratchet locked the fingers where
//    they were, and the object dropped within ~35 ms, before any disturbance (230 of 305 failed
//    Table 1 trials, every plug trial). On a free object the same squeeze either balances (the
//    object rests, the grasp is then judged under gravity) or does not (the object is squeezed
//    out while closing, which is the grasp's own failure, and is released moving). A power grasp
//    may pull the object by several mm while closing (the plug against the palm: up to 10 mm).
// 2. Holding (settle_time): gravity acts on the object ("lifted"), undamped from here on, and
//    with the velocity it had at the end of closing (nothing is reset): the grasp alone holds
//    it. The pose at the end is the reference; the drift during this phase must stay within the
//    slip thresholds (else failure "settle": the object fell or slid out).
//    What still drops here on the bundled tasks, as far as measured: grasps that end as a pinch
//    between two fingertips (point contacts cannot resist the weight's torque about the line
//    through them), grasps squeezed out while closing, and -- a limit of the contact model, not
//    of the grasp -- face-on-face contacts: Bullet's default GJK/EPA gives one contact point per
//    step between the convex hull and a link box, so a palm pressed flat on a face acts as a
//    point. SAT with polyhedral clipping gives the contact polygon: it kept the mouse's palm and
//    thumb grasp through settling (0.2 mm, 0.3 deg, against a drop at 60 ms), but one mouse run
//    took 6.7 s instead of 1.2 s and its Table 1 pool did not finish in 9 min (2.7 min
//    without): not enabled, not measured further.
// 3. Disturbance: sample k of the sequence (object frame, about the COM) is applied during
//    [k/rate, (k+1)/rate) (zero-order hold) as an external force at the COM and torque, rotated
//    into the world with the object's current orientation every step. Success = the object's
//    pose relative to the (fixed) palm stays within slip_distance of the reference position (of
//    the COM) and slip_angle of the reference orientation for the whole sequence.
//    Gravity: when disturbances_include_gravity is false (default) the samples must NOT contain
//    the object's weight; the world keeps applying gravity. When true (e.g. a recorded TWC, eq. 7
//    w = w_c + w_n, whose gravity is in the object frame as demonstrated), the world's gravity on
//    the object is switched off for phase 3, so the weight is applied once, as recorded.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <taskwrench/batch.hpp>
#include <taskwrench/grasp_planner.hpp>
#include <taskwrench/hand_model.hpp>
#include <taskwrench/types.hpp>
#include <vector>

namespace taskwrench {

/// A grasp to execute: the root link pose in the object frame and the value of EVERY joint
/// (HandModel::joints order, as GraspResult::joints and AutoGrasp::joints hold them).
struct ExecutionGrasp {
  Eigen::Isometry3d wrist = Eigen::Isometry3d::Identity();
  VectorX joints;
};

/// Every knob of one execution. Defaults follow the paper (mu = 1, 100 Hz) and FACTS.md (20 N).
struct ExecutionRequest {
  /// m/s^2, in the object's nominal frame (= the world). Finite.
  Vec3 gravity{0.0, 0.0, -9.80665};
  /// True: the samples contain the object's weight (and inertia), so world gravity on the object
  /// is switched off during the disturbance phase. False: samples without gravity.
  bool disturbances_include_gravity = false;
  double sample_rate = 100.0;    ///< Hz of the disturbance sequence, > 0
  double internal_step = 5e-4;   ///< s, Bullet's fixed step (2 kHz), > 0
  /// Sequential-impulse iterations, >= 1. 100, not fewer: the chain motor -> ratchet limit ->
  /// contact is stiff, and at 60 the unconverged solve let a held mouse creep ~0.1 rad/s
  /// with no load (10 degrees within 1.5 s); 100, 150 and 200 all leave the same ~5 degrees.
  /// More is closer to MuJoCo on the user's meshes (benchmarks/bench_agreement.py, Barrett and
  /// Shadow on generated objects: 1000 raise the agreement on MuJoCo-held grasps from 4 to 13 of
  /// 30) at about 3x the Bullet time; not the default yet, as every recorded number used 100.
  /// Neither holds the Shadow's ratchet: its closing joints reopen up to 63 degrees at 100 and
  /// 12 at 1000 (ClosingState::ratchet_reopening; MuJoCo 0.1), docs/howto/bullet_and_mujoco.md.
  int solver_iterations = 100;
  double friction = 1.0;         ///< Coulomb mu between hand and object (paper: 1), > 0
  double fingertip_force = 20.0; ///< N: sets every joint's torque limit (see the header), > 0
  double closing_speed = 1.0;    ///< rad/s (m/s for prismatic) of the closing motors, > 0
  double preopen = 0.05;         ///< rad the closing joints start more open than the grasp, >= 0
  double close_time = 0.25;      ///< s, >= 0: phase 1 lasts at least this long
  /// s, >= close_time: phase 1 goes on after close_time while a closing joint still moves (more
  /// than 2 % of its free closing speed times 20 ms within the last 20 ms), but not beyond this.
  double max_close_time = 1.0;
  /// False (default): the object is free (dynamic, no gravity, damped) while the fingers close.
  /// True: it is held static during phase 1 and released at phase 2 (the earlier protocol, kept
  /// to measure against; see the header comment for why it dropped grasps that hold).
  bool hold_object_while_closing = false;
  /// Bullet's linear and angular damping of the free object during phase 1 only, in [0, 1]
  /// (the fraction of velocity lost per second: 0.99 leaves 1 % after 1 s, an e-folding time of
  /// 0.22 s): it lets an object that a finger nudged come to rest before it is judged. Measured
  /// on the plug's Table 1 pool (12 grasps x 10 trials): 0, 0.9, 0.99, 0.999 and 1 give 69 to 77
  /// settle drops, against 105 with the object held: the free object matters, not the damping.
  double closing_damping = 0.99;
  /// s, >= 0, default 0 (off); non-backdrivable hands only. After the fingers stall, phase 1
  /// goes on this long with the ratchet released: each closing joint is then a torque-limited
  /// servo still driving closed, so a finger that the closing impact pressed into the object
  /// backs off until the contact pushes with its motor's torque; then the ratchet locks again
  /// where the fingers are. Why: the ratchet keeps the compression the impact left, which
  /// depends on each engine's contact model and solver (benchmarks/bench_squeeze.py: the Barrett's
  /// handle grasp ends closing at 103 N per finger in MuJoCo, 32 N in Bullet, 175 N with 10x
  /// the solver iterations, against a 20 N fingertip force), so the hand's squeeze is not its
  /// motors'. The closing drift is judged after it.
  double equalize_time = 0.0;
  double settle_time = 0.5;      ///< s of phase 2, > 0
  double slip_distance = 0.01;   ///< m: the position threshold (default 10 mm), > 0
  double slip_angle = 0.17453292519943295;  ///< rad: the orientation threshold (10 deg), > 0
  /// m and rad (defaults 10 mm, 15 deg), > 0, inf: not judged. The closing-drift thresholds: a
  /// free object that the closing fingers pushed farther than this from where it started (or
  /// turned more) is no longer held by the planned grasp, and the trial fails with phase
  /// "closing" (the executed grasp is not the planned one). Why 15 deg, not the 10 of the slip
  /// threshold: closing nudges an object as it centres it between the fingers (measured up to
  /// 10 mm on power grasps of the plug), which a real close command also does; a turn beyond
  /// 15 deg changes which faces the fingers hold (the pencil's coverage-best grasp: 1.5 rad).
  double close_slip_distance = 0.01;
  double close_slip_angle = 0.2617993877991494;
  /// kg/m^3 of the object; 0 keeps the PlanningObject's own mass (its density at construction).
  double object_density = 0.0;
  double link_density = 2700.0;  ///< kg/m^3 of the hand links (aluminium), > 0
  double object_margin = 3e-4;   ///< m: Bullet margin of the object hull (grows it by this), >= 0
  /// Bullet only, >= 1: each hand link's capsules, boxes and convex hulls are cut into up to
  /// this many pieces per long axis (a piece about as long as the link is thick; the union is
  /// the link exactly), so that a line or face contact holds at several points: Bullet gives
  /// one point per shape pair and step (contact_pieces.hpp says why). 1 (default): links whole.
  /// Why not cut by default (measured, docs/howto/bullet_and_mujoco.md): 4 brings a flat pad
  /// pinch to the analytic slide (4.94 of 5.0, whole 4.06), but the top-5 grasps of the three
  /// Table 1 tasks (--robust 8, 150 trials) survive settling less often (116 against 125; MuJoCo
  /// 134) and the agreement with MuJoCo on generated meshes does not improve (3/24 against 4/24).
  int link_contact_pieces = 1;
  /// Bullet only, default true (Bullet's own default). Bullet's multibody joint-limit rows, the
  /// ratchet's among them, put the position error of a limit violated by more than 0.04 rad
  /// (btContactSolverInfo::m_splitImpulsePenetrationThreshold) into the split-impulse term,
  /// which its multibody solver never solves: a limit pushed open past 2.3 degrees is no longer
  /// pulled back, only kept from opening faster. Its contact rows ignore split impulse and the
  /// object is the only rigid body, so false changes exactly that: every violated limit is
  /// pulled back. It does not make Bullet hold the ratchet (measured,
  /// docs/howto/bullet_and_mujoco.md): the pulled-back fingers jam against the rigid contacts
  /// (the Shadow's bottle grasp: 3.2 kN against 240 N, and it still reopens 50 degrees), and
  /// settle survival of the top-5 grasps of the three Table 1 tasks (--robust 8) falls from 125
  /// to 78 of 150; the agreement with MuJoCo on generated meshes falls too (Barrett 3 to 0 of
  /// 15 held trials, Shadow 1 of 15 at both).
  bool split_impulse = true;
  /// False (default): the joints are not backdrivable, like the Barrett's worm gears: a finger
  /// squeezes with its torque limit but does not reopen, and the spread is locked. True: every
  /// joint is a symmetric torque-limited servo (it yields once the load exceeds its limit).
  bool backdrivable = false;
  /// Stop at the first threshold crossing (max slip then reads the value at failure).
  bool stop_at_failure = true;

  /// Throws InvalidArgument naming the first bad field ("request.<field>"), what was expected
  /// and what came. execute_grasp and run_trials call it.
  void validate() const;
};

/// A perturbation of one trial: where the object actually sits relative to the planned pose, and
/// how far friction differs.
struct Perturbation {
  Vec3 translation = Vec3::Zero();  ///< m, COM offset, object nominal frame
  Vec3 rotation = Vec3::Zero();     ///< rotation vector (rad) about the COM, nominal frame
  double friction_scale = 1.0;      ///< mu used = request.friction * friction_scale, > 0

  /// Throws InvalidArgument naming the first bad field ("perturbation.<field>").
  void validate() const;
};

/// The outcome of one execution.
struct ExecutionResult {
  bool success = false;
  /// "" on success; "closing" (the fingers pushed the object beyond the closing-drift
  /// thresholds: not the planned grasp), "settle" (lost while held against gravity) or
  /// "disturbance" (protocol::kFailurePhases, in the protocol's order).
  std::string failure;
  /// s since the start of the failing phase at the first threshold crossing; NaN on success.
  double failure_time = 0.0;
  /// Largest slip during the disturbance phase: COM distance (m) and rotation angle (rad)
  /// relative to the reference (the end of the holding phase), palm frame.
  double max_slip_distance = 0.0, max_slip_angle = 0.0;
  /// Drift during the holding phase (m, rad), from the pose at the end of closing.
  double settle_slip_distance = 0.0, settle_slip_angle = 0.0;
  /// Drift of the free object while the fingers closed (m, rad): from where it started (after
  /// any move out of the palm) to where the squeeze left it; 0 with hold_object_while_closing.
  double close_slip_distance = 0.0, close_slip_angle = 0.0;
  double close_duration = 0.0;  ///< s that phase 1 lasted (until the fingers stalled)
  double slip_distance_threshold = 0.0, slip_angle_threshold = 0.0;  ///< m, rad, as used
  /// m, rad, as used (inf: closing drift not judged, as in results recorded before it was).
  double close_slip_distance_threshold = 0.0, close_slip_angle_threshold = 0.0;
  /// (K, 2) slip distance (m) and angle (rad) at the end of each disturbance sample (rows up to
  /// the failure when stop_at_failure).
  MatrixXr slip_trace;
  Perturbation perturbation;  ///< as applied
  double friction = 0.0;      ///< mu as used
  std::uint64_t seed = 0;     ///< the trial's seed (0 for a direct execute_grasp call)
  VectorX torque_limits;      ///< (n_joints,) N m (N for prismatic) per joint; 0 if fixed
  double fingertip_force = 0.0;
  double object_mass = 0.0;   ///< kg, as simulated
  double internal_step = 0.0; ///< s
  double sequence_duration = 0.0;  ///< s of disturbances (K / sample_rate)
};

/// Torque limit of every joint (n_joints,): fingertip_force times the lever of the joint (the
/// header comment gives the rule). Joints outside every finger get 0 lever, hence a limit of
/// fingertip_force * 0.05 m as a floor, so no moving joint is left without a servo.
VectorX joint_torque_limits(const HandModel& hand, double fingertip_force);

/// One run of the protocol (see the header comment). `disturbances`: (K >= 1, 6), N and N m,
/// object frame, about the COM. Deterministic: the same inputs give the same result bit for bit.
/// Throws InvalidArgument naming the argument for: grasp.joints of the wrong size or not finite,
/// a non-finite or non-rigid wrist, an empty or non-finite disturbance sequence, non-positive
/// rates, thresholds, steps or friction, a bad perturbation. `progress` (optional) may cancel
/// (taskwrench::Cancelled).
ExecutionResult execute_grasp(const HandModel& hand, const PlanningObject& object,
                              const ExecutionGrasp& grasp,
                              const Eigen::Ref<const Wrenches>& disturbances,
                              const ExecutionRequest& request = {},
                              const Perturbation& perturbation = {},
                              Progress* progress = nullptr);

/// Seeded trials.
struct TrialRequest {
  int trials = 10;                  ///< per grasp, >= 1
  std::uint64_t seed = 0;
  double pose_jitter = 0.003;       ///< m: translation uniform in a ball of this radius, >= 0
  /// rad (3 deg): rotation angle uniform in [0, this] about a uniform axis, >= 0. The value is
  /// 3 * (pi / 180) as Python's math.radians(3) rounds it, one ulp above the double nearest to
  /// 3 pi / 180: the value every validation ran with while Python passed it in.
  double angle_jitter = 0.05235987755982989;
  double friction_jitter = 0.2;     ///< friction scale uniform in [1 - j, 1 + j], 0 <= j < 1
  int threads = 0;                  ///< 0: one per hardware thread, >= 0

  /// Throws InvalidArgument naming the first bad field ("trials.<field>").
  void validate() const;
};

/// The perturbation of trial `trial` for `seed` (a splitmix64 stream of its own per trial, so
/// the same trial gets the same perturbation for every grasp: common random numbers make grasps
/// comparable) and that trial's seed.
Perturbation trial_perturbation(const TrialRequest& request, int trial, std::uint64_t* trial_seed);

/// The trials of one grasp.
struct TrialsResult {
  std::vector<ExecutionResult> trials;
  double success_rate = 0.0;  ///< successes / trials
  std::uint64_t seed = 0;
};

/// Every grasp x every trial (work over threads, one Bullet world per run; results do not depend
/// on the thread count). `progress->done` counts finished runs (of grasps * trials).
std::vector<TrialsResult> run_trials(const HandModel& hand, const PlanningObject& object,
                                     const std::vector<ExecutionGrasp>& grasps,
                                     const Eigen::Ref<const Wrenches>& disturbances,
                                     const ExecutionRequest& request,
                                     const TrialRequest& trials, Progress* progress = nullptr);

}  // namespace taskwrench
