// The coverage protocol: what a force-limited hand holding the PLANNED grasp resists, wrench by
// wrench, measured in simulation against the prediction of the planner's gauge (issue 23).
//
// Why a protocol of its own. Table 1's protocol (execution.hpp) replays a recorded disturbance
// sequence at its real scale on a non-backdrivable hand: the ratchet's holding force is
// unbounded once closed and the real scale is small next to the squeeze, so success measures
// geometry and friction, not the contact-force budget that Q(k) is about. Here:
// - The hand is force-limited: backdrivable (every joint a symmetric torque-limited servo) with
//   every closing joint capped at its torque limit from fingertip_force (joint_torque_limits).
// - The executed grasp is the planned grasp: the fingers close on the object HELD static at its
//   planned pose (hold_object_while_closing), then it is released into the torque-limited
//   squeeze and settles (settle_time) under the task's gravity policy (weight on unless the
//   wrenches contain it). Its drift from the planned pose, over the release and the settling, is
//   judged against the closing thresholds (request.close_slip_distance / close_slip_angle):
//   beyond either, or with fewer than two hand links pressing on it after the settling (an
//   object the fingers do not touch stays where it was planned when no weight acts), the grasp
//   is "not executed as planned", recorded, and no wrench is applied.
// - Else the settled state is saved (ExecutionBackend::save_state). For each wrench w_i (object
//   frame, about the COM, N and N m), from that snapshot: s x w_i is applied, ramped linearly
//   over ramp_time then held hold_time; the object holds when it stays within slip_distance and
//   slip_angle of the snapshot pose throughout. The breaking scale s_i* is the largest s found to
//   hold: bracket by doubling up from initial_scale (or halving down from it) to max_scale
//   (min_scale), then `halvings` bisections of the bracket [lo, hi]. Each hold starts from the
//   same snapshot, so the hand closes once per grasp.
#pragma once

#include <Eigen/Core>
#include <string>
#include <taskwrench/batch.hpp>
#include <taskwrench/execution.hpp>
#include <taskwrench/execution_protocol.hpp>
#include <taskwrench/hand_model.hpp>
#include <taskwrench/types.hpp>
#include <vector>

namespace taskwrench {

/// The coverage protocol's own knobs (the execution's are ExecutionRequest's).
struct CoverageRequest {
  double ramp_time = 0.1;      ///< s, > 0: s x w ramps linearly from 0 over this
  double hold_time = 0.3;      ///< s, > 0: then is held this long
  int halvings = 6;            ///< >= 1: bisections of the bracket
  double initial_scale = 1.0;  ///< > 0: the first scale tried
  /// > initial_scale: the bracket doubles up to this at most; a wrench held at it is censored
  /// (bracket [max_scale, inf]).
  double max_scale = 1024.0;
  /// In (0, initial_scale]: the bracket halves down to this at most; a wrench that breaks even at
  /// it gets the bracket [0, its last scale] before the bisections.
  double min_scale = 1.0 / 1024.0;

  /// Throws InvalidArgument naming the first bad field ("coverage.<field>").
  void validate() const;
};

/// The outcome of the coverage protocol on one grasp.
struct CoverageResult {
  /// The object stayed within the closing thresholds of its planned pose through the release and
  /// the settling, with at least two links pressing; false: no wrench was applied (NaN scales).
  bool executed_as_planned = false;
  /// m, rad: the largest drift from the planned pose during the release and the settling.
  double close_slip_distance = 0.0, close_slip_angle = 0.0;
  double close_duration = 0.0;  ///< s: the closing phase (until the fingers stalled)
  /// (N,) s_i*: the largest scale held (the bracket's lower end); NaN when not executed.
  VectorX breaking_scales;
  /// (N, 2) [lo, hi] per wrench: lo held, hi broke (inf: held at max_scale; lo 0: broke even at
  /// min_scale); NaN when not executed.
  MatrixXr brackets;
  Eigen::VectorXi holds;        ///< (N,) holds run per wrench (0 when not executed)
  /// The hand links pressing on the object in the settled snapshot (force > the diagnosis floor).
  std::vector<LinkContact> pressing_links;
  VectorX torque_limits;        ///< (n_joints,) N m (N prismatic), as used
  double fingertip_force = 0.0; ///< N
  double friction = 0.0;        ///< mu as used
  double object_mass = 0.0;     ///< kg
  double internal_step = 0.0;   ///< s
};

/// The execution request the coverage protocol runs with: `request` with backdrivable and
/// hold_object_while_closing set (the setup must be made from it).
ExecutionRequest coverage_execution_request(const ExecutionRequest& request);

/// The coverage protocol on a backend built from `setup` (made by execution_setup from
/// coverage_execution_request(...)). `wrenches`: (N >= 1, 6) N and N m, object frame, about the
/// COM. Throws InvalidArgument for bad inputs, a request that is not coverage_execution_request's
/// (not backdrivable or not closing held), or a hand without a torque-limited closing joint.
/// `progress->done` counts finished wrenches; progress may cancel (taskwrench::Cancelled).
CoverageResult run_coverage(ExecutionBackend& backend, const HandModel& hand,
                            const ExecutionSetup& setup, const Eigen::Ref<const Wrenches>& wrenches,
                            const ExecutionRequest& request, const CoverageRequest& coverage,
                            Progress* progress = nullptr);

/// The coverage protocol in Bullet (one world per call; `request` is passed through
/// coverage_execution_request; no perturbation: the planned pose). Deterministic.
CoverageResult measure_coverage(const HandModel& hand, const PlanningObject& object,
                                const ExecutionGrasp& grasp,
                                const Eigen::Ref<const Wrenches>& wrenches,
                                const ExecutionRequest& request = {},
                                const CoverageRequest& coverage = {}, Progress* progress = nullptr);

}  // namespace taskwrench
