"""What the experiments share: search and execution sizes, the bundled tasks, the
planning / held-out split, figure and JSON helpers.

Every experiment is a function ``run(out_dir, quick=False, seed=0, *, advance=None)`` that writes
PNG figures and one JSON of numbers into ``out_dir`` and returns the same document. ``advance``
is called once per step (``steps(quick)`` of them), so one outer progress bar can follow the
whole reproduction; the planners and validators inside run with their own bars off.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.assets import asset_path
from taskwrench.demos import TASKS
from taskwrench.io import atomic_write
from taskwrench.planning import PlanRequest, default_preshapes, load_hand, load_object, plan
from taskwrench.twc import TaskWrenchCluster, load_twc

__all__ = [
    "FULL",
    "QUICK",
    "Settings",
    "check_args",
    "clean_json",
    "grasp_numbers",
    "load_task",
    "plan_task",
    "settings_for",
    "split_demonstrations",
    "start_run",
    "write_json",
]

# N, eq. 10 with the Barrett's fingertip force (FACTS.md): the native planning default.
F_MAX_BARRETT = float(_core.PlanRequest().f_max)


@dataclass(frozen=True)
class Settings:
    """Sizes of the searches and executions.

    Attributes
    ----------
    site_spacing : float, m
        Thumb sites thinned to one per cell of this size.
    max_candidates : int
        Seeded random subset of the candidate grid (0: the whole grid).
    pitches_deg : tuple of float, degrees
        Hand pitches about the thumb contact.
    n_free, n_thumb, n_synergy : int
        Preshape grid (:func:`taskwrench.planning.default_preshapes`).
    trials : int
        Execution trials per grasp (the paper: 10).
    max_sequence : int or None
        Samples of the held-out demonstration applied (the first ones; None: all of it).
    pool_per_objective : int
        Grasps taken from the top of each ranking (coverage, epsilon, volume) for the rank
        correlation between metrics and success.
    threads : int or None
        Worker threads of planning and execution (None: every core; results do not depend on it).
    """

    site_spacing: float
    max_candidates: int
    pitches_deg: tuple[float, ...]
    n_free: int
    n_thumb: int
    n_synergy: int
    trials: int
    max_sequence: int | None
    pool_per_objective: int
    threads: int | None = None

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


# Quick: what the tests and `taskwrench reproduce --quick` run (a few minutes on 2 cores): a seeded
# 300-candidate subset of a 2 cm site grid with the default pitches and preshapes (a 2-value
# preshape grid, spread 0 or 180 degrees only, left the bulb with no grasp above Q = 0.01), 3
# trials and a short held-out sequence (1.5 s at 100 Hz). Its numbers are a smoke test of the
# pipeline, not a measurement.
QUICK = Settings(
    site_spacing=0.02,
    max_candidates=300,
    pitches_deg=(-30.0, -15.0, 0.0, 15.0, 30.0),
    n_free=3,
    n_thumb=3,
    n_synergy=3,
    trials=3,
    max_sequence=150,
    pool_per_objective=3,
)
# Full: the paper's protocol (10 trials, the native default; the whole held-out demonstration) on
# a seeded 3,000 candidate subset of the default grid (about 15 s of search per task on 2 cores);
# the same pitches and preshape grid as quick.
FULL = replace(
    QUICK,
    site_spacing=0.01,
    max_candidates=3000,
    trials=_core.TrialRequest().trials,
    max_sequence=None,
    pool_per_objective=8,
)


def settings_for(quick: bool) -> Settings:
    return QUICK if quick else FULL


def check_args(out_dir: Any, quick: Any, seed: Any) -> Path:
    """Validate the common arguments; returns ``out_dir`` as a created Path.

    Raises
    ------
    ValueError
        A seed that is not an integer >= 0, or a quick flag that is not a bool.
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed: expected an integer >= 0, got {seed!r}")
    if not isinstance(quick, (bool, np.bool_)):
        raise ValueError(f"quick: expected True or False, got {quick!r}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return out


def load_task(task: str) -> tuple[Any, TaskWrenchCluster, Any]:
    """The bundled object and recorded TWC of a task (torques about the object's COM).

    Returns
    -------
    (PlanningObject, TaskWrenchCluster, demos.Task)
    """
    if task not in TASKS:
        raise ValueError(f"task: expected one of {', '.join(TASKS)}, got {task!r}")
    spec = TASKS[task]
    obj = load_object(asset_path("objects", f"{spec.tool}.ply"))
    # The recordings are about the tool COM already; shifting is a no-op within rounding but
    # makes the planner's 1 mm reference check independent of the two mass computations.
    twc = load_twc(asset_path("tasks", f"{task}.csv")).shifted(obj.center)
    return obj, twc, spec


def split_demonstrations(
    twc: TaskWrenchCluster, held_out: int | None = None
) -> tuple[TaskWrenchCluster, TaskWrenchCluster, list[int], int]:
    """Planning demonstrations and one held-out demonstration.

    Parameters
    ----------
    twc : TaskWrenchCluster
        With per-sample demonstration labels (the recorded tasks have 5).
    held_out : int, optional
        Label held out (default: the last one).

    Returns
    -------
    (planning TWC, held-out TWC in time order, planning labels, held-out label)
    """
    if twc.labels is None:
        raise ValueError("task: expected demonstration labels to hold one out, got none")
    labels = sorted(set(np.asarray(twc.labels).tolist()))
    if len(labels) < 2:
        raise ValueError(f"task: expected at least 2 demonstrations, got {len(labels)}")
    held = labels[-1] if held_out is None else int(held_out)
    if held not in labels:
        raise ValueError(f"held_out: expected one of {labels}, got {held_out!r}")
    planning = twc.subset(np.asarray(twc.labels) != held)
    return planning, twc.demonstration(held), [v for v in labels if v != held], held


def plan_task(
    hand: Any,
    obj: Any,
    task: TaskWrenchCluster,
    settings: Settings,
    seed: int,
    robust_samples: int = 0,
) -> Any:
    """Every valid grasp of one seeded search (``top=0``), ranked by coverage; rerank for the
    other objectives instead of searching again.

    ``robust_samples > 0``: the same search with robust ranking instead, ranked by ``robust_q``
    with a ``robust_epsilon`` list (``result.top_by``), each the native ``robust_pool`` best of
    its nominal objective re-closed on that many perturbations (re-closing every valid grasp,
    ``top=0``, would cost the search many times over)."""
    robust = (
        dict(
            objective="robust_q",
            objectives=("robust_epsilon",),
            robust_samples=int(robust_samples),
            top=int(_core.PlanRequest().robust_pool),
        )
        if robust_samples
        else dict(objective="coverage", top=0)
    )
    request = PlanRequest(
        **robust,
        f_max=F_MAX_BARRETT,
        site_spacing=settings.site_spacing,
        pitches=tuple(np.deg2rad(settings.pitches_deg)),
        preshapes=default_preshapes(
            hand, n_free=settings.n_free, n_thumb=settings.n_thumb, n_synergy=settings.n_synergy
        ),
        max_candidates=settings.max_candidates,
        seed=seed,
        threads=settings.threads,
        progress=False,
    )
    result = plan(hand, obj, task, request)
    if not result.grasps:
        raise ValueError(
            f"{hand.name} on {obj.mesh.source}: no valid grasp among "
            f"{result.evaluated} candidates (rejected: {result.rejected}); use a "
            "finer grid"
        )
    return result


@dataclass(frozen=True)
class HeldOutPlan:
    """One task planned on its planning demonstrations, with the held-out one kept aside."""

    obj: Any
    spec: Any
    planning_twc: TaskWrenchCluster
    held: TaskWrenchCluster
    plan_labels: list[int]
    held_label: int
    result: Any


def plan_held_out(
    hand: Any,
    task: str,
    settings: Settings,
    seed: int,
    plans: dict[Any, HeldOutPlan] | None = None,
    robust_samples: int = 0,
) -> HeldOutPlan:
    """Load a task, hold out its last demonstration and plan on the others (``plan_task``,
    with ``robust_samples``).

    ``plans`` shares searches between experiments run together: Fig. 14 and Table 1 search the
    same tasks with the same settings and seed, so ``reproduce`` passes one dict to both and
    each task is searched once. Without it (a single experiment, the tests) every call plans.
    """
    key = (hand.name, task, settings, seed, int(robust_samples))
    if plans is not None and key in plans:
        return plans[key]
    obj, twc, spec = load_task(task)
    planning_twc, held, plan_labels, held_label = split_demonstrations(twc)
    result = plan_task(hand, obj, planning_twc, settings, seed, robust_samples)
    planned = HeldOutPlan(obj, spec, planning_twc, held, plan_labels, held_label, result)
    if plans is not None:
        plans[key] = planned
    return planned


def hands() -> dict[str, Any]:
    return {"barrett": load_hand("barrett"), "shadow": load_hand("shadow")}


def grasp_numbers(g: Any) -> dict[str, Any]:
    """The metrics of one grasp, JSON-ready (k_m None when some disturbance is never covered)."""
    return {
        "candidate_index": int(g.candidate_index),
        "q": float(g.q),
        "k": float(g.k),
        "epsilon": float(g.epsilon),
        "volume": float(g.volume),
        "k_m": float(g.k_m) if math.isfinite(g.k_m) else None,
        "force_closure": bool(g.force_closure),
        "n_contacts": int(g.n_contacts),
        "thumb_site_m": [float(v) for v in g.thumb_site],
        "pitch_deg": float(np.degrees(g.pitch)),
    }


def search_numbers(result: Any) -> dict[str, Any]:
    """Counts of a search (its timing goes to :func:`search_timing`, which is not reproducible)."""
    return {
        "candidates": int(result.candidates),
        "evaluated": int(result.evaluated),
        "valid": int(result.valid),
        "rejected": dict(result.rejected),
        "k0": float(result.k),
        "rho_m": float(result.rho),
        "seed": int(result.seed),
        "n_disturbances": int(result.n_disturbances),
    }


def search_timing(result: Any) -> dict[str, float]:
    return {
        "wall_s": float(result.wall_seconds),
        "contact_s": float(result.contact_seconds),
        "hull_s": float(result.hull_seconds),
        "coverage_s": float(result.coverage_seconds),
        "threads": int(result.threads),
    }


def clean_json(value: Any) -> Any:
    """numpy scalars and arrays to Python, nan and inf to None (JSON has neither)."""
    if isinstance(value, dict):
        return {str(k): clean_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [clean_json(v) for v in value]
    if isinstance(value, np.ndarray):
        return clean_json(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        v = float(value)
        return v if math.isfinite(v) else None
    return value


def write_json(doc: dict[str, Any], path: Path) -> Path:
    atomic_write(path, json.dumps(clean_json(doc), indent=1, allow_nan=False) + "\n")
    return path


@contextmanager
def timed(timing: dict[str, float], name: str) -> Iterator[None]:
    """Adds the wall time (s) of the block to ``timing[name]``."""
    start = time.perf_counter()
    try:
        yield
    finally:
        timing[name] = timing.get(name, 0.0) + time.perf_counter() - start


def noop(_: str) -> None:
    return None


Advance = Callable[[str], None]


def document(name: str, quick: bool, seed: int, settings: Settings) -> dict[str, Any]:
    """The skeleton every experiment's JSON shares."""
    q = " --quick" if quick else ""
    return {
        "experiment": name,
        "quick": bool(quick),
        "seed": int(seed),
        "settings": settings.to_dict(),
        "command": f'python -c "from taskwrench.experiments import run_experiment; '
        f"run_experiment('{name}', OUT_DIR, quick={bool(quick)}, seed={seed})\"",
        "report_command": f"taskwrench reproduce{q} --seed {seed} --out OUT_DIR",
        "results": {},
        "figures": [],
        "tables": [],
        "timing": {},
    }


def start_run(
    name: str, out_dir: Any, quick: Any, seed: Any, advance: Advance | None
) -> tuple[Path, Advance, Settings, dict[str, Any]]:
    """What every experiment's ``run`` starts with.

    Returns
    -------
    out : Path
        ``out_dir``, checked and created (:func:`check_args`).
    advance : callable(str)
        ``advance``, or a no-op.
    settings : Settings
        The quick or full sizes.
    doc : dict
        The JSON skeleton (:func:`document`); ``doc["timing"]`` collects the wall times.
    """
    out = check_args(out_dir, quick, seed)
    settings = settings_for(quick)
    return out, advance or noop, settings, document(name, quick, seed, settings)


def figure(doc: dict[str, Any], path: Path, caption: str) -> None:
    doc["figures"].append({"file": path.name, "caption": caption})


def table(doc: dict[str, Any], title: str, columns: list[str], rows: list[list[Any]]) -> None:
    doc["tables"].append({"title": title, "columns": columns, "rows": rows})


def fmt(v: Any, digits: int = 3) -> str:
    """A table cell: numbers rounded, None as 'inf/none'."""
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return "nan" if not math.isfinite(v) else f"{float(v):.{digits}f}"
    return str(v)
