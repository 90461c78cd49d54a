"""
taskwrench native core: grasp wrench spaces, task coverage and batch evaluation.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Cancelled', 'Contacts', 'Coupling', 'Disturbances', 'Environment', 'GraspWrenchSpace', 'HandModel', 'MassProperties', 'OutOfMemoryError', 'PlanningObject', 'QhullError', 'ShapeKind', 'ShapePart', 'TaskwrenchError', 'ThumbRegion', 'ThumbRegions', 'ToolModel', 'TriangleMesh', 'default_torque_scale', 'gauge_kernel_variant', 'load_hand', 'load_mesh', 'load_thumb_regions', 'mass_properties', 'primitive_wrenches', 'record_demonstration', 'resolve_threads', 'save_mesh', 'select_k']
class TaskwrenchError(RuntimeError):
    """
    Base class of the errors taskwrench raises on purpose.
    """
class QhullError(TaskwrenchError):
    """
    Qhull failed; the message carries Qhull's own text.
    """
class Cancelled(TaskwrenchError):
    """
    Work stopped early at the caller's request.
    """
class Contacts:
    """
    A set of n point contacts with friction (hard finger model, paper eq. 1).
    
    Parameters
    ----------
    points : (n, 3) float, metres
        Contact points in the object frame.
    normals : (n, 3) float
        Normals pointing INTO the object (the way a finger pushes); normalised here.
    friction : float or (n,) float, default 1.0
        Coulomb friction coefficient mu >= 0 (mu = 0 gives a degenerate, frictionless set).
    tangents : (n, 3) float, optional
        First tangent t1 of each contact, fixing the rotation of the linearised cone about its
        normal (projected onto the contact plane). Default: a deterministic choice per normal.
    
    Raises
    ------
    ValueError
        Wrong shapes, non-finite values, a zero-length normal, mu < 0.
    """
    def __init__(self, points: typing.Any, normals: typing.Any, friction: typing.Any = 1.0, tangents: typing.Any = None) -> None:
        ...
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    def cone_edges(self, index: typing.Any, cone_edges: typing.Any = 8) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        Edges f_j = n + mu (cos a_j t1 + sin a_j t2) of contact `index`'s cone, (m, 3).
        """
    @property
    def friction(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n,) float: friction coefficients (read-only view).
        """
    @property
    def normals(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n, 3) float: unit inward normals (read-only view).
        """
    @property
    def points(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n, 3) float, metres: contact points (read-only view).
        """
    @property
    def tangents(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n, 3) float: unit first tangents t1 of the cones (read-only view).
        """
class Disturbances:
    """
    A task's disturbance wrenches, laid out once for the coverage kernel and reused for every grasp.
    
    A disturbance is the wrench the environment applies to the object (DESIGN.md), so a grasp
    covers w at scale k when -w lies in k * UGWS. Passing a Disturbances object instead of an array
    to GraspWrenchSpace.gauge / coverage or evaluate_grasps skips the per-call layout.
    
    Parameters
    ----------
    wrenches : (L, 6) float
        [fx, fy, fz, tx, ty, tz] in N and N*m, torques about the task's reference point.
    weights : (L,) float, optional
        Sample weights >= 0 with a positive sum (default: every sample counts 1).
    """
    def __init__(self, wrenches: typing.Any, weights: typing.Any = None) -> None:
        ...
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def max_force_norm(self) -> float:
        """
        max_i ||f_i|| in N, the task side of eq. 10.
        """
    @property
    def weights(self) -> typing.Any:
        """
        (L,) float or None: sample weights (read-only view).
        """
    @property
    def wrenches(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (L, 6) float: the wrenches as given (read-only view).
        """
class GraspWrenchSpace:
    """
    The unit grasp wrench space (UGWS, paper eq. 4) of a contact set, built with Qhull.
    
    Hulls live in the scaled space [f, tau / rho]. A degenerate set (rank < 6: one or two
    contacts, collinear or coplanar contacts, mu = 0) is a normal result: it is not force closure,
    epsilon and volume are 0, and gauges are finite only inside its span.
    
    Parameters
    ----------
    contacts : Contacts
    center : (3,) float, metres, default (0, 0, 0)
        Reference point for torques; disturbance torques must be taken about the same point
        (by convention the object's centre of mass).
    torque_scale : float, metres, optional
        rho > 0. Default: the largest distance from center to a contact.
    cone_edges : int, default 8
        Edges m >= 3 of each linearised friction cone.
    norm : {"L1", "Linf"}, default "L1"
        L1: normal forces sum to at most 1 (eq. 4). Linf: each normal force at most 1 (the
        Minkowski sum of per-contact sets; refused when (m + 1)^n > max_minkowski_points).
    max_minkowski_points : int, default 200000
    max_hull_points : int, default 512
        Contact sets with more primitive wrenches (contacts x cone_edges) are refused: a 6-D hull
        costs about the cube of its points and Qhull cannot be stopped part-way. Ctrl-C during a
        large hull returns at once (KeyboardInterrupt); the bounded hull finishes in the background.
    
    Raises
    ------
    ValueError
        Bad options. taskwrench.QhullError if Qhull fails (with Qhull's message).
    """
    def __init__(self, contacts: Contacts, center: typing.Any = (0.0, 0.0, 0.0), torque_scale: typing.Any = None, cone_edges: typing.Any = 8, norm: typing.Any = 'L1', max_minkowski_points: typing.Any = 200000, max_hull_points: typing.Any = 512) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def coverage(self, disturbances: typing.Any, k: typing.Any, weights: typing.Any = None) -> float:
        """
        Task coverage Q(k) (paper eq. 9): the (weighted) fraction of disturbances with gamma <= k.
        
        Parameters
        ----------
        disturbances : (L, 6) float or Disturbances
        k : float > 0
            Contact-force scale (N), e.g. from select_k (eq. 10).
        weights : (L,) float, optional
        
        Returns
        -------
        float in [0, 1]
        """
    def coverage_curve(self, disturbances: typing.Any, ks: typing.Any, weights: typing.Any = None) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        The Q-k curve: Q at every k in `ks` from one gauge pass.
        
        Returns
        -------
        (len(ks),) float
        """
    def gauge(self, disturbances: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        gamma(w) = min {k >= 0 : -w in k * UGWS} for each disturbance (DESIGN.md).
        
        Parameters
        ----------
        disturbances : (L, 6) float or Disturbances
            Physical units (N, N*m) about `center`.
        
        Returns
        -------
        (L,) float
            The smallest contact-force scale that resists each disturbance; inf where none does.
        """
    def k_m(self, disturbances: typing.Any) -> float:
        """
        k_m = max gamma (eq. 6): the smallest k covering every disturbance (inf if none).
        """
    def km_ball(self, radius: typing.Any) -> float:
        """
        k_m of a ball of `radius` about the origin in the scaled space (eq. 6): radius / epsilon, inf without force closure.
        """
    def km_ellipsoid(self, center: typing.Any, shape: typing.Any) -> float:
        """
        k_m of the disturbance ellipsoid {w : (w - c)^T shape^+ (w - c) <= 1} (physical units).
        
        Parameters
        ----------
        center : (6,) float
        shape : (6, 6) float, symmetric positive semi-definite
        """
    def km_polytope(self, vertices: typing.Any) -> float:
        """
        k_m of the disturbance polytope conv(vertices), (V, 6) physical units.
        """
    @property
    def center(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float, metres: the torque reference point.
        """
    @property
    def cone_edges(self) -> int:
        ...
    @property
    def contacts(self) -> Contacts:
        """
        Contacts: a copy of the contact set.
        """
    @property
    def epsilon(self) -> float:
        """
        Ferrari-Canny epsilon: the smallest facet offset if force closure, else 0 (scaled space).
        """
    @property
    def facet_normals(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K, 6) float: unit outward facet normals a_j, scaled space (read-only view).
        """
    @property
    def facet_offsets(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K,) float: offsets b_j >= 0, UGWS = {y : a_j . y <= b_j} (read-only view).
        """
    @property
    def force_closure(self) -> bool:
        """
        Whether the origin is strictly inside a full-rank UGWS.
        """
    @property
    def norm(self) -> str:
        ...
    @property
    def primitive_wrenches(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n * m, 6) float: scaled primitive wrenches (read-only view).
        """
    @property
    def rank(self) -> int:
        """
        Dimension of the span of the UGWS (6 when full).
        """
    @property
    def span_basis(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (6, rank) float: orthonormal basis of the span, in the scaled space.
        """
    @property
    def torque_scale(self) -> float:
        """
        rho in metres: hulls live in [f, tau / rho].
        """
    @property
    def volume(self) -> float:
        """
        Hull volume in the scaled space (0 when rank < 6).
        """
class OutOfMemoryError(ValueError, MemoryError):
    """
    A request needed more memory than the process could get (a ValueError and a MemoryError).
    """
class TriangleMesh:
    """
    A triangle mesh in metres (object frame), with optional per-vertex RGB colours.
    
    Attributes
    ----------
    vertices : (V, 3) float, metres
    triangles : (T, 3) int, counter-clockwise seen from outside
    colors : (V, 3) uint8 or (0, 3)
    source : str, the file it came from
    """
    def __init__(self, vertices: typing.Any, triangles: typing.Any, colors: typing.Any = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def colors(self) -> typing.Annotated[numpy.typing.NDArray[numpy.uint8], "[m, 3]"]:
        ...
    @property
    def source(self) -> str:
        ...
    @property
    def triangles(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 3]"]:
        ...
    @property
    def vertices(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class MassProperties:
    """
    Mass properties of the solid a mesh bounds.
    """
    @property
    def center_of_mass(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) m, mesh frame
        """
    @property
    def density(self) -> float:
        """
        kg/m^3
        """
    @property
    def inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        (3, 3) kg m^2 about the COM
        """
    @property
    def mass(self) -> float:
        """
        kg
        """
    @property
    def max_radius(self) -> float:
        """
        largest COM-to-surface distance, m (the default torque scale)
        """
    @property
    def volume(self) -> float:
        """
        m^3
        """
    @property
    def warning(self) -> str:
        """
        empty for a closed solid; otherwise why and which fallback was used
        """
    @property
    def watertight(self) -> bool:
        ...
class ThumbRegion:
    """
    Painted vertices where the thumb may go, and its directions.
    """
    @property
    def color(self) -> tuple[int, int, int]:
        ...
    @property
    def directions(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        (k, 3) unit thumb directions, object frame
        """
    @property
    def name(self) -> str:
        ...
    @property
    def vertices(self) -> list[int]:
        """
        indices of the region's vertices
        """
class ThumbRegions:
    """
    Thumb regions of an object (paper Fig. 8).
    """
    @property
    def painted(self) -> bool:
        ...
    @property
    def regions(self) -> list[ThumbRegion]:
        ...
    @property
    def warning(self) -> str:
        ...
class HandModel:
    """
    A robot hand from a URDF and its sidecar (thumb chain, fingers, grasp types, synergies, clutch).
    """
    def __repr__(self) -> str:
        ...
    def clamp(self, q: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        q clamped into the joint limits.
        """
    def dof_index(self, joint: str) -> int:
        ...
    def joint_positions(self, q: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        Every joint's value for actuated values q (mimic joints follow).
        """
    def link_poses(self, q: typing.Any, root: typing.Any = None) -> numpy.typing.NDArray[numpy.float64]:
        """
        World poses of every link, (n_links, 4, 4), for actuated values q and the root pose.
        """
    def link_poses_from_joints(self, joints: typing.Any, root: typing.Any = None) -> numpy.typing.NDArray[numpy.float64]:
        """
        The same from the values of every joint (as planned grasps report them).
        """
    def synergy_posture(self, coefficients: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        Posture from synergy coefficients, clamped to the limits.
        """
    @property
    def collision_shapes(self) -> list:
        """
        every collision shape: link, type, size (box full sides; cylinder (r, length)), origin 4x4, points
        """
    @property
    def dof_names(self) -> list[str]:
        """
        names of the actuated joints, in the order of q
        """
    @property
    def fingers(self) -> list:
        """
        list of dicts: name, tip_link, closing rate per DOF
        """
    @property
    def grasp_types(self) -> list[str]:
        ...
    @property
    def joint_names(self) -> list[str]:
        ...
    @property
    def link_names(self) -> list[str]:
        ...
    @property
    def lower_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_dofs,) rad or m
        """
    @property
    def n_dofs(self) -> int:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def palm_link(self) -> str:
        ...
    @property
    def sidecar_path(self) -> str:
        ...
    @property
    def synergy_basis(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (k, n_dofs) synergy rows (0 rows without synergies)
        """
    @property
    def synergy_mean(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def thumb_dofs(self) -> list[int]:
        """
        indices of the actuated DOFs on the thumb chain
        """
    @property
    def upper_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_dofs,) rad or m
        """
    @property
    def urdf_path(self) -> str:
        ...
class PlanningObject:
    """
    An object ready for planning: mesh, mass properties (COM, torque scale), thumb regions,
    vertex normals and the Bullet collision mesh.
    
    Parameters
    ----------
    mesh : TriangleMesh
    regions : ThumbRegions
    density : float, kg/m^3, default 1000
    """
    def __init__(self, mesh: TriangleMesh, regions: ThumbRegions, density: typing.SupportsFloat | typing.SupportsIndex = 1000.0) -> None:
        ...
    @property
    def center(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) m: the COM, the torque reference point
        """
    @property
    def mass(self) -> MassProperties:
        ...
    @property
    def mesh(self) -> TriangleMesh:
        ...
    @property
    def regions(self) -> ThumbRegions:
        ...
    @property
    def torque_scale(self) -> float:
        """
        rho, m
        """
    @property
    def vertex_normals(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        ...
class _GraspResult:
    @property
    def candidate(self) -> tuple:
        ...
    @property
    def candidate_index(self) -> int:
        ...
    @property
    def contact_depths(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def contact_links(self) -> list[int]:
        ...
    @property
    def contacts(self) -> Contacts:
        ...
    @property
    def coverage(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def dofs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def epsilon(self) -> float:
        ...
    @property
    def force_closure(self) -> bool:
        ...
    @property
    def joints(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def k_m(self) -> float:
        ...
    @property
    def rank(self) -> int:
        ...
    @property
    def score(self) -> float:
        ...
    @property
    def volume(self) -> float:
        ...
    @property
    def wrist(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        ...
class _PlanResult:
    @property
    def cancelled(self) -> bool:
        ...
    @property
    def candidates(self) -> int:
        ...
    @property
    def contact_seconds(self) -> float:
        ...
    @property
    def coverage_seconds(self) -> float:
        ...
    @property
    def evaluated(self) -> int:
        ...
    @property
    def grasps(self) -> list[_GraspResult]:
        ...
    @property
    def hull_seconds(self) -> float:
        ...
    @property
    def rejected(self) -> dict:
        ...
    @property
    def screen_seconds(self) -> float:
        ...
    @property
    def screened(self) -> int:
        ...
    @property
    def seed(self) -> int:
        ...
    @property
    def threads(self) -> int:
        ...
    @property
    def torque_scale(self) -> float:
        ...
    @property
    def valid(self) -> int:
        ...
class ShapeKind:
    """
    Geometry of a ShapePart.
    
    Members:
    
      Box
    
      Sphere
    
      Cylinder
    
      ConvexHull
    
      Plane
    
      TriangleMesh
    """
    Box: typing.ClassVar[ShapeKind]
    ConvexHull: typing.ClassVar[ShapeKind]
    Cylinder: typing.ClassVar[ShapeKind]
    Plane: typing.ClassVar[ShapeKind]
    Sphere: typing.ClassVar[ShapeKind]
    TriangleMesh: typing.ClassVar[ShapeKind]
    __members__: typing.ClassVar[dict[str, ShapeKind]]
    @typing.overload
    def __eq__(self, other: ShapeKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ShapeKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ShapePart:
    """
    One convex part of a tool (object frame) or one static part of the environment (world frame).
    Build with the static factories; pose by ``position`` (m) and ``orientation`` (w, x, y, z).
    Environment parts also carry ``friction``, ``contact_stiffness`` (N/m, 0 = rigid) and
    ``contact_damping`` (N s/m). ``margin`` (m) is Bullet's collision margin (hulls grow by it).
    """
    @staticmethod
    def box(half_extents: typing.Any, position: typing.Any = (0.0, 0.0, 0.0), orientation: typing.Any = (1.0, 0.0, 0.0, 0.0)) -> ShapePart:
        """
        A box of half extents (3,) m.
        """
    @staticmethod
    def convex_hull(points: typing.Any) -> ShapePart:
        """
        The convex hull of (n >= 4, 3) points, m.
        """
    @staticmethod
    def cylinder(radius: typing.SupportsFloat | typing.SupportsIndex, half_height: typing.SupportsFloat | typing.SupportsIndex, position: typing.Any = (0.0, 0.0, 0.0), orientation: typing.Any = (1.0, 0.0, 0.0, 0.0)) -> ShapePart:
        """
        A cylinder along the part's z axis.
        """
    @staticmethod
    def plane(normal: typing.Any, point: typing.Any = (0.0, 0.0, 0.0)) -> ShapePart:
        """
        The plane through point with outward normal (solid behind it). Environment only.
        """
    @staticmethod
    def sphere(radius: typing.SupportsFloat | typing.SupportsIndex, position: typing.Any = (0.0, 0.0, 0.0)) -> ShapePart:
        ...
    @staticmethod
    def triangle_mesh(vertices: typing.Any, triangles: typing.Any) -> ShapePart:
        """
        A static triangle mesh (BVH). Environment only.
        """
    def __repr__(self) -> str:
        ...
    @property
    def contact_damping(self) -> float:
        ...
    @contact_damping.setter
    def contact_damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def contact_stiffness(self) -> float:
        ...
    @contact_stiffness.setter
    def contact_stiffness(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction(self) -> float:
        ...
    @friction.setter
    def friction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kind(self) -> ShapeKind:
        ...
    @property
    def margin(self) -> float:
        ...
    @margin.setter
    def margin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def orientation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @orientation.setter
    def orientation(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"]) -> None:
        ...
    @property
    def points(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        ...
    @property
    def position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @position.setter
    def position(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def size(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class ToolModel:
    """
    The tool: convex parts and mass properties in the OBJECT frame (the TWC's frame).
    
    Parameters
    ----------
    parts : list of ShapePart (box, sphere, cylinder, convex_hull)
    mass : float, kg
    center_of_mass : (3,) float, m
    inertia : (3, 3) float, kg m^2 about the COM, object axes (symmetric positive definite)
    friction : float, Coulomb coefficient (Bullet multiplies it with the surface's)
    """
    def __init__(self, parts: collections.abc.Sequence[ShapePart], mass: typing.SupportsFloat | typing.SupportsIndex, center_of_mass: typing.Any, inertia: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"], friction: typing.SupportsFloat | typing.SupportsIndex = 0.5) -> None:
        ...
    @property
    def center_of_mass(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @center_of_mass.setter
    def center_of_mass(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def friction(self) -> float:
        ...
    @friction.setter
    def friction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @inertia.setter
    def inertia(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
    @property
    def mass(self) -> float:
        ...
    @mass.setter
    def mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def parts(self) -> list[ShapePart]:
        ...
    @parts.setter
    def parts(self, arg0: collections.abc.Sequence[ShapePart]) -> None:
        ...
class Environment:
    """
    The static world: parts (world frame) and gravity.
    """
    def __init__(self, parts: collections.abc.Sequence[ShapePart] = [], gravity: typing.Any = (0.0, 0.0, -9.80665)) -> None:
        ...
    @property
    def gravity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @gravity.setter
    def gravity(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def parts(self) -> list[ShapePart]:
        ...
    @parts.setter
    def parts(self, arg0: collections.abc.Sequence[ShapePart]) -> None:
        ...
class Coupling:
    """
    The 6-DOF virtual spring-damper between the operator's pose and the tool:
    f = Kp (p_op - p) + Kd (v_op - v) at the COM (world), tau = R [Kr e + Dr (w_op - w)] with
    object-frame 3x3 gains and e the rotation vector of R_op R^T (in object axes).
    """
    @staticmethod
    def for_tool(tool: ToolModel, linear_stiffness: typing.SupportsFloat | typing.SupportsIndex, angular_frequency: typing.SupportsFloat | typing.SupportsIndex = 60.0, damping_ratio: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> Coupling:
        """
        Kd = 2 zeta sqrt(Kp m), Kr = omega^2 I, Dr = 2 zeta omega I (inertia-scaled, so every axis has the same natural frequency).
        """
    def __init__(self, linear_stiffness: typing.SupportsFloat | typing.SupportsIndex = 0.0, linear_damping: typing.SupportsFloat | typing.SupportsIndex = 0.0, angular_stiffness: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"] = ..., angular_damping: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"] = ...) -> None:
        ...
    @property
    def angular_damping(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @angular_damping.setter
    def angular_damping(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
    @property
    def angular_stiffness(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @angular_stiffness.setter
    def angular_stiffness(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
    @property
    def linear_damping(self) -> float:
        ...
    @linear_damping.setter
    def linear_damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def linear_stiffness(self) -> float:
        ...
    @linear_stiffness.setter
    def linear_stiffness(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
def _auto_grasp(hand: HandModel, object: PlanningObject, request: dict, candidate: typing.Any) -> dict:
    """
    Auto-grasp one candidate: wrist, joints, per-link contacts (link, points, normals, depths).
    """
def _convex_hull(points: typing.Any) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], float]:
    """
    Testing hook: the raw Qhull backend, (normals, offsets, volume) of conv(points).
    """
def _enumerate_candidates(hand: HandModel, object: PlanningObject, request: dict) -> list:
    """
    Candidates (vertex, direction, pitch, preshape) of a request, in search order.
    """
def _evaluate_grasps(contact_sets: collections.abc.Sequence[Contacts], disturbances: typing.Any, ks: typing.Any, threads: typing.Any = 0, center: typing.Any = (0.0, 0.0, 0.0), torque_scale: typing.Any = None, cone_edges: typing.Any = 8, norm: typing.Any = 'L1', max_minkowski_points: typing.Any = 200000, max_hull_points: typing.Any = 512, on_progress: typing.Any = None) -> dict:
    """
    Native batch evaluation behind taskwrench.evaluate_grasps (see its docstring).
    """
def _execute_grasp(hand: HandModel, object: PlanningObject, wrist: typing.Any, joints: typing.Any, disturbances: typing.Any, request: dict, perturbation: typing.Any = None) -> dict:
    """
    Native single execution behind taskwrench.validation.execute_grasp (see there).
    """
def _joint_torque_limits(hand: HandModel, fingertip_force: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    Torque limit (N m) of every joint: fingertip_force x the joint's lever to its fingertip.
    """
def _plan(hand: HandModel, object: PlanningObject, disturbances: typing.Any, request: dict, candidates: typing.Any = None, on_progress: typing.Any = None) -> _PlanResult:
    """
    Native search behind taskwrench.planning.plan (see there).
    """
def _run_trials(hand: HandModel, object: PlanningObject, wrists: typing.Any, joints: typing.Any, disturbances: typing.Any, request: dict, trials: dict, on_progress: typing.Any = None) -> list:
    """
    Native seeded trials behind taskwrench.validation.validate (see there).
    """
def default_torque_scale(contacts: Contacts, center: typing.Any = (0.0, 0.0, 0.0)) -> float:
    """
    Largest distance from center to a contact, metres (1 if all sit at the center).
    """
def gauge_kernel_variant() -> str:
    """
    Which compiled variant of the coverage kernel this CPU runs.
    """
def load_hand(urdf: str, sidecar: typing.Any = None, package_dirs: collections.abc.Sequence[str] = []) -> HandModel:
    """
    Load a hand from a URDF and its sidecar (default ``<urdf stem>.hand.json`` beside it).
    
    Raises
    ------
    ValueError
        A URDF or sidecar that does not parse, a missing link, a broken mimic, no thumb chain
        (the message names the file).
    """
def load_mesh(path: str, unit: str = 'm') -> TriangleMesh:
    """
    Load a PLY, OBJ, STL, DAE or glTF mesh (assimp) into one triangle mesh in metres.
    
    Parameters
    ----------
    path : str
    unit : {"m", "cm", "mm"}, default "m"
        The file's length unit; vertices are scaled to metres.
    
    Raises
    ------
    ValueError
        The file is missing, does not parse, or holds no triangle (the message names it).
    """
def load_thumb_regions(mesh: TriangleMesh, sidecar: typing.Any = None) -> ThumbRegions:
    """
    Match a thumb-region sidecar (JSON: colour -> thumb directions) against the mesh's vertex colours.
    No sidecar: every vertex allowed along the six axes, with a warning in ``.warning``.
    """
def mass_properties(mesh: TriangleMesh, density: typing.SupportsFloat | typing.SupportsIndex = 1000.0) -> MassProperties:
    """
    Volume, mass, COM, inertia and largest radius of a mesh's solid at `density` kg/m^3.
    """
def primitive_wrenches(contacts: Contacts, center: typing.Any, torque_scale: typing.Any, cone_edges: typing.Any = 8) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 6]"]:
    """
    Primitive wrenches [f_ij, ((p_i - c) x f_ij) / rho] in the scaled space.
    
    Returns
    -------
    (n * m, 6) float
    """
def record_demonstration(tool: ToolModel, environment: Environment, times: typing.Any, positions: typing.Any, orientations: typing.Any, coupling: Coupling, sample_rate: typing.SupportsFloat | typing.SupportsIndex = 100.0, internal_step: typing.SupportsFloat | typing.SupportsIndex = 0.001, solver_iterations: typing.SupportsInt | typing.SupportsIndex = 50, on_progress: typing.Any = None) -> dict:
    """
    Runs one demonstration in Bullet and records it (paper sec. 2.2, eq. 7).
    
    Parameters
    ----------
    tool : ToolModel
    environment : Environment
    times : (N,) float, s, strictly increasing, N >= 2
    positions : (N, 3) float, m: the operator's object-frame origin in the world
    orientations : (N, 4) float: the operator's object-to-world quaternions (w, x, y, z), unit
    coupling : Coupling
    sample_rate : float, Hz (100: the paper's rate)
    internal_step : float, s (1 ms); 1 / sample_rate must be a whole number of steps
    solver_iterations : int
    on_progress : callable(int) or None
        Called about every 0.1 s with the number of internal steps done.
    
    Returns
    -------
    dict
        ``times`` (K,) s; ``contact`` (K, 6) w_c, the environment on the tool; ``noncontact`` (K, 6)
        w_n = [R^T m (g - a), -(I alpha + omega x I omega)] as a disturbance; ``coupling`` (K, 6) the
        hand's wrench (= -(contact + noncontact) by Newton-Euler); all N and N m in the object frame
        about the COM, averaged over each sample window. ``positions`` (K, 3) m and ``orientations``
        (K, 4) (w, x, y, z) of the object frame at the window ends; ``contact_points`` (K,).
    """
def resolve_threads(threads: typing.Any = 0) -> int:
    """
    Workers a request for `threads` gets (0 = one per hardware thread).
    """
def save_mesh(mesh: TriangleMesh, path: str) -> None:
    """
    Write a mesh (PLY keeps vertex colours; OBJ/STL/DAE/glTF through assimp).
    """
def select_k(disturbances: typing.Any, f_max: typing.Any) -> float:
    """
    The scale k0 = min(max_i ||f_i||, f_max) of the paper's eq. 10.
    
    Parameters
    ----------
    disturbances : (L, 6) float or Disturbances
    f_max : float, N
        The hand's largest contact force (20 N for the Barrett BH8-280).
    
    Returns
    -------
    float, N
    """
__version__: str = '0.1.0'
