// Malformed inputs that once crashed, hung or were silently misread: each case is a minimal file
// written here, and each must load correctly or be refused with InvalidArgument naming the file.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <string>
#include <taskwrench/errors.hpp>
#include <taskwrench/hand_model.hpp>
#include <taskwrench/mesh.hpp>

#include "model_support.hpp"

namespace taskwrench {
namespace {

using model_testing::expect_invalid;
using model_testing::TempDir;

const char* kTriangleHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(ModelRobustPly, FaceOfZeroIndicesIsRefusedWithItsLine) {
  TempDir dir;
  const std::string path = dir.write("zero.ply", std::string(kTriangleHeader) +
                                                     "0 0 0\n1 0 0\n0 1 0\n0\n");
  expect_invalid([&] { load_mesh(path); }, {path, "line 13", "face 0", "got 0"});
}

TEST(ModelRobustPly, BlankLinesInTheVertexBlockAreSkipped) {
  TempDir dir;
  const std::string path = dir.write("blank.ply", std::string(kTriangleHeader) +
                                                      "0 0 0\n\n\n1 0 0\n  \n0 1 0\n3 0 1 2\n");
  const TriangleMesh mesh = load_mesh(path);
  ASSERT_EQ(mesh.vertices.rows(), 3);
  ASSERT_EQ(mesh.triangles.rows(), 1);
  EXPECT_DOUBLE_EQ(mesh.vertices(1, 0) + mesh.vertices(2, 1), 2.0);
}

TEST(ModelRobustPly, ShortAndLongLinesNameTheirLine) {
  TempDir dir;
  const std::string shorter = dir.write("short.ply", std::string(kTriangleHeader) +
                                                         "0 0 0\n1 0\n0 1 0\n3 0 1 2\n");
  expect_invalid([&] { load_mesh(shorter); }, {shorter, "line 11"});
  const std::string longer = dir.write("long.ply", std::string(kTriangleHeader) +
                                                       "0 0 0\n1 0 0 7\n0 1 0\n3 0 1 2\n");
  expect_invalid([&] { load_mesh(longer); }, {longer, "line 11", "expected 3 values, got 4"});
}

std::string binary_triangle(std::uint8_t first_x_byte) {
  std::string out =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty uchar x\n"
      "property uchar y\nproperty uchar z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::uint8_t v[9] = {first_x_byte, 0, 0, 20, 0, 0, 0, 20, 0};
  out.append(reinterpret_cast<const char*>(v), 9);
  out.push_back(3);
  for (std::int32_t i = 0; i < 3; ++i) out.append(reinterpret_cast<const char*>(&i), 4);
  return out;
}

TEST(ModelRobustPly, BinaryBodyStartingWithANewlineByteIsRead) {
  // The first data byte is 0x0a (x = 10): it belongs to the body, not to the header's line end.
  TempDir dir;
  const std::string path = dir.write("nl.ply", binary_triangle(0x0a));
  const TriangleMesh mesh = load_mesh(path);
  ASSERT_EQ(mesh.vertices.rows(), 3);
  EXPECT_DOUBLE_EQ(mesh.vertices(0, 0), 10.0);
  EXPECT_DOUBLE_EQ(mesh.vertices(1, 0), 20.0);
  EXPECT_DOUBLE_EQ(mesh.vertices(2, 1), 20.0);
}

TEST(ModelRobustPly, DamagedBinaryBodiesAreRefused) {
  TempDir dir;
  const std::string good = binary_triangle(1);
  // Truncated inside the face list.
  const std::string cut = dir.write("cut.ply", good.substr(0, good.size() - 5));
  expect_invalid([&] { load_mesh(cut); }, {cut, "byte"});
  // An index far out of range.
  std::string bad = good;
  const std::int32_t huge = 0x7fffffff;
  std::memcpy(&bad[bad.size() - 4], &huge, 4);
  const std::string out_of_range = dir.write("range.ply", bad);
  expect_invalid([&] { load_mesh(out_of_range); }, {out_of_range, "vertex indices in [0, 3)"});
  // A count that promises more than the file holds: refused before anything is allocated.
  std::string greedy = good;
  greedy.replace(greedy.find("vertex 3"), 8, "vertex 4000000000");
  const std::string promise = dir.write("greedy.ply", greedy);
  expect_invalid([&] { load_mesh(promise); }, {promise, "4000000000"});
  // Extra bytes after the declared data.
  const std::string extra = dir.write("extra.ply", good + "garbage");
  expect_invalid([&] { load_mesh(extra); }, {extra, "more bytes"});
}

TEST(ModelRobustPly, HeaderThatNeverEndsIsRefusedAtOnce) {
  TempDir dir;
  const std::string path = dir.write("endless.ply", "ply\nformat ascii 1.0\n");
  expect_invalid([&] { load_mesh(path); }, {path, "end_header"});
  const std::string huge = dir.write("huge.ply", "ply\n" + std::string(2 << 20, '\n'));
  expect_invalid([&] { load_mesh(huge); }, {huge, "end_header"});
}

TEST(ModelRobustPly, NonFiniteCoordinatesNameTheVertex) {
  TempDir dir;
  const std::string path = dir.write("nan.ply", std::string(kTriangleHeader) +
                                                    "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  expect_invalid([&] { load_mesh(path); }, {path, "vertex 1", "finite"});
}

TEST(ModelRobustPly, BigEndianAndPolygonsMatchTheAsciiFile) {
  TempDir dir;
  // A square as one quad, ascii and big-endian binary: two triangles each, same vertices.
  const std::string ascii = dir.write(
      "sq.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  std::string big =
      "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty double x\n"
      "property double y\nproperty double z\nelement face 1\n"
      "property list uchar uint vertex_indices\nend_header\n";
  const double xy[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const auto& v : xy)
    for (double c : v) {
      char b[8];
      std::memcpy(b, &c, 8);
      for (int k = 7; k >= 0; --k) big.push_back(b[k]);
    }
  big.push_back(4);
  for (std::uint32_t i = 0; i < 4; ++i) {
    const char b[4] = {0, 0, 0, static_cast<char>(i)};
    big.append(b, 4);
  }
  const TriangleMesh a = load_mesh(ascii), b = load_mesh(dir.write("sqb.ply", big));
  ASSERT_EQ(a.triangles.rows(), 2);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(ModelRobustMesh, SpecialFilesAndDirectoriesAreRefused) {
  TempDir dir;
  expect_invalid([&] { load_mesh(dir.file("")); }, {"directory"});
  expect_invalid([&] { load_mesh("/dev/zero"); }, {"/dev/zero", "special file"});
}

TEST(ModelRobustMesh, ImportChildTimeLimitAndCancel) {
  TempDir dir;
  const std::string obj = dir.write("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(load_mesh(obj).triangles.rows(), 1);  // through the child, the normal way
  MeshLoadOptions limited;
  limited.timeout = 1e-9;
  expect_invalid([&] { load_mesh(obj, LengthUnit::Metre, limited); },
                 {obj, "within", "TASKWRENCH_MESH_TIMEOUT"});
  std::atomic<bool> cancel{true};
  MeshLoadOptions cancelled;
  cancelled.cancel = &cancel;
  EXPECT_THROW(load_mesh(obj, LengthUnit::Metre, cancelled), Cancelled);
  // Whatever the importer makes of garbage, the caller gets InvalidArgument.
  const std::string junk = dir.write("j.stl", std::string("solid x\n") + std::string(300, '\xff'));
  EXPECT_THROW(load_mesh(junk), InvalidArgument);
}

TEST(ModelRobustMesh, SaveIsAtomicAndLeavesNoTemporaryFiles) {
  TempDir dir;
  const std::string path = dir.write("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const TriangleMesh mesh = load_mesh(path);
  for (const char* ext : {"ply", "stl", "obj"}) save_mesh(mesh, dir.file(std::string("o.") + ext));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.file(""))) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos);
    ++files;
  }
  EXPECT_EQ(files, 4);
}

TEST(ModelRobustUrdf, DeepNestingIsRefusedBeforeTheParser) {
  TempDir dir;
  std::string deep = "<robot name=\"deep\">\n";
  for (int i = 0; i < 100000; ++i) deep += "<a>";
  const std::string path = dir.write("deep.urdf", deep);
  expect_invalid([&] { load_hand(path, dir.file("none.hand.json")); },
                 {path, "nested at most 256"});
}

TEST(ModelRobustUrdf, NonFiniteGeometryIsRefusedWithItsLine) {
  TempDir dir;
  const std::string path = dir.write(
      "nan.urdf",
      "<robot name=\"r\">\n  <link name=\"palm\">\n    <collision>\n      <geometry>\n"
      "        <box size=\"nan nan nan\"/>\n      </geometry>\n    </collision>\n  </link>\n"
      "</robot>\n");
  expect_invalid([&] { load_hand(path, dir.file("none.hand.json")); },
                 {path, "line 5", "<box> size", "finite numbers", "nan nan nan"});
  const std::string origin = dir.write(
      "inf.urdf", "<robot name=\"r\"><link name=\"p\"><visual><origin xyz=\"1e400 0 0\"/>"
                  "</visual></link></robot>");
  expect_invalid([&] { load_hand(origin, ""); }, {origin, "<origin> xyz"});
  const std::string entity = dir.write(
      "dtd.urdf", "<!DOCTYPE r [<!ENTITY a \"aaaa\">]><robot name=\"r\"/>");
  expect_invalid([&] { load_hand(entity, ""); }, {entity, "DOCTYPE"});
}

}  // namespace
}  // namespace taskwrench
