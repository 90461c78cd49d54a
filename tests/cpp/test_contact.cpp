#include <gtest/gtest.h>

#include <taskwrench/contact.hpp>
#include <taskwrench/errors.hpp>

#include "test_support.hpp"

namespace taskwrench {
namespace {

TEST(Contact, ConeEdgesHaveUnitNormalComponentAndFrictionRadius) {
  Points p(1, 3), n(1, 3);
  p << 0.1, 0.0, 0.0;
  n << -2.0, 0.0, 0.0;  // normalised by make()
  const ContactSet c = ContactSet::make(p, n, VectorX::Constant(1, 0.5));
  EXPECT_NEAR(c.normals.row(0).norm(), 1.0, 1e-15);
  const Points edges = friction_cone_edges(c, 0, 8);
  ASSERT_EQ(edges.rows(), 8);
  const Vec3 unit = c.normals.row(0).transpose();
  for (int j = 0; j < 8; ++j) {
    const Vec3 f = edges.row(j).transpose();
    EXPECT_NEAR(f.dot(unit), 1.0, 1e-14);
    EXPECT_NEAR((f - unit * f.dot(unit)).norm(), 0.5, 1e-14);
  }
  // Edges are spread evenly: consecutive tangential parts are 45 degrees apart.
  const Vec3 t0 = edges.row(0).transpose() - unit, t1 = edges.row(1).transpose() - unit;
  EXPECT_NEAR(std::acos(t0.dot(t1) / 0.25), M_PI / 4, 1e-12);
}

TEST(Contact, PrimitiveTorqueIsLeverCrossForceOverRho) {
  Points p(1, 3), n(1, 3);
  p << 0.0, 0.2, 0.0;
  n << 0.0, -1.0, 0.0;
  const ContactSet c = ContactSet::make(p, n, VectorX::Constant(1, 0.0));
  const Vec3 center(0.0, 0.1, 0.0);
  const Wrenches w = primitive_wrenches(c, center, 0.5, 4);
  for (int j = 0; j < 4; ++j) {
    const Vec3 f = w.row(j).head<3>().transpose();
    const Vec3 expected = (Vec3(0.0, 0.1, 0.0).cross(f)) / 0.5;
    EXPECT_TRUE(w.row(j).tail<3>().transpose().isApprox(expected, 1e-14) || expected.norm() < 1e-15);
    EXPECT_TRUE(f.isApprox(Vec3(0, -1, 0)));  // mu = 0: every edge is the normal
  }
}

TEST(Contact, GivenTangentFixesConeOrientation) {
  Points p(1, 3), n(1, 3), t(1, 3);
  p << 0, 0, 0;
  n << 0, 0, 1;
  t << 1, 0, 0.3;  // projected onto the contact plane
  const ContactSet c = ContactSet::make(p, n, VectorX::Constant(1, 1.0), t);
  EXPECT_TRUE(c.tangents.row(0).isApprox(Eigen::RowVector3d(1, 0, 0)));
  const Points edges = friction_cone_edges(c, 0, 4);
  EXPECT_TRUE(edges.row(0).isApprox(Eigen::RowVector3d(1, 0, 1)));
  EXPECT_TRUE(edges.row(1).isApprox(Eigen::RowVector3d(0, 1, 1)));
}

TEST(Contact, BadInputIsRefusedWithTheArgumentName) {
  Points p(2, 3), n(2, 3);
  p.setZero();
  n << 1, 0, 0, 0, 1, 0;
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { ContactSet::make(Points(0, 3), Points(0, 3), VectorX::Ones(1)); })
                .find("points"), std::string::npos);
  EXPECT_NE(message([&] { ContactSet::make(p, n, VectorX::Constant(1, -0.1)); }).find("mu >= 0"),
            std::string::npos);
  Points zero = n;
  zero.row(1).setZero();
  EXPECT_NE(message([&] { ContactSet::make(p, zero, VectorX::Ones(1)); }).find("normals"),
            std::string::npos);
  Points nan = p;
  nan(0, 1) = std::nan("");
  EXPECT_NE(message([&] { ContactSet::make(nan, n, VectorX::Ones(1)); }).find("finite"),
            std::string::npos);
  EXPECT_NE(message([&] { ContactSet::make(p, n, VectorX::Ones(3)); }).find("friction"),
            std::string::npos);
  const ContactSet ok = ContactSet::make(p, n, VectorX::Ones(1));
  EXPECT_NE(message([&] { primitive_wrenches(ok, Vec3::Zero(), 1.0, 2); }).find("cone_edges"),
            std::string::npos);
  EXPECT_NE(message([&] { primitive_wrenches(ok, Vec3::Zero(), 0.0, 8); }).find("torque_scale"),
            std::string::npos);
}

}  // namespace
}  // namespace taskwrench
