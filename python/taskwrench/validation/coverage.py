"""Measured task coverage: test in simulation exactly what Q predicts, wrench by wrench (issue 23).

The protocol is the C++ one (``cpp/include/taskwrench/coverage_protocol.hpp``), the same for
Bullet and MuJoCo: a force-limited hand (backdrivable, every closing joint capped at
``fingertip_force`` x its lever) closes on the object held at its planned pose, releases it into
the squeeze and lets it settle; a grasp that drifts beyond the closing thresholds
(``close_slip_distance``, ``close_slip_angle``) is "not executed as planned" and left out. From
the settled snapshot, each task wrench w_i is applied at scale s (ramped over ``ramp_time``, held
``hold_time``); the breaking scale s_i* is the largest s within the slip thresholds, found by
bracket doubling and ``halvings`` bisections.

The prediction is the planner's gauge g(w_i) = min {k : -w_i in k UGWS} of the planned contacts
(``GraspWrenchSpace.gauge``, with the simulation's friction and the grasp's centre and rho). If
the metric is right, s_i* = c / g(w_i) within a grasp for one factor c, the hand's effective force
budget (N): the measured curve Q_sim(s) = share of i with s_i* >= s is the predicted Q(k) = share
of i with g_i <= k at k = c / s.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.io import atomic_write, save_figure
from taskwrench.simulators import check_simulator
from taskwrench.simulators.requests import MUJOCO_OWN, execution_request, mujoco_requests
from taskwrench.twc import TaskWrenchCluster
from taskwrench.validation.inputs import as_grasp

__all__ = [
    "DEFAULT_WRENCHES",
    "FORMAT",
    "CoverageValidation",
    "GraspCoverage",
    "measure_coverage",
    "predicted_gauges",
    "spearman",
    "task_wrenches",
]

#: The ``format`` of the documents :meth:`CoverageValidation.to_dict` writes.
FORMAT = "taskwrench.coverage/1"

#: The coverage protocol's own fields (``_core.CoverageRequest``), taken from ``**options``.
COVERAGE_FIELDS = tuple(
    n for n in dir(_core.CoverageRequest()) if not n.startswith("_") and n != "validate"
)
# Fields the protocol sets itself (refused as options) or that keyword arguments set.
_RESERVED = (
    "friction",
    "fingertip_force",
    "disturbances_include_gravity",
    "backdrivable",
    "hold_object_while_closing",
)
#: Friction pyramid edges of the predicted GWS (the planner's default).
CONE_EDGES = _core.PlanRequest().cone_edges
#: N, the task wrenches drawn from a cluster by default (the issue's 32).
DEFAULT_WRENCHES = 32


def _finite_or_none(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None


def _increasing(values: Any, name: str) -> np.ndarray:
    a = np.asarray(values, dtype=float)
    if a.ndim != 1 or a.size < 1:
        raise ValueError(f"{name}: expected a 1-D grid of at least one value, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: expected finite values, got {a.tolist()}")
    if a.size > 1 and not np.all(np.diff(a) > 0):
        at = int(np.argmax(np.diff(a) <= 0))
        raise ValueError(
            f"{name}: expected a strictly increasing grid, got {a[at]:g} then {a[at + 1]:g} "
            f"at positions {at} and {at + 1}"
        )
    return a


def _ranks(x: np.ndarray) -> np.ndarray:
    from scipy.stats import rankdata

    return rankdata(x)


def spearman(x: Any, y: Any) -> float:
    """Spearman's rank correlation of two (n,) arrays (ties at mid-rank); NaN when n < 2 or
    either is constant.

    Parameters
    ----------
    x, y : (n,) float
        Finite or infinite values (ranks only); NaN entries are left out pairwise.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    keep = ~(np.isnan(x) | np.isnan(y))
    x, y = x[keep], y[keep]
    if x.size < 2:
        return math.nan
    rx, ry = _ranks(x), _ranks(y)
    if np.ptp(rx) == 0 or np.ptp(ry) == 0:
        return math.nan
    return float(np.corrcoef(rx, ry)[0, 1])


@dataclass(frozen=True, eq=False)
class GraspCoverage:
    """The coverage protocol on one grasp: predicted gauges and measured breaking scales.

    Attributes
    ----------
    index : int
        Position of the grasp in the input.
    executed_as_planned : bool
        The object stayed within the closing thresholds of its planned pose through the release
        and the settling; else no wrench was applied and the grasp is left out of correlations.
    close_slip_distance : float, m
    close_slip_angle : float, rad
        The largest drift from the planned pose during the release and the settling.
    gauges : (N,) float, N
        Predicted g(w_i) of the planned contacts' GWS; inf outside it.
    breaking_scales : (N,) float
        Measured s_i* (dimensionless multiples of w_i); NaN when not executed as planned.
    brackets : (N, 2) float
        [lo, hi] per wrench: lo held, hi broke (inf: held at ``max_scale``).
    holds : (N,) int
        Holds run per wrench.
    spearman : float
        Spearman correlation of s_i* with 1 / g_i within the grasp (NaN if undefined).
    fitted_scale : float, N
        c of s* = c / g, least squares in log space over the wrenches with a finite bracket,
        s* > 0 and a finite gauge: the hand's effective force budget (NaN if none).
    pressing_links : tuple of str
        Hand links pressing on the object in the settled snapshot.
    fingertip_force : float, N
        The force that set the torque limits.
    native : CoverageResult
        The native result (every field, ``to_dict``).
    """

    index: int
    executed_as_planned: bool
    close_slip_distance: float
    close_slip_angle: float
    gauges: np.ndarray
    breaking_scales: np.ndarray
    brackets: np.ndarray
    holds: np.ndarray
    spearman: float
    fitted_scale: float
    pressing_links: tuple[str, ...]
    fingertip_force: float
    native: Any

    @classmethod
    def from_native(cls, index: int, gauges: np.ndarray, native: Any) -> GraspCoverage:
        """From the predicted gauges (N,) and a native ``CoverageResult``."""
        g = np.asarray(gauges, dtype=float)
        s = np.asarray(native.breaking_scales, dtype=float)
        b = np.asarray(native.brackets, dtype=float).reshape(-1, 2)
        rho, c = math.nan, math.nan
        if native.executed_as_planned:
            with np.errstate(divide="ignore"):
                rho = spearman(s, 1.0 / g)
            fit = np.isfinite(b[:, 1]) & (s > 0) & np.isfinite(g) & (g > 0)
            if fit.any():
                c = float(np.exp(np.mean(np.log(s[fit]) + np.log(g[fit]))))
        return cls(
            index=int(index),
            executed_as_planned=bool(native.executed_as_planned),
            close_slip_distance=float(native.close_slip_distance),
            close_slip_angle=float(native.close_slip_angle),
            gauges=g,
            breaking_scales=s,
            brackets=b,
            holds=np.asarray(native.holds, dtype=int),
            spearman=rho,
            fitted_scale=c,
            pressing_links=tuple(lc.link for lc in native.pressing_links),
            fingertip_force=float(native.fingertip_force),
            native=native,
        )

    @property
    def budget_reference(self) -> float:
        """N: ``fingertip_force`` x the number of pressing links, to hold ``fitted_scale``
        against."""
        return self.fingertip_force * len(self.pressing_links)

    @property
    def resolution(self) -> np.ndarray:
        """(N,) float: the bisection's bracket width hi - lo per wrench (inf when censored)."""
        return self.brackets[:, 1] - self.brackets[:, 0]

    def measured_curve(self, scales: Any) -> np.ndarray:
        """Q_sim(s): the share of wrenches with s_i* >= s, at each of ``scales`` (an increasing
        (m,) grid); NaN everywhere when the grasp was not executed as planned."""
        s = _increasing(scales, "scales")
        if not self.executed_as_planned:
            return np.full(s.shape, math.nan)
        return (self.breaking_scales[None, :] >= s[:, None]).mean(axis=1)

    def predicted_curve(self, ks: Any) -> np.ndarray:
        """Q(k): the share of wrenches with g_i <= k, at each of ``ks`` (an increasing (m,) grid,
        N): eq. 9 on these wrenches."""
        k = _increasing(ks, "ks")
        return (self.gauges[None, :] <= k[:, None]).mean(axis=1)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict: the native result's fields, the gauges (inf as None) and the
        derived numbers."""
        d = dict(self.native.to_dict())
        d.update(
            index=self.index,
            gauges=[_finite_or_none(v) for v in self.gauges],
            spearman=_finite_or_none(self.spearman),
            fitted_scale=_finite_or_none(self.fitted_scale),
            budget_reference=self.budget_reference,
        )
        return d

    @classmethod
    def from_dict(cls, doc: dict[str, Any]) -> GraspCoverage:
        """Inverse of :meth:`to_dict` (the derived numbers are recomputed)."""
        d = dict(doc)
        try:
            index = int(d.pop("index"))
            gauges = np.array([math.inf if v is None else float(v) for v in d.pop("gauges")])
        except (KeyError, TypeError) as error:
            raise ValueError(
                f"grasp coverage: expected the fields of a GraspCoverage: {error}"
            ) from None
        for derived in ("spearman", "fitted_scale", "budget_reference"):
            d.pop(derived, None)
        return cls.from_native(index, gauges, _core.CoverageResult.from_dict(d))


@dataclass(frozen=True, eq=False)
class CoverageValidation:
    """The outcome of :func:`measure_coverage`.

    Attributes
    ----------
    wrenches : (N, 6) float
        The task wrenches (disturbances, N and N m, object frame, about the COM).
    grasps : list of GraspCoverage
    parameters : dict
        Every parameter of the protocol as used (the execution request's, the coverage
        request's, MuJoCo's scene settings for MuJoCo, the seed, the simulator, ...).
    """

    wrenches: np.ndarray
    grasps: list[GraspCoverage]
    parameters: dict[str, Any]

    @property
    def executed(self) -> list[GraspCoverage]:
        """The grasps executed as planned (the ones the correlations count)."""
        return [g for g in self.grasps if g.executed_as_planned]

    def table(self) -> str:
        """A text table: per grasp, executed as planned, Spearman, fitted scale against
        fingertip force x pressing links."""
        lines = [
            f"{'grasp':>5} {'planned':>7} {'drift mm':>8} {'deg':>6} {'spearman':>8} "
            f"{'c (N)':>8} {'f x links (N)':>13}  pressing links"
        ]
        for g in self.grasps:
            rho = "-" if math.isnan(g.spearman) else f"{g.spearman:+.3f}"
            c = "-" if math.isnan(g.fitted_scale) else f"{g.fitted_scale:.2f}"
            lines.append(
                f"{g.index:>5} {'yes' if g.executed_as_planned else 'no':>7} "
                f"{1000 * g.close_slip_distance:>8.2f} {math.degrees(g.close_slip_angle):>6.2f} "
                f"{rho:>8} {c:>8} {g.budget_reference:>13.1f}  {', '.join(g.pressing_links)}"
            )
        n_out = len(self.grasps) - len(self.executed)
        rhos = [g.spearman for g in self.executed if not math.isnan(g.spearman)]
        mean = f"{np.mean(rhos):+.3f}" if rhos else "-"
        lines.append(
            f"{len(self.grasps)} grasps, {n_out} not executed as planned (left out); "
            f"mean within-grasp Spearman {mean} over {len(rhos)}"
        )
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (``format`` taskwrench.coverage/1)."""
        return {
            "format": FORMAT,
            "version": _core.__version__,
            "parameters": dict(self.parameters),
            "wrenches": np.asarray(self.wrenches, dtype=float).tolist(),
            "grasps": [g.to_dict() for g in self.grasps],
        }

    @classmethod
    def from_dict(cls, doc: dict[str, Any]) -> CoverageValidation:
        """Inverse of :meth:`to_dict` (ValueError for another format or a missing field)."""
        if not isinstance(doc, dict) or doc.get("format") != FORMAT:
            got = doc.get("format") if isinstance(doc, dict) else type(doc).__name__
            raise ValueError(f"coverage document: expected format {FORMAT!r}, got {got!r}")
        try:
            w = np.asarray(doc["wrenches"], dtype=float).reshape(-1, 6)
            grasps = [GraspCoverage.from_dict(g) for g in doc["grasps"]]
            params = dict(doc["parameters"])
        except (KeyError, TypeError) as error:
            raise ValueError(f"coverage document: missing or bad field: {error}") from None
        return cls(wrenches=w, grasps=grasps, parameters=params)

    def save_json(self, path: str | Path) -> Path:
        """Write :meth:`to_dict` as JSON atomically; returns the path."""
        text = json.dumps(self.to_dict(), indent=1, allow_nan=False) + "\n"
        return atomic_write(path, text)

    def plot(self, path: str | Path | None = None, *, max_grasps: int = 12) -> Any:
        """Predicted Q(k) against measured Q_sim mapped to k = c / s, per grasp (left), and
        s_i* against 1 / g_i over all executed grasps (right, log-log).

        Parameters
        ----------
        path : path, optional
            Save the figure there (atomically); else return it.
        max_grasps : int
            Curves of at most this many grasps (the first ones).

        Returns
        -------
        matplotlib.figure.Figure
        """
        import matplotlib

        if path is not None:
            matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt

        fig, (ax, sc) = plt.subplots(1, 2, figsize=(11, 4.5))
        colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for n, g in enumerate(self.grasps[:max_grasps]):
            color = colors[n % len(colors)]
            finite = np.isfinite(g.gauges)
            if finite.any():
                ks = np.unique(g.gauges[finite])
                ax.step(ks, g.predicted_curve(ks), where="post", color=color, lw=1.2,
                        label=f"grasp {g.index} predicted")  # fmt: skip
            if g.executed_as_planned and math.isfinite(g.fitted_scale):
                s = np.unique(g.breaking_scales[g.breaking_scales > 0])
                if s.size:
                    k = g.fitted_scale / s[::-1]
                    ax.step(k, g.measured_curve(s)[::-1], where="post", color=color, ls="--",
                            lw=1.2, label=f"grasp {g.index} measured (c = {g.fitted_scale:.1f} N)")  # fmt: skip
            if g.executed_as_planned:
                ok = np.isfinite(g.gauges) & (g.breaking_scales > 0)
                sc.loglog(1.0 / g.gauges[ok], g.breaking_scales[ok], "o", color=color, ms=4,
                          label=f"grasp {g.index}: rho {g.spearman:+.2f}")  # fmt: skip
        ax.set_xlabel("k (N): predicted gauge; measured at k = c / s")
        ax.set_ylabel("share of task wrenches covered")
        ax.set_title("Q(k) predicted (solid) and measured (dashed)")
        for a in (ax, sc):  # a legend only where something was drawn (none executed: none)
            if a.get_legend_handles_labels()[0]:
                a.legend(fontsize=6)
        sc.set_xlabel("1 / g(w_i) (1/N)")
        sc.set_ylabel("breaking scale s_i*")
        sc.set_title("within-grasp prediction")
        fig.tight_layout()
        if path is None:
            return fig
        save_figure(fig, path)
        plt.close(fig)
        return Path(path)


def task_wrenches(task: Any, obj: Any, n: int, seed: int, shift_to_com: bool = False) -> np.ndarray:
    """The (N, 6) wrenches of a coverage run: N drawn from a cluster (the resampler's default,
    stratified, seeded; its torques about the object's COM by the planner's frame policy), or an
    (N, 6) array as is.

    Parameters
    ----------
    task : TaskWrenchCluster or (N, 6) float
    obj : PlanningObject
    n : int >= 1
        Wrenches drawn from a cluster (ignored for an array).
    seed : int
    shift_to_com : bool
        See :func:`taskwrench.validation.task_sequence`.
    """
    from taskwrench.planning.task_frame import about_center
    from taskwrench.twc import resample
    from taskwrench.twc.cluster import as_wrench_array

    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"wrenches: expected an integer >= 1, got {n!r}")
    if isinstance(task, TaskWrenchCluster):
        if len(task) < 1:
            raise ValueError("task: expected a cluster with at least one wrench, got none")
        centred = about_center(task, obj.center, shift_to_com)
        w = np.asarray(resample(centred, int(n), seed=int(seed)).wrenches, dtype=float)
    else:
        if task is None:
            raise ValueError("task: expected a TaskWrenchCluster or an (N, 6) array, got None")
        w = np.asarray(as_wrench_array(task, "task"), dtype=float)
    if w.ndim != 2 or w.shape[0] < 1:
        raise ValueError(f"task: expected at least one wrench, got shape {w.shape}")
    return np.ascontiguousarray(w)


def predicted_gauges(grasp: Any, obj: Any, wrenches: np.ndarray, friction: float) -> np.ndarray:
    """(N,) g(w_i) of the planned contacts' GWS (``GraspWrenchSpace.gauge``): the grasp's
    contacts with the simulation's friction, about the grasp's centre (default the object's
    COM) with its rho (default the GWS's own), ``CONE_EDGES`` edges. ValueError for a grasp form
    without contacts."""
    points = getattr(grasp, "contact_points", None)
    normals = getattr(grasp, "contact_normals", None)
    if points is None or normals is None:
        raise ValueError(
            f"grasps: the coverage prediction needs the planned contacts, and a "
            f"{type(grasp).__name__} has none (pass PlanResult.grasps entries)"
        )
    contacts = _core.Contacts(np.asarray(points, float), np.asarray(normals, float), friction)
    center = getattr(grasp, "center", None)
    rho = getattr(grasp, "rho", None)
    gws = _core.GraspWrenchSpace(
        contacts,
        center=obj.center if center is None else np.asarray(center, float),
        torque_scale=None if rho is None else float(rho),
        cone_edges=CONE_EDGES,
    )
    return np.asarray(gws.gauge(wrenches), dtype=float)


def _requests(
    options: dict[str, Any], simulator: str, friction: float, fingertip_force: float, gravity: str
):
    options = dict(options)
    cov = _core.CoverageRequest()
    for name in COVERAGE_FIELDS:
        if name in options:
            value = options.pop(name)
            if value is not None:
                setattr(cov, name, value)
    for name in ("backdrivable", "hold_object_while_closing"):
        if name in options:
            raise ValueError(f"{name}: the coverage protocol sets it (True); it is no option here")
    if simulator == "mujoco":
        req, settings = mujoco_requests(options, _RESERVED)
    else:
        req, settings = execution_request(options, _RESERVED), None
    req.friction = friction
    req.fingertip_force = fingertip_force
    req.disturbances_include_gravity = gravity == "included"
    req = _core._coverage_execution_request(req)
    req.validate()
    cov.validate()
    return req, settings, cov


def _fields(native: Any) -> dict[str, Any]:
    out = {}
    for name in dir(native):
        if name.startswith("_") or name == "validate":
            continue
        v = getattr(native, name)
        if callable(v):
            continue
        out[name] = v.tolist() if isinstance(v, np.ndarray) else v
    return out


def measure_coverage(
    hand: _core.HandModel,
    obj: _core.PlanningObject,
    grasps: Sequence[Any],
    task: Any,
    *,
    wrenches: int = DEFAULT_WRENCHES,
    seed: int = 0,
    simulator: str = "mujoco",
    friction: float = _core.ExecutionRequest().friction,
    fingertip_force: float = _core.ExecutionRequest().fingertip_force,
    task_gravity: str | None = None,
    shift_to_com: bool = False,
    progress: bool = True,
    threads: int | None = None,
    **options: Any,
) -> CoverageValidation:
    """The coverage protocol on every grasp: measured breaking scales against the gauge.

    Parameters
    ----------
    hand : HandModel
        Every closing joint is torque-limited from ``fingertip_force`` (a hand whose fingers
        close no joint is refused).
    obj : PlanningObject
    grasps : sequence of GraspResult
        ``PlanResult.grasps`` entries: the wrist, the joints and the planned contacts (the
        prediction needs the contacts; a form without them is refused).
    task : TaskWrenchCluster or (N, 6) float
        Disturbances, N and N m, object frame: ``wrenches`` drawn from a cluster (stratified,
        seeded), or an array used as is (torques about the COM).
    wrenches : int >= 1
        N, the wrenches drawn from a cluster.
    seed : int
        Seed of the draw (recorded).
    simulator : {"mujoco", "bullet"}
    friction : float
        Coulomb mu in the simulation and in the predicted GWS.
    fingertip_force : float, N
        Sets every joint's torque limit (force x lever).
    task_gravity : {"included", "removed"}, optional
        Whether the wrenches hold the object's weight (a cluster's ``metadata.gravity`` by
        default; an array: "removed"). "removed": the world's weight acts in the settling and
        every hold; "included": it does not (the wrenches carry it, scaled with them).
    shift_to_com : bool
        Move a cluster's torques to the object's COM instead of refusing another reference.
    progress : bool
        A tqdm bar over grasps x wrenches.
    threads : int, optional
        Grasps run at once (default 1): Bullet's on threads (its runs leave the GIL), MuJoCo's
        in forked worker processes (its protocol calls back into Python every step; see
        :mod:`taskwrench.simulators.run_pool`). Results do not depend on it.
    **options
        The coverage protocol's ``_core.CoverageRequest`` fields (``ramp_time`` s, ``hold_time``
        s, ``halvings``, ``initial_scale``, ``max_scale``, ``min_scale``), the execution's
        (``_core.ExecutionRequest``: ``gravity``, ``slip_distance`` m, ``slip_angle`` rad,
        ``close_slip_distance`` m, ``close_slip_angle`` rad, ``settle_time`` s,
        ``internal_step`` s, ...) and MuJoCo's scene's (``_core.MujocoSettings``).

    Returns
    -------
    CoverageValidation
    """
    from taskwrench.validation.inputs import task_sequence

    check_simulator(simulator)
    grasps = list(grasps)
    if not grasps:
        raise ValueError("grasps: expected at least one grasp, got none")
    w = task_wrenches(task, obj, wrenches, seed, shift_to_com)
    if isinstance(task, TaskWrenchCluster):
        _, _, gravity = task_sequence(task, obj, None, task_gravity, shift_to_com=shift_to_com)
    else:
        _, _, gravity = task_sequence(w, obj, None, task_gravity)
    req, settings, cov = _requests(options, simulator, friction, fingertip_force, gravity)
    pairs = [as_grasp(hand, g, f"grasps[{i}]") for i, g in enumerate(grasps)]
    gauges = [predicted_gauges(g, obj, w, req.friction) for g in grasps]

    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(pairs) * w.shape[0], desc="coverage", unit="wrench")
    n_workers = 1 if threads is None else int(threads)
    if isinstance(threads, bool) or n_workers < 1:
        raise ValueError(f"threads: expected an integer >= 1 or None, got {threads!r}")

    def one(i: int) -> Any:
        wrist, joints = pairs[i]
        if simulator == "mujoco":
            from taskwrench.simulators.mujoco_exec import measure_coverage as mujoco_one

            return mujoco_one(hand, obj, wrist, joints, w, req, settings, cov)
        start = 0 if bar is None else bar.n

        def on_progress(done: int) -> None:
            if bar is not None and n_workers == 1:  # per wrench on one thread, else per grasp
                bar.update(start + done - bar.n)

        return _core._measure_coverage(hand, obj, wrist, joints, w, req, cov, on_progress)

    natives: list[Any] = [None] * len(pairs)
    try:
        if simulator == "mujoco":  # worker processes (run_pool: MuJoCo's runs hold the GIL)
            from taskwrench.simulators.run_pool import map_runs

            for i, native in enumerate(map_runs(one, range(len(pairs)), n_workers)):
                natives[i] = native
                if bar is not None:
                    bar.update((i + 1) * w.shape[0] - bar.n)
        elif n_workers == 1:  # on this thread, so that Ctrl-C reaches the run at once
            for i in range(len(pairs)):
                natives[i] = one(i)
                if bar is not None:
                    bar.update((i + 1) * w.shape[0] - bar.n)
        else:
            with ThreadPoolExecutor(max_workers=n_workers) as pool:
                futures = {pool.submit(one, i): i for i in range(len(pairs))}
                for done, future in enumerate(as_completed(futures), start=1):
                    natives[futures[future]] = future.result()
                    if bar is not None:
                        bar.update(done * w.shape[0] - bar.n)
    finally:
        if bar is not None:
            bar.close()
    out = [GraspCoverage.from_native(i, gauges[i], n) for i, n in enumerate(natives)]
    params: dict[str, Any] = {
        "simulator": simulator,
        "seed": int(seed),
        "wrenches": int(w.shape[0]),
        "task_gravity": gravity,
        "shift_to_com": bool(shift_to_com),
        "cone_edges": CONE_EDGES,
        "hand": str(getattr(hand, "name", "")),
        "object": str(getattr(obj.mesh, "source", "")),
        "task": "cluster" if isinstance(task, TaskWrenchCluster) else "array",
        "execution": _fields(req),
        "coverage": _fields(cov),
    }
    if settings is not None:
        params["execution"] = {k: v for k, v in params["execution"].items() if k not in MUJOCO_OWN}
        params["mujoco"] = _fields(settings)
    return CoverageValidation(wrenches=w, grasps=out, parameters=params)
