"""
taskwrench native core: grasp wrench spaces, task coverage and batch evaluation.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Cancelled', 'ClosingState', 'Contacts', 'Coupling', 'CoverageRequest', 'CoverageResult', 'DEFAULT_DENSITY', 'Disturbances', 'Environment', 'ExecutionBackend', 'ExecutionRequest', 'ExecutionResult', 'ExecutionSetup', 'GraspCandidate', 'GraspResult', 'GraspWrenchSpace', 'HandDescription', 'HandFinger', 'HandJoint', 'HandLink', 'HandModel', 'HandShape', 'HullOptions', 'LinkContact', 'MassProperties', 'MujocoSettings', 'OBJECTIVES', 'ObjectPose', 'ObjectRegime', 'OutOfMemoryError', 'PalmOverlap', 'Perturbation', 'PlanRequest', 'PlanResult', 'PlanningObject', 'PreshapeOptions', 'QhullError', 'Shape', 'ShapePart', 'ShapeType', 'TOLERANCES', 'TaskwrenchError', 'ThumbRegion', 'ThumbRegions', 'ToolModel', 'TrialRequest', 'TrialsResult', 'TriangleMesh', 'build_hand', 'default_preshapes', 'default_torque_scale', 'dofs_below_palm', 'finger_closing_rates', 'free_dofs', 'gauge_kernel_variant', 'load_hand', 'load_mesh', 'load_thumb_regions', 'mass_properties', 'objective_score', 'plan_scales', 'preshape_box', 'preshape_grid_size', 'primitive_wrenches', 'protocol', 'rank_key', 'record_demonstration', 'resolve_preshapes', 'resolve_threads', 'save_mesh', 'scrambled_halton', 'select_k']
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
        """
        int: m, the edges of each contact's friction pyramid, so the space has contacts x m primitive wrenches (each with unit normal force).
        """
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
        """
        str, "L1" or "Linf": the unit GWS's bound on the normal contact forces, their sum at most 1 (L1, eq. 4: the convex hull of the primitive wrenches) or each at most 1 (Linf: the Minkowski sum of the per-contact hulls).
        """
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
        """
        (V, 3) uint8: RGB per vertex, or (0, 3) when the file has none (a copy).
        """
    @property
    def source(self) -> str:
        """
        str: the file the mesh was loaded from ('' when built in memory).
        """
    @property
    def triangles(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 3]"]:
        """
        (T, 3) int: vertex indices of each triangle, counter-clockwise seen from outside (a copy).
        """
    @property
    def vertices(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (V, 3) float, metres: the vertices (a view on the mesh's own array, no copy).
        """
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
        """
        bool: every edge shared by exactly two consistently wound triangles.
        """
class ThumbRegion:
    """
    Painted vertices where the thumb may go, and its directions.
    """
    @property
    def color(self) -> tuple[int, int, int]:
        """
        (r, g, b) ints 0-255: the vertex colour that marks the region.
        """
    @property
    def directions(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        (k, 3) unit thumb directions, object frame
        """
    @property
    def name(self) -> str:
        """
        str: the region's name in the sidecar.
        """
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
        """
        bool: False when nothing was painted or matched: then ``regions`` is one region 'all' with every vertex and the six axis directions.
        """
    @property
    def regions(self) -> list[ThumbRegion]:
        """
        list of ThumbRegion.
        """
    @property
    def warning(self) -> str:
        """
        str: empty when the regions were painted and matched, else why not.
        """
class HullOptions:
    """
    How mesh collision shapes of a hand are reduced (the C++ ``taskwrench::HullOptions``): the convex
    hull, then at most ``max_vertices`` of its vertices chosen farthest first until every hull vertex
    is within ``tolerance`` of their hull. Its defaults are those of :func:`load_hand` and
    :func:`build_hand`.
    """
    def __init__(self) -> None:
        ...
    @property
    def max_vertices(self) -> int:
        """
        int >= 4, default 48
        """
    @max_vertices.setter
    def max_vertices(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance(self) -> float:
        """
        float > 0, m, default 0.5e-3
        """
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class HandShape:
    """
    One collision shape of a hand link, in the link frame (the C++ ``taskwrench::LinkCollision``, with
    the link it belongs to).
    
    Attributes
    ----------
    link : str
    link_index : int
        The link (``HandModel.link_names`` order).
    type : {"box", "sphere", "cylinder", "capsule", "convex_hull"}
    origin : (4, 4) float, m
        The shape frame in the link frame (cylinders and capsules along the shape's z).
    half_sizes : (3,) float, m
        Box: half sides. Cylinder and capsule: (radius, half length of the axis or of the capsule's
        cylinder part, 0). Sphere: (radius, 0, 0). Convex hull: unused (zeros).
    points : (P, 3) float, m
        Convex hull vertices in the shape frame ((0, 3) otherwise).
    mesh_file : str
        The mesh a hull came from ('' for primitives).
    hull_deviation : float, m
        How far the mesh's full hull reaches outside ``points``' hull (0 if whole).
    
    Item access (``shape["points"]``) takes the same names.
    """
    def __getitem__(self, key: str) -> typing.Any:
        """
        The attribute ``key`` (see the class; KeyError for other names).
        """
    def __repr__(self) -> str:
        ...
    def get(self, key: str, default: typing.Any = None) -> typing.Any:
        """
        The item ``key``, or ``default``.
        """
    def keys(self) -> list[str]:
        """
        The names item access takes.
        """
    @property
    def half_sizes(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float, m: half sizes (see the class)
        """
    @property
    def hull_deviation(self) -> float:
        """
        float, m (see the class)
        """
    @property
    def link(self) -> str:
        """
        str: the link's name
        """
    @property
    def link_index(self) -> int:
        """
        int: the link's index
        """
    @property
    def mesh_file(self) -> str:
        """
        str: a hull's mesh file ('' otherwise)
        """
    @property
    def origin(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        (4, 4) float, m: the shape frame in the link frame
        """
    @property
    def points(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        (P, 3) float, m: convex hull vertices ((0, 3) otherwise)
        """
    @property
    def pose(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        (4, 4) float, m: ``origin`` (the name the simulators read)
        """
    @property
    def type(self) -> str:
        """
        str: box, sphere, cylinder, capsule or convex_hull
        """
class HandFinger:
    """
    One finger of a hand's sidecar (the C++ ``taskwrench::Finger``, its tip link named).
    
    Attributes
    ----------
    name : str
    tip_link : str
    tip_link_index : int
    links : list of int
        Links from the palm (exclusive) to the tip (inclusive).
    closing : (n_dofs,) float
        Closing rate per actuated DOF (0 for the others).
    
    Item access (``finger["tip_link"]``) takes the same names.
    """
    def __getitem__(self, key: str) -> typing.Any:
        """
        The attribute ``key`` (see the class; KeyError for other names).
        """
    def __repr__(self) -> str:
        ...
    def get(self, key: str, default: typing.Any = None) -> typing.Any:
        """
        The item ``key``, or ``default``.
        """
    def keys(self) -> list[str]:
        """
        The names item access takes.
        """
    @property
    def closing(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_dofs,) float: closing rate per actuated DOF
        """
    @property
    def links(self) -> list[int]:
        """
        list of int: palm (exclusive) to tip (inclusive)
        """
    @property
    def name(self) -> str:
        """
        str
        """
    @property
    def tip_link(self) -> str:
        """
        str: the tip link's name
        """
    @property
    def tip_link_index(self) -> int:
        """
        int: the tip link's index
        """
class HandLink:
    """
    One link of a hand: its name, the joint that moves it and its shapes.
    """
    def __repr__(self) -> str:
        ...
    @property
    def index(self) -> int:
        """
        int: its index (``HandModel.link_names`` order)
        """
    @property
    def name(self) -> str:
        """
        str
        """
    @property
    def parent_joint(self) -> int:
        """
        int: index of the joint that moves it; -1 for the root
        """
    @property
    def shapes(self) -> list[HandShape]:
        """
        list of HandShape: its collision shapes (link frame)
        """
class HandJoint:
    """
    One joint of a hand's tree (the C++ ``taskwrench::Joint``, with the name of the joint it follows).
    
    The child link frame is ``origin`` (in the parent link frame) at value 0, then moved about or
    along ``axis`` (unit, child frame) by the joint's value. Item access (``joint["child_link"]``)
    takes the attribute names, except ``"mimic"``, which gives ``mimic_leader`` (the leader's name, as
    the dicts these records replace did).
    """
    def __getitem__(self, key: str) -> typing.Any:
        """
        The attribute ``key`` (see the class; KeyError for other names).
        """
    def __repr__(self) -> str:
        ...
    def get(self, key: str, default: typing.Any = None) -> typing.Any:
        """
        The item ``key``, or ``default``.
        """
    def keys(self) -> list[str]:
        """
        The names item access takes.
        """
    @property
    def axis(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float: unit, child frame
        """
    @property
    def child(self) -> int:
        """
        int: ``child_link`` (the name the simulators read)
        """
    @property
    def child_link(self) -> int:
        """
        int: index of the child link
        """
    @property
    def dof(self) -> int:
        """
        int: index into the actuated vector q; -1 for fixed and mimic joints (and in a description not built yet)
        """
    @property
    def effort(self) -> float:
        """
        float, N m or N (0 if the model gives none)
        """
    @property
    def lower(self) -> float:
        """
        float, rad or m (-inf for continuous joints)
        """
    @property
    def mimic(self) -> int:
        """
        int: ``mimic_joint`` (the name the simulators read)
        """
    @property
    def mimic_joint(self) -> int:
        """
        int: index of the joint this one follows (-1: none); its value is multiplier times the leader's plus offset
        """
    @property
    def mimic_leader(self) -> typing.Any:
        """
        str or None: the name of the joint this one follows
        """
    @property
    def multiplier(self) -> float:
        """
        float
        """
    @property
    def name(self) -> str:
        """
        str
        """
    @property
    def offset(self) -> float:
        """
        float, rad or m
        """
    @property
    def origin(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        (4, 4) float, m: the child frame in the parent frame at value 0
        """
    @property
    def parent(self) -> int:
        """
        int: ``parent_link`` (the name the simulators read)
        """
    @property
    def parent_link(self) -> int:
        """
        int: index of the parent link
        """
    @property
    def type(self) -> str:
        """
        str: revolute, continuous, prismatic or fixed
        """
    @property
    def upper(self) -> float:
        """
        float, rad or m (inf for continuous joints)
        """
    @property
    def velocity(self) -> float:
        """
        float, rad/s or m/s (0 if the model gives none)
        """
class HandDescription:
    """
    A hand's kinematic tree and collision shapes (the C++ ``taskwrench::HandDescription``): what a
    model file gives (the URDF parser, the MJCF reader) and what a loaded ``HandModel`` is made of
    (:meth:`HandModel.description`). ``links[0]`` is the root; links come parents first.
    
    Its dict form (:meth:`to_dict`, :meth:`from_dict`, the one reader and writer):
    ``{"name", "source", "links": [{"name", "shapes": [{"type", "origin", "half_sizes",
    "points"}]}], "joints": [{"name", "type", "parent_link", "child_link", "origin", "axis",
    "lower", "upper", "mimic": None or {"joint", "multiplier", "offset"}}]}`` (arrays as numpy
    arrays, m and rad).
    """
    @staticmethod
    def from_dict(doc: typing.Any) -> HandDescription:
        """
        A description from its dict form (see the class); ValueError naming the entry.
        """
    def __repr__(self) -> str:
        ...
    def to_dict(self) -> dict:
        """
        The dict form (see the class).
        """
    @property
    def joints(self) -> typing.Any:
        """
        list of HandJoint (the same list at every access)
        """
    @property
    def links(self) -> typing.Any:
        """
        list of HandLink, root first, parents before children (the same list at every access)
        """
    @property
    def name(self) -> str:
        """
        str: the hand's name
        """
    @property
    def root(self) -> int:
        """
        int: index of the root link (the wrist, fixed in the world): 0
        """
    @property
    def source(self) -> str:
        """
        str: the model file
        """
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
    def description(self) -> HandDescription:
        """
        HandDescription: the model's links and joints as built (couplings resolved, DOFs numbered), what the simulators build their hands from.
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
    def collision_shapes(self) -> list[HandShape]:
        """
        list of HandShape: every collision shape, links in model order (type box, sphere, cylinder, capsule or convex_hull; half_sizes (3,) m: box half extents, sphere (r, 0, 0), cylinder and capsule (r, half length, 0) along z; origin 4x4; points (n, 3) m; hull_deviation m)
        """
    @property
    def dof_names(self) -> list[str]:
        """
        names of the actuated joints, in the order of q
        """
    @property
    def fingers(self) -> list[HandFinger]:
        """
        list of HandFinger: the sidecar's fingers (name, tip_link, closing rate per DOF)
        """
    @property
    def grasp_types(self) -> list[str]:
        """
        list of str: the grasp types of the sidecar (preshape families)
        """
    @property
    def joint_names(self) -> list[str]:
        """
        list of str: every joint of the URDF (fixed and mimic ones too), in model order
        """
    @property
    def joints(self) -> list[HandJoint]:
        """
        list of HandJoint: every joint, in model order (couplings resolved: ``mimic_leader`` names the actuated joint a mimic follows)
        """
    @property
    def link_names(self) -> list[str]:
        """
        list of str: every link, in model order (contact_links index into it)
        """
    @property
    def lower_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_dofs,) rad or m
        """
    @property
    def n_dofs(self) -> int:
        """
        int: actuated joints, the length of a joint vector q.
        """
    @property
    def name(self) -> str:
        """
        str: the hand's name (the URDF's robot name).
        """
    @property
    def palm_link(self) -> typing.Any:
        """
        the palm link's name (None for a kinematics-only model)
        """
    @property
    def sidecar_path(self) -> str:
        """
        str: the sidecar it was loaded from ('' when none).
        """
    @property
    def synergy_basis(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (k, n_dofs) synergy rows (0 rows without synergies)
        """
    @property
    def synergy_mean(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_dofs,) rad or m: the synergy origin, q = mean + basis^T c (empty without synergies)
        """
    @property
    def thumb_contact_frame(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        (4, 4) the pad frame in the tip link: x out of the pad, z along pointing
        """
    @property
    def thumb_contact_normal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) unit, out of the pad, thumb tip link frame
        """
    @property
    def thumb_contact_point(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) m, the pad point in the thumb tip link frame
        """
    @property
    def thumb_dofs(self) -> list[int]:
        """
        indices of the actuated DOFs on the thumb chain, palm first
        """
    @property
    def thumb_pointing(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) unit, where the thumb points, thumb tip link frame
        """
    @property
    def thumb_tip_link(self) -> typing.Any:
        """
        the thumb's tip link (None for a kinematics-only model)
        """
    @property
    def upper_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_dofs,) rad or m
        """
    @property
    def urdf_path(self) -> str:
        """
        str: the URDF it was loaded from.
        """
class PlanningObject:
    """
    An object ready for planning: mesh, mass properties (COM, torque scale), thumb regions,
    vertex normals and the Bullet collision mesh.
    
    Parameters
    ----------
    mesh : TriangleMesh
    regions : ThumbRegions
    density : float, kg/m^3, default DEFAULT_DENSITY (1000)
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
        """
        MassProperties: volume, mass, COM, inertia at the object's density.
        """
    @property
    def mesh(self) -> TriangleMesh:
        """
        TriangleMesh: the object's surface, metres.
        """
    @property
    def regions(self) -> ThumbRegions:
        """
        ThumbRegions: where the thumb may go.
        """
    @property
    def torque_scale(self) -> float:
        """
        rho, m
        """
    @property
    def vertex_normals(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        (V, 3) float: unit outward normals per vertex (area-weighted face normals).
        """
class PlanRequest:
    """
    What the planner searches and how it ranks the grasps (the C++ ``taskwrench::PlanRequest``).
    
    Every default is the C++ default; :meth:`validate` is the one check (it raises ValueError naming
    the field, what was expected and what came). Setting a field checks its type only.
    ``taskwrench.planning.PlanRequest`` is the keyword face on this class.
    """
    default_pitches: typing.ClassVar[list] = [-0.5235987755982988, -0.2617993877991494, 0.0, 0.2617993877991494, 0.5235987755982988]
    def __copy__(self) -> PlanRequest:
        ...
    def __deepcopy__(self, memo: dict) -> PlanRequest:
        ...
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, other: PlanRequest) -> None:
        """
        A copy.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Check every field that does not depend on the hand; ValueError naming the field.
        """
    @property
    def closing_tolerance(self) -> float:
        """
        float > 0, m, default 2e-4: how close a closing finger comes before it stops.
        """
    @closing_tolerance.setter
    def closing_tolerance(self, arg1: typing.Any) -> None:
        ...
    @property
    def cone_edges(self) -> int:
        """
        int >= 3, default 8: edges of each linearised friction cone.
        """
    @cone_edges.setter
    def cone_edges(self, arg1: typing.Any) -> None:
        ...
    @property
    def contact_distance(self) -> float:
        """
        float > 0, m, default 4e-4: links within this distance of the object after closing count as touching (twice the closing tolerance).
        """
    @contact_distance.setter
    def contact_distance(self, arg1: typing.Any) -> None:
        ...
    @property
    def f_max(self) -> float:
        """
        float > 0, N, default 20: the hand's largest contact force for eq. 10 (Barrett BH8-280).
        """
    @f_max.setter
    def f_max(self, arg1: typing.Any) -> None:
        ...
    @property
    def friction(self) -> float:
        """
        float > 0, default 1: Coulomb coefficient of the contacts (the paper's mu = 1).
        """
    @friction.setter
    def friction(self, arg1: typing.Any) -> None:
        ...
    @property
    def grasp_type(self) -> str:
        """
        str, default '' (any): a grasp type of the hand's sidecar ('power': palm contact, 'precision': fingertips only for the bundled hands).
        """
    @grasp_type.setter
    def grasp_type(self, arg1: typing.Any) -> None:
        ...
    @property
    def k(self) -> float | None:
        """
        float > 0 or None, N: contact-force scale of Q and of the objective; None (default): k0 = min(max_i ||f_i||, f_max) of the task (eq. 10).
        """
    @k.setter
    def k(self, arg1: typing.Any) -> None:
        ...
    @property
    def ks(self) -> list[float]:
        """
        list of float > 0, N: scales of each grasp's Q-k curve (used ascending); empty (default): 40 evenly spaced scales from k/20 to 3 k.
        """
    @ks.setter
    def ks(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_candidates(self) -> int:
        """
        int >= 0, default 0: if > 0 and the grid is larger, a seeded random subset of this many.
        """
    @max_candidates.setter
    def max_candidates(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_penetration(self) -> float:
        """
        float > 0, m, default 1e-3: a link deeper than this in the object before closing rejects the candidate.
        """
    @max_penetration.setter
    def max_penetration(self, arg1: typing.Any) -> None:
        ...
    @property
    def objective(self) -> str:
        """
        str, default 'coverage': rank by task coverage Q at k (eq. 9), 'epsilon' (Ferrari-Canny, L1), 'volume' (UGWS volume, scaled space), 'km' (k_m of eq. 6, smaller is better), or with robust_samples > 0 'robust_q' (mean Q(k) over perturbed object poses), 'robust_q_p10' (its robust_quantile), 'robust_fc' (share in force closure) or 'robust_epsilon' (mean epsilon over them, re-ranking the best by epsilon).
        """
    @objective.setter
    def objective(self, arg1: typing.Any) -> None:
        ...
    @property
    def objectives(self) -> list[str]:
        """
        list of str, default []: further objectives whose top lists the same search keeps (PlanResult.tops), distinct; 'objective' is always the first list. The screen keeps a grasp while it could still enter any of them.
        """
    @objectives.setter
    def objectives(self, arg1: typing.Any) -> None:
        ...
    @property
    def pitches(self) -> list[float]:
        """
        list of float, rad, default -30, -15, 0, 15, 30 degrees: pitches of the hand about the thumb contact.
        """
    @pitches.setter
    def pitches(self, arg1: typing.Any) -> None:
        ...
    @property
    def preshapes(self) -> typing.Any:
        """
        (P, n_dofs) float or None, rad or m: the remaining hand DOFs tried at every site, direction and pitch; None (default): the hand's default_preshapes with the request's seed (resolve_preshapes).
        """
    @preshapes.setter
    def preshapes(self, arg1: typing.Any) -> None:
        ...
    @property
    def robust_angle(self) -> float:
        """
        float in [0, pi], rad, default 3 degrees: largest rotation of a perturbation about the object's COM (angle uniform up to it, uniform axis).
        """
    @robust_angle.setter
    def robust_angle(self, arg1: typing.Any) -> None:
        ...
    @property
    def robust_pool(self) -> int:
        """
        int >= 1, default 20: with a robust objective, the best max(top, robust_pool) grasps by coverage are re-closed and ranked by it (top = 0: every valid grasp).
        """
    @robust_pool.setter
    def robust_pool(self, arg1: typing.Any) -> None:
        ...
    @property
    def robust_position(self) -> float:
        """
        float >= 0, m, default 0.002: largest translation of a perturbation (uniform in a ball).
        """
    @robust_position.setter
    def robust_position(self, arg1: typing.Any) -> None:
        ...
    @property
    def robust_quantile(self) -> float:
        """
        float in [0, 1], default 0.1: the quantile of the perturbations' Q(k) reported as robust_q_p10 (linear interpolation, numpy's default).
        """
    @robust_quantile.setter
    def robust_quantile(self, arg1: typing.Any) -> None:
        ...
    @property
    def robust_samples(self) -> int:
        """
        int >= 0, default 0 (off): re-close each kept grasp on this many seeded perturbations of the object pose (the same ones for every grasp) and score it by robust_q, robust_q_p10 and robust_fc.
        """
    @robust_samples.setter
    def robust_samples(self, arg1: typing.Any) -> None:
        ...
    @property
    def screen(self) -> bool:
        """
        bool, default True: with top > 0 (objectives other than 'volume'), skip the hull of grasps whose certified bounds cannot reach the top (the same top grasps).
        """
    @screen.setter
    def screen(self, arg1: typing.Any) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        int >= 0, default 0: seed of every random choice; recorded in results.
        """
    @seed.setter
    def seed(self, arg1: typing.Any) -> None:
        ...
    @property
    def site_spacing(self) -> float:
        """
        float > 0, m, default 0.01: thumb sites are the painted vertices thinned to one per grid cell of this size.
        """
    @site_spacing.setter
    def site_spacing(self, arg1: typing.Any) -> None:
        ...
    @property
    def threads(self) -> int:
        """
        int >= 0, default 0 (one per hardware thread): worker threads; results do not depend on it.
        """
    @threads.setter
    def threads(self, arg1: typing.Any) -> None:
        ...
    @property
    def top(self) -> int:
        """
        int >= 0, default 10: grasps kept, best first (0 keeps every valid grasp).
        """
    @top.setter
    def top(self, arg1: typing.Any) -> None:
        ...
class GraspCandidate:
    """
    One point of the search space: a thumb site, a direction, a pitch and a preshape.
    """
    def __init__(self, vertex: typing.SupportsInt | typing.SupportsIndex, direction: typing.Any, pitch: typing.SupportsFloat | typing.SupportsIndex = 0.0, preshape: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def direction(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float: thumb direction before pitching (unit, object frame)
        """
    @direction.setter
    def direction(self, arg1: typing.Any) -> None:
        ...
    @property
    def pitch(self) -> float:
        """
        float, rad
        """
    @pitch.setter
    def pitch(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def preshape(self) -> int:
        """
        int: index into the request's preshapes
        """
    @preshape.setter
    def preshape(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def vertex(self) -> int:
        """
        int: object vertex the thumb contact sits on
        """
    @vertex.setter
    def vertex(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class GraspResult:
    """
    A planned grasp with every metric (the C++ ``taskwrench::GraspResult``); taskwrench.planning
    wraps it with names, the thumb site and JSON I/O.
    """
    @property
    def candidate(self) -> GraspCandidate:
        """
        GraspCandidate
        """
    @candidate.setter
    def candidate(self, arg0: GraspCandidate) -> None:
        ...
    @property
    def candidate_index(self) -> int:
        """
        int: index of the candidate in the search's list
        """
    @candidate_index.setter
    def candidate_index(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def contact_depths(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) float, m: > 0 penetrating
        """
    @contact_depths.setter
    def contact_depths(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def contact_links(self) -> list[int]:
        """
        list of int: hand link of each contact
        """
    @contact_links.setter
    def contact_links(self, arg0: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> None:
        ...
    @property
    def contact_margin(self) -> float:
        """
        float, m: clearance of the least engaged touching link (each link's nearest contact's signed distance, negative = penetrating; the largest over links)
        """
    @contact_margin.setter
    def contact_margin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def contacts(self) -> Contacts:
        """
        Contacts on the object, inward normals
        """
    @contacts.setter
    def contacts(self, arg0: Contacts) -> None:
        ...
    @property
    def coverage(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (m,) float: Q at each of the result's ks
        """
    @coverage.setter
    def coverage(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def dofs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_dofs,) float: actuated values after closing
        """
    @dofs.setter
    def dofs(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def epsilon(self) -> float:
        """
        float: Ferrari-Canny epsilon (L1, scaled space)
        """
    @epsilon.setter
    def epsilon(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def force_closure(self) -> bool:
        """
        bool
        """
    @force_closure.setter
    def force_closure(self, arg0: bool) -> None:
        ...
    @property
    def joints(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) float: every joint after closing (the clutch may break mimics)
        """
    @joints.setter
    def joints(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def k_m(self) -> float:
        """
        float, N: eq. 6; inf if some disturbance is never covered
        """
    @k_m.setter
    def k_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def q(self) -> float:
        """
        float: Q at the result's k (eq. 9)
        """
    @q.setter
    def q(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rank(self) -> int:
        """
        int: rank of the UGWS (6 unless degenerate)
        """
    @rank.setter
    def rank(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def robust_epsilon(self) -> float:
        """
        float: mean epsilon over the perturbations (0 where not force closure)
        """
    @robust_epsilon.setter
    def robust_epsilon(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def robust_fc(self) -> float:
        """
        float in [0, 1]: share of the perturbations in force closure
        """
    @robust_fc.setter
    def robust_fc(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def robust_q(self) -> float:
        """
        float: mean Q(k) over the perturbations
        """
    @robust_q.setter
    def robust_q(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def robust_q_p10(self) -> float:
        """
        float: the request's robust_quantile of Q(k) over the perturbations
        """
    @robust_q_p10.setter
    def robust_q_p10(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def robust_qs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (robust_samples,) float: Q(k) of each perturbation (0: no valid grasp)
        """
    @robust_qs.setter
    def robust_qs(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def robust_samples(self) -> int:
        """
        int: perturbations the grasp was re-closed on (0: not re-closed)
        """
    @robust_samples.setter
    def robust_samples(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def score(self) -> float:
        """
        float: the objective's value (higher is better; -k_m for 'km')
        """
    @score.setter
    def score(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def volume(self) -> float:
        """
        float: UGWS volume, scaled space
        """
    @volume.setter
    def volume(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wrist(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        (4, 4) float: pose of the hand's root link in the object frame, m
        """
class PlanResult:
    """
    The outcome of a native search (the C++ ``taskwrench::PlanResult``).
    """
    @property
    def cancelled(self) -> bool:
        """
        bool: stopped early (best so far kept)
        """
    @cancelled.setter
    def cancelled(self, arg0: bool) -> None:
        ...
    @property
    def candidates(self) -> int:
        """
        int: candidates in the search space
        """
    @candidates.setter
    def candidates(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def contact_seconds(self) -> float:
        """
        float, s (summed over workers): placing and closing the hand, reading contacts
        """
    @contact_seconds.setter
    def contact_seconds(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def coverage_seconds(self) -> float:
        """
        float, s: gauge and Q
        """
    @coverage_seconds.setter
    def coverage_seconds(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def evaluated(self) -> int:
        """
        int: candidates processed (fewer than candidates if cancelled)
        """
    @evaluated.setter
    def evaluated(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def grasps(self) -> list[GraspResult]:
        """
        list of GraspResult, best first
        """
    @grasps.setter
    def grasps(self, arg0: collections.abc.Sequence[GraspResult]) -> None:
        ...
    @property
    def hull_seconds(self) -> float:
        """
        float, s: building hulls
        """
    @hull_seconds.setter
    def hull_seconds(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k(self) -> float:
        """
        float, N: the k of each grasp's q
        """
    @k.setter
    def k(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ks(self) -> list[float]:
        """
        list of float, N: the scales of each grasp's coverage
        """
    @ks.setter
    def ks(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def objectives(self) -> list[str]:
        """
        list of str: the objective of each list of tops (the request's objective first)
        """
    @property
    def rejected(self) -> dict:
        """
        dict of str -> int: rejected candidates per reason
        """
    @property
    def robust_grasps(self) -> int:
        """
        int: grasps re-closed for robust ranking
        """
    @robust_grasps.setter
    def robust_grasps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def robust_rejected(self) -> dict:
        """
        dict of str -> int: robust re-closings per outcome ('valid', or the rejection reason; empty when robust ranking is off)
        """
    @property
    def robust_seconds(self) -> float:
        """
        float, s: robust re-closing (closing, contacts, hulls, Q), over workers
        """
    @robust_seconds.setter
    def robust_seconds(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def screen_seconds(self) -> float:
        """
        float, s: screening bounds
        """
    @screen_seconds.setter
    def screen_seconds(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def screened(self) -> int:
        """
        int: valid grasps ranked out by their bounds, never hulled
        """
    @screened.setter
    def screened(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        int
        """
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def threads(self) -> int:
        """
        int: worker threads used
        """
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tops(self) -> list[list[GraspResult]]:
        """
        list of list of GraspResult: per objective of objectives, its grasps best first, scored by that objective; tops[0] is grasps
        """
    @tops.setter
    def tops(self, arg0: collections.abc.Sequence[collections.abc.Sequence[GraspResult]]) -> None:
        ...
    @property
    def torque_scale(self) -> float:
        """
        float, m: rho of every hull
        """
    @torque_scale.setter
    def torque_scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def valid(self) -> int:
        """
        int: candidates that gave a grasp (scored or screened)
        """
    @valid.setter
    def valid(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class PreshapeOptions:
    """
    How default_preshapes builds a hand's preshapes (the defaults are the planner's).
    
    Attributes
    ----------
    n_free, n_thumb, n_synergy : int >= 1
        Values per free DOF, per thumb DOF, per synergy coefficient (default 3 each).
    synergy_range : (lo, hi) float
        Range of each synergy coefficient (default (-1, 1)).
    thumb_fractions : (lo, hi) float
        Thumb values span these fractions of each thumb DOF's range (default (0.2, 0.55)).
    thumb_values : list of float (rad or m) or None
        Explicit thumb values for every thumb DOF instead of the fractions.
    n_preshapes : int >= 1
        Largest grid used as it is; above it, the size of the Halton sample (default 27).
    seed : int >= 0
        Seed of the sample (default 0).
    """
    thumb_values: typing.Any
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, other: PreshapeOptions) -> None:
        """
        A copy.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming the first bad field.
        """
    @property
    def n_free(self) -> int:
        ...
    @n_free.setter
    def n_free(self, arg1: typing.Any) -> None:
        ...
    @property
    def n_preshapes(self) -> int:
        ...
    @n_preshapes.setter
    def n_preshapes(self, arg1: typing.Any) -> None:
        ...
    @property
    def n_synergy(self) -> int:
        ...
    @n_synergy.setter
    def n_synergy(self, arg1: typing.Any) -> None:
        ...
    @property
    def n_thumb(self) -> int:
        ...
    @n_thumb.setter
    def n_thumb(self, arg1: typing.Any) -> None:
        ...
    @property
    def seed(self) -> int:
        ...
    @seed.setter
    def seed(self, arg1: typing.Any) -> None:
        ...
    @property
    def synergy_range(self) -> tuple[float, float]:
        ...
    @synergy_range.setter
    def synergy_range(self, arg1: typing.Any) -> None:
        ...
    @property
    def thumb_fractions(self) -> tuple[float, float]:
        ...
    @thumb_fractions.setter
    def thumb_fractions(self, arg1: typing.Any) -> None:
        ...
class ShapeType:
    """
    The type of a Shape.
    
    Members:
    
      Box
    
      Sphere
    
      Cylinder
    
      Capsule
    
      ConvexHull
    
      Plane
    
      TriangleMesh
    """
    Box: typing.ClassVar[ShapeType]
    Capsule: typing.ClassVar[ShapeType]
    ConvexHull: typing.ClassVar[ShapeType]
    Cylinder: typing.ClassVar[ShapeType]
    Plane: typing.ClassVar[ShapeType]
    Sphere: typing.ClassVar[ShapeType]
    TriangleMesh: typing.ClassVar[ShapeType]
    __members__: typing.ClassVar[dict[str, ShapeType]]
    @typing.overload
    def __eq__(self, other: ShapeType) -> bool:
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
    def __ne__(self, other: ShapeType) -> bool:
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
class Shape:
    """
    One geometric shape in its own frame (read-only here; ShapePart's factories build them).
    
    Attributes
    ----------
    type : ShapeType
    half_sizes : (3,) float, m
        Every entry a half size: box (hx, hy, hz) half extents; sphere (r, 0, 0); cylinder (r, h, 0)
        along z from -h to h; capsule (r, h, 0), cap centres at z = -h and h. Unused otherwise.
    points : (n, 3) float, m
        Convex hull points, or a triangle mesh's vertices.
    triangles : (T, 3) int
        A triangle mesh's vertex indices.
    """
    def __repr__(self) -> str:
        ...
    @property
    def half_sizes(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float, m: half sizes (see the class); unused by hulls, planes and meshes.
        """
    @property
    def points(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        (n, 3) float, m: convex hull points or mesh vertices ((0, 3) otherwise).
        """
    @property
    def triangles(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 3]"]:
        """
        (T, 3) int: a triangle mesh's vertex indices ((0, 3) otherwise).
        """
    @property
    def type(self) -> ShapeType:
        """
        ShapeType: the geometry.
        """
class ShapePart:
    """
    One convex part of a tool (object frame) or one static part of the environment (world frame):
    a ``shape`` (Shape) placed by ``position`` (m) and ``orientation``, a unit quaternion (w, x, y, z)
    given as a (4,) array or a scipy Rotation (read back as the (4,) (w, x, y, z) array). Build with
    the static factories.
    Environment parts also carry ``friction``, ``contact_stiffness`` (N/m, 0 = rigid) and
    ``contact_damping`` (N s/m). ``margin`` (m) is Bullet's collision margin (hulls grow by it).
    """
    @staticmethod
    def box(half_extents: typing.Any, position: typing.Any = (0.0, 0.0, 0.0), orientation: typing.Any = (1.0, 0.0, 0.0, 0.0)) -> ShapePart:
        """
        A box of half extents (3,) m; orientation (4,) (w, x, y, z) or a scipy Rotation.
        """
    @staticmethod
    def convex_hull(points: typing.Any) -> ShapePart:
        """
        The convex hull of (n >= 4, 3) points, m.
        """
    @staticmethod
    def cylinder(radius: typing.SupportsFloat | typing.SupportsIndex, half_length: typing.SupportsFloat | typing.SupportsIndex, position: typing.Any = (0.0, 0.0, 0.0), orientation: typing.Any = (1.0, 0.0, 0.0, 0.0)) -> ShapePart:
        """
        A cylinder along the part's z axis, from -half_length to half_length (m); orientation (4,) (w, x, y, z) or a scipy Rotation.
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
        """
        float, N s/m: damping of a soft environment surface.
        """
    @contact_damping.setter
    def contact_damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def contact_stiffness(self) -> float:
        """
        float, N/m: stiffness of a soft environment surface (0: rigid).
        """
    @contact_stiffness.setter
    def contact_stiffness(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction(self) -> float:
        """
        float: Coulomb coefficient of an environment part (Bullet multiplies the two bodies' values).
        """
    @friction.setter
    def friction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def margin(self) -> float:
        """
        float, m: Bullet's collision margin (convex shapes grow by it).
        """
    @margin.setter
    def margin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def orientation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (4,) float: unit quaternion (w, x, y, z), the part's axes in its owner's frame; set from a (4,) (w, x, y, z) array or a scipy Rotation
        """
    @orientation.setter
    def orientation(self, arg1: typing.Any) -> None:
        ...
    @property
    def position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float, m: the part's origin in its owner's frame.
        """
    @position.setter
    def position(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def shape(self) -> Shape:
        """
        Shape: the geometry, in the part's frame.
        """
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
        """
        (3,) float, m, object frame.
        """
    @center_of_mass.setter
    def center_of_mass(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def friction(self) -> float:
        """
        float: the tool's Coulomb coefficient.
        """
    @friction.setter
    def friction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        (3, 3) float, kg m^2: about the COM, object axes.
        """
    @inertia.setter
    def inertia(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
    @property
    def mass(self) -> float:
        """
        float, kg.
        """
    @mass.setter
    def mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def parts(self) -> list[ShapePart]:
        """
        list of ShapePart: convex parts, object frame.
        """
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
        """
        (3,) float, m/s^2, world frame.
        """
    @gravity.setter
    def gravity(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def parts(self) -> list[ShapePart]:
        """
        list of ShapePart: static parts, world frame.
        """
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
        """
        (3, 3) float, N m s/rad: Dr, object axes.
        """
    @angular_damping.setter
    def angular_damping(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
    @property
    def angular_stiffness(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        (3, 3) float, N m/rad: Kr, object axes.
        """
    @angular_stiffness.setter
    def angular_stiffness(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
    @property
    def linear_damping(self) -> float:
        """
        float, N s/m: Kd.
        """
    @linear_damping.setter
    def linear_damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def linear_stiffness(self) -> float:
        """
        float, N/m: Kp.
        """
    @linear_stiffness.setter
    def linear_stiffness(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ExecutionRequest:
    """
    Every knob of one simulated execution (the C++ ``taskwrench::ExecutionRequest``; the protocol is
    described in cpp/include/taskwrench/execution.hpp and taskwrench.validation). Every default is
    the C++ default; :meth:`validate` is the one check (ValueError naming the field).
    """
    def __copy__(self) -> ExecutionRequest:
        ...
    def __deepcopy__(self, memo: dict) -> ExecutionRequest:
        ...
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, other: ExecutionRequest) -> None:
        """
        A copy.
        """
    def validate(self) -> None:
        """
        ValueError naming the first bad field.
        """
    @property
    def backdrivable(self) -> bool:
        """
        bool, default False: the joints do not backdrive (the Barrett's worm gears).
        """
    @backdrivable.setter
    def backdrivable(self, arg1: typing.Any) -> None:
        ...
    @property
    def close_slip_angle(self) -> float:
        """
        float > 0, rad, default 15 degrees (inf: not judged): the closing-drift orientation threshold.
        """
    @close_slip_angle.setter
    def close_slip_angle(self, arg1: typing.Any) -> None:
        ...
    @property
    def close_slip_distance(self) -> float:
        """
        float > 0, m, default 0.01 (inf: not judged): a free object the closing fingers push farther fails with phase 'closing' (not the planned grasp).
        """
    @close_slip_distance.setter
    def close_slip_distance(self, arg1: typing.Any) -> None:
        ...
    @property
    def close_time(self) -> float:
        """
        float >= 0, s, default 0.25: phase 1 (closing) lasts at least this long.
        """
    @close_time.setter
    def close_time(self, arg1: typing.Any) -> None:
        ...
    @property
    def closing_damping(self) -> float:
        """
        float in [0, 1], default 0.99: Bullet damping of the free object in phase 1.
        """
    @closing_damping.setter
    def closing_damping(self, arg1: typing.Any) -> None:
        ...
    @property
    def closing_speed(self) -> float:
        """
        float > 0, rad/s (m/s prismatic), default 1: speed of the closing motors.
        """
    @closing_speed.setter
    def closing_speed(self, arg1: typing.Any) -> None:
        ...
    @property
    def disturbances_include_gravity(self) -> bool:
        """
        bool, default False: the samples hold the object's weight, so world gravity on the object is off during the disturbance phase.
        """
    @disturbances_include_gravity.setter
    def disturbances_include_gravity(self, arg1: typing.Any) -> None:
        ...
    @property
    def equalize_time(self) -> float:
        """
        float >= 0, s, default 0 (off; non-backdrivable hands): after the fingers stall, phase 1 goes on this long with the ratchet released (each closing joint a torque-limited servo), so the squeeze becomes the motors' and not what the closing impact left; then the ratchet locks again.
        """
    @equalize_time.setter
    def equalize_time(self, arg1: typing.Any) -> None:
        ...
    @property
    def fingertip_force(self) -> float:
        """
        float > 0, N, default 20: sets every joint's torque limit (force x lever).
        """
    @fingertip_force.setter
    def fingertip_force(self, arg1: typing.Any) -> None:
        ...
    @property
    def friction(self) -> float:
        """
        float > 0, default 1: Coulomb mu between hand and object (the paper's).
        """
    @friction.setter
    def friction(self, arg1: typing.Any) -> None:
        ...
    @property
    def gravity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float, m/s^2, default (0, 0, -9.80665): in the object's nominal frame.
        """
    @gravity.setter
    def gravity(self, arg1: typing.Any) -> None:
        ...
    @property
    def hold_object_while_closing(self) -> bool:
        """
        bool, default False: hold the object static while the fingers close (the earlier protocol) instead of free, without gravity and damped.
        """
    @hold_object_while_closing.setter
    def hold_object_while_closing(self, arg1: typing.Any) -> None:
        ...
    @property
    def internal_step(self) -> float:
        """
        float > 0, s, default 5e-4: Bullet's fixed step (at most one sample period).
        """
    @internal_step.setter
    def internal_step(self, arg1: typing.Any) -> None:
        ...
    @property
    def link_contact_pieces(self) -> int:
        """
        int >= 1, default 1 (Bullet only): each hand link's capsules, boxes and hulls cut into up to this many pieces per long axis, so that a line or face contact holds at several points (1: links whole, one point per link).
        """
    @link_contact_pieces.setter
    def link_contact_pieces(self, arg1: typing.Any) -> None:
        ...
    @property
    def link_density(self) -> float:
        """
        float > 0, kg/m^3, default 2700 (aluminium): hand link masses.
        """
    @link_density.setter
    def link_density(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_close_time(self) -> float:
        """
        float >= close_time, s, default 1: phase 1 goes on after close_time while a closing joint still moves (more than 2 % of its free closing speed times 20 ms within the last 20 ms), but not beyond this.
        """
    @max_close_time.setter
    def max_close_time(self, arg1: typing.Any) -> None:
        ...
    @property
    def object_density(self) -> float:
        """
        float >= 0, kg/m^3, default 0 (the PlanningObject's own mass).
        """
    @object_density.setter
    def object_density(self, arg1: typing.Any) -> None:
        ...
    @property
    def object_margin(self) -> float:
        """
        float >= 0, m, default 3e-4: Bullet margin of the object hull.
        """
    @object_margin.setter
    def object_margin(self, arg1: typing.Any) -> None:
        ...
    @property
    def preopen(self) -> float:
        """
        float >= 0, rad, default 0.05: the closing joints start this much more open.
        """
    @preopen.setter
    def preopen(self, arg1: typing.Any) -> None:
        ...
    @property
    def sample_rate(self) -> float:
        """
        float > 0, Hz, default 100: rate of the disturbance sequence.
        """
    @sample_rate.setter
    def sample_rate(self, arg1: typing.Any) -> None:
        ...
    @property
    def settle_time(self) -> float:
        """
        float > 0, s, default 0.5: phase 2 (held against gravity).
        """
    @settle_time.setter
    def settle_time(self, arg1: typing.Any) -> None:
        ...
    @property
    def slip_angle(self) -> float:
        """
        float > 0, rad, default 10 degrees: the orientation threshold of success.
        """
    @slip_angle.setter
    def slip_angle(self, arg1: typing.Any) -> None:
        ...
    @property
    def slip_distance(self) -> float:
        """
        float > 0, m, default 0.01: the position threshold of success.
        """
    @slip_distance.setter
    def slip_distance(self, arg1: typing.Any) -> None:
        ...
    @property
    def solver_iterations(self) -> int:
        """
        int >= 1, default 100: sequential-impulse iterations.
        """
    @solver_iterations.setter
    def solver_iterations(self, arg1: typing.Any) -> None:
        ...
    @property
    def split_impulse(self) -> bool:
        """
        bool, default True (Bullet only, Bullet's default): a joint limit (and the ratchet) violated by more than 0.04 rad loses its position correction; False corrects every violation (the limits then jam the rigid contacts).
        """
    @split_impulse.setter
    def split_impulse(self, arg1: typing.Any) -> None:
        ...
    @property
    def stop_at_failure(self) -> bool:
        """
        bool, default True: stop at the first threshold crossing.
        """
    @stop_at_failure.setter
    def stop_at_failure(self, arg1: typing.Any) -> None:
        ...
class TrialRequest:
    """
    Seeded trials of every grasp (the C++ ``taskwrench::TrialRequest``): trial i meets the same
    object-placement and friction perturbation for every grasp.
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, other: TrialRequest) -> None:
        """
        A copy.
        """
    def validate(self) -> None:
        """
        ValueError naming the first bad field.
        """
    @property
    def angle_jitter(self) -> float:
        """
        float >= 0, rad, default 3 degrees: rotation angle uniform in [0, this] about a uniform axis.
        """
    @angle_jitter.setter
    def angle_jitter(self, arg1: typing.Any) -> None:
        ...
    @property
    def friction_jitter(self) -> float:
        """
        float in [0, 1), default 0.2: friction scale uniform in [1 - j, 1 + j].
        """
    @friction_jitter.setter
    def friction_jitter(self, arg1: typing.Any) -> None:
        ...
    @property
    def pose_jitter(self) -> float:
        """
        float >= 0, m, default 0.003: translation uniform in a ball of this radius.
        """
    @pose_jitter.setter
    def pose_jitter(self, arg1: typing.Any) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        int >= 0, default 0.
        """
    @seed.setter
    def seed(self, arg1: typing.Any) -> None:
        ...
    @property
    def threads(self) -> int:
        """
        int >= 0, default 0 (one per hardware thread).
        """
    @threads.setter
    def threads(self, arg1: typing.Any) -> None:
        ...
    @property
    def trials(self) -> int:
        """
        int >= 1, default 10: per grasp.
        """
    @trials.setter
    def trials(self, arg1: typing.Any) -> None:
        ...
class Perturbation:
    """
    Where the object actually sits relative to the planned pose, and how far friction differs.
    """
    @staticmethod
    def from_dict(doc: dict) -> Perturbation:
        """
        From :meth:`to_dict`'s dict (ValueError naming a bad field).
        """
    def __getstate__(self) -> dict:
        ...
    def __init__(self) -> None:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def to_dict(self) -> dict:
        """
        JSON-ready dict: translation, rotation, friction_scale.
        """
    def validate(self) -> None:
        """
        ValueError naming the first bad field.
        """
    @property
    def friction_scale(self) -> float:
        """
        float > 0, default 1: mu used = request.friction x this.
        """
    @friction_scale.setter
    def friction_scale(self, arg1: typing.Any) -> None:
        ...
    @property
    def rotation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float, rad: rotation vector about the COM, nominal frame.
        """
    @rotation.setter
    def rotation(self, arg1: typing.Any) -> None:
        ...
    @property
    def translation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float, m: COM offset, object nominal frame.
        """
    @translation.setter
    def translation(self, arg1: typing.Any) -> None:
        ...
class ExecutionResult:
    """
    The outcome of one execution (C++ taskwrench::ExecutionResult).
    """
    @staticmethod
    def from_dict(doc: dict) -> ExecutionResult:
        """
        From :meth:`to_dict`'s dict (ValueError naming a missing or bad field).
        """
    def __getstate__(self) -> dict:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def to_dict(self, trace: bool = False) -> dict:
        """
        JSON-ready dict of every field (a NaN failure time as None; the slip trace only if ``trace``): the one serializer of an execution outcome.
        """
    @property
    def close_duration(self) -> float:
        """
        float, s: how long the closing lasted (until the fingers stalled)
        """
    @close_duration.setter
    def close_duration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def close_slip_angle(self) -> float:
        """
        float, rad: drift of the free object while the fingers closed
        """
    @close_slip_angle.setter
    def close_slip_angle(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def close_slip_angle_threshold(self) -> float:
        """
        float, rad, as used (inf: closing drift not judged)
        """
    @close_slip_angle_threshold.setter
    def close_slip_angle_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def close_slip_distance(self) -> float:
        """
        float, m: drift of the free object while the fingers closed
        """
    @close_slip_distance.setter
    def close_slip_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def close_slip_distance_threshold(self) -> float:
        """
        float, m, as used (inf: closing drift not judged)
        """
    @close_slip_distance_threshold.setter
    def close_slip_distance_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def failure(self) -> str:
        """
        str: '' on success, 'closing' (pushed beyond the closing-drift thresholds: not the planned grasp), 'settle' (lost while held against gravity) or 'disturbance'
        """
    @failure.setter
    def failure(self, arg0: str) -> None:
        ...
    @property
    def failure_time(self) -> float:
        """
        float, s since the start of the failing phase; nan on success
        """
    @failure_time.setter
    def failure_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def fingertip_force(self) -> float:
        """
        float, N
        """
    @fingertip_force.setter
    def fingertip_force(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction(self) -> float:
        """
        float: mu as used
        """
    @friction.setter
    def friction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def internal_step(self) -> float:
        """
        float, s
        """
    @internal_step.setter
    def internal_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_slip_angle(self) -> float:
        """
        float, rad: largest rotation during the disturbance phase
        """
    @max_slip_angle.setter
    def max_slip_angle(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_slip_distance(self) -> float:
        """
        float, m: largest COM slip during the disturbance phase
        """
    @max_slip_distance.setter
    def max_slip_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def object_mass(self) -> float:
        """
        float, kg, as simulated
        """
    @object_mass.setter
    def object_mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def perturbation(self) -> Perturbation:
        """
        Perturbation, as applied
        """
    @perturbation.setter
    def perturbation(self, arg0: Perturbation) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        int: the trial's seed (0 for one execute_grasp)
        """
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def sequence_duration(self) -> float:
        """
        float, s of disturbances
        """
    @sequence_duration.setter
    def sequence_duration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def settle_slip_angle(self) -> float:
        """
        float, rad: drift while held
        """
    @settle_slip_angle.setter
    def settle_slip_angle(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def settle_slip_distance(self) -> float:
        """
        float, m: drift while held
        """
    @settle_slip_distance.setter
    def settle_slip_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def slip_angle_threshold(self) -> float:
        """
        float, rad, as used
        """
    @slip_angle_threshold.setter
    def slip_angle_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def slip_distance_threshold(self) -> float:
        """
        float, m, as used
        """
    @slip_distance_threshold.setter
    def slip_distance_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def slip_trace(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (K, 2) float: slip distance (m) and angle (rad) after each disturbance sample
        """
    @slip_trace.setter
    def slip_trace(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]) -> None:
        ...
    @property
    def success(self) -> bool:
        """
        bool
        """
    @success.setter
    def success(self, arg0: bool) -> None:
        ...
    @property
    def torque_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) float, N m (N prismatic); 0 for fixed joints
        """
    @torque_limits.setter
    def torque_limits(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
class TrialsResult:
    """
    The trials of one grasp (C++ taskwrench::TrialsResult).
    """
    @property
    def seed(self) -> int:
        """
        int
        """
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def success_rate(self) -> float:
        """
        float: successes / trials
        """
    @success_rate.setter
    def success_rate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trials(self) -> list[ExecutionResult]:
        """
        list of ExecutionResult
        """
    @trials.setter
    def trials(self, arg0: collections.abc.Sequence[ExecutionResult]) -> None:
        ...
class protocol:
    """
    The execution protocol's fixed numbers (C++ taskwrench::protocol).
    """
    FAILURE_PHASES: typing.ClassVar[tuple] = ('closing', 'settle', 'disturbance')
    HOLD_SERVO_GAIN: typing.ClassVar[float] = 50.0
    MIN_LINK_CONTACT_FORCE: typing.ClassVar[float] = 0.05
    MIN_LINK_INERTIA: typing.ClassVar[float] = 1e-07
    MIN_LINK_MASS: typing.ClassVar[float] = 0.005
    PALM_CLEAR_PASSES: typing.ClassVar[int] = 8
    STALL_FRACTION: typing.ClassVar[float] = 0.02
    STALL_TIME: typing.ClassVar[float] = 0.02
class ObjectRegime:
    """
    What the object does in a phase of the protocol.
    """
    def __init__(self) -> None:
        ...
    @property
    def damping(self) -> float:
        """
        float in [0, 1]: fraction of its velocity lost per second
        """
    @damping.setter
    def damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def held(self) -> bool:
        """
        bool: pinned where it is (static)
        """
    @held.setter
    def held(self, arg0: bool) -> None:
        ...
    @property
    def weight(self) -> bool:
        """
        bool: the world's gravity acts on it
        """
    @weight.setter
    def weight(self, arg0: bool) -> None:
        ...
class ObjectPose:
    """
    The object's COM (m) and orientation in the world.
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, com: typing.Any, rotation: typing.Any) -> None:
        """
        From a (3,) COM (m) and a (3, 3) rotation.
        """
    @property
    def com(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float, m, world frame
        """
    @com.setter
    def com(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def rotation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        (3, 3) float: the object axes as columns
        """
    @rotation.setter
    def rotation(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
class PalmOverlap:
    """
    The deepest object-palm overlap and the way out.
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, depth: typing.SupportsFloat | typing.SupportsIndex, direction: typing.Any) -> None:
        """
        From a depth (m) and a (3,) unit direction.
        """
    @property
    def depth(self) -> float:
        """
        float, m (0: no overlap)
        """
    @depth.setter
    def depth(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def direction(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float: the way the object moves out
        """
    @direction.setter
    def direction(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
class LinkContact:
    """
    One hand link touching the object.
    """
    def __init__(self, link: str, force: typing.SupportsFloat | typing.SupportsIndex, points: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def force(self) -> float:
        """
        float, N: summed normal force
        """
    @force.setter
    def force(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def link(self) -> str:
        """
        str: the link's name
        """
    @link.setter
    def link(self, arg0: str) -> None:
        ...
    @property
    def points(self) -> int:
        """
        int: contact points
        """
    @points.setter
    def points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class ClosingState:
    """
    The state when the fingers have closed (phase 1).
    """
    @property
    def close_duration(self) -> float:
        """
        float, s
        """
    @property
    def close_slip_angle(self) -> float:
        """
        float, rad
        """
    @property
    def close_slip_distance(self) -> float:
        """
        float, m
        """
    @property
    def links(self) -> list[LinkContact]:
        """
        list of LinkContact
        """
    @property
    def ratchet_reopening(self) -> float:
        """
        float, rad (m for prismatic): the most a ratcheted closing joint stood open past its ratchet while closing (the worm gear allows none); 0 when backdrivable
        """
    @property
    def weight(self) -> float:
        """
        float, N: object mass x |gravity|
        """
class ExecutionSetup:
    """
    What the protocol decides for one run before any physics (C++ taskwrench::ExecutionSetup, made by
    :func:`_execution_setup`): a backend builds its scene from it. Per-joint arrays are in the hand's
    joint order.
    """
    @property
    def closing_rates(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) float
        """
    @property
    def friction(self) -> float:
        """
        float: mu as used
        """
    @property
    def joints(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) float: the planned joint values
        """
    @property
    def locked(self) -> list[bool]:
        """
        list of bool: locked at the grasp value
        """
    @property
    def object_com(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) float, m: the start COM
        """
    @property
    def object_mass(self) -> float:
        """
        float, kg
        """
    @property
    def object_rotation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        (3, 3) float: the object's start orientation (about its COM)
        """
    @property
    def perturbation(self) -> Perturbation:
        """
        Perturbation
        """
    @property
    def range_lower(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) float
        """
    @property
    def range_upper(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) float
        """
    @property
    def start_joints(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) float: preopened start
        """
    @property
    def torque_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) float, N m (N)
        """
    @property
    def wrist(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        (4, 4) float: the wrist pose, object frame = world
        """
class ExecutionBackend:
    """
    A physics engine behind the execution protocol (C++ taskwrench::ExecutionBackend). Subclass it in
    Python and implement every method; :func:`_run_protocol` calls, per step, ``joint_positions()``,
    ``command_joints(velocity, lower, upper)`` (and ``apply_object_wrench(force, torque)`` in the
    disturbance phase), ``step()``, ``object_pose()``; ``set_object_regime(regime)`` at each phase;
    ``palm_overlap()`` / ``translate_object(shift)`` before the first step; ``link_contacts()`` after
    closing (diagnosis only); ``save_state()`` / ``restore_state()`` (one snapshot slot) for the
    coverage protocol only (:func:`_run_coverage`; the base class refuses). Call
    ``super().__init__()`` in ``__init__``.
    """
    def __init__(self) -> None:
        ...
    def apply_object_wrench(self, force: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], torque: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        """
        (3,) N at the COM and (3,) N m, world frame, for the next step.
        """
    def command_joints(self, velocity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], lower: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], upper: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        """
        Velocity targets and ranges (n_joints,) for the next step.
        """
    def joint_positions(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) float: joint values now.
        """
    def link_contacts(self) -> list[LinkContact]:
        """
        list of LinkContact now.
        """
    def object_pose(self) -> ObjectPose:
        """
        ObjectPose now.
        """
    def palm_overlap(self) -> PalmOverlap:
        """
        PalmOverlap now.
        """
    def restore_state(self) -> None:
        """
        Return to the snapshot: runs from it repeat bit for bit.
        """
    def save_state(self) -> None:
        """
        Keep the whole dynamic state now in the one snapshot slot (the coverage protocol).
        """
    def set_object_regime(self, regime: ObjectRegime) -> None:
        """
        The object's ObjectRegime from now on.
        """
    def step(self) -> None:
        """
        One step.
        """
    def step_size(self) -> float:
        """
        float, s: the engine's fixed step.
        """
    def translate_object(self, shift: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        """
        Move the object rigidly by (3,) m, world frame.
        """
class MujocoSettings:
    """
    The MuJoCo scene's own settings (C++ taskwrench::MujocoSettings; the protocol's are
    ExecutionRequest's). Every default is the C++ default; :meth:`validate` is the one check.
    taskwrench.simulators.mujoco_scene says why each value.
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, other: MujocoSettings) -> None:
        """
        A copy.
        """
    def validate(self) -> None:
        """
        ValueError naming the first bad field.
        """
    @property
    def armature(self) -> float:
        """
        float > 0, kg m^2, default 1e-3: reflected motor inertia per hand joint.
        """
    @armature.setter
    def armature(self, arg1: typing.Any) -> None:
        ...
    @property
    def coacd_threshold(self) -> float:
        """
        float in (0, 1], default 0.05: CoACD's concavity threshold.
        """
    @coacd_threshold.setter
    def coacd_threshold(self, arg1: typing.Any) -> None:
        ...
    @property
    def condim(self) -> int:
        """
        int, 3 (default, sliding friction) or 4 (and torsional).
        """
    @condim.setter
    def condim(self, arg1: typing.Any) -> None:
        ...
    @property
    def impratio(self) -> float:
        """
        float > 0, default 10: frictional / normal impedance of elliptic cones.
        """
    @impratio.setter
    def impratio(self, arg1: typing.Any) -> None:
        ...
    @property
    def internal_step(self) -> float:
        """
        float > 0, s, default 1e-3: MuJoCo's fixed step (implicitfast).
        """
    @internal_step.setter
    def internal_step(self, arg1: typing.Any) -> None:
        ...
    @property
    def noslip_iterations(self) -> int:
        """
        int >= 0, default 10: noslip passes.
        """
    @noslip_iterations.setter
    def noslip_iterations(self, arg1: typing.Any) -> None:
        ...
    @property
    def object_collision(self) -> str:
        """
        str, 'hull' (default) or 'coacd': the object's collision geometry.
        """
    @object_collision.setter
    def object_collision(self, arg1: typing.Any) -> None:
        ...
    @property
    def solref_time(self) -> float:
        """
        float > 0, s, default 0.004: contact time constant.
        """
    @solref_time.setter
    def solref_time(self, arg1: typing.Any) -> None:
        ...
    @property
    def solver_iterations(self) -> int:
        """
        int >= 1, default 100: Newton iterations.
        """
    @solver_iterations.setter
    def solver_iterations(self, arg1: typing.Any) -> None:
        ...
    @property
    def torsional(self) -> float:
        """
        float > 0, m, default 0.005: torsional friction = this x mu (condim 4).
        """
    @torsional.setter
    def torsional(self, arg1: typing.Any) -> None:
        ...
class CoverageRequest:
    """
    The coverage protocol's own knobs (C++ taskwrench::CoverageRequest; the protocol is told in
    cpp/include/taskwrench/coverage_protocol.hpp). Every default is the C++ default; :meth:`validate`
    is the one check (ValueError naming the field).
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, other: CoverageRequest) -> None:
        """
        A copy.
        """
    def validate(self) -> None:
        """
        ValueError naming the first bad field.
        """
    @property
    def halvings(self) -> int:
        """
        int >= 1, default 6: bisections of the bracket.
        """
    @halvings.setter
    def halvings(self, arg1: typing.Any) -> None:
        ...
    @property
    def hold_time(self) -> float:
        """
        float > 0, s, default 0.3: then is held this long.
        """
    @hold_time.setter
    def hold_time(self, arg1: typing.Any) -> None:
        ...
    @property
    def initial_scale(self) -> float:
        """
        float > 0, default 1: the first scale tried.
        """
    @initial_scale.setter
    def initial_scale(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_scale(self) -> float:
        """
        float > initial_scale, default 1024: the bracket doubles up to this at most.
        """
    @max_scale.setter
    def max_scale(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_scale(self) -> float:
        """
        float in (0, initial_scale], default 1/1024: the bracket halves down to this at most.
        """
    @min_scale.setter
    def min_scale(self, arg1: typing.Any) -> None:
        ...
    @property
    def ramp_time(self) -> float:
        """
        float > 0, s, default 0.1: s x w ramps linearly from 0 over this.
        """
    @ramp_time.setter
    def ramp_time(self, arg1: typing.Any) -> None:
        ...
class CoverageResult:
    """
    The coverage protocol's outcome on one grasp (C++ taskwrench::CoverageResult).
    """
    @staticmethod
    def from_dict(doc: dict) -> CoverageResult:
        """
        From :meth:`to_dict`'s dict (ValueError naming a missing or bad field).
        """
    def __getstate__(self) -> dict:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def to_dict(self) -> dict:
        """
        JSON-ready dict of every field (non-finite numbers as None).
        """
    @property
    def brackets(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (N, 2) float: [lo, hi] (hi inf: held at max_scale); nan when not executed
        """
    @property
    def breaking_scales(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N,) float: s_i*, the largest scale held; nan when not executed
        """
    @property
    def close_duration(self) -> float:
        """
        float, s
        """
    @property
    def close_slip_angle(self) -> float:
        """
        float, rad: largest turn from the planned pose (release and settling)
        """
    @property
    def close_slip_distance(self) -> float:
        """
        float, m: largest drift from the planned pose (release and settling)
        """
    @property
    def executed_as_planned(self) -> bool:
        """
        bool: within the closing thresholds of the planned pose after release and settling
        """
    @property
    def fingertip_force(self) -> float:
        """
        float, N
        """
    @property
    def friction(self) -> float:
        """
        float: mu as used
        """
    @property
    def holds(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        """
        (N,) int: holds run per wrench
        """
    @property
    def internal_step(self) -> float:
        """
        float, s
        """
    @property
    def object_mass(self) -> float:
        """
        float, kg
        """
    @property
    def pressing_links(self) -> list[LinkContact]:
        """
        list of LinkContact: the links pressing in the settled snapshot
        """
    @property
    def torque_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) float, N m (N)
        """
def _auto_grasp(hand: HandModel, object: PlanningObject, request: PlanRequest, candidate: GraspCandidate) -> dict:
    """
    Auto-grasp one candidate: wrist, joints, per-link contacts (link, points, normals, depths).
    """
def _closing_rates(hand: HandModel) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    (n_joints,) float: the closing rate of every joint (0: holding or fixed).
    """
def _closing_state(hand: HandModel, object: PlanningObject, wrist: typing.Any, joints: typing.Any, request: ExecutionRequest, perturbation: Perturbation = ...) -> ClosingState:
    """
    Phase 1 in Bullet, then the links touching the object: ClosingState.
    """
def _convex_hull(points: typing.Any) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], float]:
    """
    Testing hook: the raw Qhull backend, (normals, offsets, volume) of conv(points).
    """
def _coverage_execution_request(request: ExecutionRequest) -> ExecutionRequest:
    """
    The request the coverage protocol runs with (backdrivable, closing on the held object).
    """
def _enumerate_candidates(object: PlanningObject, request: PlanRequest) -> list[GraspCandidate]:
    """
    Candidates of a request, in search order.
    """
def _evaluate_grasps(contact_sets: collections.abc.Sequence[Contacts], disturbances: typing.Any, ks: typing.Any, threads: typing.Any = 0, center: typing.Any = (0.0, 0.0, 0.0), torque_scale: typing.Any = None, cone_edges: typing.Any = 8, norm: typing.Any = 'L1', max_minkowski_points: typing.Any = 200000, max_hull_points: typing.Any = 512, on_progress: typing.Any = None) -> dict:
    """
    Native batch evaluation behind taskwrench.evaluate_grasps (see its docstring).
    """
def _execute_grasp(hand: HandModel, object: PlanningObject, wrist: typing.Any, joints: typing.Any, disturbances: typing.Any, request: ExecutionRequest, perturbation: Perturbation = ...) -> ExecutionResult:
    """
    Native single execution behind taskwrench.validation.execute_grasp (see there).
    """
def _execution_object_mass(object: PlanningObject, object_density: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> float:
    """
    kg: the object's mass in a run (density x volume, or its own mass for density 0).
    """
def _execution_setup(hand: HandModel, object: PlanningObject, wrist: typing.Any, joints: typing.Any, request: ExecutionRequest, perturbation: Perturbation = ...) -> ExecutionSetup:
    """
    The protocol's setup of one run (checks every input; ValueError naming it).
    """
def _joint_torque_limits(hand: HandModel, fingertip_force: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    Torque limit (N m) of every joint: fingertip_force x the joint's lever to its fingertip.
    """
def _measure_coverage(hand: HandModel, object: PlanningObject, wrist: typing.Any, joints: typing.Any, wrenches: typing.Any, request: ExecutionRequest, coverage: CoverageRequest, on_progress: typing.Any = None) -> CoverageResult:
    """
    The coverage protocol in Bullet on one grasp: CoverageResult (on_progress(wrenches done)).
    """
def _plan(hand: HandModel, object: PlanningObject, disturbances: typing.Any, request: PlanRequest, candidates: typing.Any = None, on_progress: typing.Any = None) -> PlanResult:
    """
    Native search behind taskwrench.planning.plan (see there); on_progress(done, total).
    """
def _run_closing(backend: ExecutionBackend, hand: HandModel, setup: ExecutionSetup, request: ExecutionRequest) -> ClosingState:
    """
    Phase 1 of the protocol on a backend, then its link contacts: ClosingState.
    """
def _run_coverage(backend: ExecutionBackend, hand: HandModel, setup: ExecutionSetup, wrenches: typing.Any, request: ExecutionRequest, coverage: CoverageRequest) -> CoverageResult:
    """
    The coverage protocol on a backend (its setup made from _coverage_execution_request): CoverageResult.
    """
def _run_protocol(backend: ExecutionBackend, hand: HandModel, setup: ExecutionSetup, disturbances: typing.Any, request: ExecutionRequest) -> ExecutionResult:
    """
    One run of the protocol on a backend: ExecutionResult.
    """
def _run_trials(hand: HandModel, object: PlanningObject, wrists: typing.Any, joints: typing.Any, disturbances: typing.Any, request: ExecutionRequest, trials: TrialRequest, on_progress: typing.Any = None) -> list[TrialsResult]:
    """
    Native seeded trials behind taskwrench.validation.validate (see there).
    """
def _trial_perturbations(trials: TrialRequest) -> list[tuple[Perturbation, int]]:
    """
    [(Perturbation, trial seed)] of every trial: the one seeded draw both simulators use.
    """
def build_hand(description: typing.Any, sidecar: typing.Any = None, max_hull_vertices: typing.SupportsInt | typing.SupportsIndex = 48, hull_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.0005) -> HandModel:
    """
    Build a hand from a description (what ``taskwrench.planning.mjcf.read_mjcf`` returns): the same
    native model a URDF gives, with its forward kinematics.
    
    Parameters
    ----------
    description : HandDescription or dict
        A description, or its dict form (read by :meth:`HandDescription.from_dict`).
    sidecar : str, optional
        The hand sidecar; None gives a kinematics-only model.
    max_hull_vertices, hull_tolerance
        As in :func:`load_hand`.
    
    Raises
    ------
    ValueError
        A malformed description (the entry named), and every error of :func:`load_hand`.
    """
def default_preshapes(hand: HandModel, options: ... = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    The hand's default preshapes, (P, n_dofs) float (rad or m): the planner's own default for a request
    without preshapes. The documented face with the rule is taskwrench.planning.default_preshapes.
    """
def default_torque_scale(contacts: Contacts, center: typing.Any = (0.0, 0.0, 0.0)) -> float:
    """
    Largest distance from center to a contact, metres (1 if all sit at the center).
    """
def dofs_below_palm(hand: HandModel) -> list[int]:
    """
    list of int: DOFs that move a link below the palm (a mimic counts for its leader).
    """
def finger_closing_rates(hand: HandModel) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    (n_dofs,) float: the closing rate of each DOF summed over the non-thumb fingers.
    """
def free_dofs(hand: HandModel) -> list[int]:
    """
    list of int: DOFs below the palm that no non-thumb finger closes and the thumb does not hold (the Barrett spread): the search must choose them.
    """
def gauge_kernel_variant() -> str:
    """
    Which compiled variant of the coverage kernel this CPU runs.
    """
def load_hand(urdf: str, sidecar: typing.Any = None, package_dirs: collections.abc.Sequence[str] = [], kinematics_only: bool = False, max_hull_vertices: typing.SupportsInt | typing.SupportsIndex = 48, hull_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.0005) -> HandModel:
    """
    Load a hand from a URDF and its sidecar (default ``<urdf stem>.hand.json`` beside it).
    
    Parameters
    ----------
    urdf : str
    sidecar : str, optional
    package_dirs : list of str
        Where ``package://`` mesh URIs are searched.
    kinematics_only : bool, default False
        Read the URDF alone (no sidecar: no palm, thumb or fingers), for drafting a sidecar.
    max_hull_vertices : int >= 4, default 48
    hull_tolerance : float, m, default 0.5e-3
        Mesh collision shapes become their convex hull reduced to at most ``max_hull_vertices``
        vertices, stopping once every hull vertex is within ``hull_tolerance``.
    
    Raises
    ------
    ValueError
        A URDF or sidecar that does not parse, a missing link, a broken mimic or coupling, no thumb
        chain (the message names the file).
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
def objective_score(objective: str, q: typing.SupportsFloat | typing.SupportsIndex, k_m: typing.SupportsFloat | typing.SupportsIndex, epsilon: typing.SupportsFloat | typing.SupportsIndex, volume: typing.SupportsFloat | typing.SupportsIndex, robust_q: typing.SupportsFloat | typing.SupportsIndex = 0.0, robust_q_p10: typing.SupportsFloat | typing.SupportsIndex = 0.0, robust_fc: typing.SupportsFloat | typing.SupportsIndex = 0.0, robust_epsilon: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> float:
    """
    The objective's value of a grasp (GraspResult.score, larger is better; -k_m for "km"): the
    component of :func:`rank_key` that is the objective's own score (the first; the second for
    robust_q and robust_q_p10, whose first is the closure gate). Arguments as :func:`rank_key`.
    """
def plan_scales(request: PlanRequest, disturbances: typing.Any) -> tuple[float, list[float]]:
    """
    (k, ks) of a request on a task: k0 by eq. 10 unless request.k is set, and the Q-k curve's scales (the default curve when request.ks is empty).
    """
def preshape_box(hand: HandModel, options: ... = ...) -> dict:
    """
    dict: dofs (the grid's axes: free DOFs, then thumb DOFs), lower and upper (per axis, rad or m: the box the preshapes span) and base ((n_dofs,): the posture of the other DOFs).
    """
def preshape_grid_size(hand: HandModel, options: ... = ...) -> int:
    """
    int: postures in the full preshape grid (before any sampling).
    """
def primitive_wrenches(contacts: Contacts, center: typing.Any, torque_scale: typing.Any, cone_edges: typing.Any = 8) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 6]"]:
    """
    Primitive wrenches [f_ij, ((p_i - c) x f_ij) / rho] in the scaled space.
    
    Returns
    -------
    (n * m, 6) float
    """
def rank_key(objective: str, q: typing.SupportsFloat | typing.SupportsIndex, k_m: typing.SupportsFloat | typing.SupportsIndex, epsilon: typing.SupportsFloat | typing.SupportsIndex, volume: typing.SupportsFloat | typing.SupportsIndex, robust_q: typing.SupportsFloat | typing.SupportsIndex = 0.0, robust_q_p10: typing.SupportsFloat | typing.SupportsIndex = 0.0, robust_fc: typing.SupportsFloat | typing.SupportsIndex = 0.0, robust_epsilon: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[list[float], "FixedSize(3)"]:
    """
    The planner's ranking key of a grasp: three numbers compared lexicographically, larger is better
    (ties then go to the lower candidate index). The other metrics break ties on the objective; an
    infinite k_m ranks last.
    
    Parameters
    ----------
    objective : str
        One of OBJECTIVES.
    q : float
        Q at k.
    k_m : float, N
    epsilon, volume : float
    robust_q, robust_q_p10, robust_fc, robust_epsilon : float, default 0
        The robust scores (GraspResult.robust_*), used by the robust objectives only.
    
    robust_q and robust_q_p10 rank first by whether any perturbation stays force closure
    (robust_fc > 0): Q needs no closure, and without the gate a grasp that never closes ranked first.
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
def resolve_preshapes(hand: HandModel, request: PlanRequest) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    (P, n_dofs) float: the preshapes a search of `request` on `hand` tries (the request's, else the hand's default_preshapes with the request's seed).
    """
def resolve_threads(threads: typing.Any = 0) -> int:
    """
    Workers a request for `threads` gets (0 = one per hardware thread).
    """
def save_mesh(mesh: TriangleMesh, path: str, *, ascii: bool = False, single_precision: bool = False, significant_digits: typing.SupportsInt | typing.SupportsIndex = 0, comments: collections.abc.Sequence[str] = []) -> None:
    """
    Write a mesh, atomically (a temporary file in the same folder, then a rename).
    
    The format follows the extension: PLY by our own writer (vertex colours kept), OBJ, STL, DAE,
    glTF and GLB through assimp (geometry only). Coordinates are in metres.
    
    Parameters
    ----------
    mesh : TriangleMesh
    path : str
    ascii : bool, default False
        PLY only: ASCII text instead of binary little-endian doubles.
    single_precision : bool, default False
        ASCII PLY only: declare the coordinates ``float`` (readers take them as float32).
    significant_digits : int, default 0
        ASCII PLY only: significant digits per coordinate (C's ``%.*g``), 1 to 17; 0 writes enough
        to read the declared type back exactly (17 for double, 9 for float).
    comments : list of str, default []
        PLY only: extra header comment lines (one line each).
    
    Raises
    ------
    ValueError
        An unknown extension, an option the format does not take, or a write failure (the message
        names the file or the option).
    """
def scrambled_halton(n: typing.Any, dims: typing.Any, seed: typing.Any = 0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    (n, dims) float in [0, 1): a scrambled Halton sequence (prime bases, a seeded random permutation
    of the digits per dimension and digit position). Deterministic per seed; not scipy's bits.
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
DEFAULT_DENSITY: float = 1000.0
OBJECTIVES: tuple = ('coverage', 'epsilon', 'volume', 'km', 'robust_q', 'robust_q_p10', 'robust_fc', 'robust_epsilon')
TOLERANCES: dict = {'zero_length': 1e-12, 'zero_sidecar_vector': 1e-09, 'parallel_relative': 1e-09, 'rigid_rotation': 1e-06, 'homogeneous_row': 1e-09, 'unit_quaternion': 1e-06, 'rate_product_slack': 1e-12, 'sample_count_slack': 1e-09, 'small_angle': 1e-15, 'small_angle_quaternion': 1e-12, 'palm_clear': 1e-06}
__version__: str = '0.1.0'
