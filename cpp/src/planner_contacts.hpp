// Private: the object-side geometry of the planner: vertex normals (where a thumb site faces) and
// the reduction of a rigid contact patch to its corners.
#pragma once

#include <taskwrench/collision_scene.hpp>
#include <taskwrench/mesh.hpp>

namespace taskwrench::detail {

/// (V, 3) unit outward vertex normals: area-weighted sums of the incident face normals.
Points vertex_normals(const TriangleMesh& mesh);

/// Contacts closer than this (m) merge while reading a patch; small, so that each patch keeps
/// its ends for patch_corners.
constexpr double kPatchMergeRadius = 1e-3;

/// The corners of every rigid contact patch of `in` (exact for the UGWS; see the source).
ShapeContacts patch_corners(const ShapeContacts& in);

}  // namespace taskwrench::detail
