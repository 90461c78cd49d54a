"""Planned grasps and searches, and their JSON form."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.io import atomic_write

__all__ = ["FORMAT", "GraspResult", "PlanResult", "load_plan_json"]

FORMAT = "taskwrench.plan/3"
# Read, never written: plan/1, before ``GraspResult.rank`` became ``position`` (and the
# request's ``extra_ks`` became ``ks``); plan/2, before plans recorded their hand's files
# (``PlanResult.hand_files``: such a plan names its hand only).
READABLE_FORMATS = ("taskwrench.plan/1", "taskwrench.plan/2", FORMAT)


def _array(value: Any, shape_tail: tuple[int, ...] = ()) -> np.ndarray:
    a = np.array(value, dtype=float)
    if a.size == 0 and shape_tail:
        a = a.reshape((0, *shape_tail))
    a.setflags(write=False)
    return a


def _finite_or_none(value: float) -> float | None:
    """JSON has no infinity: an infinite k_m (a disturbance never covered) is written as null."""
    return float(value) if math.isfinite(value) else None


@dataclass(frozen=True, eq=False)
class GraspResult:
    """One planned grasp with every metric.

    Attributes
    ----------
    position : int
        Place in its search's ranking, 1 = best (not ``gws_rank``, the rank of the UGWS).
    candidate_index : int
        Index of the candidate in the search's candidate list.
    thumb_vertex : int
        Object vertex the thumb contact was placed on.
    thumb_site : (3,) float, m
        That vertex's position (object frame).
    thumb_direction : (3,) float
        The thumb direction of the candidate (object frame, before pitching).
    pitch : float, rad
    preshape : (n_dofs,) float
        The preshape the hand started from (rad or m).
    wrist : (4, 4) float
        Pose of the hand's root link in the object frame (m).
    dofs : (n_dofs,) float
        Actuated DOF values after closing, rad or m.
    joints : (n_joints,) float
        Every joint after closing (the Barrett clutch may break the distal mimic; pass these to
        ``HandModel.link_poses_from_joints``).
    contact_points, contact_normals : (n, 3) float
        Contacts on the object (m) and their unit normals pointing INTO the object.
    contact_links : (n,) int
        Hand link index of each contact; ``contact_link_names`` gives the names.
    contact_link_names : tuple of str
    contact_depths : (n,) float, m
        Penetration of each contact (> 0 penetrating).
    friction : float
        Coulomb coefficient the metrics used.
    q : float in [0, 1]
        Task coverage Q at ``k`` (eq. 9).
    epsilon : float
        Ferrari-Canny epsilon (L1 UGWS, scaled space); 0 without force closure.
    volume : float
        UGWS volume in the scaled space [f, tau / rho].
    k_m : float, N
        Smallest k covering the whole task (eq. 6); ``inf`` if some disturbance is never covered.
    force_closure : bool
    gws_rank : int
        Rank of the UGWS (6 unless degenerate).
    score : float
        The objective's value (higher is better; -k_m for "km").
    curve_ks, curve_q : (m,) float
        The Q-k curve: Q at each k (N).
    rho : float, m
        Torque scale of the hull.
    k : float, N
        The k of ``q``.
    center : (3,) float, m
        Torque reference point (the object's COM).
    seed : int
        Seed of the search.
    hand : str
        Hand name.
    object : str
        Object mesh source (file).
    contact_margin : float, m, or None
        Clearance of the least engaged touching link: each touching link's clearance is the
        signed distance of its nearest contact (minus its largest depth; negative =
        penetrating), and the margin is the largest over the links. Close to the request's
        ``contact_distance`` (0.4 mm by default), some link only grazes the object: a contact a
        small pose error loses. None in plans written before it was recorded.
    robust_q, robust_q_p10, robust_fc, robust_epsilon : float or None
        Robust ranking (``PlanRequest.robust_samples > 0``): the mean and the
        ``robust_quantile`` of Q(k) over the perturbed object poses, the share of them in
        force closure and their mean epsilon (0 where not force closure). None when robust
        ranking was off (and robust_epsilon in plans written before it was recorded).
    robust_samples : int
        Perturbations the grasp was re-closed on (0: robust ranking off).
    """

    position: int
    candidate_index: int
    thumb_vertex: int
    thumb_site: np.ndarray
    thumb_direction: np.ndarray
    pitch: float
    preshape: np.ndarray
    wrist: np.ndarray
    dofs: np.ndarray
    joints: np.ndarray
    contact_points: np.ndarray
    contact_normals: np.ndarray
    contact_links: np.ndarray
    contact_link_names: tuple[str, ...]
    contact_depths: np.ndarray
    friction: float
    q: float
    epsilon: float
    volume: float
    k_m: float
    force_closure: bool
    gws_rank: int
    score: float
    curve_ks: np.ndarray
    curve_q: np.ndarray
    rho: float
    k: float
    center: np.ndarray
    seed: int
    hand: str
    object: str
    contact_margin: float | None = None
    robust_q: float | None = None
    robust_q_p10: float | None = None
    robust_fc: float | None = None
    robust_samples: int = 0
    robust_epsilon: float | None = None

    @property
    def n_contacts(self) -> int:
        """Number of contact points (rows of ``contact_points``)."""
        return int(self.contact_points.shape[0])

    def contacts(self) -> _core.Contacts:
        """The contacts as a ``taskwrench.Contacts`` (for ``GraspWrenchSpace``)."""
        return _core.Contacts(self.contact_points, self.contact_normals, self.friction)

    def wrench_space(self, cone_edges: int = 8) -> _core.GraspWrenchSpace:
        """The grasp's UGWS with the same centre and rho as the planner used."""
        return _core.GraspWrenchSpace(
            self.contacts(), center=self.center, torque_scale=self.rho, cone_edges=cone_edges
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (arrays as lists, an infinite k_m as None)."""
        doc: dict[str, Any] = {}
        for name in self.__dataclass_fields__:
            value = getattr(self, name)
            if isinstance(value, np.ndarray):
                value = value.tolist()
            elif isinstance(value, tuple):
                value = list(value)
            doc[name] = value
        doc["k_m"] = _finite_or_none(self.k_m)
        doc["score"] = _finite_or_none(self.score)
        if self.contact_margin is not None:
            doc["contact_margin"] = _finite_or_none(self.contact_margin)
        return doc

    @classmethod
    def from_dict(cls, doc: dict[str, Any]) -> GraspResult:
        """Inverse of :meth:`to_dict`."""
        d = dict(doc)
        if "rank" in d and "position" not in d:  # a taskwrench.plan/1 document
            d["position"] = d.pop("rank")
        try:
            for name in (
                "thumb_site",
                "thumb_direction",
                "preshape",
                "dofs",
                "joints",
                "contact_depths",
                "curve_ks",
                "curve_q",
                "center",
            ):
                d[name] = _array(d[name])
            d["wrist"] = _array(d["wrist"]).reshape(4, 4)
            d["contact_points"] = _array(d["contact_points"], (3,))
            d["contact_normals"] = _array(d["contact_normals"], (3,))
            links = np.array(d["contact_links"], dtype=int)
            links.setflags(write=False)
            d["contact_links"] = links
            d["contact_link_names"] = tuple(d["contact_link_names"])
            d["k_m"] = math.inf if d["k_m"] is None else float(d["k_m"])
            d["score"] = -math.inf if d["score"] is None else float(d["score"])
            return cls(**d)
        except (KeyError, TypeError) as error:
            raise ValueError(f"grasp: expected the fields of a GraspResult: {error}") from None


@dataclass(frozen=True, eq=False)
class PlanResult:
    """The outcome of a search.

    Attributes
    ----------
    grasps : list of GraspResult
        Best first (at most ``request.top``).
    candidates : int
        Candidates in the search space (for ``optimize``: candidates evaluated in total).
    evaluated : int
        Candidates processed (fewer than ``candidates`` when cancelled).
    valid : int
        Candidates that gave a grasp (scored in full, or screened).
    screened : int
        Valid grasps ranked out of the top by certified bounds without building their hulls
        (``PlanRequest.screen``); they carry no metrics and are not in ``grasps``. May vary
        slightly with the thread count; the ranking does not.
    rejected : dict of str -> int
        Why the others did not (hand_collides, thumb_no_contact, few_contacts: fewer than two
        hand links touching, grasp_type, bad_placement, hull_failed).
    contact_seconds, hull_seconds, coverage_seconds : float, s
        Time spent placing and closing the hand and reading contacts, building hulls, and
        computing coverage, summed over worker threads.
    robust_grasps : int
        Grasps re-closed for robust ranking (each on ``request["robust_samples"]``
        perturbations); 0 when it was off.
    robust_seconds : float, s
        Time spent re-closing them (closing, contacts, hulls, Q), summed over worker threads.
    robust_rejected : dict of str -> int
        The outcomes of those re-closings: "valid", or why the re-closed hand gave no grasp
        (hand_collides: a link deeper than ``max_penetration`` before closing;
        thumb_no_contact: the thumb's approach misses the moved object; few_contacts;
        grasp_type; hull_failed). Each such perturbation scores Q = 0 and no force closure.
    screen_seconds : float, s
        Time spent on the screening bounds, summed over worker threads.
    wall_seconds : float, s
        Elapsed time of the whole call.
    threads : int
        Worker threads used.
    cancelled : bool
        True when the search was interrupted (Ctrl-C) and holds the best grasps so far.
    rho : float, m
        Torque scale.
    k : float, N
        The k of Q (k0 by eq. 10 unless the request set it).
    ks : (m,) float, N
        The Q-k curve's scales.
    seed : int
    objective : str
    method : {"exhaustive", "differential_evolution"}
    hand : str
    object : str
    center : (3,) float, m
        Torque reference point (the object's COM).
    n_disturbances : int
        Samples in the task.
    request : dict
        The request (``PlanRequest.to_dict``), preshapes resolved.
    tops : dict of str -> list of GraspResult
        The best grasps by each further objective of ``request["objectives"]``, ranked by the
        same search (:meth:`top_by`); empty for a single objective.
    hand_files : dict or None
        The files the hand was loaded from, with their SHA-256 digests
        (:func:`taskwrench.planning.hand_files`: ``model``, ``model_sha256``, ``sidecar``,
        ``sidecar_sha256``, ``mjcf_body``), so that ``taskwrench validate`` loads the same hand
        (:func:`taskwrench.planning.load_recorded_hand`); None in plans
        written before plans recorded them.
    task_rotation : (3, 3) float or None
        The rotation the task was re-expressed with before planning (CLI ``plan
        --task-rotation``, :func:`taskwrench.planning.task_frame.rotate_task`): its wrenches are
        R times the file's. None when the task was planned as recorded.
    """

    grasps: list[GraspResult]
    candidates: int
    evaluated: int
    valid: int
    rejected: dict[str, int]
    contact_seconds: float
    hull_seconds: float
    coverage_seconds: float
    wall_seconds: float
    threads: int
    cancelled: bool
    rho: float
    k: float
    ks: np.ndarray
    seed: int
    objective: str
    method: str
    hand: str
    object: str
    center: np.ndarray
    n_disturbances: int
    request: dict[str, Any] = field(default_factory=dict)
    screened: int = 0
    screen_seconds: float = 0.0
    tops: dict[str, list[GraspResult]] = field(default_factory=dict)
    hand_files: dict[str, str | None] | None = None
    task_rotation: np.ndarray | None = None
    robust_grasps: int = 0
    robust_seconds: float = 0.0
    robust_rejected: dict[str, int] = field(default_factory=dict)

    def top_by(self, objective: str) -> list[GraspResult]:
        """The best grasps by one of the searched objectives (``objective`` or one of the
        request's ``objectives``), best first, each scored by that objective.

        Raises ValueError for an objective the search did not rank by."""
        if objective == "k_m":
            objective = "km"
        if objective == self.objective:
            return self.grasps
        if objective in self.tops:
            return self.tops[objective]
        raise ValueError(
            f"objective: expected one of the searched objectives "
            f"{', '.join([self.objective, *self.tops])}, got {objective!r}"
        )

    @property
    def best(self) -> GraspResult:
        """The best grasp. Raises ValueError if the search found none."""
        if not self.grasps:
            raise ValueError(
                f"no valid grasp among {self.evaluated} candidates (rejected: {self.rejected})"
            )
        return self.grasps[0]

    @property
    def grasps_per_second(self) -> float:
        """Candidates evaluated per wall-clock second."""
        return self.evaluated / self.wall_seconds if self.wall_seconds > 0 else math.nan

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict: ``format`` (:data:`FORMAT`), every field, each grasp's
        :meth:`GraspResult.to_dict`."""
        doc: dict[str, Any] = {"format": FORMAT}
        for name in self.__dataclass_fields__:
            value = getattr(self, name)
            if name == "grasps":
                value = [g.to_dict() for g in value]
            elif name == "tops":
                value = {o: [g.to_dict() for g in gs] for o, gs in value.items()}
            elif isinstance(value, np.ndarray):
                value = value.tolist()
            elif name == "hand_files" and value is not None:
                value = dict(value)
            doc[name] = value
        return doc

    @classmethod
    def from_dict(cls, doc: dict[str, Any], what: str = "plan") -> PlanResult:
        """Inverse of :meth:`to_dict`; also reads the earlier plan formats.

        Raises
        ------
        ValueError
            A document of another format or with a missing or malformed field, naming ``what``.
        """
        if not isinstance(doc, dict) or doc.get("format") not in READABLE_FORMATS:
            got = doc.get("format") if isinstance(doc, dict) else type(doc).__name__
            raise ValueError(f"{what}: expected a {FORMAT!r} document, got {got!r}")
        d = {k: v for k, v in doc.items() if k != "format"}
        try:
            d["grasps"] = [GraspResult.from_dict(g) for g in d["grasps"]]
            d["tops"] = {
                str(o): [GraspResult.from_dict(g) for g in gs]
                for o, gs in d.get("tops", {}).items()
            }
            d["ks"] = _array(d["ks"])
            d["center"] = _array(d["center"])
            d["rejected"] = {str(k): int(v) for k, v in d["rejected"].items()}
            if d.get("task_rotation") is not None:
                R = _array(d["task_rotation"])
                if R.shape != (3, 3):
                    raise ValueError(f"task_rotation: expected a (3, 3) matrix, got {R.shape}")
                d["task_rotation"] = R
            if (doc["format"] == FORMAT) != ("hand_files" in d):
                raise ValueError(f"hand_files: expected it in {FORMAT!r} documents only")
            return cls(**d)
        except (KeyError, TypeError, ValueError) as error:
            raise ValueError(f"{what}: {error}") from None

    def save_json(self, path: str | Path) -> Path:
        """Write the result as JSON (every metric, contact, pose and seed); returns the path."""
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        # allow_nan=False: an inf or nan that slipped through would make invalid JSON.
        return atomic_write(p, json.dumps(self.to_dict(), indent=1, allow_nan=False) + "\n")

    def table(self, n: int | None = None) -> str:
        """A short text table of the top grasps: ranking position, Q, epsilon, k_m, force
        closure, contacts, the contact margin (mm), the robust scores when robust ranking was
        on, and the thumb site."""
        robust = any(g.robust_q is not None for g in self.grasps)
        head = f"{'rank':>4} {'Q(k)':>7} {'epsilon':>8} {'k_m (N)':>8} {'FC':>3} {'contacts':>8}"
        head += f" {'margin':>7}"
        if robust:
            head += f" {'rob. Q':>7} {'Q p10':>7} {'rob. FC':>7} {'rob. eps':>8}"
        rows = [head + "  thumb site (mm)"]
        for g in self.grasps[: n or len(self.grasps)]:
            km = f"{g.k_m:8.3f}" if math.isfinite(g.k_m) else f"{'inf':>8}"
            site = " ".join(f"{1000 * v:+6.1f}" for v in g.thumb_site)
            margin = f"{'-':>7}" if g.contact_margin is None else f"{1000 * g.contact_margin:+7.3f}"
            row = (
                f"{g.position:>4} {g.q:7.4f} {g.epsilon:8.4f} {km} "
                f"{'yes' if g.force_closure else 'no':>3} {g.n_contacts:>8} {margin}"
            )
            if robust:
                row += "".join(
                    f"{'-':>8}" if v is None else f" {v:7.4f}"
                    for v in (g.robust_q, g.robust_q_p10, g.robust_fc)
                )
                row += f"{'-':>9}" if g.robust_epsilon is None else f" {g.robust_epsilon:8.4f}"
            rows.append(row + f"  {site}")
        return "\n".join(rows)


def load_plan_json(path: str | Path) -> PlanResult:
    """Read a plan written by :meth:`PlanResult.save_json`.

    Raises
    ------
    ValueError
        A missing file, invalid JSON or a document of another format (naming the file).
    """
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"plan file: no such file: {p}")
    try:
        doc = json.loads(p.read_text())
    except json.JSONDecodeError as error:
        raise ValueError(f"plan file: {p} is not valid JSON: {error}") from None
    return PlanResult.from_dict(doc, what=f"plan file {p}")
