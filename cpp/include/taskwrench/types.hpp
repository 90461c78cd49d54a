// Named Eigen types shared by every part of taskwrench, and the numerical tolerances (one place).
#pragma once

#include <Eigen/Core>

namespace taskwrench {

using Vec3 = Eigen::Vector3d;
using Wrench = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using VectorX = Eigen::VectorXd;
// Row-major N x 3 and N x 6 blocks so that C-contiguous numpy arrays map without a copy.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Wrenches = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;
using MatrixXr = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Which unit grasp wrench space to build (paper eq. 4 and its L-infinity variant).
enum class Norm {
  L1,    ///< sum of normal forces <= 1: conv({0} U {w_ij})
  LInf,  ///< each normal force <= 1: Minkowski sum of conv({0} U {w_i1..w_im})
};

namespace tol {
/// A singular value of the primitive wrenches below this fraction of the largest one counts as
/// zero when the rank (dimension of the UGWS span) is computed.
inline constexpr double kRank = 1e-9;
/// A facet offset below this fraction of the largest primitive norm counts as zero: the origin
/// then lies on that facet (no force closure) and wrenches beyond it are never covered.
inline constexpr double kZeroOffset = 1e-10;
/// A disturbance whose component outside the span of the UGWS exceeds this fraction of its norm
/// (in the scaled space) is not in the span, so its gauge is infinite.
inline constexpr double kSpan = 1e-8;
}  // namespace tol

}  // namespace taskwrench
