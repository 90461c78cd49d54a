#include <taskwrench/hand_model.hpp>

// The model's own queries. Loading is in hand_urdf.cpp (the URDF) and hand_sidecar.cpp (the
// planner's sidecar); kinematics in hand_kinematics.cpp.

#include "check.hpp"

namespace taskwrench {

using detail::fail;

int HandModel::link_index(const std::string& name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == name) return static_cast<int>(i);
  return -1;
}

int HandModel::joint_index(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

int HandModel::dof_index(const std::string& name) const {
  const int j = joint_index(name);
  if (j < 0) fail("joint: expected a joint of hand '", this->name, "', got \"", name, "\"");
  if (joints[j].dof < 0)
    fail("joint: expected an actuated joint of hand '", this->name, "', got \"", name, "\" (",
         joints[j].mimic_joint >= 0 ? "a mimic of \"" + joints[joints[j].mimic_joint].name + "\""
                                    : std::string("fixed"),
         ")");
  return joints[j].dof;
}

VectorX HandModel::lower_limits() const {
  VectorX out(n_dofs());
  for (int d = 0; d < n_dofs(); ++d) out[d] = joints[dof_joints[d]].lower;
  return out;
}

VectorX HandModel::upper_limits() const {
  VectorX out(n_dofs());
  for (int d = 0; d < n_dofs(); ++d) out[d] = joints[dof_joints[d]].upper;
  return out;
}

}  // namespace taskwrench
