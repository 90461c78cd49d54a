// Where the thumb may go on an object and which way it may point (paper section 2.6, Fig. 8):
// vertex colours painted on the mesh plus a JSON sidecar mapping each colour to directions.
//
// Sidecar format (JSON; "#rrggbb" colours; directions as object axes or explicit vectors):
//   {
//     "format": "taskwrench.thumb_regions/1",          (optional)
//     "regions": [
//       { "name": "side", "color": "#00ff00", "directions": ["+y", "-y"] },
//       { "name": "top",  "color": "#0000ff", "directions": ["+z", [0.0, 0.6, 0.8]] }
//     ]
//   }
// Vertices whose colour is in no region (for example a grey base coat) are not thumb sites.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <taskwrench/mesh.hpp>
#include <taskwrench/types.hpp>
#include <vector>

namespace taskwrench {

struct ThumbRegion {
  std::string name;                      ///< from the sidecar, or "#rrggbb" when unnamed
  std::array<std::uint8_t, 3> color{};   ///< RGB
  Points directions;                     ///< (k, 3) unit thumb directions, object frame
  std::vector<int> vertices;             ///< indices of the mesh vertices of this colour, sorted
};

struct ThumbRegions {
  std::vector<ThumbRegion> regions;
  /// False when the object has no painted region: then `regions` holds one region "all" with
  /// every vertex and the six axis directions, and `warning` says so.
  bool painted = false;
  std::string warning;  ///< empty when regions were painted and matched
};

/// Reads the sidecar and matches its colours against the mesh's vertex colours (exact RGB).
/// `sidecar_path` empty means no sidecar: every vertex allowed, with a warning. Likewise a sidecar
/// with an empty "regions" list. Throws InvalidArgument naming the sidecar when it does not parse,
/// a colour or direction is malformed, a colour repeats, or a colour matches no vertex (the
/// message names the colour; a mesh without vertex colours matches none).
ThumbRegions load_thumb_regions(const TriangleMesh& mesh, const std::string& sidecar_path);

/// Every vertex allowed, the six axis directions, painted = false, with a warning.
ThumbRegions unconstrained_thumb_regions(const TriangleMesh& mesh);

/// Parses "#rrggbb" (case-insensitive). Throws InvalidArgument naming `name` otherwise.
std::array<std::uint8_t, 3> parse_hex_color(const std::string& text, const std::string& name);

/// Parses "+x", "-x", "x", ... "-z" into a unit axis. Throws InvalidArgument naming `name`.
Vec3 parse_axis(const std::string& text, const std::string& name);

}  // namespace taskwrench
