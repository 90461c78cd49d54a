"""Running one unit (on a Dask worker) and writing its files (on the client).

A worker plans the unit, validates it if asked, and returns the documents; the client writes them
under ``DIR/units/UNIT_ID/``: ``plan.json``, ``validation.json`` and, last, ``unit.json``, the
record that marks the unit finished. Every file is written to a temporary file in the same folder
and renamed into place, so a unit folder never holds a half-written file, and only the client
touches the output folder (workers need to read the inputs, not to share the output).
"""

from __future__ import annotations

import json
import math
import os
import platform
import time
from pathlib import Path
from typing import Any

from taskwrench import TaskwrenchError, __version__, load_twc
from taskwrench.io import atomic_write
from taskwrench.planning import PlanRequest, load_hand, load_object, plan
from taskwrench.sweep.spec import file_digest

__all__ = [
    "RECORD_FORMAT",
    "execute_unit",
    "failed_record",
    "input_layout",
    "read_record",
    "write_unit",
]

RECORD_FORMAT = "taskwrench.sweep.record/1"
# Errors that say the unit's inputs are bad: retrying cannot help, so they are recorded at once.
# Anything else propagates to Dask, which retries the unit on another worker first.
INPUT_ERRORS = (ValueError, TaskwrenchError, FileNotFoundError)


def _check_inputs(unit: Any) -> None:
    """The worker sees the files the unit's id was computed from (same contents)."""
    for role, path in unit.paths.items():
        if not os.path.isfile(path):
            raise FileNotFoundError(
                f"{role} file {path}: not found on worker {platform.node()} (inputs must be at "
                "the same paths on every worker, or pass --upload-inputs)"
            )
        if file_digest(path) != unit.files[role]:
            raise ValueError(
                f"{role} file {path}: its contents changed since the sweep started "
                "(rerun the sweep: the unit gets a new id)"
            )


def input_layout(unit: Any) -> dict[str, str]:
    """Where each input of ``unit`` goes below a worker's own folder, by role.

    Files keep their places relative to one another (a URDF finds its meshes, an MJCF file its
    includes, a cluster its sidecar), below a folder named by their digests.
    """
    paths = {role: Path(p) for role, p in unit.paths.items()}
    root = Path(os.path.commonpath([str(p.parent) for p in paths.values()]))
    return {role: p.relative_to(root).as_posix() for role, p in paths.items()}


def _materialise(unit: Any, inputs: dict[str, bytes]) -> Any:
    """``unit`` with its inputs written below this worker's temporary folder (content-addressed:
    two units with the same files share them) and its paths pointing there."""
    import dataclasses
    import hashlib
    import tempfile

    layout = input_layout(unit)
    tag = hashlib.sha256(
        json.dumps(sorted((layout[r], unit.files[r]) for r in layout)).encode()
    ).hexdigest()[:16]
    root = Path(tempfile.gettempdir()) / f"taskwrench-inputs-{os.getuid()}" / tag
    moved = {}
    for role, rel in layout.items():
        target = root / rel
        if not target.is_file() or file_digest(target) != unit.files[role]:
            target.parent.mkdir(parents=True, exist_ok=True)
            atomic_write(target, inputs[unit.files[role]])
        moved[role] = str(target)
    changes = {"paths": moved, "object": moved["object"], "task": moved["task"]}
    changes["regions"] = moved.get("regions")
    if unit.hand == unit.paths.get("hand"):
        changes["hand"] = moved["hand"]
    if unit.hand_sidecar is not None:
        changes["hand_sidecar"] = moved.get("hand_sidecar", unit.hand_sidecar)
    return dataclasses.replace(unit, **changes)


def _finite(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def _summary(result: Any) -> dict[str, Any]:
    """The numbers of one plan that go into the results table."""
    doc: dict[str, Any] = {
        "candidates": int(result.candidates),
        "evaluated": int(result.evaluated),
        "valid": int(result.valid),
        "screened": int(result.screened),
        "grasps": len(result.grasps),
        "k": float(result.k),
        "rho": float(result.rho),
        "n_disturbances": int(result.n_disturbances),
        "plan_seconds": float(result.wall_seconds),
    }
    if result.grasps:
        g = result.best
        doc.update(
            best_candidate=int(g.candidate_index),
            q=float(g.q),
            epsilon=float(g.epsilon),
            volume=float(g.volume),
            k_m=_finite(g.k_m),
            force_closure=bool(g.force_closure),
            n_contacts=int(g.n_contacts),
            contact_links=",".join(sorted(set(g.contact_link_names))),
        )
    return doc


def _validate(unit: Any, hand: Any, obj: Any, grasps: list, held: Any) -> dict[str, Any]:
    from taskwrench.validation import validate

    options = unit.validate
    sequence = held
    if options["max_samples"] is not None and len(held) > options["max_samples"]:
        sequence = held.subset(slice(0, options["max_samples"]))
    outcome = validate(
        hand,
        obj,
        grasps[: options["top"]],
        sequence,
        trials=options["trials"],
        seed=options["seed"],
        friction=unit.friction,
        threads=unit.plan.get("threads", 1),
        progress=False,
    )
    return outcome.to_dict()


def execute_unit(unit: Any, inputs: dict[str, bytes] | None = None) -> dict[str, Any]:
    """Plan one unit (and validate it if the spec asks); runs on a Dask worker.

    Parameters
    ----------
    unit : taskwrench.sweep.spec.Unit
    inputs : dict, optional
        The contents of the unit's input files by SHA-256 (``--upload-inputs``): written below
        the worker's temporary folder, keeping their relative places, and used from there.

    Returns
    -------
    dict
        ``record`` (what ``unit.json`` holds: status ``"done"`` or ``"failed"`` with the error,
        the parameters, the summary numbers, wall seconds), ``plan`` (the ``taskwrench.plan/1``
        document) and ``validation`` (the ``taskwrench.validation/1`` document or None).

    Raises
    ------
    Exception
        Anything but an input error (``ValueError``, ``TaskwrenchError``,
        ``FileNotFoundError``, which are recorded as a failed unit), so Dask can retry it.
    """
    start = time.perf_counter()
    record: dict[str, Any] = {
        "format": RECORD_FORMAT,
        "unit": unit.to_dict(),
        "parameters": unit.parameters(),
        "taskwrench": __version__,
        "host": platform.node(),
    }
    plan_doc = validation_doc = None
    try:
        if inputs is not None:
            unit = _materialise(unit, inputs)
        _check_inputs(unit)
        obj = load_object(unit.object, regions=unit.regions)
        hand = load_hand(unit.hand, sidecar=unit.hand_sidecar, body=unit.hand_body)
        task = load_twc(unit.task)
        if unit.shift_to_com:
            task = task.shifted(obj.center)
        held = None
        if unit.validate is not None and unit.validate["hold_out"]:
            if task.labels is None or len(set(task.labels.tolist())) < 2:
                raise ValueError(
                    f"validate.hold_out: task {unit.task} has no two labelled demonstrations to "
                    "hold one out (set hold_out = false to validate on the planning samples)"
                )
            last = max(task.labels.tolist())
            held = task.demonstration(last)
            task = task.subset(task.labels != last)
        elif unit.validate is not None:
            held = task
        request = PlanRequest(
            **{"threads": 1, **unit.plan},
            objective=unit.objective,
            seed=unit.seed,
            friction=unit.friction,
            f_max=unit.f_max,
            progress=False,
        )
        result = plan(hand, obj, task, request)
        plan_doc = result.to_dict()
        record["summary"] = _summary(result)
        if unit.validate is not None and result.grasps:
            validation_doc = _validate(unit, hand, obj, result.grasps, held)
            rates = validation_doc["success_rates"]
            record["summary"]["success_rate"] = float(rates[0])
            record["summary"]["validated_grasps"] = len(rates)
            record["summary"]["trials"] = int(validation_doc["trials"])
        record["status"] = "done"
        record["error"] = None
    except INPUT_ERRORS as error:
        record["status"] = "failed"
        record["error"] = f"{type(error).__name__}: {error}"
        record["summary"] = {}
        plan_doc = validation_doc = None
    record["wall_seconds"] = time.perf_counter() - start
    return {"record": record, "plan": plan_doc, "validation": validation_doc}


def failed_record(unit: Any, error: BaseException | str) -> dict[str, Any]:
    """The record of a unit whose task Dask gave up on (a worker died too often, or it raised)."""
    message = error if isinstance(error, str) else f"{type(error).__name__}: {error}"
    return {
        "format": RECORD_FORMAT,
        "unit": unit.to_dict(),
        "parameters": unit.parameters(),
        "taskwrench": __version__,
        "host": None,
        "status": "failed",
        "error": message,
        "summary": {},
        "wall_seconds": None,
    }


def _dump(doc: Any) -> str:
    return json.dumps(doc, indent=1, allow_nan=False) + "\n"


def write_unit(units_dir: Path, outcome: dict[str, Any]) -> Path:
    """Write a unit's files (plan, validation, then the record); returns its folder.

    A finished unit's older files are replaced; a failed unit leaves no plan behind.
    """
    record = outcome["record"]
    folder = units_dir / record["parameters"]["unit_id"]
    folder.mkdir(parents=True, exist_ok=True)
    for name in ("plan", "validation"):
        path = folder / f"{name}.json"
        if outcome.get(name) is not None:
            atomic_write(path, _dump(outcome[name]))
        elif path.exists():
            path.unlink()
    atomic_write(folder / "unit.json", _dump(record))
    return folder


def read_record(folder: Path) -> dict[str, Any] | None:
    """The record of a unit folder, or None if it has none (or an unreadable one)."""
    path = folder / "unit.json"
    try:
        doc = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(doc, dict) or doc.get("format") != RECORD_FORMAT:
        return None
    if doc.get("status") == "done" and not (folder / "plan.json").is_file():
        return None
    return doc
