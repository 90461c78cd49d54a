"""
taskwrench native core: grasp wrench spaces, task coverage and batch evaluation.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Cancelled', 'Contacts', 'Disturbances', 'GraspWrenchSpace', 'QhullError', 'TaskwrenchError', 'default_torque_scale', 'gauge_kernel_variant', 'primitive_wrenches', 'resolve_threads', 'select_k']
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
    def cone_edges(self, index: typing.SupportsInt | typing.SupportsIndex, cone_edges: typing.SupportsInt | typing.SupportsIndex = 8) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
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
    
    Raises
    ------
    ValueError
        Bad options. taskwrench.QhullError if Qhull fails (with Qhull's message).
    """
    def __init__(self, contacts: Contacts, center: typing.Any = (0.0, 0.0, 0.0), torque_scale: typing.Any = None, cone_edges: typing.SupportsInt | typing.SupportsIndex = 8, norm: str = 'L1', max_minkowski_points: typing.SupportsInt | typing.SupportsIndex = 200000) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def coverage(self, disturbances: typing.Any, k: typing.SupportsFloat | typing.SupportsIndex, weights: typing.Any = None) -> float:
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
    def km_ball(self, radius: typing.SupportsFloat | typing.SupportsIndex) -> float:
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
def _convex_hull(points: typing.Any) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], float]:
    """
    Testing hook: the raw Qhull backend, (normals, offsets, volume) of conv(points).
    """
def _evaluate_grasps(contact_sets: collections.abc.Sequence[Contacts], disturbances: typing.Any, ks: typing.Any, threads: typing.SupportsInt | typing.SupportsIndex = 0, center: typing.Any = (0.0, 0.0, 0.0), torque_scale: typing.Any = None, cone_edges: typing.SupportsInt | typing.SupportsIndex = 8, norm: str = 'L1', max_minkowski_points: typing.SupportsInt | typing.SupportsIndex = 200000, on_progress: typing.Any = None) -> dict:
    """
    Native batch evaluation behind taskwrench.evaluate_grasps (see its docstring).
    """
def default_torque_scale(contacts: Contacts, center: typing.Any = (0.0, 0.0, 0.0)) -> float:
    """
    Largest distance from center to a contact, metres (1 if all sit at the center).
    """
def gauge_kernel_variant() -> str:
    """
    Which compiled variant of the coverage kernel this CPU runs.
    """
def primitive_wrenches(contacts: Contacts, center: typing.Any, torque_scale: typing.SupportsFloat | typing.SupportsIndex, cone_edges: typing.SupportsInt | typing.SupportsIndex = 8) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 6]"]:
    """
    Primitive wrenches [f_ij, ((p_i - c) x f_ij) / rho] in the scaled space.
    
    Returns
    -------
    (n * m, 6) float
    """
def resolve_threads(threads: typing.SupportsInt | typing.SupportsIndex = 0) -> int:
    """
    Workers a request for `threads` gets (0 = one per hardware thread).
    """
def select_k(disturbances: typing.Any, f_max: typing.SupportsFloat | typing.SupportsIndex) -> float:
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
