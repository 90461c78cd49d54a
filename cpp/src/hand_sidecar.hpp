// Private: the hand sidecar (thumb chain, fingers, grasp types, synergies, clutch) read into a
// HandModel whose links and joints come from its URDF.
#pragma once

#include <string>
#include <taskwrench/hand_model.hpp>
#include <vector>

#include "json.hpp"

namespace taskwrench::detail {

/// The sidecar's JSON. Throws InvalidArgument naming the file when it is missing (with the
/// command that drafts one) or is not JSON.
json::Value parse_sidecar(const std::string& path);

/// One sidecar coupling: joints[follower] = ratio * joints[leader] + offset.
struct SidecarCoupling {
  int follower = -1;
  int leader = -1;
  double ratio = 1.0;
  double offset = 0.0;
};

/// The sidecar's "couplings", checked against the hand's joints (names, numbers, no fixed or
/// self coupling); read before the DOFs are numbered. Throws InvalidArgument naming the member.
std::vector<SidecarCoupling> read_couplings(const HandModel& hand, const json::Value& doc,
                                            const std::string& path);

/// Fills the sidecar's parts of `hand` (DOFs numbered) from the parsed sidecar at `path`.
/// Throws InvalidArgument naming the file and the member on any unknown name or bad member.
void read_sidecar(HandModel& hand, const json::Value& doc, const std::string& path);

}  // namespace taskwrench::detail
