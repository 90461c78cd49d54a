// Shared helpers of the model tests: a per-test temporary folder, file writing, analytic meshes
// built independently of the library, the bundled asset folder, and the tolerances.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <taskwrench/errors.hpp>
#include <taskwrench/mesh.hpp>

namespace taskwrench::model_testing {

/// Tolerances, in one place.
inline constexpr double kExact = 1e-12;     // exact formulas in double precision
inline constexpr double kFloatFile = 2e-6;  // relative: through a file with 32-bit floats

inline std::filesystem::path assets_dir() { return TASKWRENCH_ASSETS_DIR; }

/// A fresh folder for the running test, removed with the object.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("taskwrench_model_" + std::string(info->test_suite_name()) + "_" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

/// Asserts that `body` throws InvalidArgument whose message contains every one of `parts`.
template <typename Body>
void expect_invalid(Body body, std::initializer_list<std::string> parts) {
  try {
    body();
    ADD_FAILURE() << "expected InvalidArgument, got no exception";
  } catch (const InvalidArgument& e) {
    const std::string message = e.what();
    for (const auto& part : parts)
      EXPECT_NE(message.find(part), std::string::npos)
          << "message lacks \"" << part << "\": " << message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InvalidArgument, got another exception: " << e.what();
  }
}

/// Axis-aligned box with side lengths `size` centred at `centre`, 8 vertices, 12 outward
/// triangles (counter-clockwise seen from outside).
inline TriangleMesh box_mesh(const Vec3& size, const Vec3& centre = Vec3::Zero()) {
  Points v(8, 3);
  for (int i = 0; i < 8; ++i)
    v.row(i) = (centre + 0.5 * Vec3((i & 1) ? size.x() : -size.x(), (i & 2) ? size.y() : -size.y(),
                                    (i & 4) ? size.z() : -size.z()))
                   .transpose();
  Triangles t(12, 3);
  t << 0, 2, 1, 1, 2, 3,  // -z
      4, 5, 6, 5, 7, 6,   // +z
      0, 1, 4, 1, 5, 4,   // -y
      2, 6, 3, 3, 6, 7,   // +y
      0, 4, 2, 2, 4, 6,   // -x
      1, 3, 5, 3, 7, 5;   // +x
  TriangleMesh mesh;
  mesh.vertices = v;
  mesh.triangles = t;
  return mesh;
}

/// Prism over a regular n-gon of circumradius r, axis z, from -length/2 to +length/2, with
/// the caps fanned from their centres.
inline TriangleMesh prism_mesh(int n, double r, double length) {
  TriangleMesh mesh;
  mesh.vertices.resize(2 * n + 2, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    mesh.vertices.row(i) << r * std::cos(a), r * std::sin(a), -length / 2;
    mesh.vertices.row(n + i) << r * std::cos(a), r * std::sin(a), length / 2;
  }
  mesh.vertices.row(2 * n) << 0, 0, -length / 2;
  mesh.vertices.row(2 * n + 1) << 0, 0, length / 2;
  mesh.triangles.resize(4 * n, 3);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.row(4 * i) << i, j, n + j;
    mesh.triangles.row(4 * i + 1) << i, n + j, n + i;
    mesh.triangles.row(4 * i + 2) << 2 * n, j, i;
    mesh.triangles.row(4 * i + 3) << 2 * n + 1, n + i, n + j;
  }
  return mesh;
}

/// UV sphere of radius r: `rings` latitude bands, `segments` longitudes, poles as single vertices.
inline TriangleMesh sphere_mesh(int rings, int segments, double r) {
  TriangleMesh mesh;
  const int inner = rings - 1;
  mesh.vertices.resize(inner * segments + 2, 3);
  for (int k = 1; k <= inner; ++k) {
    const double theta = M_PI * k / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2.0 * M_PI * s / segments;
      mesh.vertices.row((k - 1) * segments + s) << r * std::sin(theta) * std::cos(phi),
          r * std::sin(theta) * std::sin(phi), r * std::cos(theta);
    }
  }
  const int north = inner * segments, south = north + 1;
  mesh.vertices.row(north) << 0, 0, r;
  mesh.vertices.row(south) << 0, 0, -r;
  std::vector<Eigen::Vector3i> tris;
  for (int s = 0; s < segments; ++s) {
    const int t = (s + 1) % segments;
    tris.emplace_back(north, s, t);
    tris.emplace_back(south, (inner - 1) * segments + t, (inner - 1) * segments + s);
    for (int k = 0; k + 1 < inner; ++k) {
      const int a = k * segments + s, b = k * segments + t;
      const int c = (k + 1) * segments + s, d = (k + 1) * segments + t;
      tris.emplace_back(a, c, d);
      tris.emplace_back(a, d, b);
    }
  }
  mesh.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t i = 0; i < tris.size(); ++i) mesh.triangles.row(i) = tris[i].transpose();
  return mesh;
}

}  // namespace taskwrench::model_testing
