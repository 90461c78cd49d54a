"""The planning request: what to search and how to rank (paper section 2.6).

:class:`PlanRequest` is the keyword face on the native ``taskwrench._core.PlanRequest``: every
default and every check is the C++ one (``cpp/include/taskwrench/grasp_planner.hpp``), so a C++
caller and a Python caller get the same search from "the defaults". Python adds two things only:
``None`` for the fields whose C++ form is an empty value (``k``, ``ks``, ``grasp_type``,
``preshapes``, ``threads``), and ``progress`` (a tqdm bar, which C++ has no use for).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from taskwrench import _core

__all__ = ["NATIVE_FIELDS", "OBJECTIVES", "PlanRequest"]

#: What a search can rank by (``PlanRequest.objective``), as the native planner names them.
OBJECTIVES: tuple[str, ...] = tuple(_core.OBJECTIVES)

# The fields of the native request, in the order of the C++ struct.
NATIVE_FIELDS = (
    "objective",
    "objectives",
    "k",
    "f_max",
    "ks",
    "grasp_type",
    "site_spacing",
    "pitches",
    "preshapes",
    "max_candidates",
    "seed",
    "friction",
    "cone_edges",
    "max_penetration",
    "contact_distance",
    "closing_tolerance",
    "top",
    "screen",
    "threads",
    "robust_samples",
    "robust_position",
    "robust_angle",
    "robust_quantile",
    "robust_pool",
)
# Python None <-> the C++ empty value.
_EMPTY = {"objectives": [], "ks": [], "grasp_type": "", "threads": 0}


class PlanRequest:
    """What the planner searches and how it ranks the grasps (keyword arguments only).

    Every default below is read from the native ``taskwrench._core.PlanRequest()``.

    Attributes
    ----------
    objective : str, one of ``_core.OBJECTIVES``
        What to rank by: task coverage Q at k (eq. 9), the Ferrari-Canny epsilon (L1), the UGWS
        volume in the scaled space, or k_m (eq. 6; smaller is better). Every result carries
        every metric regardless. With ``robust_samples > 0``: the mean Q(k) over perturbed
        object poses ("robust_q"), its ``robust_quantile`` ("robust_q_p10") or the share of
        perturbations in force closure ("robust_fc"); these rank the best
        ``max(top, robust_pool)`` grasps by coverage ("robust_q" and "robust_q_p10" first by
        whether any perturbation closes, ``_core.rank_key``). "robust_epsilon", their mean epsilon,
        ranks the best ``max(top, robust_pool)`` grasps by epsilon (the robust epsilon arm).
    objectives : sequence of str, optional
        Further objectives (distinct, from the same set) whose top lists the same search keeps,
        ``objective`` always first: :meth:`PlanResult.top_by` gives each list. The screen keeps
        a grasp while it could still enter any of them, so one screened search replaces a full
        search per objective. None (default): just ``objective``.
    k : float > 0, N, optional
        Contact-force scale of Q and of the objective. None (default): k0 = min(max_i ||f_i||,
        f_max) of the task (eq. 10).
    f_max : float > 0, N, default 20
        The hand's largest contact force for eq. 10 (20 N for the Barrett BH8-280, FACTS.md).
    ks : sequence of float > 0, N, optional
        Scales of each grasp's Q-k curve (used in ascending order). None (default): 40 evenly
        spaced scales from k/20 to 3 k.
    grasp_type : str, optional
        A grasp type of the hand's sidecar (the bundled hands: "power", palm contact;
        "precision", fingertips only); checked against the hand when planning. None accepts any.
    site_spacing : float > 0, m, default 0.01
        Thumb sites: painted vertices thinned to one per grid cell of this size.
    pitches : sequence of float, rad, default -30, -15, 0, 15, 30 degrees
        Pitches of the hand about the thumb contact (at least one, finite).
    preshapes : (P, n_dofs) float, optional
        Remaining hand DOFs (Barrett spread and thumb flexion, Shadow synergy postures).
        None (default): :func:`taskwrench.planning.default_preshapes` of the hand with this
        request's ``seed``, the native planner's own default.
    max_candidates : int >= 0, default 0
        If > 0 and the grid is larger, a random subset of this many (seeded by ``seed``).
    seed : int >= 0, default 0
        Seed of every random choice (candidate subset, optimiser); recorded in results.
    friction : float > 0, default 1.0
        Coulomb coefficient of the contacts (the paper's mu = 1).
    cone_edges : int >= 3, default 8
        Edges of each linearised friction cone.
    max_penetration : float > 0, m, default 1e-3
        A link deeper than this in the object before closing rejects the candidate.
    contact_distance : float > 0, m, default 4e-4
        Links within this distance of the object after closing count as touching (twice the
        closing tolerance: a link further away is not pressed on the object when the hand
        closes, and simulated execution showed such planned contacts never form).
    closing_tolerance : float > 0, m, default 2e-4
        How close a closing finger comes before it stops.
    top : int >= 0, default 10
        Grasps kept, best first (0 keeps every valid grasp).
    screen : bool, default True
        With ``top > 0`` (objectives other than "volume"), bound each grasp's Q(k), k_m and
        epsilon from its primitive wrenches first and skip the hull of grasps that provably
        cannot reach the top: the same top grasps, several times faster. Off, or ``top=0``,
        every valid grasp is scored in full.
    threads : int >= 1, optional
        Worker threads; None (default) uses every core. Results do not depend on it.
    robust_samples : int >= 0, default 0
        Robust ranking: > 0 re-closes every kept grasp on this many seeded perturbations of the
        object pose (the same perturbations for every grasp), with the planner's own closing and
        contact reading: the hand stays at the planned wrist, approaches along the thumb pad's
        axis until the pad meets the moved surface, and closes. Each grasp then carries
        ``robust_q`` (mean Q(k)), ``robust_q_p10`` (the ``robust_quantile`` of Q(k)) and
        ``robust_fc`` (share in force closure) and ``robust_epsilon`` (mean epsilon). 0
        (default): off, the nominal search exactly.
    robust_position : float >= 0, m, default 0.002
        Largest translation of a perturbation (uniform in a ball).
    robust_angle : float in [0, pi], rad, default 3 degrees
        Largest rotation of a perturbation about the object's COM (uniform axis, angle uniform
        up to it).
    robust_quantile : float in [0, 1], default 0.1
        The quantile of the perturbations' Q(k) reported as ``robust_q_p10`` (linear
        interpolation between order statistics, numpy's default).
    robust_pool : int >= 1, default 20
        With a robust objective, how many of the best grasps by coverage it ranks (at least
        ``top``; ``top=0``: every valid grasp).
    progress : bool, default True
        Show a tqdm progress bar (Python only).

    Raises
    ------
    ValueError
        On construction, naming the field, what was expected and what came (the native
        ``validate()``): k <= 0, an unknown objective, a non-positive spacing, empty pitches, a
        bad preshape array, a value of the wrong type...
    TypeError
        An unknown keyword.
    """

    __slots__ = ("_native", "_progress")

    def __init__(self, *, progress: bool = True, **fields: Any) -> None:
        native = _core.PlanRequest()
        for name, value in fields.items():
            if name not in NATIVE_FIELDS:
                raise TypeError(
                    f"PlanRequest: unexpected keyword {name!r} (fields: "
                    f"{', '.join((*NATIVE_FIELDS, 'progress'))})"
                )
            if value is None and name in _EMPTY:
                value = _EMPTY[name]
            elif name == "threads" and value == 0 and not isinstance(value, bool):
                raise ValueError(f"threads: expected an integer >= 1 or None, got {value!r}")
            setattr(native, name, value)
        native.validate()
        if not isinstance(progress, (bool, np.bool_)):
            raise ValueError(f"progress: expected True or False, got {progress!r}")
        object.__setattr__(self, "_native", native)
        object.__setattr__(self, "_progress", bool(progress))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"PlanRequest is immutable; use request.replace({name}=...)")

    # ------------------------------------------------------------------ fields
    @property
    def objective(self) -> str:
        return str(self._native.objective)

    @property
    def objectives(self) -> tuple[str, ...] | None:
        return tuple(str(o) for o in self._native.objectives) or None

    @property
    def k(self) -> float | None:
        return self._native.k

    @property
    def f_max(self) -> float:
        return float(self._native.f_max)

    @property
    def ks(self) -> tuple[float, ...] | None:
        return tuple(self._native.ks) or None

    @property
    def grasp_type(self) -> str | None:
        return self._native.grasp_type or None

    @property
    def site_spacing(self) -> float:
        return float(self._native.site_spacing)

    @property
    def pitches(self) -> tuple[float, ...]:
        return tuple(self._native.pitches)

    @property
    def preshapes(self) -> np.ndarray | None:
        pre = self._native.preshapes
        if pre is None:
            return None
        pre = np.array(pre, dtype=float)
        pre.setflags(write=False)
        return pre

    @property
    def max_candidates(self) -> int:
        return int(self._native.max_candidates)

    @property
    def seed(self) -> int:
        return int(self._native.seed)

    @property
    def friction(self) -> float:
        return float(self._native.friction)

    @property
    def cone_edges(self) -> int:
        return int(self._native.cone_edges)

    @property
    def max_penetration(self) -> float:
        return float(self._native.max_penetration)

    @property
    def contact_distance(self) -> float:
        return float(self._native.contact_distance)

    @property
    def closing_tolerance(self) -> float:
        return float(self._native.closing_tolerance)

    @property
    def top(self) -> int:
        return int(self._native.top)

    @property
    def screen(self) -> bool:
        return bool(self._native.screen)

    @property
    def threads(self) -> int | None:
        return int(self._native.threads) or None

    @property
    def robust_samples(self) -> int:
        return int(self._native.robust_samples)

    @property
    def robust_position(self) -> float:
        return float(self._native.robust_position)

    @property
    def robust_angle(self) -> float:
        return float(self._native.robust_angle)

    @property
    def robust_quantile(self) -> float:
        return float(self._native.robust_quantile)

    @property
    def robust_pool(self) -> int:
        return int(self._native.robust_pool)

    @property
    def progress(self) -> bool:
        return self._progress

    # ------------------------------------------------------------------ conversions
    def native(self) -> _core.PlanRequest:
        """A copy of the native request (mutable; changing it does not change this one)."""
        return _core.PlanRequest(self._native)

    def replace(self, **changes: Any) -> PlanRequest:
        """A copy with some fields changed (validated again)."""
        fields = {name: getattr(self, name) for name in (*NATIVE_FIELDS, "progress")}
        fields.update(changes)
        return PlanRequest(**fields)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields (tuples as lists, preshapes as nested lists)."""
        doc: dict[str, Any] = {}
        for name in (*NATIVE_FIELDS, "progress"):
            value = getattr(self, name)
            if isinstance(value, tuple):
                value = list(value)
            elif isinstance(value, np.ndarray):
                value = value.tolist()
            doc[name] = value
        return doc

    @classmethod
    def from_dict(cls, doc: dict[str, Any]) -> PlanRequest:
        """Inverse of :meth:`to_dict` (also reads the ``extra_ks`` of earlier plan files)."""
        doc = dict(doc)
        if "extra_ks" in doc:
            doc.setdefault("ks", doc.pop("extra_ks"))
        try:
            return cls(**doc)
        except TypeError as error:
            raise ValueError(f"request: {error}") from None

    def __reduce__(self) -> tuple:
        # Pickle and copy by fields (the native object is not picklable): requests travel to
        # worker processes.
        return (_rebuild, (self.to_dict(),))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, PlanRequest):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        default = PlanRequest().to_dict()
        changed = [f"{k}={v!r}" for k, v in self.to_dict().items() if default[k] != v]
        return f"PlanRequest({', '.join(changed)})"


def _rebuild(fields: dict[str, Any]) -> PlanRequest:
    return PlanRequest(**fields)
