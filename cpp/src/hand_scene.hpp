// Private: a hand's collision shapes in one Bullet scene, posed by forward kinematics.
#pragma once

#include <taskwrench/collision_scene.hpp>
#include <taskwrench/hand_model.hpp>
#include <vector>

namespace taskwrench::detail {

/// Every collision shape of every hand link as a scene shape. Not thread-safe (one per worker).
class HandScene {
 public:
  HandScene(const HandModel& hand, std::shared_ptr<const CollisionMesh> mesh);

  /// Poses every shape for the root pose and the values of EVERY joint.
  void set_joints(const Eigen::Isometry3d& root, const VectorX& joint_values);

  CollisionScene& scene() { return scene_; }
  const CollisionScene& scene() const { return scene_; }
  int num_shapes() const { return static_cast<int>(shape_link_.size()); }
  int link_of_shape(int shape) const { return shape_link_[static_cast<std::size_t>(shape)]; }
  const std::vector<int>& shapes_of_link(int link) const {
    return link_shapes_[static_cast<std::size_t>(link)];
  }

 private:
  const HandModel& hand_;
  KinematicsWorkspace kinematics_;  // set_joints runs in the closing loop: no allocation per call
  CollisionScene scene_;
  std::vector<int> shape_link_;
  std::vector<Eigen::Isometry3d> shape_origin_;
  std::vector<std::vector<int>> link_shapes_;
};

}  // namespace taskwrench::detail
