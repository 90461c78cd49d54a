#include <Eigen/Geometry>
// Contacts and linearised friction cones (paper eqs. 1-3).
#pragma once

#include <taskwrench/types.hpp>

namespace taskwrench {

/// A set of n point contacts with friction (hard finger). Normals point INTO the object, the way a
/// finger pushes. Built through make(), which validates and normalises.
struct ContactSet {
  Points points;     ///< (n, 3) contact points, metres, object frame
  Points normals;    ///< (n, 3) unit inward normals
  VectorX friction;  ///< (n,) Coulomb friction coefficients, >= 0
  Points tangents;   ///< (n, 3) unit first tangent t1 per contact (fixes the cone's rotation)

  /// Validates and builds a contact set.
  /// friction has size 1 (shared) or n. tangents may be empty (0 rows): a deterministic t1 is then
  /// chosen per normal; otherwise each row is projected onto the contact plane and normalised.
  /// Throws InvalidArgument on empty sets, non-finite values, zero-length normals, mu < 0, or a
  /// tangent parallel to its normal.
  static ContactSet make(const Eigen::Ref<const Points>& points,
                         const Eigen::Ref<const Points>& normals,
                         const Eigen::Ref<const VectorX>& friction,
                         const Eigen::Ref<const Points>& tangents = Points(0, 3));

  Eigen::Index size() const { return points.rows(); }
};

/// The m edges of the linearised cone of contact i: f_j = n + mu (cos a_j t1 + sin a_j t2),
/// a_j = 2 pi j / m, each with normal component 1. Returns (m, 3).
Points friction_cone_edges(const ContactSet& contacts, Eigen::Index i, int cone_edges);

/// Largest distance from center to a contact point; 1 if every contact sits at the center.
/// This is the default torque scale rho for bare contacts (DESIGN.md).
double default_torque_scale(const ContactSet& contacts, const Vec3& center);

/// Primitive wrenches w_ij = [f_ij, ((p_i - c) x f_ij) / rho], (n*m, 6), contact-major.
/// Throws InvalidArgument if cone_edges < 3 or rho is not finite and > 0.
Wrenches primitive_wrenches(const ContactSet& contacts, const Vec3& center, double torque_scale,
                            int cone_edges);

}  // namespace taskwrench
