// Meshes, mass properties and thumb regions, against formulas and hand-written files.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <taskwrench/mass_properties.hpp>
#include <taskwrench/mesh.hpp>
#include <taskwrench/thumb_regions.hpp>

#include "model_support.hpp"

namespace taskwrench {
namespace {

using model_testing::assets_dir;
using model_testing::box_mesh;
using model_testing::expect_invalid;
using model_testing::kExact;
using model_testing::kFloatFile;
using model_testing::TempDir;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Eigen::Matrix3d box_inertia(double m, const Vec3& s) {
  return (m / 12.0 * Vec3(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                          s.x() * s.x() + s.y() * s.y()))
      .asDiagonal();
}

// ---------------------------------------------------------------------------------------------
// mass properties of analytic solids

TEST(ModelMassProperties, BoxMatchesFormulas) {
  const Vec3 size(0.1, 0.2, 0.3), centre(0.5, -0.25, 1.0);
  const double density = 2700.0;
  const MassProperties mp = mass_properties(box_mesh(size, centre), density);
  const double volume = 0.1 * 0.2 * 0.3, mass = density * volume;
  EXPECT_TRUE(mp.watertight);
  EXPECT_FALSE(mp.inward_facing);
  EXPECT_EQ(mp.source, MassSource::ClosedMesh);
  EXPECT_TRUE(mp.warning.empty()) << mp.warning;
  EXPECT_NEAR(mp.volume, volume, kExact);
  EXPECT_NEAR(mp.mass, mass, 1e-9);
  EXPECT_LT((mp.center_of_mass - centre).norm(), kExact);
  EXPECT_LT((mp.inertia - box_inertia(mass, size)).norm(), 1e-9 * box_inertia(mass, size).norm());
  // Largest COM-to-surface distance of a box: half its diagonal.
  EXPECT_NEAR(mp.max_radius, 0.5 * size.norm(), kExact);
}

TEST(ModelMassProperties, RotatedBoxInertiaTransformsAsATensor) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Matrix3d r = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  const Vec3 size(0.04, 0.07, 0.11), shift(0.3, 0.1, -0.2);
  TriangleMesh mesh = box_mesh(size);
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
    mesh.vertices.row(v) = (r * mesh.vertices.row(v).transpose() + shift).transpose();
  const MassProperties mp = mass_properties(mesh, 1000.0);
  const double mass = 1000.0 * size.prod();
  const Eigen::Matrix3d expected = r * box_inertia(mass, size) * r.transpose();
  EXPECT_LT((mp.center_of_mass - shift).norm(), 1e-12);
  EXPECT_LT((mp.inertia - expected).norm(), 1e-9 * expected.norm());
}

TEST(ModelMassProperties, RegularPrismIsExactAndApproachesTheCylinder) {
  const int n = 512;
  const double r = 0.02, length = 0.15, density = 800.0;
  const MassProperties mp = mass_properties(model_testing::prism_mesh(n, r, length), density);
  // Regular n-gon, circumradius r: area (n/2) r^2 sin(2 pi/n); polar moment
  // J = A r^2 (1 + 2 cos^2(pi/n)) / 6; about a diameter, J / 2.
  const double area = 0.5 * n * r * r * std::sin(2 * M_PI / n);
  const double mass = density * area * length;
  const double c2 = std::pow(std::cos(M_PI / n), 2);
  const double izz = mass * r * r * (1 + 2 * c2) / 6.0;
  const double ixx = mass * (r * r * (1 + 2 * c2) / 12.0 + length * length / 12.0);
  EXPECT_NEAR(mp.volume, area * length, 1e-15);
  EXPECT_NEAR(mp.inertia(2, 2), izz, 1e-12 * izz);
  EXPECT_NEAR(mp.inertia(0, 0), ixx, 1e-12 * ixx);
  EXPECT_NEAR(mp.inertia(1, 1), ixx, 1e-12 * ixx);
  EXPECT_NEAR(mp.inertia(0, 1), 0.0, 1e-12 * ixx);
  // And the cylinder formulas, to the polygon's relative area deficit (about 2.5e-5 here).
  const double m_cyl = density * M_PI * r * r * length;
  EXPECT_NEAR(mp.mass, m_cyl, 1e-4 * m_cyl);
  EXPECT_NEAR(mp.inertia(2, 2), 0.5 * m_cyl * r * r, 1e-4 * 0.5 * m_cyl * r * r);
  EXPECT_NEAR(mp.inertia(0, 0), m_cyl * (3 * r * r + length * length) / 12.0,
              1e-4 * m_cyl * (3 * r * r + length * length) / 12.0);
  EXPECT_NEAR(mp.max_radius, std::hypot(r, length / 2), kExact);
}

TEST(ModelMassProperties, FineSphereApproachesTheFormulas) {
  const double r = 0.05;
  const MassProperties mp = mass_properties(model_testing::sphere_mesh(128, 256, r), 1000.0);
  const double volume = 4.0 / 3.0 * M_PI * r * r * r;
  const double inertia = 0.4 * 1000.0 * volume * r * r;
  EXPECT_TRUE(mp.watertight);
  // An inscribed polyhedron with 128 x 256 cells misses about 4e-4 of the volume.
  EXPECT_NEAR(mp.volume, volume, 1e-3 * volume);
  EXPECT_LT(mp.volume, volume);
  EXPECT_LT(mp.center_of_mass.norm(), 1e-12);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mp.inertia(k, k), inertia, 2e-3 * inertia);
  EXPECT_NEAR(mp.max_radius, r, 1e-15);
}

TEST(ModelMassProperties, InwardWoundClosedMeshIsReversed) {
  TriangleMesh mesh = box_mesh(Vec3(1, 2, 3));
  mesh.triangles.col(1).swap(mesh.triangles.col(2));
  const MassProperties mp = mass_properties(mesh, 1.0);
  EXPECT_TRUE(mp.watertight);
  EXPECT_TRUE(mp.inward_facing);
  EXPECT_FALSE(mp.warning.empty());
  EXPECT_NEAR(mp.volume, 6.0, 1e-12);
  EXPECT_LT((mp.inertia - box_inertia(6.0, Vec3(1, 2, 3))).norm(), 1e-12);
}

TEST(ModelMassProperties, OpenMeshFallsBackToTheConvexHull) {
  // A box with one face missing: not watertight; the hull of its vertices is the whole box.
  TriangleMesh open = box_mesh(Vec3(0.1, 0.2, 0.3), Vec3(1, 0, 0));
  open.triangles.conservativeResize(10, 3);  // drop the +x face
  EXPECT_FALSE(is_watertight(open));
  const MassProperties mp = mass_properties(open, 1000.0);
  EXPECT_FALSE(mp.watertight);
  EXPECT_EQ(mp.source, MassSource::ConvexHull);
  EXPECT_NE(mp.warning.find("not watertight"), std::string::npos) << mp.warning;
  EXPECT_NE(mp.warning.find("convex hull"), std::string::npos) << mp.warning;
  EXPECT_NEAR(mp.volume, 0.006, 1e-15);
  EXPECT_LT((mp.center_of_mass - Vec3(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((mp.inertia - box_inertia(6.0, Vec3(0.1, 0.2, 0.3))).norm(), 1e-12);
}

TEST(ModelMassProperties, InconsistentWindingIsNotWatertight) {
  TriangleMesh mesh = box_mesh(Vec3(1, 1, 1));
  mesh.triangles.row(0) = Eigen::RowVector3i(mesh.triangles(0, 0), mesh.triangles(0, 2), mesh.triangles(0, 1));
  EXPECT_FALSE(is_watertight(mesh));
  EXPECT_EQ(mass_properties(mesh, 1.0).source, MassSource::ConvexHull);
}

TEST(ModelMassProperties, FlatMeshHasNoVolumeAndASurfaceCentroid) {
  Points v(4, 3);
  v << 0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0;
  Triangles t(2, 3);
  t << 0, 1, 2, 0, 2, 3;
  const MassProperties mp = mass_properties(TriangleMesh::make(v, t), 1000.0);
  EXPECT_EQ(mp.source, MassSource::Surface);
  EXPECT_EQ(mp.volume, 0.0);
  EXPECT_EQ(mp.mass, 0.0);
  EXPECT_LT((mp.center_of_mass - Vec3(1, 0.5, 0)).norm(), 1e-15);
  EXPECT_NEAR(mp.max_radius, std::hypot(1.0, 0.5), 1e-15);
  EXPECT_NE(mp.warning.find("flat"), std::string::npos);
}

TEST(ModelMassProperties, RejectsBadDensityAndBadMeshes) {
  expect_invalid([] { mass_properties(box_mesh(Vec3(1, 1, 1)), 0.0); }, {"density", "> 0"});
  expect_invalid([] { mass_properties(box_mesh(Vec3(1, 1, 1)), std::nan("")); }, {"density"});
  Points v(3, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Triangles t(1, 3);
  t << 0, 1, 3;
  expect_invalid([&] { TriangleMesh::make(v, t, Colors(0, 3), "bad.ply"); },
                 {"bad.ply", "triangles", "[0, 3)", "got 3"});
  v(1, 1) = std::nan("");
  t(0, 2) = 2;
  expect_invalid([&] { TriangleMesh::make(v, t); }, {"vertices", "finite"});
}

// ---------------------------------------------------------------------------------------------
// loading files

// A 100 x 200 x 300 mm box as ASCII PLY, written by hand (not by our writer), with one colour
// per vertex: red on the -z face, green on +z.
std::string box_ply_mm() {
  std::string text =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  const TriangleMesh box = box_mesh(Vec3(100, 200, 300));
  for (int v = 0; v < 8; ++v) {
    text += std::to_string(box.vertices(v, 0)) + " " + std::to_string(box.vertices(v, 1)) + " " +
            std::to_string(box.vertices(v, 2));
    text += box.vertices(v, 2) < 0 ? " 255 0 0\n" : " 0 255 0\n";
  }
  for (int f = 0; f < 12; ++f)
    text += "3 " + std::to_string(box.triangles(f, 0)) + " " + std::to_string(box.triangles(f, 1)) +
            " " + std::to_string(box.triangles(f, 2)) + "\n";
  return text;
}

TEST(ModelMesh, HandWrittenPlyInMillimetresWithColours) {
  TempDir dir;
  const std::string path = dir.write("box.ply", box_ply_mm());
  const TriangleMesh mesh = load_mesh(path, LengthUnit::Millimetre);
  EXPECT_EQ(mesh.source, path);
  ASSERT_EQ(mesh.vertices.rows(), 8);
  ASSERT_EQ(mesh.triangles.rows(), 12);
  ASSERT_TRUE(mesh.has_colors());
  for (int v = 0; v < 8; ++v) {
    const bool bottom = mesh.vertices(v, 2) < 0;
    EXPECT_NEAR(std::abs(mesh.vertices(v, 2)), 0.15, 1e-9);
    EXPECT_EQ(int(mesh.colors(v, 0)), bottom ? 255 : 0);
    EXPECT_EQ(int(mesh.colors(v, 1)), bottom ? 0 : 255);
    EXPECT_EQ(int(mesh.colors(v, 2)), 0);
  }
  const MassProperties mp = mass_properties(mesh, 1000.0);
  EXPECT_TRUE(mp.watertight);
  EXPECT_NEAR(mp.volume, 0.006, 0.006 * kFloatFile);
}

TEST(ModelMesh, UnitsScaleToMetres) {
  TempDir dir;
  const std::string path = dir.write("box.ply", box_ply_mm());
  const TriangleMesh m = load_mesh(path, LengthUnit::Metre);
  const TriangleMesh cm = load_mesh(path, LengthUnit::Centimetre);
  const TriangleMesh mm = load_mesh(path, LengthUnit::Millimetre);
  EXPECT_NEAR(m.vertices.cwiseAbs().maxCoeff(), 150.0, 1e-9);
  EXPECT_NEAR(cm.vertices.cwiseAbs().maxCoeff(), 1.5, 1e-9);
  EXPECT_NEAR(mm.vertices.cwiseAbs().maxCoeff(), 0.15, 1e-9);
  EXPECT_NEAR(mass_properties(cm).volume, 6e-3 * 1e3, 6.0 * kFloatFile);
  EXPECT_EQ(parse_length_unit("mm"), LengthUnit::Millimetre);
  EXPECT_EQ(parse_length_unit("cm"), LengthUnit::Centimetre);
  EXPECT_EQ(parse_length_unit("m"), LengthUnit::Metre);
  expect_invalid([] { parse_length_unit("inch"); }, {"unit", "\"mm\"", "inch"});
}

TEST(ModelMesh, HandWrittenObjWithVertexColoursAndQuads) {
  // A unit cube (cm) written with quads: assimp triangulates them.
  TempDir dir;
  const std::string path = dir.write(
      "cube.obj",
      "v 0 0 0 1 0 0\nv 1 0 0 1 0 0\nv 1 1 0 1 0 0\nv 0 1 0 1 0 0\n"
      "v 0 0 1 0 0 1\nv 1 0 1 0 0 1\nv 1 1 1 0 0 1\nv 0 1 1 0 0 1\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const TriangleMesh mesh = load_mesh(path, LengthUnit::Centimetre);
  EXPECT_EQ(mesh.triangles.rows(), 12);
  ASSERT_TRUE(mesh.has_colors());
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
    EXPECT_EQ(int(mesh.colors(v, 2)), mesh.vertices(v, 2) > 0.005 ? 255 : 0);
  const MassProperties mp = mass_properties(mesh, 1000.0);
  EXPECT_TRUE(mp.watertight) << mp.warning;
  EXPECT_NEAR(mp.volume, 1e-6, 1e-6 * kFloatFile);
  EXPECT_LT((mp.center_of_mass - Vec3(0.005, 0.005, 0.005)).norm(), 1e-8);
}

TEST(ModelMesh, AsciiStlTriangleSoupIsJoinedAndClosed) {
  // STL repeats every vertex per triangle; joined, the box has 8 vertices and is closed.
  const TriangleMesh box = box_mesh(Vec3(2, 4, 6));
  std::string text = "solid box\n";
  for (int f = 0; f < 12; ++f) {
    text += "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      const auto p = box.vertices.row(box.triangles(f, k));
      text += "vertex " + std::to_string(p(0)) + " " + std::to_string(p(1)) + " " +
              std::to_string(p(2)) + "\n";
    }
    text += "endloop\nendfacet\n";
  }
  text += "endsolid box\n";
  TempDir dir;
  const TriangleMesh mesh = load_mesh(dir.write("box.stl", text));
  EXPECT_EQ(mesh.vertices.rows(), 8);
  EXPECT_FALSE(mesh.has_colors());
  const MassProperties mp = mass_properties(mesh, 1.0);
  EXPECT_TRUE(mp.watertight);
  EXPECT_NEAR(mp.volume, 48.0, 48.0 * kFloatFile);
  EXPECT_LT((mp.inertia - box_inertia(48.0, Vec3(2, 4, 6))).norm(),
            kFloatFile * box_inertia(48.0, Vec3(2, 4, 6)).norm());
}

class ModelMeshRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(ModelMeshRoundTrip, MassPropertiesSurviveTheFormat) {
  const Vec3 size(0.03, 0.05, 0.12), centre(0.01, -0.02, 0.04);
  TriangleMesh box = box_mesh(size, centre);
  TempDir dir;
  const std::string path = dir.file("box." + GetParam());
  save_mesh(box, path);
  const TriangleMesh back = load_mesh(path);
  const MassProperties mp = mass_properties(back, 1000.0);
  const double volume = size.prod();
  EXPECT_TRUE(mp.watertight) << GetParam() << ": " << mp.warning;
  EXPECT_NEAR(mp.volume, volume, volume * kFloatFile);
  EXPECT_LT((mp.center_of_mass - centre).norm(), 1e-7);
  const Eigen::Matrix3d expected = box_inertia(1000.0 * volume, size);
  EXPECT_LT((mp.inertia - expected).norm(), 1e-5 * expected.norm());
}

INSTANTIATE_TEST_SUITE_P(Formats, ModelMeshRoundTrip,
                         ::testing::Values("ply", "obj", "stl", "dae", "gltf", "glb"));

TEST(ModelMesh, PlyRoundTripKeepsColours) {
  TriangleMesh box = box_mesh(Vec3(1, 1, 1));
  box.colors.resize(8, 3);
  for (int v = 0; v < 8; ++v) box.colors.row(v) << std::uint8_t(10 * v), std::uint8_t(255 - v), 7;
  TempDir dir;
  save_mesh(box, dir.file("c.ply"));
  const TriangleMesh back = load_mesh(dir.file("c.ply"));
  ASSERT_EQ(back.vertices.rows(), 8);
  ASSERT_TRUE(back.has_colors());
  for (int v = 0; v < 8; ++v) {
    // Match by position: a reader may reorder vertices.
    int original = -1;
    for (int w = 0; w < 8; ++w)
      if ((box.vertices.row(w) - back.vertices.row(v)).norm() < 1e-6) original = w;
    ASSERT_GE(original, 0);
    EXPECT_EQ(back.colors.row(v), box.colors.row(original));
  }
}

TEST(ModelMesh, AsciiPlyReadsBackWhatItSays) {
  // Thirds and sevenths have no short decimal: the digits decide what comes back.
  TriangleMesh box = box_mesh(Vec3(1.0 / 3.0, 2.0 / 7.0, 0.1), Vec3(1e-17, -0.0, 1.0 / 9.0));
  box.colors = Colors::Constant(box.vertices.rows(), 3, 9);
  TempDir dir;
  MeshSaveOptions exact;
  exact.ascii = true;
  exact.comments = {"a box", "second line"};
  save_mesh(box, dir.file("exact.ply"), exact);
  const std::string text = read_file(dir.file("exact.ply"));
  EXPECT_NE(text.find("format ascii 1.0\ncomment written by taskwrench, metres\ncomment a box\n"
                      "comment second line\n"),
            std::string::npos);
  EXPECT_NE(text.find("property double x"), std::string::npos);
  const TriangleMesh back = load_mesh(dir.file("exact.ply"));
  ASSERT_EQ(back.vertices.rows(), box.vertices.rows());
  for (Eigen::Index v = 0; v < back.vertices.rows(); ++v) {
    bool found = false;  // 17 digits: every double comes back bit for bit
    for (Eigen::Index w = 0; w < box.vertices.rows(); ++w)
      found = found || back.vertices.row(v) == box.vertices.row(w);
    EXPECT_TRUE(found) << back.vertices.row(v);
  }
  MeshSaveOptions short_float = exact;
  short_float.single_precision = true;
  short_float.significant_digits = 7;
  save_mesh(box, dir.file("short.ply"), short_float);
  EXPECT_NE(read_file(dir.file("short.ply")).find("property float x"), std::string::npos);
  const TriangleMesh rounded = load_mesh(dir.file("short.ply"));
  for (Eigen::Index v = 0; v < rounded.vertices.rows(); ++v)
    for (int k = 0; k < 3; ++k) {
      const double x = rounded.vertices(v, k);
      char cell[40];
      std::snprintf(cell, sizeof cell, "%.7g", x);
      // Declared float: read as the float32 nearest to a 7-digit decimal.
      EXPECT_EQ(x, static_cast<double>(static_cast<float>(std::strtod(cell, nullptr)))) << cell;
    }
  MeshSaveOptions bad;
  bad.significant_digits = 18;
  bad.ascii = true;
  expect_invalid([&] { save_mesh(box, dir.file("bad.ply"), bad); }, {"significant_digits", "18"});
  bad = MeshSaveOptions();
  bad.single_precision = true;
  expect_invalid([&] { save_mesh(box, dir.file("bad.ply"), bad); }, {"ascii"});
  bad = exact;
  bad.comments = {"two\nlines"};
  expect_invalid([&] { save_mesh(box, dir.file("bad.ply"), bad); }, {"comments"});
  expect_invalid([&] { save_mesh(box, dir.file("box.stl"), exact); }, {"box.stl", ".ply"});
}

TEST(ModelMesh, BadFilesNameTheFile) {
  TempDir dir;
  const std::string missing = dir.file("missing.ply");
  expect_invalid([&] { load_mesh(missing); }, {missing});
  const std::string garbage = dir.write("garbage.ply", "this is not a mesh\n");
  expect_invalid([&] { load_mesh(garbage); }, {garbage});
  const std::string empty = dir.write(
      "empty.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
  expect_invalid([&] { load_mesh(empty); }, {empty});
  expect_invalid([&] { save_mesh(box_mesh(Vec3(1, 1, 1)), dir.file("box.xyz")); },
                 {"box.xyz", ".xyz"});
}

// ---------------------------------------------------------------------------------------------
// thumb regions

TriangleMesh painted_box() {
  TriangleMesh box = box_mesh(Vec3(1, 1, 1));
  box.source = "painted_box";
  box.colors.resize(8, 3);
  for (int v = 0; v < 8; ++v) {
    if (box.vertices(v, 2) > 0) box.colors.row(v) << 0, 255, 0;      // top: green
    else if (box.vertices(v, 0) > 0) box.colors.row(v) << 0, 0, 255;  // bottom +x: blue
    else box.colors.row(v) << 200, 200, 200;                            // unpainted
  }
  return box;
}

TEST(ModelThumbRegions, SidecarColoursSelectVerticesAndDirections) {
  TempDir dir;
  const std::string sidecar = dir.write("box.regions.json", R"({
    "format": "taskwrench.thumb_regions/1",
    "regions": [
      {"name": "top", "color": "#00FF00", "directions": ["+x", "-y"]},
      {"color": "#0000ff", "directions": [[0, 3, 4], "z"]}
    ]
  })");
  const ThumbRegions regions = load_thumb_regions(painted_box(), sidecar);
  EXPECT_TRUE(regions.painted);
  EXPECT_TRUE(regions.warning.empty());
  ASSERT_EQ(regions.regions.size(), 2u);
  const ThumbRegion& top = regions.regions[0];
  EXPECT_EQ(top.name, "top");
  EXPECT_EQ(top.vertices, (std::vector<int>{4, 5, 6, 7}));
  ASSERT_EQ(top.directions.rows(), 2);
  EXPECT_EQ(top.directions.row(0), Eigen::RowVector3d(1, 0, 0));
  EXPECT_EQ(top.directions.row(1), Eigen::RowVector3d(0, -1, 0));
  const ThumbRegion& blue = regions.regions[1];
  EXPECT_EQ(blue.name, "#0000ff");
  EXPECT_EQ(blue.vertices, (std::vector<int>{1, 3}));
  EXPECT_LT((blue.directions.row(0) - Eigen::RowVector3d(0, 0.6, 0.8)).norm(), 1e-15);
  EXPECT_EQ(blue.directions.row(1), Eigen::RowVector3d(0, 0, 1));
}

TEST(ModelThumbRegions, NoPaintedRegionAllowsEveryVertexWithAWarning) {
  const ThumbRegions none = load_thumb_regions(box_mesh(Vec3(1, 1, 1)), "");
  EXPECT_FALSE(none.painted);
  EXPECT_FALSE(none.warning.empty());
  ASSERT_EQ(none.regions.size(), 1u);
  EXPECT_EQ(none.regions[0].vertices.size(), 8u);
  EXPECT_EQ(none.regions[0].directions.rows(), 6);
  TempDir dir;
  const ThumbRegions empty =
      load_thumb_regions(painted_box(), dir.write("e.json", R"({"regions": []})"));
  EXPECT_FALSE(empty.painted);
  EXPECT_NE(empty.warning.find("e.json"), std::string::npos);
}

TEST(ModelThumbRegions, BadSidecarsNameTheFileAndTheProblem) {
  TempDir dir;
  const TriangleMesh box = painted_box();
  const std::string unmatched = dir.write(
      "unmatched.json", R"({"regions": [{"color": "#123456", "directions": ["+x"]}]})");
  expect_invalid([&] { load_thumb_regions(box, unmatched); }, {unmatched, "#123456", "no vertex"});
  expect_invalid([&] { load_thumb_regions(box_mesh(Vec3(1, 1, 1)), unmatched); },
                 {unmatched, "#123456", "no vertex colours"});
  const std::string broken = dir.write("broken.json", "{\"regions\": [\n  {\"color\": }\n]}");
  expect_invalid([&] { load_thumb_regions(box, broken); }, {broken, "line 2"});
  const std::string bad_axis = dir.write(
      "axis.json", R"({"regions": [{"color": "#00ff00", "directions": ["+w"]}]})");
  expect_invalid([&] { load_thumb_regions(box, bad_axis); }, {bad_axis, "directions[0]", "+w"});
  const std::string bad_color = dir.write(
      "color.json", R"({"regions": [{"color": "green", "directions": ["+x"]}]})");
  expect_invalid([&] { load_thumb_regions(box, bad_color); }, {bad_color, "#rrggbb", "green"});
  const std::string twice = dir.write("twice.json", R"({"regions": [
      {"color": "#00ff00", "directions": ["+x"]}, {"color": "#00ff00", "directions": ["+y"]}]})");
  expect_invalid([&] { load_thumb_regions(box, twice); }, {twice, "#00ff00"});
  const std::string zero = dir.write(
      "zero.json", R"({"regions": [{"color": "#00ff00", "directions": [[0, 0, 0]]}]})");
  expect_invalid([&] { load_thumb_regions(box, zero); }, {zero, "non-zero"});
  expect_invalid([&] { load_thumb_regions(box, dir.file("none.json")); }, {"none.json"});
  const std::string trailing = dir.write("trailing.json", R"({"regions": [],})");
  expect_invalid([&] { load_thumb_regions(box, trailing); },
                 {trailing, "invalid JSON", "line 1, column 16", "string literal"});
}

// ---------------------------------------------------------------------------------------------
// the bundled objects

TEST(ModelAssets, PencilMatchesItsDimensionsAndRegions) {
  const std::string path = (assets_dir() / "objects" / "pencil.ply").string();
  const TriangleMesh mesh = load_mesh(path);
  const MassProperties mp = mass_properties(mesh, 1000.0);
  EXPECT_TRUE(mp.watertight);
  EXPECT_FALSE(mp.inward_facing);
  EXPECT_EQ(mp.source, MassSource::ClosedMesh);
  // Hexagon 7 mm across flats (apothem a = 3.5 mm): area 2 sqrt(3) a^2; 155 mm prism plus a
  // 20 mm pyramid to the point.
  const double a = 0.0035, area = 2 * std::sqrt(3.0) * a * a;
  const double volume = area * 0.155 + area * 0.020 / 3.0;
  EXPECT_NEAR(mp.volume, volume, volume * 1e-5);
  EXPECT_NEAR(mesh.vertices.col(2).minCoeff(), -0.0875, 1e-7);  // the tip (examples.py)
  EXPECT_NEAR(mesh.vertices.col(2).maxCoeff(), 0.0875, 1e-7);
  EXPECT_NEAR(mesh.vertices.col(0).maxCoeff(), a / std::cos(M_PI / 6), 1e-7);
  EXPECT_LT(std::abs(mp.center_of_mass.z()), 0.01);  // near the origin
  const ThumbRegions regions =
      load_thumb_regions(mesh, (assets_dir() / "objects" / "pencil.regions.json").string());
  ASSERT_EQ(regions.regions.size(), 1u);
  EXPECT_GT(regions.regions[0].vertices.size(), 100u);
  for (int v : regions.regions[0].vertices) {
    EXPECT_GT(mesh.vertices(v, 2), -0.0675);  // never on the sharpened cone
    EXPECT_NEAR(std::hypot(mesh.vertices(v, 0), mesh.vertices(v, 1)), a, 0.6e-3);  // on the body
  }
}

TEST(ModelAssets, KnifeAndHammerAreClosedAndSized) {
  struct Case {
    const char* name;
    Vec3 extent;
    std::size_t regions;
  };
  for (const Case& c : {Case{"knife", Vec3(0.22, 0.015, 0.020), 2},
                        Case{"hammer", Vec3(0.31, 0.025, 0.11), 2}}) {
    SCOPED_TRACE(c.name);
    const TriangleMesh mesh =
        load_mesh((assets_dir() / "objects" / (std::string(c.name) + ".ply")).string());
    const MassProperties mp = mass_properties(mesh, 1000.0);
    EXPECT_TRUE(mp.watertight);
    EXPECT_FALSE(mp.inward_facing);
    const Vec3 extent = (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).transpose();
    EXPECT_LT((extent - c.extent).cwiseAbs().maxCoeff(), 1e-6) << extent.transpose();
    EXPECT_LT(mp.center_of_mass.norm(), 1e-6);  // authored with the COM at the origin
    const ThumbRegions regions = load_thumb_regions(
        mesh, (assets_dir() / "objects" / (std::string(c.name) + ".regions.json")).string());
    EXPECT_EQ(regions.regions.size(), c.regions);
    EXPECT_TRUE(regions.painted);
  }
}

TEST(ModelAssets, KnifeVolumeFromItsParts) {
  const MassProperties mp =
      mass_properties(load_mesh((assets_dir() / "objects" / "knife.ply").string()), 1000.0);
  // Handle 100 x 15 x 20 mm; blade 100 x 1.8 x 20 mm, then a 20 mm frustum down to 0.4 of the
  // blade's section: h/3 (A1 + A2 + sqrt(A1 A2)).
  const double a1 = 0.0018 * 0.020, a2 = 0.16 * a1;
  const double volume =
      0.1 * 0.015 * 0.020 + 0.1 * a1 + 0.02 / 3.0 * (a1 + a2 + std::sqrt(a1 * a2));
  EXPECT_NEAR(mp.volume, volume, volume * 1e-5);
}

}  // namespace
}  // namespace taskwrench
