// Private: our own PLY reader (ASCII, binary little- and big-endian). PLY is the format of every
// bundled object, and assimp's PLY importer aborts, spins or reads out of bounds on malformed
// files, so PLY never reaches assimp: this reader checks every count against the bytes that are
// really there before it allocates, and reports the line (ASCII) or byte offset (binary).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <taskwrench/types.hpp>

namespace taskwrench::detail {

/// What a PLY file holds, before joining identical vertices and dropping unused ones.
struct PlyData {
  std::vector<Vec3> vertices;                           ///< as written (file units)
  std::vector<std::array<std::uint8_t, 3>> colors;      ///< one per vertex, or empty
  std::vector<std::array<int, 3>> triangles;            ///< polygons fan-triangulated
};

/// Parses a whole PLY file held in `bytes`. `path` names the file in messages. Faces of one or
/// two indices (points, lines) are dropped; a face of 0 indices, an index out of range, a count
/// larger than the data, a truncated or over-long body and non-finite coordinates throw
/// InvalidArgument naming the file and the line or byte offset.
PlyData read_ply(std::string_view bytes, const std::string& path);

}  // namespace taskwrench::detail
