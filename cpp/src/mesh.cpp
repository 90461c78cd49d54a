#include <taskwrench/mesh.hpp>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <algorithm>
#include <array>
#include <cstdint>
#include <cctype>
#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "check.hpp"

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

bool file_exists(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return static_cast<bool>(in);
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, LengthUnit unit) {
  if (!file_exists(path))
    detail::fail("mesh file '", path, "': expected a readable file, got none at that path");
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

namespace {

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// Binary little-endian PLY written by hand: assimp 5.2's binary PLY exporter declares uchar
// colours but writes floats, which makes the file unreadable.
void write_ply(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) detail::fail("mesh file '", path, "': expected to write it, got a file that cannot be opened");
  out << "ply\nformat binary_little_endian 1.0\ncomment written by taskwrench, metres\n"
      << "element vertex " << mesh.vertices.rows() << "\n"
      << "property double x\nproperty double y\nproperty double z\n";
  if (mesh.has_colors()) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "element face " << mesh.triangles.rows() << "\n"
      << "property list uchar int vertex_indices\nend_header\n";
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
  if (!out) detail::fail("mesh file '", path, "': expected to write it, got a write error");
}

}  // namespace

void save_mesh(const TriangleMesh& mesh, const std::string& path) {
  const std::string ext = lower_extension(path);
  std::string format;
  if (ext == "ply") {
    TriangleMesh::make(mesh.vertices, mesh.triangles, mesh.colors, path);  // validates
    write_ply(mesh, path);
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
  if (exporter.Export(scene.get(), format, path) != aiReturn_SUCCESS)
    detail::fail("mesh file '", path, "': expected to write it, got an error: ",
                 exporter.GetErrorString());
}

}  // namespace taskwrench
