// Building a HandModel from a HandDescription (what the URDF parser and the MJCF reader give):
// the sidecar's couplings joined to the model's mimics, mimics resolved to actuated leaders, DOFs
// numbered, mesh hulls reduced to their vertex budget, then the rest of the sidecar.
#include <taskwrench/hand_model.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "check.hpp"
#include "hand_sidecar.hpp"
#include "hull3d.hpp"

namespace taskwrench {

using detail::fail;
using detail::parse_sidecar;
using detail::read_couplings;
using detail::read_sidecar;
using detail::SidecarCoupling;
namespace fs = std::filesystem;
namespace json = detail::json;

namespace {

// A coupling target named by the sidecar or the model, for messages.
struct Leader {
  std::string name;
  double multiplier = 1.0, offset = 0.0;
  std::string from;  // "model" or "sidecar"
};

void check_description(const HandDescription& d, const std::string& label) {
  if (d.links.empty()) fail(label, ": expected at least one link, got none");
  if (!d.mimics.empty() && d.mimics.size() != d.joints.size())
    fail(label, ": expected one mimic entry per joint (", d.joints.size(), "), got ", d.mimics.size());
  std::vector<int> parent_of(d.links.size(), -1);
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    const Joint& joint = d.joints[j];
    const int n = static_cast<int>(d.links.size());
    if (joint.parent_link < 0 || joint.parent_link >= n || joint.child_link <= 0 || joint.child_link >= n)
      fail(label, ": joint \"", joint.name, "\": expected parent and child link indices in [0, ", n,
           "), the child not the root, got ", joint.parent_link, " and ", joint.child_link);
    if (joint.parent_link >= joint.child_link)
      fail(label, ": joint \"", joint.name, "\": expected links listed parents first, got parent ",
           joint.parent_link, " after child ", joint.child_link);
    if (parent_of[joint.child_link] >= 0)
      fail(label, ": link \"", d.links[joint.child_link].name, "\": expected one parent joint, got two");
    parent_of[joint.child_link] = static_cast<int>(j);
    if (!joint.origin.matrix().allFinite() || !joint.axis.allFinite())
      fail(label, ": joint \"", joint.name, "\": expected a finite origin and axis");
    if (joint.type != JointType::Fixed && !(joint.axis.norm() > 1e-12))
      fail(label, ": joint \"", joint.name, "\": expected a non-zero axis, got zero");
    if (std::isnan(joint.lower) || std::isnan(joint.upper) || !(joint.lower <= joint.upper))
      fail(label, ": joint \"", joint.name, "\": expected lower <= upper limit, got ", joint.lower,
           " > ", joint.upper);
  }
  for (std::size_t l = 1; l < d.links.size(); ++l)
    if (parent_of[l] < 0) fail(label, ": link \"", d.links[l].name, "\": expected a parent joint, got none");
  for (const Link& link : d.links)
    for (const LinkCollision& c : link.collisions) {
      const std::string name = label + ": link \"" + link.name + "\": shape";
      check_shape(c.shape, name);
      if (!c.shape.convex())
        fail(name, ": expected a convex shape, got a ", shape_type_name(c.shape.type));
      if (!c.origin.matrix().allFinite())
        fail(name, " origin: expected finite values, got NaN or inf");
    }
}

}  // namespace

HandModel build_hand(const HandDescription& description, const std::string& sidecar_path,
                     const HullOptions& hulls) {
  const bool is_urdf = fs::path(description.source).extension() == ".urdf";
  const std::string label = std::string("hand ") + (is_urdf ? "URDF" : "model") + " '" +
                            description.source + "'";
  if (hulls.max_vertices < 4) fail("hulls.max_vertices: expected an integer >= 4, got ", hulls.max_vertices);
  detail::require_positive(hulls.tolerance, "hulls.tolerance");
  check_description(description, label);
  HandModel hand;
  hand.name = description.name;
  hand.urdf_path = description.source;
  hand.links = description.links;
  hand.joints = description.joints;
  for (Link& link : hand.links) link.parent_joint = -1;
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    Joint& joint = hand.joints[j];
    joint.dof = -1;
    joint.mimic_joint = -1;
    joint.multiplier = 1.0;
    joint.offset = 0.0;
    if (joint.type != JointType::Fixed) joint.axis.normalize();
    if (joint.type == JointType::Fixed) joint.lower = joint.upper = 0.0;
    hand.links[static_cast<std::size_t>(joint.child_link)].parent_joint = static_cast<int>(j);
  }
  for (Link& link : hand.links)
    for (LinkCollision& c : link.collisions)
      if (c.shape.type == ShapeType::ConvexHull && c.shape.points.rows() > hulls.max_vertices) {
        const detail::SimplifiedHull simple =
            detail::simplify_hull(c.shape.points, hulls.max_vertices, hulls.tolerance);
        c.shape.points = simple.points;
        c.hull_deviation = simple.deviation;
      }

  // Couplings: the model's mimics, then the sidecar's couplings on joints that have none.
  std::vector<Leader> leader_of(hand.joints.size());
  for (std::size_t i = 0; i < description.mimics.size(); ++i)
    if (!description.mimics[i].leader.empty())
      leader_of[i] = {description.mimics[i].leader, description.mimics[i].multiplier,
                      description.mimics[i].offset, "model"};
  json::Value doc;
  const bool with_sidecar = !sidecar_path.empty();
  if (with_sidecar) {
    doc = parse_sidecar(sidecar_path);
    for (const SidecarCoupling& c : read_couplings(hand, doc, sidecar_path)) {
      const auto f = static_cast<std::size_t>(c.follower);
      const std::string& leader = hand.joints[static_cast<std::size_t>(c.leader)].name;
      if (leader_of[f].from == "model" && leader_of[f].name != leader)
        fail("hand sidecar '", sidecar_path, "': couplings.", hand.joints[f].name,
             ": expected a joint the model leaves free, got \"", hand.joints[f].name,
             "\", which already mimics \"", leader_of[f].name,
             "\" in the model: remove the coupling or the <mimic> tag");
      leader_of[f] = {leader, c.ratio, c.offset, "sidecar"};
    }
  }
  // Resolve to actuated leaders (a mimic of a mimic composes).
  auto where = [&](const Leader& l) {
    return l.from == "sidecar" ? "hand sidecar '" + sidecar_path + "': couplings" : label;
  };
  for (std::size_t i = 0; i < hand.joints.size(); ++i)
    if (!leader_of[i].name.empty() && hand.joint_index(leader_of[i].name) < 0)
      fail(where(leader_of[i]), ": joint \"", hand.joints[i].name,
           "\": expected its mimic to name a joint of the hand, got unknown joint \"",
           leader_of[i].name, "\" (broken mimic)");
  // A closed linkage written both ways in the model (a parallel gripper whose jaws mimic each
  // other, as some Robotiq 2F-85 URDFs do): a cycle of the model's own mimics whose composed
  // coupling is the identity is one DOF. Its first joint in file order becomes the actuated one.
  // A cycle the sidecar closes, or one that is not the identity, stays a broken mimic.
  for (std::size_t i = 0; i < hand.joints.size(); ++i) {
    if (leader_of[i].from != "model") continue;
    std::vector<std::size_t> cycle{i};
    double multiplier = 1.0, offset = 0.0;
    std::size_t cur = i;
    bool closed = false;
    while (leader_of[cur].from == "model" && cycle.size() <= hand.joints.size()) {
      offset = multiplier * leader_of[cur].offset + offset;
      multiplier *= leader_of[cur].multiplier;
      cur = static_cast<std::size_t>(hand.joint_index(leader_of[cur].name));
      if (cur == i) {
        closed = true;
        break;
      }
      if (std::find(cycle.begin(), cycle.end(), cur) != cycle.end()) break;
      cycle.push_back(cur);
    }
    if (!closed || std::abs(multiplier - 1.0) > 1e-9 || std::abs(offset) > 1e-9) continue;
    if (*std::min_element(cycle.begin(), cycle.end()) != i) continue;
    leader_of[i] = Leader();
  }
  for (std::size_t i = 0; i < hand.joints.size(); ++i) {
    if (leader_of[i].name.empty() || hand.joints[i].type == JointType::Fixed) continue;
    double multiplier = leader_of[i].multiplier, offset = leader_of[i].offset;
    std::set<std::size_t> seen{i};
    std::size_t leader = static_cast<std::size_t>(hand.joint_index(leader_of[i].name));
    while (!leader_of[leader].name.empty()) {
      if (!seen.insert(leader).second)
        fail(where(leader_of[i]), ": joint \"", hand.joints[i].name,
             "\": expected a mimic chain ending at an actuated joint, got a cycle (broken mimic)");
      offset = multiplier * leader_of[leader].offset + offset;
      multiplier *= leader_of[leader].multiplier;
      leader = static_cast<std::size_t>(hand.joint_index(leader_of[leader].name));
    }
    if (hand.joints[leader].type == JointType::Fixed)
      fail(where(leader_of[i]), ": joint \"", hand.joints[i].name, "\": expected to mimic a "
           "moving joint, got fixed joint \"", hand.joints[leader].name, "\" (broken mimic)");
    hand.joints[i].mimic_joint = static_cast<int>(leader);
    hand.joints[i].multiplier = multiplier;
    hand.joints[i].offset = offset;
  }
  for (std::size_t i = 0; i < hand.joints.size(); ++i) {
    Joint& joint = hand.joints[i];
    if (joint.type == JointType::Fixed || joint.mimic_joint >= 0) continue;
    joint.dof = hand.n_dofs();
    hand.dof_joints.push_back(static_cast<int>(i));
  }
  hand.synergies.mean = VectorX::Zero(hand.n_dofs());
  hand.synergies.basis = MatrixXr::Zero(0, hand.n_dofs());
  if (!with_sidecar) return hand;
  hand.sidecar_path = sidecar_path;
  read_sidecar(hand, doc, sidecar_path);
  return hand;
}

}  // namespace taskwrench
