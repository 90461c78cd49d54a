// Private: conversions between Eigen (our headers) and Bullet (behind them), for every source
// that talks to Bullet. Bullet is built in double precision (BT_USE_DOUBLE_PRECISION), so each
// conversion is exact except where a name says otherwise.
#pragma once

#include <LinearMath/btMatrix3x3.h>
#include <LinearMath/btQuaternion.h>
#include <LinearMath/btTransform.h>
#include <LinearMath/btVector3.h>

#include <Eigen/Geometry>
#include <taskwrench/types.hpp>

namespace taskwrench::detail {

inline btVector3 to_bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Vec3 from_bt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

/// Bullet's quaternion takes (x, y, z, w), Eigen's constructor (w, x, y, z): by name, never by
/// position.
inline btQuaternion to_bt(const Eigen::Quaterniond& q) {
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

inline Eigen::Matrix3d from_bt(const btMatrix3x3& m) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m[r][c];
  return out;
}

/// The pose with its rotation matrix copied as is.
inline btTransform to_bt(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d& r = pose.linear();
  return btTransform(btMatrix3x3(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0),
                                 r(2, 1), r(2, 2)),
                     to_bt(Vec3(pose.translation())));
}

/// The pose with its rotation re-orthonormalised through a unit quaternion (for poses that
/// accumulated rounding: the simulation's bodies then start exactly rigid).
inline btTransform to_bt_through_quaternion(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  return btTransform(to_bt(q.normalized()), to_bt(Vec3(pose.translation())));
}

}  // namespace taskwrench::detail
