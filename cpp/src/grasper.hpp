// Private: finger closing. A Grasper places the hand for a candidate, closes every finger but the
// thumb by conservative advancement (with the Barrett clutch) and reads the contacts.
#pragma once

#include <set>
#include <utility>
#include <vector>

#include <taskwrench/grasp_planner.hpp>

#include "hand_scene.hpp"

namespace taskwrench::detail {

// Hand facts the auto-grasp needs, derived once per hand.
struct HandFacts {
  int thumb_finger = -1;                 // index into hand.fingers, -1 if the thumb is none
  std::set<int> thumb_links;             // links of the thumb chain
  std::set<int> fingertip_links;         // last link with collision shapes of each finger
  const GraspType* grasp_type = nullptr;
};

HandFacts hand_facts(const HandModel& hand, const PlanRequest& request);

/// PlanRequest::validate(), then the preshapes' width against `hand`: throws InvalidArgument
/// naming the first bad field.
void check_request(const HandModel& hand, const PlanRequest& r);

// The per-worker engine: a scene of the hand on the shared object mesh.
class Grasper {
 public:
  Grasper(const HandModel& hand, const PlanningObject& object, const PlanRequest& request,
          const HandFacts& facts, const std::vector<VectorX>& preshapes);

  AutoGrasp run(const GraspCandidate& c);
  /// The candidate re-closed with the object moved by `motion` (object frame: x -> motion * x),
  /// computed as the hand moved by its inverse. The hand then approaches along its thumb pad's
  /// axis until the pad meets the surface (the guarded move that places the nominal thumb on
  /// its site), and closes as run() does. The thumb missing the object: ThumbNoContact.
  AutoGrasp run_moved(const GraspCandidate& c, const Eigen::Isometry3d& motion);

 private:
  template <typename Path, typename Wrist>
  std::pair<double, int> advance(const Path& path, const Wrist& wrist_of, double t_max,
                                 const std::vector<int>& shapes, double reach, double spin);
  double reach_from(int joint, const std::vector<int>& shapes, const Eigen::Isometry3d& wrist,
                    const VectorX& joints);
  std::vector<int> shapes_of(const std::vector<int>& links);
  void close_finger(const Finger& finger, AutoGrasp& g);
  // The thumb pad's frame of a candidate (false: BadPlacement).
  bool thumb_target(const GraspCandidate& c, Eigen::Isometry3d& target) const;
  // Places the hand with its thumb pad at `target` and closes it (run's body).
  AutoGrasp close_at(const GraspCandidate& c, const Eigen::Isometry3d& target);

  const HandModel& hand_;
  const PlanningObject& object_;
  const PlanRequest& request_;
  const HandFacts& facts_;
  const std::vector<VectorX>& preshapes_;
  HandScene scene_;
  Eigen::Isometry3d target_ = Eigen::Isometry3d::Identity();  // the thumb pad's frame (run)
  KinematicsWorkspace kinematics_;  // reach_from's forward kinematics, reused per finger
  // Per-worker caches, fixed for the hand and object: each scene shape's bounding radius about
  // its frame origin (the lever-arm bound of conservative advancement, and with the object's
  // bounding sphere a cheap lower bound on its distance), each finger's shapes, and the
  // per-shape lower bounds that let one advancement step skip the shapes that cannot be nearest.
  std::vector<double> extent_;
  std::vector<std::vector<int>> finger_shapes_;
  Vec3 object_centre_ = Vec3::Zero();
  double object_radius_ = 0.0;
  std::vector<double> bound_;    // per shape: a lower bound on its distance at bound_t_
  std::vector<double> bound_t_;  // per shape: the path parameter where bound_ was measured
};

}  // namespace taskwrench::detail
