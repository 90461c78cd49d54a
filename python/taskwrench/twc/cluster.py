"""The task wrench cluster (TWC, paper eq. 7): disturbance samples plus what a reader needs to know.

A TWC stores *disturbances*: the wrench the environment applies to the object, gravity and inertia
included when the metadata says so (``gravity``). Wrenches are always held in SI units (N, N*m),
in the object frame, with torques about ``metadata.reference_point`` (normally the centre of
mass). Files in other units are converted when read.

Files (CSV with a JSON sidecar, or NPZ) are read and written by :mod:`taskwrench.twc.files`;
the methods here (``save``, ``load``, ``from_csv``...) are the same functions.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.io import WRENCH_COLUMNS
from taskwrench.tolerances import same_point
from taskwrench.twc import files
from taskwrench.twc.arrays import as_wrench_array, optional_column, readonly
from taskwrench.twc.files import sidecar_path
from taskwrench.twc.frames import (
    check_rotation,
    shift_reference,
    transform_wrenches,
    wrench_from_contact_forces,
)

__all__ = [
    "COMPONENTS",
    "FORMAT",
    "TWCMetadata",
    "TaskWrenchCluster",
    "as_wrench_array",
    "concatenate",
    "load_twc",
    "sidecar_path",
]

#: The six wrench components in storage order: forces (N) then torques (N*m).
COMPONENTS = WRENCH_COLUMNS
FORMAT = "taskwrench.twc/1"
# Physical unit of each component as stored (always SI).
COMPONENT_UNITS = {"fx": "N", "fy": "N", "fz": "N", "tx": "N*m", "ty": "N*m", "tz": "N*m"}
_SUBSPACES = {"force": (0, 1, 2), "torque": (3, 4, 5), "all": (0, 1, 2, 3, 4, 5)}
GRAVITY_STATES = ("unknown", "included", "removed", "tared")


@dataclass
class TWCMetadata:
    """What a later reader needs to interpret a TWC.

    Attributes
    ----------
    task, object : str
        Task name ("pencil writing") and object name.
    frame : str
        Name of the frame the wrenches are expressed in (default "object").
    reference_point : (3,) float, m
        Point the torques are taken about, in ``frame`` (normally the COM).
    sample_rate : float or None, Hz
    source : str
        Where the samples came from (file, simulator, resampling).
    seed : int or None
        Seed of the random process that produced the samples (set by resampling).
    gravity : str
        The non-contact part (eq. 7, w_n): "included" (gravity is in the disturbances), "removed"
        (compensated), "tared" (a bias window taken with the tool mounted subtracted the weight at
        the tare pose), or "unknown".
    demonstrations : list of str
        Names of the demonstrations; a sample's ``label`` indexes this list.
    history : list of dict
        Processing steps and their parameters, oldest first.
    extra : dict
        Anything else (kept on round trips; must be JSON-serialisable).
    """

    task: str = ""
    object: str = ""
    frame: str = "object"
    reference_point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    sample_rate: float | None = None
    source: str = ""
    seed: int | None = None
    gravity: str = "unknown"
    demonstrations: list[str] = field(default_factory=list)
    history: list[dict[str, Any]] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        c = np.asarray(self.reference_point, dtype=float)
        if c.shape != (3,) or not np.all(np.isfinite(c)):
            raise ValueError(
                f"reference_point: expected 3 finite numbers (m), got {self.reference_point!r}"
            )
        self.reference_point = tuple(float(v) for v in c)
        if self.sample_rate is not None:
            rate = float(self.sample_rate)
            if not math.isfinite(rate) or rate <= 0:
                raise ValueError(f"sample_rate: expected a number > 0 (Hz) or None, got {rate}")
            self.sample_rate = rate
        if self.seed is not None:
            if isinstance(self.seed, bool) or int(self.seed) != self.seed:
                raise ValueError(f"seed: expected an integer or None, got {self.seed!r}")
            self.seed = int(self.seed)
        if self.gravity not in GRAVITY_STATES:
            raise ValueError(
                f"gravity: expected one of {', '.join(GRAVITY_STATES)}, got {self.gravity!r}"
            )
        for name in ("task", "object", "frame", "source"):
            value = getattr(self, name)
            if isinstance(value, (dict, list, tuple, set)):
                raise ValueError(f"{name}: expected a string, got {type(value).__name__}")
            setattr(self, name, "" if value is None else str(value))
        if not isinstance(self.demonstrations, (list, tuple)):
            raise ValueError(
                f"demonstrations: expected a list of names, got "
                f"{type(self.demonstrations).__name__}"
            )
        self.demonstrations = [str(d) for d in self.demonstrations]
        if not isinstance(self.history, list) or not all(isinstance(h, dict) for h in self.history):
            raise ValueError("history: expected a list of objects (one per processing step)")
        if not isinstance(self.extra, dict):
            raise ValueError(f"extra: expected an object, got {type(self.extra).__name__}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (with ``format`` and the SI units the wrenches are stored in)."""
        doc = {"format": FORMAT, "force_unit": "N", "torque_unit": "N*m"}
        doc.update(asdict(self))
        doc["reference_point"] = list(self.reference_point)
        return doc

    @classmethod
    def from_dict(cls, doc: dict[str, Any], what: str = "metadata") -> TWCMetadata:
        """Inverse of :meth:`to_dict`; unknown keys go to ``extra``."""
        if not isinstance(doc, dict):
            raise ValueError(f"{what}: expected a JSON object, got {type(doc).__name__}")
        doc = dict(doc)
        for key in ("format", "force_unit", "torque_unit"):
            doc.pop(key, None)
        names = {f.name for f in fields(cls)}
        known = {k: v for k, v in doc.items() if k in names}
        extra = known.pop("extra", {}) or {}
        if not isinstance(extra, dict):
            raise ValueError(f"{what}: extra: expected an object, got {type(extra).__name__}")
        extra = dict(extra)
        extra.update({k: v for k, v in doc.items() if k not in names})
        try:
            return cls(**known, extra=extra)
        except (TypeError, ValueError, OverflowError) as error:
            raise ValueError(f"{what}: {error}") from None

    def copy(self, **changes: Any) -> TWCMetadata:
        """A deep copy with some fields changed."""
        new = copy.deepcopy(self)
        for key, value in changes.items():
            if not hasattr(new, key):
                raise ValueError(f"metadata: no field {key!r}")
            setattr(new, key, value)
        new.__post_init__()
        return new


class TaskWrenchCluster:
    """A task wrench cluster: N disturbance wrenches with optional times, weights and labels.

    Parameters
    ----------
    wrenches : (N, 6) float
        Disturbances [fx, fy, fz, tx, ty, tz], N and N*m, in ``metadata.frame`` about
        ``metadata.reference_point`` (eq. 7: w = w_c + w_n).
    timestamps : (N,) float, s, optional
    weights : (N,) float >= 0, optional
        Sample weights (coverage counts a weighted fraction, eq. 9).
    labels : (N,) int, optional
        Demonstration index of each sample (into ``metadata.demonstrations``).
    metadata : TWCMetadata or dict, optional
    **meta
        Metadata fields given directly (``task="writing"``, ``reference_point=com``...).

    Arrays are copied and made read-only, so a cluster never changes under its user.
    """

    def __init__(
        self,
        wrenches: Any,
        *,
        timestamps: Any = None,
        weights: Any = None,
        labels: Any = None,
        metadata: TWCMetadata | dict[str, Any] | None = None,
        **meta: Any,
    ) -> None:
        w = as_wrench_array(wrenches).copy()
        n = w.shape[0]
        if metadata is None:
            metadata = TWCMetadata()
        elif isinstance(metadata, dict):
            metadata = TWCMetadata.from_dict(metadata)
        elif not isinstance(metadata, TWCMetadata):
            raise ValueError(
                f"metadata: expected a TWCMetadata, a dict or None, got {type(metadata).__name__}"
            )
        self._metadata = metadata.copy(**meta)
        self._wrenches = readonly(w)
        self._timestamps = optional_column(timestamps, n, "timestamps")
        if self._timestamps is not None and np.any(np.diff(self._timestamps) < 0):
            i = int(np.flatnonzero(np.diff(self._timestamps) < 0)[0]) + 1
            raise ValueError(f"timestamps: expected non-decreasing times, got a step back at {i}")
        self._weights = optional_column(weights, n, "weights")
        if self._weights is not None:
            if np.any(self._weights < 0):
                raise ValueError("weights: expected values >= 0, got a negative weight")
            if self._weights.sum() <= 0:
                raise ValueError("weights: expected a positive total, got all zero")
        self._labels = None
        if labels is not None:
            lab = optional_column(labels, n, "labels")
            if np.any(lab != np.round(lab)) or np.any(lab < 0):
                raise ValueError("labels: expected integers >= 0 (demonstration indices)")
            lab = lab.astype(np.int64)
            names = self._metadata.demonstrations
            if names and lab.max() >= len(names):
                raise ValueError(
                    f"labels: expected indices below {len(names)} (metadata.demonstrations), "
                    f"got {int(lab.max())}"
                )
            self._labels = readonly(lab)
        self._disturbances: _core.Disturbances | None = None

    # ------------------------------------------------------------------ contents
    @property
    def wrenches(self) -> np.ndarray:
        """(N, 6) float, N and N*m (read-only view)."""
        return self._wrenches

    @property
    def forces(self) -> np.ndarray:
        """(N, 3) float, N: the force subspace."""
        return self._wrenches[:, :3]

    @property
    def torques(self) -> np.ndarray:
        """(N, 3) float, N*m: the torque subspace, about ``metadata.reference_point``."""
        return self._wrenches[:, 3:]

    @property
    def timestamps(self) -> np.ndarray | None:
        """(N,) float, s, or None."""
        return self._timestamps

    @property
    def weights(self) -> np.ndarray | None:
        """(N,) float, or None (every sample counts once)."""
        return self._weights

    @property
    def labels(self) -> np.ndarray | None:
        """(N,) int demonstration indices, or None."""
        return self._labels

    @property
    def metadata(self) -> TWCMetadata:
        """The cluster's metadata (a copy: change it with :meth:`with_metadata`)."""
        return self._metadata.copy()

    @property
    def reference_point(self) -> np.ndarray:
        """(3,) float, m: the torque reference point (pass it as a GraspWrenchSpace's center)."""
        return np.array(self._metadata.reference_point)

    def __len__(self) -> int:
        return self._wrenches.shape[0]

    def __repr__(self) -> str:
        m = self._metadata
        name = f" task={m.task!r}" if m.task else ""
        return f"<TaskWrenchCluster N={len(self)}{name} frame={m.frame!r} gravity={m.gravity}>"

    @property
    def disturbances(self) -> _core.Disturbances:
        """The native, pre-laid-out form for the coverage kernel (built once, then cached)."""
        if self._disturbances is None:
            self._disturbances = _core.Disturbances(self._wrenches, self._weights)
        return self._disturbances

    def component(self, name: str) -> np.ndarray:
        """One component by name ("fx" ... "tz"), (N,)."""
        return self._wrenches[:, _component_index(name, "name")]

    def subspace(self, which: str | Sequence[str]) -> np.ndarray:
        """A projection of the cluster.

        Parameters
        ----------
        which : "force", "torque", "all", or a sequence of component names such as ("fx", "fz")

        Returns
        -------
        (N, k) float
        """
        if isinstance(which, str):
            if which not in _SUBSPACES:
                raise ValueError(
                    f"which: expected 'force', 'torque', 'all' or component names, got {which!r}"
                )
            cols = _SUBSPACES[which]
        else:
            cols = tuple(_component_index(c, "which") for c in which)
        return self._wrenches[:, cols]

    # ------------------------------------------------------------------ derived clusters
    def with_metadata(self, **changes: Any) -> TaskWrenchCluster:
        """The same samples with some metadata fields changed."""
        return self._replace(metadata=self._metadata.copy(**changes))

    def subset(self, index: Any) -> TaskWrenchCluster:
        """The samples selected by ``index`` (indices, a boolean mask or a slice)."""
        sel = np.atleast_1d(np.arange(len(self))[index])
        if sel.size == 0:
            raise ValueError("index: expected a selection of at least one sample, got none")
        # Times only make sense for an ordered selection; a shuffled one drops them.
        ordered = bool(np.all(np.diff(sel) >= 0))
        return self._replace(
            wrenches=self._wrenches[sel],
            timestamps=self._timestamps[sel] if self._timestamps is not None and ordered else None,
            weights=None if self._weights is None else self._weights[sel],
            labels=None if self._labels is None else self._labels[sel],
        )

    def demonstration(self, label: int | str) -> TaskWrenchCluster:
        """The samples of one demonstration, by index or by name."""
        if self._labels is None:
            raise ValueError("label: this cluster has no demonstration labels")
        names = self._metadata.demonstrations
        if isinstance(label, str):
            if label not in names:
                raise ValueError(f"label: expected one of {names}, got {label!r}")
            label = names.index(label)
        mask = self._labels == int(label)
        if not mask.any():
            raise ValueError(f"label: no samples with label {label}")
        return self.subset(mask)

    def shifted(self, reference_point: Sequence[float]) -> TaskWrenchCluster:
        """The same disturbances with torques taken about another point (m, same frame)."""
        new = np.asarray(reference_point, dtype=float)
        w = shift_reference(self._wrenches, self._metadata.reference_point, new)
        meta = self._metadata.copy(reference_point=tuple(new))
        meta.history.append({"step": "shift_reference", "to": list(meta.reference_point)})
        return self._replace(wrenches=w, metadata=meta)

    def transformed(
        self,
        rotation: Any,
        translation: Sequence[float] = (0.0, 0.0, 0.0),
        frame: str = "transformed",
    ) -> TaskWrenchCluster:
        """The cluster expressed in another frame B.

        Parameters
        ----------
        rotation : (3, 3) float
            R_BA: the current frame A's axes in B (a proper rotation).
        translation : (3,) float, m
            A's origin in B.
        frame : str
            Name of B.

        The reference point moves with the frame (it is the same physical point, now in B's
        coordinates), so the torques stay about it.
        """
        R = np.asarray(rotation, dtype=float)
        p = np.asarray(translation, dtype=float)
        c_a = self.reference_point
        # Express about A's origin, carry to B, then back to the same physical point.
        about_origin = shift_reference(self._wrenches, c_a, np.zeros(3))
        w_b = transform_wrenches(about_origin, R, p)
        c_b = check_rotation(R) @ c_a + p
        w_b = shift_reference(w_b, np.zeros(3), c_b)
        meta = self._metadata.copy(frame=frame, reference_point=tuple(c_b))
        meta.history.append(
            {"step": "transform", "rotation": R.tolist(), "translation": p.tolist(), "frame": frame}
        )
        return self._replace(wrenches=w_b, metadata=meta)

    def _replace(self, **changes: Any) -> TaskWrenchCluster:
        args = {
            "wrenches": self._wrenches,
            "timestamps": self._timestamps,
            "weights": self._weights,
            "labels": self._labels,
            "metadata": self._metadata,
        }
        args.update(changes)
        return TaskWrenchCluster(**args)

    # ------------------------------------------------------------------ numbers
    def select_k(self, f_max: float) -> float:
        """k0 = min(max_i ||f_i||, f_max), N (eq. 10)."""
        return float(_core.select_k(self.disturbances, f_max))

    def summary(self, f_max: float | None = None) -> dict[str, Any]:
        """Counts, ranges and moments (weighted when the cluster has weights).

        Returns
        -------
        dict
            ``n``, ``n_effective`` (Kish), ``duration`` (s or None), metadata highlights,
            ``components``: one record per component (unit, mean, std, min, max),
            ``max_force`` (N), ``max_torque`` (N*m), per-demonstration counts, and ``k0``
            (eq. 10) when ``f_max`` is given.
        """
        w = self._weights if self._weights is not None else np.ones(len(self))
        p = w / w.sum()
        mean = p @ self._wrenches
        std = np.sqrt(p @ (self._wrenches - mean) ** 2)
        rows = []
        for j, name in enumerate(COMPONENTS):
            rows.append(
                {
                    "component": name,
                    "unit": COMPONENT_UNITS[name],
                    "mean": float(mean[j]),
                    "std": float(std[j]),
                    "min": float(self._wrenches[:, j].min()),
                    "max": float(self._wrenches[:, j].max()),
                }
            )
        m = self._metadata
        out: dict[str, Any] = {
            "n": len(self),
            "n_effective": float(w.sum() ** 2 / (w**2).sum()),
            "task": m.task,
            "object": m.object,
            "frame": m.frame,
            "reference_point": list(m.reference_point),
            "gravity": m.gravity,
            "sample_rate": m.sample_rate,
            "seed": m.seed,
            "duration": None
            if self._timestamps is None
            else float(self._timestamps[-1] - self._timestamps[0]),
            "components": rows,
            "max_force": float(np.linalg.norm(self.forces, axis=1).max()),
            "max_torque": float(np.linalg.norm(self.torques, axis=1).max()),
        }
        if self._labels is not None:
            counts = np.bincount(self._labels)
            names = m.demonstrations or [str(i) for i in range(counts.size)]
            out["demonstrations"] = {names[i]: int(c) for i, c in enumerate(counts) if c}
        if f_max is not None:
            out["f_max"] = float(f_max)
            out["k0"] = self.select_k(f_max)
        return out

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_contact_forces(
        cls,
        points: Any,
        forces: Any,
        reference_point: Sequence[float] = (0.0, 0.0, 0.0),
        **kwargs: Any,
    ) -> TaskWrenchCluster:
        """A TWC from contact forces the environment applies to the object (eq. 7, w_c).

        Parameters
        ----------
        points : (N, 3) float, m
            Points of application, object frame.
        forces : (N, 3) float, N
            Forces on the object at those points.
        reference_point : (3,) float, m
            Torques are (p - c) x f about this point (the COM).
        **kwargs
            Passed to the constructor (timestamps, weights, metadata fields).
        """
        w = wrench_from_contact_forces(points, forces, reference_point)
        return cls(w, reference_point=tuple(np.asarray(reference_point, float)), **kwargs)

    # ------------------------------------------------------------------ files
    def save(self, path: str | Path) -> Path:
        """Write to ``.csv`` (plus the JSON sidecar) or ``.npz``, chosen by the suffix.

        The write is atomic and the sidecar records the CSV's digest (see
        :mod:`taskwrench.twc.files`). An existing file is replaced.
        """
        return files.save_twc(self, path)

    def to_csv(self, path: str | Path) -> Path:
        """Write ``path`` (CSV, SI units) and its sidecar ``path.json``; returns ``path``."""
        if Path(path).suffix.lower() != ".csv":
            raise ValueError(f"path: expected a .csv file name, got {Path(path).name!r}")
        return files.save_twc(self, path)

    def to_npz(self, path: str | Path) -> Path:
        """Write ``path`` (NPZ; metadata inside as JSON); returns ``path``."""
        if Path(path).suffix.lower() != ".npz":
            raise ValueError(f"path: expected a .npz file name, got {Path(path).name!r}")
        return files.save_twc(self, path)

    @classmethod
    def load(cls, path: str | Path, **kwargs: Any) -> TaskWrenchCluster:
        """Read a ``.csv`` or ``.npz`` cluster file (see :func:`load_twc`)."""
        return load_twc(path, **kwargs)

    @classmethod
    def from_csv(
        cls,
        path: str | Path,
        force_unit: str | None = None,
        torque_unit: str | None = None,
        **meta: Any,
    ) -> TaskWrenchCluster:
        """Read a CSV cluster (and its sidecar, when present).

        Parameters
        ----------
        path : path
            Header ``fx,fy,fz,tx,ty,tz`` and optional ``t``, ``weight``, ``label``.
        force_unit, torque_unit : str, optional
            Units of the file's values (default: the sidecar's, else N and N*m); converted to SI.
        **meta
            Metadata fields that override the sidecar's.

        Raises
        ------
        ValueError
            Missing file, empty file, missing column, non-numeric cell, NaN (with the line),
            unknown units, a malformed sidecar or one that does not match the data.
        """
        p = Path(path)
        wrenches, cols, doc, side = files.read_twc_csv_si(p, force_unit, torque_unit)
        names = ("t", "weight", "label")
        return _from_file(
            cls, p, wrenches, cols, names, doc or None, f"metadata sidecar {side}", meta
        )

    @classmethod
    def from_npz(cls, path: str | Path, **meta: Any) -> TaskWrenchCluster:
        """Read an NPZ cluster written by :meth:`to_npz`."""
        p = Path(path)
        arrays, doc = files.read_twc_npz(p)
        names = ("timestamps", "weights", "labels")
        return _from_file(cls, p, arrays["wrenches"], arrays, names, doc, f"metadata in {p}", meta)


def concatenate(
    clusters: Iterable[TaskWrenchCluster],
    labels: Sequence[str] | None = None,
    **meta: Any,
) -> TaskWrenchCluster:
    """Join several demonstrations into one cluster, labelling each sample by its demonstration.

    Parameters
    ----------
    clusters : iterable of TaskWrenchCluster
        Must share frame and reference point (the torques must mean the same thing).
    labels : sequence of str, optional
        One name per cluster (default: each cluster's task, or "demo<i>").
    **meta
        Metadata overrides for the result (task, object...).

    Returns
    -------
    TaskWrenchCluster
        ``labels[i]`` indexes ``metadata.demonstrations``. Weights are kept when any input has
        them (others count 1 per sample); timestamps only when every input has them.
    """
    items = list(clusters)
    if not items:
        raise ValueError("clusters: expected at least one TaskWrenchCluster, got none")
    for i, c in enumerate(items):
        if not isinstance(c, TaskWrenchCluster):
            raise ValueError(f"clusters[{i}]: expected a TaskWrenchCluster, got {type(c).__name__}")
    if labels is None:
        labels = [c._metadata.task or f"demo{i}" for i, c in enumerate(items)]
    labels = [str(x) for x in labels]
    if len(labels) != len(items):
        raise ValueError(
            f"labels: expected {len(items)} names (one per cluster), got {len(labels)}"
        )
    first = items[0]._metadata
    for i, c in enumerate(items[1:], start=1):
        m = c._metadata
        if m.frame != first.frame or not same_point(m.reference_point, first.reference_point):
            raise ValueError(
                f"clusters[{i}]: expected frame {first.frame!r} and reference point "
                f"{list(first.reference_point)} like clusters[0], got {m.frame!r} and "
                f"{list(m.reference_point)}; use .shifted() / .transformed() first"
            )
    wrenches = np.concatenate([c.wrenches for c in items])
    sample_labels = np.concatenate([np.full(len(c), i) for i, c in enumerate(items)])
    weights = None
    if any(c.weights is not None for c in items):
        weights = np.concatenate(
            [c.weights if c.weights is not None else np.ones(len(c)) for c in items]
        )
    timestamps = None
    if all(c.timestamps is not None for c in items):
        # Each demonstration's clock restarts; lay them end to end so time stays monotonic.
        parts, offset = [], 0.0
        for c in items:
            t = c.timestamps - c.timestamps[0] + offset
            parts.append(t)
            offset = t[-1] + (1.0 / c._metadata.sample_rate if c._metadata.sample_rate else 0.0)
        timestamps = np.concatenate(parts)
    gravity = {c._metadata.gravity for c in items}
    rates = {c._metadata.sample_rate for c in items}
    metadata = first.copy(
        demonstrations=labels,
        gravity=gravity.pop() if len(gravity) == 1 else "unknown",
        sample_rate=rates.pop() if len(rates) == 1 else None,
        source="concatenation of " + ", ".join(labels),
        seed=None,
        history=[
            {
                "step": "concatenate",
                "parts": [
                    {"label": lab, "n": len(c), "source": c._metadata.source}
                    for lab, c in zip(labels, items)
                ],
            }
        ],
    )
    return TaskWrenchCluster(
        wrenches,
        timestamps=timestamps,
        weights=weights,
        labels=sample_labels,
        metadata=metadata.copy(**meta),
    )


def _component_index(name: str, arg: str) -> int:
    key = str(name).lower()
    if key not in COMPONENTS:
        raise ValueError(
            f"{arg}: expected a component name among {', '.join(COMPONENTS)}, got {name!r}"
        )
    return COMPONENTS.index(key)


def _from_file(
    cls: type,
    p: Path,
    wrenches: np.ndarray,
    columns: dict[str, np.ndarray],
    names: tuple[str, str, str],
    doc: dict[str, Any] | None,
    what: str,
    meta: dict[str, Any],
) -> TaskWrenchCluster:
    """The cluster of one file's arrays; ``names`` are the keys of the timestamps, weights and
    labels in ``columns``; without a metadata document the file is recorded as the source."""
    metadata = (
        TWCMetadata.from_dict(doc, what=what) if doc is not None else TWCMetadata(source=str(p))
    )
    timestamps, weights, labels = (columns.get(n) for n in names)
    try:
        return cls(
            wrenches,
            timestamps=timestamps,
            weights=weights,
            labels=labels,
            metadata=metadata,
            **meta,
        )
    except ValueError as error:
        raise ValueError(f"{files.WHAT}: {p}: {error}") from None


def load_twc(path: str | Path, **kwargs: Any) -> TaskWrenchCluster:
    """Read a task wrench cluster from ``.csv`` (or ``.txt``) with its sidecar, or ``.npz``.

    Parameters
    ----------
    path : path
    **kwargs
        ``force_unit``, ``torque_unit`` (CSV only: units of the file's values, default the
        sidecar's, else N and N*m) and metadata fields that override the file's.

    Returns
    -------
    TaskWrenchCluster

    Raises
    ------
    ValueError
        Naming the file and the line or field: missing or empty file, missing column, a
        non-numeric or non-finite cell, undecodable text, a sidecar that is not a JSON object
        or does not match its data, unknown units.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix == ".npz":
        return TaskWrenchCluster.from_npz(p, **kwargs)
    if suffix in (".csv", ".txt"):
        return TaskWrenchCluster.from_csv(p, **kwargs)
    raise ValueError(f"path: expected a .csv or .npz task wrench cluster, got {p.name!r}")
