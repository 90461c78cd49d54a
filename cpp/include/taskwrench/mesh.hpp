// Triangle meshes of objects and hand links, loaded from files through assimp (kept out of this
// header: only Eigen types cross the boundary).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>
#include <taskwrench/types.hpp>

namespace taskwrench {

/// (T, 3) vertex indices of triangles, row-major like Points.
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// (V, 3) 8-bit RGB vertex colours; 0 rows when the file has none.
using Colors = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// The length unit a mesh file is written in; loading converts to metres.
enum class LengthUnit { Metre, Centimetre, Millimetre };

/// Parses "m", "cm" or "mm". Throws InvalidArgument naming `name` otherwise.
LengthUnit parse_length_unit(const std::string& text, const char* name = "unit");
/// Metres per unit (1, 0.01, 0.001).
double metres_per_unit(LengthUnit unit);

/// One triangle mesh in metres. Vertex colours, when present, have one row per vertex.
struct TriangleMesh {
  Points vertices;      ///< (V, 3) metres
  Triangles triangles;  ///< (T, 3) indices into vertices; counter-clockwise seen from outside
  Colors colors;        ///< (V, 3) or (0, 3)
  std::string source;   ///< the file it came from ("" if built in memory); used in messages

  bool has_colors() const { return colors.rows() > 0; }

  /// Validates and builds a mesh: finite vertices, indices in range, at least one triangle,
  /// colours with 0 or V rows. Throws InvalidArgument naming the offending argument.
  static TriangleMesh make(const Eigen::Ref<const Points>& vertices,
                           const Eigen::Ref<const Triangles>& triangles,
                           const Eigen::Ref<const Colors>& colors = Colors(0, 3),
                           const std::string& source = "");
};

/// How load_mesh runs the importer of the formats other than PLY.
struct MeshLoadOptions {
  /// Seconds the import may take before it is abandoned with InvalidArgument; <= 0: the value of
  /// the environment variable TASKWRENCH_MESH_TIMEOUT, else 60.
  double timeout = 0.0;
  /// When set (from another thread) the import is abandoned with Cancelled.
  const std::atomic<bool>* cancel = nullptr;
};

/// Loads every triangle of a PLY, OBJ, STL, DAE (Collada), glTF/GLB (or any format assimp reads)
/// into one mesh, node transforms applied, scaled from `unit` to metres. Identical vertices are
/// joined (STL repeats them per triangle); polygons are triangulated; points and lines are
/// dropped; per-vertex colours are kept when the file has them (the first colour set).
/// Collada's up-axis rotation is NOT applied: coordinates stay as written, the robotics custom
/// (URDF meshes are authored z-up in their link frame).
/// Throws InvalidArgument naming the file when it is missing, does not parse, or holds no
/// triangle.
///
/// No file can take the process down: PLY (every bundled object) is read by our own bounded
/// reader (counts checked against the bytes present, line or byte offset in every message;
/// polygons fan-triangulated, identical position + colour joined); every other format is read
/// by assimp in a forked child process, so an importer crash becomes InvalidArgument naming the
/// signal, and an import running past options.timeout is killed and reported.
TriangleMesh load_mesh(const std::string& path, LengthUnit unit = LengthUnit::Metre);
TriangleMesh load_mesh(const std::string& path, LengthUnit unit, const MeshLoadOptions& options);

/// A function load_mesh calls every 50 ms while it waits for the import child; it may throw to
/// abandon the import (the Python bindings raise KeyboardInterrupt there). nullptr: none.
void set_mesh_interrupt_check(void (*check)());

/// How save_mesh writes a PLY file (the other formats take only the defaults).
struct MeshSaveOptions {
  /// Binary little-endian doubles (the default: exact), or ASCII text (readable, diffable).
  bool ascii = false;
  /// ASCII only: coordinates declared `float` (read back as float32) instead of `double`.
  bool single_precision = false;
  /// ASCII only: significant digits per coordinate (C's %.*g); 0 means enough to read back
  /// the declared type exactly (17 for double, 9 for float). At most 17.
  int significant_digits = 0;
  /// Extra `comment` lines for the header, after the one saying the units (each one line).
  std::vector<std::string> comments;
};

/// Writes a mesh; the format follows the extension: .ply (our own writer, with colours: binary
/// doubles by default, or ASCII, see MeshSaveOptions), and through assimp .obj, .stl, .dae,
/// .gltf, .glb (geometry only). Coordinates are written in metres. The file is written under a
/// temporary name in the same folder and renamed into place (except .gltf, whose buffers are
/// named after it). Throws InvalidArgument naming the file on an unknown extension or a write
/// failure, or naming the option on a bad option.
void save_mesh(const TriangleMesh& mesh, const std::string& path,
               const MeshSaveOptions& options = {});

}  // namespace taskwrench
