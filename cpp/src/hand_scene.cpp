#include "hand_scene.hpp"

namespace taskwrench::detail {

HandScene::HandScene(const HandModel& hand, std::shared_ptr<const CollisionMesh> mesh)
    : hand_(hand), scene_(std::move(mesh)), link_shapes_(hand.links.size()) {
  for (std::size_t l = 0; l < hand.links.size(); ++l)
    for (const LinkCollision& collision : hand.links[l].collisions) {
      const int id = scene_.add_shape(collision.shape);
      shape_link_.push_back(static_cast<int>(l));
      shape_origin_.push_back(collision.origin);
      link_shapes_[l].push_back(id);
    }
}

void HandScene::set_joints(const Eigen::Isometry3d& root, const VectorX& joint_values) {
  const std::vector<Eigen::Isometry3d>& poses =
      link_poses_from_joints(hand_, joint_values, root, kinematics_);
  for (int s = 0; s < num_shapes(); ++s)
    scene_.set_pose(s, poses[static_cast<std::size_t>(shape_link_[s])] *
                           shape_origin_[static_cast<std::size_t>(s)]);
}

}  // namespace taskwrench::detail
