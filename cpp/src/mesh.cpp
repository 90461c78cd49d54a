#include <taskwrench/mesh.hpp>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unordered_map>
#include <array>
#include <cstdint>
#include <cctype>
#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "check.hpp"
#include "ply_reader.hpp"

namespace taskwrench {

LengthUnit parse_length_unit(const std::string& text, const char* name) {
  if (text == "m") return LengthUnit::Metre;
  if (text == "cm") return LengthUnit::Centimetre;
  if (text == "mm") return LengthUnit::Millimetre;
  detail::fail(name, ": expected \"m\", \"cm\" or \"mm\", got \"", text, "\"");
}

double metres_per_unit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::Metre: return 1.0;
    case LengthUnit::Centimetre: return 0.01;
    case LengthUnit::Millimetre: return 0.001;
  }
  return 1.0;
}

TriangleMesh TriangleMesh::make(const Eigen::Ref<const Points>& vertices,
                                const Eigen::Ref<const Triangles>& triangles,
                                const Eigen::Ref<const Colors>& colors, const std::string& source) {
  const std::string where = source.empty() ? std::string() : source + ": ";
  if (vertices.rows() < 3)
    detail::fail(where, "vertices: expected at least 3 rows, got ", vertices.rows());
  if (triangles.rows() < 1)
    detail::fail(where, "triangles: expected at least 1 row, got ", triangles.rows());
  detail::require_finite(vertices, (where + "vertices").c_str());
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (triangles(t, k) < 0 || triangles(t, k) >= vertices.rows())
        detail::fail(where, "triangles: expected indices in [0, ", vertices.rows(), "), got ",
                     triangles(t, k), " at row ", t);
  if (colors.rows() != 0 && colors.rows() != vertices.rows())
    detail::fail(where, "colors: expected 0 or ", vertices.rows(), " rows (one per vertex), got ",
                 colors.rows());
  TriangleMesh mesh;
  mesh.vertices = vertices;
  mesh.triangles = triangles;
  mesh.colors = colors;
  mesh.source = source;
  return mesh;
}

namespace {

std::uint8_t to_byte(float channel) {
  const float clamped = std::clamp(channel, 0.0f, 1.0f);
  return static_cast<std::uint8_t>(std::lround(clamped * 255.0f));
}

// Collects the triangles of every mesh instance under `node`, transforms applied. Meshes instanced
// several times are copied once per instance (that is what the file describes).
void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, bool want_colors,
             std::vector<Vec3>& vertices, std::vector<Eigen::Vector3i>& triangles,
             std::vector<std::array<std::uint8_t, 3>>& colors, bool& any_colors) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int base = static_cast<int>(vertices.size());
    const bool has_colors = mesh->HasVertexColors(0);
    any_colors = any_colors || has_colors;
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = transform * mesh->mVertices[v];
      vertices.emplace_back(p.x, p.y, p.z);
      if (want_colors) {
        if (has_colors) {
          const aiColor4D& c = mesh->mColors[0][v];
          colors.push_back({to_byte(c.r), to_byte(c.g), to_byte(c.b)});
        } else {
          // A part without colours next to a coloured part: white reads as "unpainted".
          colors.push_back({255, 255, 255});
        }
      }
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left after triangulation
      triangles.emplace_back(base + int(face.mIndices[0]), base + int(face.mIndices[1]),
                             base + int(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    collect(scene, node->mChildren[c], transform, want_colors, vertices, triangles, colors,
            any_colors);
}

// The mesh as assimp reads it (every format but PLY). Runs in the import child only.
TriangleMesh load_with_assimp(const std::string& path, LengthUnit unit) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Drop points and lines so only triangle meshes remain.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  // ValidateDataStructure runs before the other steps: a corrupt file (indices out of range) is
  // rejected here instead of crashing a later step.
  if (!scene || !scene->mRootNode)
    detail::fail("mesh file '", path, "': expected a mesh assimp can read, got an error: ",
                 importer.GetErrorString());

  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<std::array<std::uint8_t, 3>> colors;
  bool any_colors = false;
  // First pass learns whether any part has colours, so colourless files carry none.
  bool probe = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) probe = probe || scene->mMeshes[m]->HasVertexColors(0);
  collect(scene, scene->mRootNode, aiMatrix4x4(), probe, vertices, triangles, colors, any_colors);
  if (triangles.empty())
    detail::fail("mesh file '", path, "': expected at least one triangle, got none (",
                 vertices.size(), " vertices)");

  // Drop vertices no triangle uses (assimp keeps them, e.g. from removed lines), so that every
  // vertex is a candidate surface point.
  std::vector<int> remap(vertices.size(), -1);
  int used = 0;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k)
      if (remap[t[k]] < 0) remap[t[k]] = used++;
  const double scale = metres_per_unit(unit);
  TriangleMesh mesh;
  mesh.source = path;
  mesh.vertices.resize(used, 3);
  if (probe) mesh.colors.resize(used, 3);
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    if (remap[v] < 0) continue;
    mesh.vertices.row(remap[v]) = vertices[v].transpose() * scale;
    if (probe)
      for (int k = 0; k < 3; ++k) mesh.colors(remap[v], k) = colors[v][k];
  }
  mesh.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) mesh.triangles(t, k) = remap[triangles[t][k]];
  for (Eigen::Index r = 0; r < mesh.vertices.rows(); ++r)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(mesh.vertices(r, k)))
        detail::fail("mesh file '", path, "': expected finite vertex coordinates, got ",
                     mesh.vertices(r, k), " at vertex ", r);
  return mesh;
}

// A PLY read by our own reader becomes the same mesh assimp's pipeline made of it: identical
// vertices (same position and colour) joined, vertices no triangle uses dropped, metres.
TriangleMesh finish_ply(detail::PlyData&& ply, LengthUnit unit, const std::string& path) {
  if (ply.triangles.empty())
    detail::fail("mesh file '", path, "': expected at least one triangle, got none (",
                 ply.vertices.size(), " vertices)");
  const bool colored = !ply.colors.empty();
  struct Key {
    std::array<double, 3> p;
    std::array<std::uint8_t, 3> c;
    bool operator==(const Key& o) const { return p == o.p && c == o.c; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::size_t h = 1469598103934665603ull;
      for (double x : k.p) {
        std::uint64_t bits;
        std::memcpy(&bits, &x, sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
      }
      return h ^ (std::size_t(k.c[0]) << 16 | std::size_t(k.c[1]) << 8 | k.c[2]);
    }
  };
  auto plus_zero = [](double x) { return x == 0.0 ? 0.0 : x; };  // -0 and +0 are one point
  std::unordered_map<Key, int, KeyHash> index;
  std::vector<int> remap(ply.vertices.size(), -1);
  std::vector<int> first;  // for each output vertex, its first input vertex
  for (const auto& t : ply.triangles)
    for (int k = 0; k < 3; ++k) {
      const int v = t[k];
      if (remap[v] >= 0) continue;
      const Vec3& p = ply.vertices[v];
      Key key{{plus_zero(p.x()), plus_zero(p.y()), plus_zero(p.z())},
              colored ? ply.colors[v] : std::array<std::uint8_t, 3>{0, 0, 0}};
      auto [it, inserted] = index.emplace(key, static_cast<int>(first.size()));
      if (inserted) first.push_back(v);
      remap[v] = it->second;
    }
  const double scale = metres_per_unit(unit);
  TriangleMesh mesh;
  mesh.source = path;
  mesh.vertices.resize(static_cast<Eigen::Index>(first.size()), 3);
  if (colored) mesh.colors.resize(static_cast<Eigen::Index>(first.size()), 3);
  for (std::size_t o = 0; o < first.size(); ++o) {
    const Eigen::Index r = static_cast<Eigen::Index>(o);
    mesh.vertices.row(r) = ply.vertices[first[o]].transpose() * scale;
    if (colored)
      for (int k = 0; k < 3; ++k) mesh.colors(r, k) = ply.colors[first[o]][k];
  }
  mesh.triangles.resize(static_cast<Eigen::Index>(ply.triangles.size()), 3);
  for (std::size_t t = 0; t < ply.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      mesh.triangles(static_cast<Eigen::Index>(t), k) = remap[ply.triangles[t][k]];
  detail::require_finite(mesh.vertices, ("mesh file '" + path + "': vertices in metres").c_str());
  return mesh;
}

// --- the import child ------------------------------------------------------------------------
// assimp aborts, reads out of bounds or spins on some malformed files, so it runs in a forked
// child: a crash there is a signal we report, a hang a time limit we enforce; the caller's
// process (a Jupyter kernel) survives both. The child sends the finished arrays through a pipe.

constexpr double kDefaultImportTimeout = 60.0;
std::atomic<void (*)()> g_interrupt_check{nullptr};

double import_timeout(const MeshLoadOptions& options) {
  if (options.timeout > 0) return options.timeout;
  if (const char* env = std::getenv("TASKWRENCH_MESH_TIMEOUT"); env && *env) {
    char* end = nullptr;
    const double t = std::strtod(env, &end);
    if (end == env || *end != '\0' || !(t > 0) || !std::isfinite(t))
      detail::fail("TASKWRENCH_MESH_TIMEOUT: expected a number of seconds > 0, got \"", env, "\"");
    return t;
  }
  return kDefaultImportTimeout;
}

void write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ::_exit(3);
    p += n;
    size -= static_cast<std::size_t>(n);
  }
}

[[noreturn]] void run_import_child(int fd, const std::string& path, LengthUnit unit) {
  std::signal(SIGINT, SIG_DFL);  // Ctrl-C ends the child with the parent
  char status = 1;
  std::string message;
  TriangleMesh mesh;
  try {
    mesh = load_with_assimp(path, unit);
    status = 0;
  } catch (const std::bad_alloc&) {
    message = "mesh file '" + path + "': expected a mesh that fits in memory, got one whose "
              "import ran out of memory";
  } catch (const std::exception& e) {
    message = e.what();
  } catch (...) {
    message = "mesh file '" + path + "': expected a mesh assimp can read, got an unknown error";
  }
  write_all(fd, &status, 1);
  if (status == 0) {
    const std::uint64_t counts[3] = {std::uint64_t(mesh.vertices.rows()),
                                     std::uint64_t(mesh.triangles.rows()),
                                     std::uint64_t(mesh.colors.rows())};
    write_all(fd, counts, sizeof counts);
    write_all(fd, mesh.vertices.data(), sizeof(double) * 3 * counts[0]);
    write_all(fd, mesh.triangles.data(), sizeof(int) * 3 * counts[1]);
    write_all(fd, mesh.colors.data(), 3 * counts[2]);
  } else {
    write_all(fd, message.data(), message.size());
  }
  ::close(fd);
  ::_exit(0);
}

// Kills and reaps the child however the parent leaves (time limit, Ctrl-C, error).
struct ChildGuard {
  pid_t pid = -1;
  int fd = -1;
  int status = 0;
  bool reaped = false;
  void reap(bool kill_first) {
    if (pid <= 0 || reaped) return;
    if (kill_first) ::kill(pid, SIGKILL);
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    reaped = true;
  }
  ~ChildGuard() {
    if (fd >= 0) ::close(fd);
    reap(true);
  }
};

const char* signal_name(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGABRT: return "SIGABRT";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGKILL: return "SIGKILL";
    default: return "a signal";
  }
}

TriangleMesh import_in_child(const std::string& path, LengthUnit unit,
                             const MeshLoadOptions& options) {
  const double timeout = import_timeout(options);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    detail::fail("mesh file '", path, "': expected to start the import, got pipe(): ",
                 std::strerror(errno));
  ChildGuard child;
  child.pid = ::fork();
  if (child.pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    detail::fail("mesh file '", path, "': expected to start the import child, got fork(): ",
                 std::strerror(e));
  }
  if (child.pid == 0) {
    ::close(fds[0]);
    run_import_child(fds[1], path, unit);
  }
  ::close(fds[1]);
  child.fd = fds[0];

  std::string data;
  const auto start = std::chrono::steady_clock::now();
  std::vector<char> chunk(1 << 16);
  for (;;) {
    // Checked before every wait, so a limit or a cancel already due takes effect at once.
    if (options.cancel && options.cancel->load())
      throw Cancelled("mesh file '" + path + "': import cancelled");
    if (auto check = g_interrupt_check.load()) check();  // may throw (Ctrl-C in Python)
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > timeout)
      detail::fail("mesh file '", path, "': expected the import to finish within ", timeout,
                   " s (the limit; set TASKWRENCH_MESH_TIMEOUT or timeout=), got an importer "
                   "still running: the file is malformed or too large");
    pollfd p{child.fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = ::read(child.fd, chunk.data(), chunk.size());
    if (n > 0) {
      data.append(chunk.data(), static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) break;  // the child closed its end: done or dead
    if (errno != EINTR && errno != EAGAIN) break;
  }
  child.reap(false);
  if (WIFSIGNALED(child.status))
    detail::fail("mesh file '", path, "': expected a file assimp can read, got one that crashed "
                 "the importer (", signal_name(WTERMSIG(child.status)), " in the import child)");
  if (data.empty() || !WIFEXITED(child.status) || WEXITSTATUS(child.status) != 0)
    detail::fail("mesh file '", path, "': expected a file assimp can read, got an import child "
                 "that ended without a result");
  if (data[0] != 0) throw InvalidArgument(data.substr(1));
  std::uint64_t counts[3];
  if (data.size() < 1 + sizeof counts)
    detail::fail("mesh file '", path, "': import child sent a truncated result");
  std::memcpy(counts, data.data() + 1, sizeof counts);
  if (counts[0] > data.size() / 24 || counts[1] > data.size() / 12 || counts[2] > data.size() / 3 ||
      data.size() != 1 + sizeof counts + 24 * counts[0] + 12 * counts[1] + 3 * counts[2])
    detail::fail("mesh file '", path, "': import child sent a truncated result");
  const char* p = data.data() + 1 + sizeof counts;
  TriangleMesh mesh;
  mesh.source = path;
  // An empty Eigen matrix's data() is null, and memcpy from or to null is undefined even for
  // zero bytes (UBSan reports it), so empty blocks are not copied.
  auto copy = [&p](auto& matrix, std::uint64_t rows, std::size_t row_bytes) {
    matrix.resize(static_cast<Eigen::Index>(rows), 3);
    if (rows > 0) std::memcpy(matrix.data(), p, row_bytes * rows);
    p += row_bytes * rows;
  };
  copy(mesh.vertices, counts[0], 24);
  copy(mesh.triangles, counts[1], 12);
  copy(mesh.colors, counts[2], 3);
  return mesh;
}

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

constexpr std::uint64_t kMaxMeshBytes = std::uint64_t(4) << 30;

}  // namespace

void set_mesh_interrupt_check(void (*check)()) { g_interrupt_check = check; }

TriangleMesh load_mesh(const std::string& path, LengthUnit unit) {
  return load_mesh(path, unit, MeshLoadOptions{});
}

TriangleMesh load_mesh(const std::string& path, LengthUnit unit, const MeshLoadOptions& options) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    detail::fail("mesh file '", path, "': expected a readable file, got none at that path");
  // A FIFO or a device would block or never end: only regular files are read.
  if (!S_ISREG(st.st_mode))
    detail::fail("mesh file '", path, "': expected a regular file, got ",
                 S_ISDIR(st.st_mode) ? "a directory" : "a special file");
  if (std::uint64_t(st.st_size) > kMaxMeshBytes)
    detail::fail("mesh file '", path, "': expected at most 4 GiB, got ", st.st_size, " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::fail("mesh file '", path, "': expected a readable file, got one that cannot be opened");
  char magic[5] = {0, 0, 0, 0, 0};
  in.read(magic, 5);
  const std::string_view head(magic, static_cast<std::size_t>(in.gcount()));
  const bool ply = lower_extension(path) == "ply" || head.substr(0, 4) == "ply\n" ||
                   head.substr(0, 5) == "ply\r\n";
  if (!ply) {
    in.close();
    return import_in_child(path, unit, options);
  }
  try {
    std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
    in.clear();
    in.seekg(0);
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    bytes.resize(static_cast<std::size_t>(in.gcount()));
    return finish_ply(detail::read_ply(bytes, path), unit, path);
  } catch (const std::bad_alloc&) {
    detail::fail("mesh file '", path, "': expected a mesh that fits in memory, got one that "
                 "does not (", st.st_size, " bytes)");
  }
}

namespace {

// PLY written by hand: assimp 5.2's binary PLY exporter declares uchar colours but writes
// floats, which makes the file unreadable. Binary is little-endian doubles; ASCII writes each
// coordinate with C's %.*g, so a value reads back as the same double as the text says.
void write_ply(const TriangleMesh& mesh, const std::string& path, const MeshSaveOptions& options) {
  std::ofstream out(path, std::ios::binary);
  if (!out) detail::fail("mesh file '", path, "': expected to write it, got a file that cannot be opened");
  const char* type = options.ascii && options.single_precision ? "float" : "double";
  out << "ply\nformat " << (options.ascii ? "ascii" : "binary_little_endian") << " 1.0\n"
      << "comment written by taskwrench, metres\n";
  for (const std::string& c : options.comments) out << "comment " << c << "\n";
  out << "element vertex " << mesh.vertices.rows() << "\n"
      << "property " << type << " x\nproperty " << type << " y\nproperty " << type << " z\n";
  if (mesh.has_colors()) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "element face " << mesh.triangles.rows() << "\n"
      << "property list uchar int vertex_indices\nend_header\n";
  if (options.ascii) {
    const int digits = options.significant_digits > 0 ? options.significant_digits
                       : options.single_precision      ? 9
                                                       : 17;
    char cell[40];
    for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
      for (int k = 0; k < 3; ++k) {
        std::snprintf(cell, sizeof cell, "%.*g", digits, mesh.vertices(v, k));
        out << (k ? " " : "") << cell;
      }
      if (mesh.has_colors())
        for (int k = 0; k < 3; ++k) out << ' ' << static_cast<int>(mesh.colors(v, k));
      out << '\n';
    }
    for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
      out << "3 " << mesh.triangles(t, 0) << ' ' << mesh.triangles(t, 1) << ' '
          << mesh.triangles(t, 2) << '\n';
  } else {
    static_assert(sizeof(double) == 8 && sizeof(int) == 4, "PLY needs 8-byte double, 4-byte int");
    for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
      for (int k = 0; k < 3; ++k) {
        const double x = mesh.vertices(v, k);
        out.write(reinterpret_cast<const char*>(&x), sizeof x);  // x86 and ARM: little-endian
      }
      if (mesh.has_colors())
        for (int k = 0; k < 3; ++k) out.put(static_cast<char>(mesh.colors(v, k)));
    }
    for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
      out.put(3);
      for (int k = 0; k < 3; ++k) {
        const std::int32_t i = mesh.triangles(t, k);
        out.write(reinterpret_cast<const char*>(&i), sizeof i);
      }
    }
  }
  out.close();
  if (!out) detail::fail("mesh file '", path, "': expected to write it, got a write error");
}

void check_save_options(const MeshSaveOptions& options) {
  if (options.significant_digits < 0 || options.significant_digits > 17)
    detail::fail("significant_digits: expected 0 (exact) to 17, got ", options.significant_digits);
  if (!options.ascii && (options.single_precision || options.significant_digits != 0))
    detail::fail("single_precision, significant_digits: expected them only with ascii, got a "
                 "binary PLY (always exact doubles)");
  for (const std::string& c : options.comments)
    if (c.find_first_of("\r\n") != std::string::npos)
      detail::fail("comments: expected one line each, got a line break in '", c, "'");
}

// A temporary name in the target's folder: renaming it into place is atomic, so a reader never
// sees a half-written mesh and a failed write leaves the previous file as it was.
std::string temporary_beside(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  return dir + "." + name + ".tmp" + std::to_string(::getpid()) + "-" +
         std::to_string(counter.fetch_add(1));
}

void commit_temporary(const std::string& temp, const std::string& path) {
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(temp.c_str());
    detail::fail("mesh file '", path, "': expected to write it, got rename(): ", std::strerror(e));
  }
}

}  // namespace

void save_mesh(const TriangleMesh& mesh, const std::string& path, const MeshSaveOptions& options) {
  const std::string ext = lower_extension(path);
  std::string format;
  check_save_options(options);
  if (ext != "ply" && (options.ascii || !options.comments.empty()))
    detail::fail("mesh file '", path, "': ascii and comments: expected a .ply file, got '.", ext, "'");
  if (ext == "ply") {
    TriangleMesh::make(mesh.vertices, mesh.triangles, mesh.colors, path);  // validates
    const std::string temp = temporary_beside(path);
    try {
      write_ply(mesh, temp, options);
    } catch (...) {
      std::remove(temp.c_str());
      throw;
    }
    commit_temporary(temp, path);
    return;
  }
  else if (ext == "obj") format = "objnomtl";
  else if (ext == "stl") format = "stlb";
  else if (ext == "dae") format = "collada";
  else if (ext == "gltf") format = "gltf2";
  else if (ext == "glb") format = "glb2";
  else
    detail::fail("mesh file '", path,
                 "': expected an extension .ply, .obj, .stl, .dae, .gltf or .glb, got '.", ext, "'");
  TriangleMesh::make(mesh.vertices, mesh.triangles, mesh.colors, path);  // validates

  // aiScene's destructor frees everything it points to, so build it with new[] as assimp expects.
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode();
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh*[1]{new aiMesh()};
  aiMesh* out = scene->mMeshes[0];
  out->mMaterialIndex = 0;
  out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out->mNumVertices = static_cast<unsigned>(mesh.vertices.rows());
  out->mVertices = new aiVector3D[out->mNumVertices];
  for (unsigned v = 0; v < out->mNumVertices; ++v)
    out->mVertices[v] = aiVector3D(static_cast<ai_real>(mesh.vertices(v, 0)),
                                   static_cast<ai_real>(mesh.vertices(v, 1)),
                                   static_cast<ai_real>(mesh.vertices(v, 2)));
  if (mesh.has_colors()) {
    out->mColors[0] = new aiColor4D[out->mNumVertices];
    for (unsigned v = 0; v < out->mNumVertices; ++v)
      out->mColors[0][v] = aiColor4D(mesh.colors(v, 0) / 255.0f, mesh.colors(v, 1) / 255.0f,
                                     mesh.colors(v, 2) / 255.0f, 1.0f);
  }
  out->mNumFaces = static_cast<unsigned>(mesh.triangles.rows());
  out->mFaces = new aiFace[out->mNumFaces];
  for (unsigned f = 0; f < out->mNumFaces; ++f) {
    out->mFaces[f].mNumIndices = 3;
    out->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) out->mFaces[f].mIndices[k] = static_cast<unsigned>(mesh.triangles(f, k));
  }
  Assimp::Exporter exporter;
  // glTF writes its buffers next to the .gltf under names derived from the path it is given, so
  // only the single-file formats go through a temporary name.
  const bool single_file = ext != "gltf";
  const std::string target = single_file ? temporary_beside(path) : path;
  if (exporter.Export(scene.get(), format, target) != aiReturn_SUCCESS) {
    if (single_file) std::remove(target.c_str());
    detail::fail("mesh file '", path, "': expected to write it, got an error: ",
                 exporter.GetErrorString());
  }
  if (single_file) commit_temporary(target, path);
}

}  // namespace taskwrench
