"""The planning request: what to search and how to rank (paper section 2.6)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np

__all__ = ["GRASP_TYPES", "OBJECTIVES", "PlanRequest"]

OBJECTIVES = ("coverage", "epsilon", "volume", "km")
GRASP_TYPES = ("power", "precision")


def _default_pitches() -> tuple[float, ...]:
    return tuple(float(v) for v in np.deg2rad([-30.0, -15.0, 0.0, 15.0, 30.0]))


def _positive(name: str, value: Any, integer: bool = False, allow_zero: bool = False) -> None:
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    if ok:
        v = float(value)
        ok = math.isfinite(v) and (v >= 0 if allow_zero else v > 0)
        if integer:
            ok = ok and v == int(v)
    if not ok:
        kind = "an integer" if integer else "a finite number"
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name}: expected {kind} {bound}, got {value!r}")


@dataclass(frozen=True)
class PlanRequest:
    """What the planner searches and how it ranks the grasps.

    Attributes
    ----------
    objective : {"coverage", "epsilon", "volume", "km"}, default "coverage"
        What to rank by: task coverage Q at k (eq. 9), the Ferrari-Canny epsilon (L1), the UGWS
        volume in the scaled space, or k_m (eq. 6; smaller is better). Every result carries
        every metric regardless.
    k : float, N, optional
        Contact-force scale of Q. Default: k0 = min(max_i ||f_i||, f_max) (eq. 10).
    f_max : float, N, default 20
        The hand's largest contact force for eq. 10 (20 N for the Barrett BH8-280, FACTS.md).
    extra_ks : sequence of float, N, optional
        Scales of each grasp's Q-k curve. Default: 40 points from k/20 to 3 k.
    grasp_type : {"power", "precision"} or None
        Grasp type the result must satisfy (power: palm contact; precision: fingertips only);
        None accepts any.
    site_spacing : float, m, default 0.01
        Thumb sites: painted vertices thinned to one per grid cell of this size.
    pitches : sequence of float, rad, default -30, -15, 0, 15, 30 degrees
        Pitches of the hand about the thumb contact.
    preshapes : (P, n_dofs) float, optional
        Remaining hand DOFs (Barrett spread and thumb flexion, Shadow synergy postures).
        Default: :func:`taskwrench.planning.default_preshapes`.
    max_candidates : int >= 0, default 0
        If > 0 and the grid is larger, a random subset of this many (seeded by ``seed``).
    seed : int >= 0, default 0
        Seed of every random choice (candidate subset, optimiser); recorded in results.
    friction : float > 0, default 1.0
        Coulomb coefficient of the contacts (the paper's mu = 1).
    cone_edges : int >= 3, default 8
        Edges of each linearised friction cone.
    top : int >= 0, default 10
        Grasps kept, best first (0 keeps every valid grasp).
    screen : bool, default True
        With ``top > 0`` (objectives other than "volume"), bound each grasp's Q(k), k_m and
        epsilon from its primitive wrenches first and skip the hull of grasps that provably
        cannot reach the top: the same top grasps, several times faster. Off, or ``top=0``,
        every valid grasp is scored in full.
    threads : int >= 1, optional
        Worker threads; None uses every core. Results do not depend on it.
    progress : bool, default True
        Show a tqdm progress bar.
    max_penetration : float, m, default 1e-3
        A link deeper than this in the object before closing rejects the candidate.
    contact_distance : float, m, default 4e-4
        Links within this distance of the object after closing count as touching (twice the
        closing tolerance: a link further away is not pressed on the object when the hand
        closes, and simulated execution showed such planned contacts never form).
    closing_tolerance : float, m, default 2e-4
        How close a closing finger comes before it stops.

    Raises
    ------
    ValueError
        On construction, naming the field: k <= 0, an unknown objective or grasp type, a
        non-positive spacing, empty pitches, a bad preshape array...
    """

    objective: str = "coverage"
    k: float | None = None
    f_max: float = 20.0
    extra_ks: tuple[float, ...] | None = None
    grasp_type: str | None = None
    site_spacing: float = 0.01
    pitches: tuple[float, ...] = field(default_factory=_default_pitches)
    preshapes: Any = None
    max_candidates: int = 0
    seed: int = 0
    friction: float = 1.0
    cone_edges: int = 8
    top: int = 10
    screen: bool = True
    threads: int | None = None
    progress: bool = True
    max_penetration: float = 1e-3
    contact_distance: float = 4e-4
    closing_tolerance: float = 2e-4

    def __post_init__(self) -> None:
        if self.objective not in OBJECTIVES:
            raise ValueError(
                f"objective: expected one of {', '.join(OBJECTIVES)}, got {self.objective!r}"
            )
        if self.k is not None:
            _positive("k", self.k)
            object.__setattr__(self, "k", float(self.k))
        _positive("f_max", self.f_max)
        if self.extra_ks is not None:
            ks = np.asarray(self.extra_ks, dtype=float).ravel()
            if ks.size == 0 or not np.all(np.isfinite(ks)) or np.any(ks <= 0):
                raise ValueError(
                    f"extra_ks: expected finite k values > 0 (N), got {self.extra_ks!r}"
                )
            object.__setattr__(self, "extra_ks", tuple(float(v) for v in ks))
        if self.grasp_type is not None and self.grasp_type not in GRASP_TYPES:
            raise ValueError(
                f"grasp_type: expected one of {', '.join(GRASP_TYPES)} or None, got "
                f"{self.grasp_type!r}"
            )
        _positive("site_spacing", self.site_spacing)
        pitches = np.asarray(self.pitches, dtype=float).ravel()
        if pitches.size == 0 or not np.all(np.isfinite(pitches)):
            raise ValueError(
                f"pitches: expected one or more finite angles (rad), got {self.pitches!r}"
            )
        object.__setattr__(self, "pitches", tuple(float(v) for v in pitches))
        if self.preshapes is not None:
            pre = np.array(self.preshapes, dtype=float)
            if pre.ndim == 1:
                pre = pre[None, :]
            if pre.ndim != 2 or pre.shape[0] == 0 or not np.all(np.isfinite(pre)):
                raise ValueError(
                    f"preshapes: expected a finite (P >= 1, n_dofs) array, got shape "
                    f"{np.shape(self.preshapes)}"
                )
            pre.setflags(write=False)
            object.__setattr__(self, "preshapes", pre)
        _positive("max_candidates", self.max_candidates, integer=True, allow_zero=True)
        _positive("seed", self.seed, integer=True, allow_zero=True)
        _positive("friction", self.friction)
        _positive("cone_edges", self.cone_edges, integer=True)
        if self.cone_edges < 3:
            raise ValueError(f"cone_edges: expected an integer >= 3, got {self.cone_edges}")
        _positive("top", self.top, integer=True, allow_zero=True)
        for name in ("screen", "progress"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise ValueError(f"{name}: expected True or False, got {getattr(self, name)!r}")
            object.__setattr__(self, name, bool(getattr(self, name)))
        if self.threads is not None:
            _positive("threads", self.threads, integer=True)
        for name in ("max_penetration", "contact_distance", "closing_tolerance"):
            _positive(name, getattr(self, name))

    def replace(self, **changes: Any) -> PlanRequest:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields (preshapes as nested lists)."""
        doc = asdict(self)
        doc["pitches"] = list(self.pitches)
        doc["extra_ks"] = None if self.extra_ks is None else list(self.extra_ks)
        doc["preshapes"] = None if self.preshapes is None else np.asarray(self.preshapes).tolist()
        return doc

    @classmethod
    def from_dict(cls, doc: dict[str, Any]) -> PlanRequest:
        """Inverse of :meth:`to_dict`."""
        doc = dict(doc)
        for key in ("pitches", "extra_ks"):
            if doc.get(key) is not None:
                doc[key] = tuple(doc[key])
        try:
            return cls(**doc)
        except TypeError as error:
            raise ValueError(f"request: {error}") from None
