#include <taskwrench/hand_model.hpp>

// Kinematics on an immutable HandModel: joint values from actuated values, forward kinematics
// (into a reusable workspace, or a fresh vector), root poses that place a link, synergies.

#include <utility>
#include <vector>

#include "check.hpp"

namespace taskwrench {

using detail::fail;

namespace {

void require_q(const HandModel& hand, const Eigen::Ref<const VectorX>& q, const char* name) {
  if (q.size() != hand.n_dofs())
    fail(name, ": expected ", hand.n_dofs(), " values (the actuated joints of hand '", hand.name,
         "'), got ", q.size());
  detail::require_finite(q, name);
}

}  // namespace

VectorX joint_positions(const HandModel& hand, const Eigen::Ref<const VectorX>& q) {
  require_q(hand, q, "q");
  VectorX out = VectorX::Zero(static_cast<Eigen::Index>(hand.joints.size()));
  for (std::size_t i = 0; i < hand.joints.size(); ++i) {
    const Joint& j = hand.joints[i];
    if (j.dof >= 0) out[i] = q[j.dof];
  }
  for (std::size_t i = 0; i < hand.joints.size(); ++i) {
    const Joint& j = hand.joints[i];
    if (j.mimic_joint >= 0) out[i] = j.multiplier * out[j.mimic_joint] + j.offset;
  }
  return out;
}

VectorX clamp_to_limits(const HandModel& hand, const Eigen::Ref<const VectorX>& q) {
  require_q(hand, q, "q");
  return q.cwiseMax(hand.lower_limits()).cwiseMin(hand.upper_limits());
}

const std::vector<Eigen::Isometry3d>& link_poses_from_joints(
    const HandModel& hand, const Eigen::Ref<const VectorX>& joint_values,
    const Eigen::Isometry3d& root_pose, KinematicsWorkspace& workspace) {
  if (joint_values.size() != static_cast<Eigen::Index>(hand.joints.size()))
    fail("joint_values: expected ", hand.joints.size(), " values (every joint of hand '", hand.name,
         "'), got ", joint_values.size());
  detail::require_finite(joint_values, "joint_values");
  std::vector<Eigen::Isometry3d>& poses = workspace.link_poses;
  poses.assign(hand.links.size(), Eigen::Isometry3d::Identity());  // no allocation once sized
  poses[hand.root_link] = root_pose;
  // Links are stored parents first, so one forward pass suffices.
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    const int ji = hand.links[l].parent_joint;
    if (ji < 0) continue;
    const Joint& j = hand.joints[ji];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    const double value = joint_values[ji];
    if (j.type == JointType::Revolute || j.type == JointType::Continuous)
      motion.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
    else if (j.type == JointType::Prismatic)
      motion.translation() = value * j.axis;
    poses[l] = poses[j.parent_link] * j.origin * motion;
  }
  return poses;
}

std::vector<Eigen::Isometry3d> link_poses_from_joints(const HandModel& hand,
                                                      const Eigen::Ref<const VectorX>& joint_values,
                                                      const Eigen::Isometry3d& root_pose) {
  KinematicsWorkspace workspace;
  link_poses_from_joints(hand, joint_values, root_pose, workspace);
  return std::move(workspace.link_poses);
}

std::vector<Eigen::Isometry3d> link_poses(const HandModel& hand, const Eigen::Ref<const VectorX>& q,
                                          const Eigen::Isometry3d& root_pose) {
  return link_poses_from_joints(hand, joint_positions(hand, q), root_pose);
}

Eigen::Isometry3d thumb_contact_frame(const HandModel& hand) {
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  const Vec3 x = hand.thumb.contact_normal;
  const Vec3 z = hand.thumb.pointing;
  frame.linear().col(0) = x;
  frame.linear().col(1) = z.cross(x);
  frame.linear().col(2) = z;
  frame.translation() = hand.thumb.contact_point;
  return frame;
}

Eigen::Isometry3d root_pose_for_link(const HandModel& hand, const Eigen::Ref<const VectorX>& q,
                                     int link, const Eigen::Isometry3d& link_world) {
  if (link < 0 || link >= static_cast<int>(hand.links.size()))
    fail("link: expected an index in [0, ", hand.links.size(), "), got ", link);
  const std::vector<Eigen::Isometry3d> poses = link_poses(hand, q);
  return link_world * poses[link].inverse();
}

Eigen::Isometry3d root_pose_for_thumb(const HandModel& hand, const Eigen::Ref<const VectorX>& q,
                                      const Eigen::Isometry3d& thumb_frame_world) {
  if (hand.thumb.tip_link < 0) fail("hand: expected a thumb chain, got none");
  return root_pose_for_link(hand, q, hand.thumb.tip_link,
                            thumb_frame_world * thumb_contact_frame(hand).inverse());
}

VectorX synergy_posture(const HandModel& hand, const Eigen::Ref<const VectorX>& coefficients) {
  if (hand.synergies.basis.rows() == 0)
    fail("hand '", hand.name, "': expected synergies in its sidecar, got none");
  if (coefficients.size() != hand.synergies.basis.rows())
    fail("coefficients: expected ", hand.synergies.basis.rows(), " values (one per synergy), got ",
         coefficients.size());
  detail::require_finite(coefficients, "coefficients");
  const VectorX q = hand.synergies.mean + hand.synergies.basis.transpose() * coefficients;
  return clamp_to_limits(hand, q);
}

}  // namespace taskwrench