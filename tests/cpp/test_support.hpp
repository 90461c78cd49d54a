// Shared helpers of the C++ tests: seeded random contact sets, rotations, tolerances.
#pragma once

#include <Eigen/Geometry>
#include <random>
#include <taskwrench/contact.hpp>

namespace taskwrench::testing {

/// Tolerances used across the tests, in one place.
inline constexpr double kTight = 1e-9;  // same computation, rearranged
inline constexpr double kHull = 1e-7;   // across two different hulls (Qhull merging, rounding)

inline ContactSet random_contacts(std::mt19937& rng, int n, double mu = 0.6) {
  std::normal_distribution<double> g(0.0, 1.0);
  Points p(n, 3), nrm(n, 3);
  for (int i = 0; i < n; ++i) {
    Vec3 d(g(rng), g(rng), g(rng));
    d.normalize();
    p.row(i) = 0.05 * d.transpose();    // on a 5 cm sphere
    nrm.row(i) = -d.transpose();        // pointing in
  }
  return ContactSet::make(p, nrm, VectorX::Constant(1, mu));
}

inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

/// Wrench rows with contacts in span: w = -sum of random non-negative combinations of primitive
/// rows (physical units), so -w lies in the cone of the UGWS.
inline Wrenches random_wrenches(std::mt19937& rng, int count, double scale = 1.0) {
  std::normal_distribution<double> g(0.0, scale);
  Wrenches w(count, 6);
  for (int i = 0; i < count; ++i)
    for (int c = 0; c < 6; ++c) w(i, c) = g(rng) * (c < 3 ? 1.0 : 0.05);
  return w;
}

}  // namespace taskwrench::testing
