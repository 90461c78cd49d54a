// Volume, centre of mass and inertia of a solid bounded by a triangle mesh (exact polyhedral
// integrals over signed tetrahedra), and the default torque scale rho.
#pragma once

#include <string>
#include <taskwrench/mesh.hpp>
#include <taskwrench/types.hpp>

namespace taskwrench {

/// Which solid the numbers describe.
enum class MassSource {
  ClosedMesh,  ///< the mesh itself: it is watertight and consistently oriented
  ConvexHull,  ///< fallback for an open or inconsistent mesh: the convex hull of its vertices
  Surface,     ///< fallback when even the hull is flat (coplanar vertices): volume and inertia 0,
               ///< centre of mass = area-weighted centroid of the triangles
};

struct MassProperties {
  double volume = 0.0;                           ///< m^3
  double density = 0.0;                          ///< kg/m^3, as given
  double mass = 0.0;                             ///< kg = density * volume
  Vec3 center_of_mass = Vec3::Zero();            ///< m, mesh frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< kg m^2 about the COM, mesh axes
  /// Largest distance from the centre of mass to a mesh vertex, m. For a polyhedron this IS the
  /// largest distance to the surface (a convex function peaks at a vertex): the default rho.
  double max_radius = 0.0;
  bool watertight = false;   ///< every edge shared by exactly two triangles of opposite order
  bool inward_facing = false;  ///< closed but wound inside-out: the integrals were negated
  MassSource source = MassSource::ClosedMesh;
  /// Empty when the mesh was a proper closed solid; otherwise why and which fallback was used.
  /// C++ never prints: callers surface this (Python warns).
  std::string warning;
};

/// The density (kg/m^3) of an object when its caller gives none: water, roughly that of the
/// plastic and wooden tools of the paper. The one definition of that default (Python reads it
/// from ``_core.DEFAULT_DENSITY``).
inline constexpr double kDefaultDensity = 1000.0;

/// Mass properties of the solid the mesh bounds, at `density` (kg/m^3, finite and > 0).
/// A closed mesh wound inward is accepted (the integrals are negated, inward_facing is set, and a
/// warning says so). A mesh that is not watertight gets `warning` and the ConvexHull fallback:
/// for a closed shape with a hole the hull is the closest solid we can define without guessing,
/// and for convex objects (most tool handles) it is exact.
MassProperties mass_properties(const TriangleMesh& mesh, double density = kDefaultDensity);

/// True when, after welding vertices with identical coordinates, every edge is used by exactly
/// two triangles, once in each direction (closed, manifold along edges, consistently oriented).
bool is_watertight(const TriangleMesh& mesh);

}  // namespace taskwrench
