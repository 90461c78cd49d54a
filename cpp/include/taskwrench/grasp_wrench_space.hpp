// The unit grasp wrench space (UGWS, paper eq. 4) of a contact set, its hull and classic metrics.
#pragma once

#include <cstddef>
#include <optional>
#include <taskwrench/contact.hpp>
#include <taskwrench/types.hpp>

namespace taskwrench {

/// How to build a grasp wrench space. Every field has a sensible default.
struct GwsOptions {
  /// Reference point for torques, object frame, metres. Disturbance torques must be taken about
  /// the same point (by convention the object's centre of mass).
  Vec3 center = Vec3::Zero();
  /// Torque scale rho in metres; hulls live in [f, tau / rho]. Unset: the largest distance from
  /// center to a contact (DESIGN.md). Must be finite and > 0 when set.
  std::optional<double> torque_scale;
  /// Number of edges m of each linearised friction cone, >= 3.
  int cone_edges = 8;
  Norm norm = Norm::L1;
  /// The L-infinity UGWS is the hull of (m + 1)^n Minkowski sums; refuse beyond this many points.
  std::size_t max_minkowski_points = 200000;
  /// A 6-D hull costs about the cube of its point count and Qhull cannot be interrupted, so a
  /// contact set with more than this many primitive wrenches (contacts x cone_edges) is refused
  /// (512 contact points spread on a sphere took 18 s on the busy 2-core reference machine).
  std::size_t max_hull_points = 512;
  /// Build the hull on joggled input (Qhull 'QJ'): about twice as fast in 6-D, with facets
  /// within ~1e-8 (relative) of the exact ones and simplicial. The planner uses it; the default
  /// is the exact merged hull.
  bool joggle = false;
};

/// Facet data rearranged for the gauge of disturbances given in PHYSICAL units (N, N*m).
/// With S = diag(1, 1, 1, 1/rho, 1/rho, 1/rho) and facets a_j . y <= b_j in the scaled space,
/// gamma(w) = max(0, max_j (S a_j / b_j) . (-w)), infinite when -w crosses a facet through the
/// origin or leaves the span of the UGWS. Folding S into the facets lets one disturbance layout
/// serve every grasp, whatever its torque scale.
struct GaugeTable {
  Wrenches over_offset;     ///< (K+, 6): S a_j / b_j for the facets with b_j > 0
  Wrenches through_origin;  ///< (K0, 6): S a_j for the facets with b_j = 0
  MatrixXr off_span;        ///< (6 - rank, 6): N^T S, N an orthonormal basis of the span's complement
  Wrench scale;             ///< diagonal of S
};

/// The UGWS of a contact set, built with reentrant Qhull. Immutable after construction, so it may
/// be shared between threads. Degenerate sets (rank < 6) are normal results: the hull is built in
/// the span of the primitive wrenches and every query is answered there.
class GraspWrenchSpace {
 public:
  /// Builds the UGWS. Throws InvalidArgument for bad options and QhullError if Qhull fails.
  explicit GraspWrenchSpace(const ContactSet& contacts, const GwsOptions& options = {});

  const ContactSet& contacts() const { return contacts_; }
  Norm norm() const { return norm_; }
  const Vec3& center() const { return center_; }
  double torque_scale() const { return torque_scale_; }
  int cone_edges() const { return cone_edges_; }

  /// (n*m, 6) primitive wrenches in the scaled space.
  const Wrenches& primitive_wrenches() const { return primitives_; }
  /// Dimension of the span of the UGWS (6 for a full-dimensional hull).
  int rank() const { return rank_; }
  /// (6, rank) orthonormal basis of that span.
  const MatrixXr& span_basis() const { return span_basis_; }

  /// Whether the origin is strictly inside a full-dimensional UGWS.
  bool force_closure() const { return force_closure_; }
  /// Ferrari-Canny epsilon (L1 or L-inf): the smallest facet offset if force closure, else 0.
  double epsilon() const { return epsilon_; }
  /// Hull volume in the scaled space (0 when rank < 6).
  double volume() const { return volume_; }

  /// (K, 6) unit outward facet normals a_j in the scaled space (in the span when rank < 6).
  const Wrenches& facet_normals() const { return facet_normals_; }
  /// (K,) facet offsets b_j >= 0, so that the UGWS is { y : a_j . y <= b_j } (within its span).
  const VectorX& facet_offsets() const { return facet_offsets_; }
  Eigen::Index facet_count() const { return facet_offsets_.size(); }

  /// Facets rearranged for the gauge of physical disturbances (see GaugeTable).
  const GaugeTable& gauge_table() const { return gauge_table_; }

 private:
  ContactSet contacts_;
  Norm norm_;
  Vec3 center_;
  double torque_scale_;
  int cone_edges_;
  Wrenches primitives_;
  int rank_ = 0;
  MatrixXr span_basis_;
  bool force_closure_ = false;
  double epsilon_ = 0.0;
  double volume_ = 0.0;
  Wrenches facet_normals_;
  VectorX facet_offsets_;
  GaugeTable gauge_table_;
};

}  // namespace taskwrench
