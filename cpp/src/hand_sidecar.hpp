// Private: the hand sidecar (thumb chain, fingers, grasp types, synergies, clutch) read into a
// HandModel whose links and joints come from its URDF.
#pragma once

#include <string>
#include <taskwrench/hand_model.hpp>

namespace taskwrench::detail {

/// Fills the sidecar's parts of `hand` from the JSON file at `path`. Throws InvalidArgument
/// naming the file and the member on a missing file, bad JSON or any unknown name.
void read_sidecar(HandModel& hand, const std::string& path);

}  // namespace taskwrench::detail
