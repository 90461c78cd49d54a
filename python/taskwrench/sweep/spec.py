"""Sweep specs: a TOML file (or the dict it parses to) expanded into units with stable ids.

A spec names the axes of the cross product (``hands``, ``objectives``, ``seeds``, optionally
``frictions`` and ``fingertip_forces``), a ``[plan]`` table of :class:`PlanRequest` fields shared by
every unit, ``[[pairs]]`` of an object mesh and a task wrench cluster, and optionally a
``[validate]`` table for simulated execution of each unit's top grasps::

    name = "pencil study"
    hands = ["barrett", { file = "bh280.urdf", sidecar = "bh280.hand.json" },
             { file = "right_hand.xml", sidecar = "allegro.hand.json", body = "palm" }]
    objectives = ["coverage", "epsilon"]
    seeds = [0, 1]
    frictions = [0.5, 1.0]          # optional: PlanRequest.friction
    fingertip_forces = [20.0]       # optional, N: PlanRequest.f_max (eq. 10)

    [plan]
    site_spacing = 0.02
    max_candidates = 300
    top = 5

    [validate]                      # optional
    trials = 3
    top = 1

    [[pairs]]
    object = "objects/pencil.ply"   # relative to the spec file
    task = "tasks/pencil_writing.csv"
    shift_to_com = true

An entry of ``hands`` is a bundled name, a ``.urdf`` or MJCF ``.xml`` path (its sidecar the
``<stem>.hand.json`` beside it), or a table ``{ file, sidecar, body }`` (``body``: MJCF only, the
body the hand hangs from).

A unit's id is a hash of everything its result depends on: its parameters and the contents of its
input files (mesh, thumb regions, TWC and its sidecar, and every file the hand loads: URDF or
MJCF, sidecar, meshes, included MJCF files; see :mod:`taskwrench.sweep.hands`), not where the
files are. Editing a spec or an input therefore gives new ids, and moving the project keeps them.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from taskwrench import __version__, _core
from taskwrench._extras import import_extra
from taskwrench.planning import BUNDLED_HANDS, OBJECTIVES, PlanRequest
from taskwrench.planning.request import NATIVE_FIELDS
from taskwrench.sweep.hands import hand_files

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11: the same parser, from PyPI (the `sweep` extra)
    tomllib = import_extra("tomli", "sweep", "reading a sweep spec on Python 3.10")

__all__ = ["UNIT_FORMAT", "SweepSpec", "Unit", "load_spec", "plan_request_fields"]

UNIT_FORMAT = "taskwrench.sweep.unit/1"

# Keys of the top level, of a [[pairs]] entry and of [validate]; anything else is refused.
TOP_KEYS = (
    "name",
    "hands",
    "objectives",
    "seeds",
    "frictions",
    "fingertip_forces",
    "plan",
    "pairs",
    "validate",
)
PAIR_KEYS = ("object", "task", "regions", "hand_sidecar", "shift_to_com", "name")
HAND_KEYS = ("file", "sidecar", "body")
HAND_SUFFIXES = (".urdf", ".xml")
VALIDATE_KEYS = ("simulator", "trials", "top", "seed", "max_samples", "hold_out")
SIMULATORS = ("bullet",)
# PlanRequest fields the sweep's own axes set, and those that only change how a unit runs.
AXIS_FIELDS = {
    "objective": "objectives",
    "seed": "seeds",
    "friction": "frictions",
    "f_max": "fingertip_forces",
}
RUN_FIELDS = ("threads", "progress")


def plan_request_fields() -> tuple[str, ...]:
    """Names of the fields :class:`PlanRequest` accepts as keyword arguments.

    The native request's fields plus the Python-only ``progress``: one list, defined by
    :mod:`taskwrench.planning.request`.
    """
    return (*NATIVE_FIELDS, "progress")


def file_digest(path: str | Path) -> str:
    """SHA-256 of a file's contents (hex), read in 1 MiB blocks; a unit id hashes these."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


@dataclass(frozen=True)
class Unit:
    """One combination of the sweep: a pair, a hand, an objective, a seed, a friction, a force.

    Attributes
    ----------
    uid : str
        16 hex digits of the SHA-256 of :attr:`identity`.
    index : int
        Position in the spec's cross product (pairs, hands, objectives, seeds, frictions,
        fingertip forces, the last varying fastest).
    pair : int
        Index of the ``[[pairs]]`` entry.
    pair_name : str
        The pair's ``name``, default ``<object stem>/<task stem>``.
    object, task : str
        The mesh and TWC paths (absolute).
    regions, hand_sidecar : str or None
        The thumb-region sidecar (the default one beside the mesh if it exists) and the hand
        sidecar, absolute paths.
    shift_to_com : bool
        Move the TWC's torques to the object's centre of mass before planning.
    hand : str
        A bundled hand name or a URDF or MJCF path (absolute).
    objective : str
    seed : int
    friction : float
    f_max : float, N
    plan : dict
        The ``[plan]`` fields, passed to :class:`PlanRequest` as keyword arguments.
    validate : dict or None
        The ``[validate]`` table with its defaults filled in, or None.
    files : dict
        SHA-256 of every input file, by role (``object``, ``regions``, ``task``,
        ``task_sidecar``, ``hand``, ``hand_sidecar``, and ``hand_file:NAME`` for each mesh or
        included file, NAME relative to the hand file's folder).
    hand_body : str or None
        MJCF only: the body the hand hangs from (None: the sidecar's, else the reader's).
    paths : dict
        The absolute path of each role of ``files`` (where the worker re-hashes it).
    """

    uid: str
    index: int
    pair: int
    pair_name: str
    object: str
    task: str
    regions: str | None
    hand_sidecar: str | None
    shift_to_com: bool
    hand: str
    objective: str
    seed: int
    friction: float
    f_max: float
    plan: dict[str, Any]
    validate: dict[str, Any] | None
    files: dict[str, str] = field(default_factory=dict)
    hand_body: str | None = None
    paths: dict[str, str] = field(default_factory=dict)

    @property
    def hand_label(self) -> str:
        """The bundled hand name, or the hand file's stem."""
        return self.hand if self.hand in BUNDLED_HANDS else Path(self.hand).stem

    def identity(self) -> dict[str, Any]:
        """What the unit's result depends on (file names and contents, not their folders)."""
        return _identity(
            {
                "object": Path(self.object).name,
                "task": Path(self.task).name,
                "regions": None if self.regions is None else Path(self.regions).name,
                "hand_sidecar": None if self.hand_sidecar is None else Path(self.hand_sidecar).name,
                "shift_to_com": self.shift_to_com,
                "hand": self.hand_label,
                "hand_body": self.hand_body,
                "objective": self.objective,
                "seed": self.seed,
                "friction": self.friction,
                "f_max": self.f_max,
                "plan": {k: v for k, v in self.plan.items() if k not in RUN_FIELDS},
                "validate": self.validate,
                "files": self.files,
            }
        )

    def parameters(self) -> dict[str, Any]:
        """The unit's parameters as they appear in the results (one row's first columns)."""
        return {
            "unit_id": self.uid,
            "index": self.index,
            "pair": self.pair,
            "pair_name": self.pair_name,
            "object": Path(self.object).name,
            "task": Path(self.task).name,
            "hand": self.hand_label,
            "objective": self.objective,
            "seed": self.seed,
            "friction": self.friction,
            "f_max": self.f_max,
        }

    def to_dict(self) -> dict[str, Any]:
        """The unit's fields as a JSON-ready dict (``dataclasses.asdict``)."""
        return dataclasses.asdict(self)


def _identity(doc: dict[str, Any]) -> dict[str, Any]:
    return {"format": UNIT_FORMAT, "taskwrench": __version__, **doc}


def _canonical(doc: Any) -> str:
    return json.dumps(doc, sort_keys=True, separators=(",", ":"), allow_nan=False)


@dataclass(frozen=True)
class SweepSpec:
    """A parsed spec and its units.

    Attributes
    ----------
    name : str
    source : str
        The spec file, or ``"<dict>"``.
    units : list of Unit
        The cross product, in spec order.
    sweep_id : str
        16 hex digits identifying the set of unit ids (the same spec and inputs, the same id).
    document : dict
        The spec as parsed.
    """

    name: str
    source: str
    units: list[Unit]
    sweep_id: str
    document: dict[str, Any]


class _Where:
    """Builds error messages that name the spec and the key."""

    def __init__(self, source: str):
        self.source = source

    def error(self, key: str, message: str) -> ValueError:
        return ValueError(f"{self.source}: {key}: {message}")


def _check_keys(where: _Where, table: Any, allowed: tuple[str, ...], prefix: str) -> None:
    if not isinstance(table, Mapping):
        raise where.error(prefix.rstrip("."), f"expected a table, got {type(table).__name__}")
    for key in table:
        if key not in allowed:
            raise where.error(
                f"{prefix}{key}", f"unknown key (expected one of: {', '.join(allowed)})"
            )


def _list(where: _Where, doc: Mapping, key: str, kind: str, default: list | None = None) -> list:
    if key not in doc:
        if default is None:
            raise where.error(key, f"missing: expected a list of {kind}")
        return default
    value = doc[key]
    if not isinstance(value, list):
        raise where.error(key, f"expected a list of {kind}, got {value!r}")
    if not value:
        raise where.error(key, f"expected at least one of {kind}, got an empty list (no units)")
    return value


def _number(where: _Where, key: str, value: Any, positive: bool = True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise where.error(key, f"expected a finite number, got {value!r}")
    if positive and value <= 0:
        raise where.error(key, f"expected a number > 0, got {value!r}")
    return float(value)


def _integer(where: _Where, key: str, value: Any, minimum: int = 0) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise where.error(key, f"expected an integer >= {minimum}, got {value!r}")
    return int(value)


def _is_file(path: Path) -> bool:
    """Whether ``path`` is a file; a name the system refuses (too long, ...) is none."""
    try:
        return path.is_file()
    except OSError:
        return False


def _file(where: _Where, key: str, value: Any, base: Path) -> Path:
    if not isinstance(value, str) or not value:
        raise where.error(key, f"expected a file path, got {value!r}")
    try:
        path = Path(value).expanduser()
        if not path.is_absolute():
            path = base / path
        path = path.resolve()
    except (OSError, RuntimeError) as error:  # RuntimeError: "~nobody/x", an unknown user
        raise where.error(key, f"expected a file path, got {value[:200]!r}: {error}") from None
    if not _is_file(path):
        raise where.error(key, f"no such file: {str(path)[:300]}")
    return path


@dataclass(frozen=True)
class _HandEntry:
    hand: str  # a bundled name or an absolute path
    file: Path
    sidecar: Path | None
    body: str | None


def _hand(where: _Where, key: str, value: Any, base: Path) -> _HandEntry:
    """A ``hands`` entry: a bundled name, a URDF or MJCF path, or a table {file, sidecar, body}."""
    from taskwrench.assets import asset_path

    expected = (
        f"a bundled hand ({', '.join(BUNDLED_HANDS)}), a .urdf or MJCF .xml file, or a table "
        "{ file, sidecar, body }"
    )
    if isinstance(value, Mapping):
        _check_keys(where, value, HAND_KEYS, f"{key}.")
        if "file" not in value:
            raise where.error(f"{key}.file", "missing: expected the hand's .urdf or .xml file")
        entry = _hand(where, f"{key}.file", value["file"], base)
        if entry.hand in BUNDLED_HANDS:
            raise where.error(f"{key}.file", "expected a hand file; a bundled name needs no table")
        sidecar = (
            _file(where, f"{key}.sidecar", value["sidecar"], base) if "sidecar" in value else None
        )
        body = value.get("body")
        if body is not None:
            if not isinstance(body, str) or not body:
                raise where.error(f"{key}.body", f"expected a body name, got {body!r}")
            if entry.file.suffix.lower() != ".xml":
                raise where.error(f"{key}.body", "only MJCF (.xml) hands have bodies to choose")
        return dataclasses.replace(entry, sidecar=sidecar, body=body)
    if not isinstance(value, str) or not value:
        raise where.error(key, f"expected {expected}, got {value!r}")
    if value.lower() in BUNDLED_HANDS:
        urdf = asset_path("hands", BUNDLED_HANDS[value.lower()])
        return _HandEntry(value.lower(), urdf, None, None)
    if not value.lower().endswith(HAND_SUFFIXES):
        raise where.error(key, f"expected {expected}, got {value!r}")
    path = _file(where, key, value, base)
    return _HandEntry(str(path), path, None, None)


def _hand_digests(
    where: _Where, key: str, entry: _HandEntry, sidecar: Path | None, digest: Any
) -> tuple[dict[str, str], dict[str, str]]:
    """Digests and paths of every file the hand loads, by role."""
    side = sidecar or entry.sidecar
    try:
        found = hand_files(entry.file, side)
    except ValueError as error:
        raise where.error(key, str(error)) from None
    default_side = entry.file.with_name(entry.file.stem + ".hand.json").resolve()
    files, paths = {}, {}
    for path in found:
        if path == entry.file.resolve():
            role = "hand"
        elif path == (side.resolve() if side is not None else default_side):
            role = "hand_sidecar"
        else:
            try:
                name = path.relative_to(entry.file.resolve().parent).as_posix()
            except ValueError:
                name = path.name
            role = f"hand_file:{name}"
        files[role] = digest(path)
        paths[role] = str(path)
    return files, paths


def _plan_table(where: _Where, doc: Mapping) -> dict[str, Any]:
    table = doc.get("plan", {})
    if not isinstance(table, Mapping):
        raise where.error("plan", f"expected a table, got {type(table).__name__}")
    allowed = plan_request_fields()
    plan: dict[str, Any] = {}
    for key, value in table.items():
        if key in AXIS_FIELDS:
            raise where.error(
                f"plan.{key}", f"set by the sweep's {AXIS_FIELDS[key]!r} list, not in [plan]"
            )
        if key == "progress":
            raise where.error("plan.progress", "units never show progress bars (the sweep does)")
        if key not in allowed:
            fields = [f for f in allowed if f not in AXIS_FIELDS and f != "progress"]
            raise where.error(
                f"plan.{key}", f"unknown PlanRequest field (expected one of: {', '.join(fields)})"
            )
        plan[key] = value
    return plan


def _validate_table(where: _Where, doc: Mapping) -> dict[str, Any] | None:
    if "validate" not in doc:
        return None
    table = doc["validate"]
    _check_keys(where, table, VALIDATE_KEYS, "validate.")
    simulator = table.get("simulator", "bullet")
    if simulator not in SIMULATORS:
        raise where.error(
            "validate.simulator", f"expected one of {', '.join(SIMULATORS)}, got {simulator!r}"
        )
    hold_out = table.get("hold_out", True)
    if not isinstance(hold_out, bool):
        raise where.error("validate.hold_out", f"expected true or false, got {hold_out!r}")
    out = {
        "simulator": simulator,
        "trials": _integer(
            where, "validate.trials", table.get("trials", _core.TrialRequest().trials), minimum=1
        ),
        "top": _integer(where, "validate.top", table.get("top", 1), minimum=1),
        "seed": _integer(where, "validate.seed", table.get("seed", 0)),
        "max_samples": None,
        "hold_out": hold_out,
    }
    if table.get("max_samples") is not None:
        out["max_samples"] = _integer(where, "validate.max_samples", table["max_samples"], 1)
    return out


def _parse(doc: Mapping, source: str, base: Path) -> SweepSpec:
    where = _Where(source)
    _check_keys(where, doc, TOP_KEYS, "")
    name = doc.get("name", Path(source).stem if source != "<dict>" else "sweep")
    if not isinstance(name, str):
        raise where.error("name", f"expected a string, got {name!r}")
    defaults = PlanRequest()

    hands = [
        _hand(where, f"hands[{i}]", h, base)
        for i, h in enumerate(_list(where, doc, "hands", "hands"))
    ]
    cache: dict[Path, str] = {}

    def digest(path: Path) -> str:
        if path not in cache:
            cache[path] = file_digest(path)
        return cache[path]

    objectives = _list(where, doc, "objectives", "objectives")
    for i, o in enumerate(objectives):
        if o not in OBJECTIVES:
            raise where.error(
                f"objectives[{i}]", f"expected one of {', '.join(OBJECTIVES)}, got {o!r}"
            )
    seeds = [
        _integer(where, f"seeds[{i}]", s) for i, s in enumerate(_list(where, doc, "seeds", "seeds"))
    ]
    frictions = [
        _number(where, f"frictions[{i}]", v)
        for i, v in enumerate(_list(where, doc, "frictions", "frictions", [defaults.friction]))
    ]
    forces = [
        _number(where, f"fingertip_forces[{i}]", v)
        for i, v in enumerate(_list(where, doc, "fingertip_forces", "forces (N)", [defaults.f_max]))
    ]
    plan = _plan_table(where, doc)
    # The planner checks every field; one request per spec reports a bad value early, naming it.
    try:
        PlanRequest(**plan, progress=False)
    except (ValueError, TypeError) as error:
        raise where.error("plan", str(error)) from None
    validate = _validate_table(where, doc)

    raw_pairs = _list(where, doc, "pairs", "[[pairs]] tables (object, task)")
    pairs = []
    for i, p in enumerate(raw_pairs):
        key = f"pairs[{i}]"
        _check_keys(where, p, PAIR_KEYS, f"{key}.")
        for required in ("object", "task"):
            if required not in p:
                raise where.error(f"{key}.{required}", "missing: expected a file path")
        obj = _file(where, f"{key}.object", p["object"], base)
        task = _file(where, f"{key}.task", p["task"], base)
        if "regions" in p:
            regions: Path | None = _file(where, f"{key}.regions", p["regions"], base)
        else:
            beside = obj.with_name(obj.stem + ".regions.json")
            regions = beside if _is_file(beside) else None
        sidecar = (
            _file(where, f"{key}.hand_sidecar", p["hand_sidecar"], base)
            if "hand_sidecar" in p
            else None
        )
        shift = p.get("shift_to_com", False)
        if not isinstance(shift, bool):
            raise where.error(f"{key}.shift_to_com", f"expected true or false, got {shift!r}")
        pair_name = p.get("name", f"{obj.stem}/{task.stem}")
        if not isinstance(pair_name, str):
            raise where.error(f"{key}.name", f"expected a string, got {pair_name!r}")
        paths = {"object": obj, "task": task}
        task_sidecar = task.with_name(task.name + ".json")
        if _is_file(task_sidecar):
            paths["task_sidecar"] = task_sidecar
        if regions is not None:
            paths["regions"] = regions
        files = {role: digest(path) for role, path in paths.items()}
        paths = {role: str(path) for role, path in paths.items()}
        pairs.append((obj, task, regions, sidecar, shift, pair_name, files, paths))

    hand_inputs = {}
    for pi, pair in enumerate(pairs):
        for hi, entry in enumerate(hands):
            hand_inputs[pi, hi] = _hand_digests(where, f"hands[{hi}]", entry, pair[3], digest)
    units = []
    combos = itertools.product(
        enumerate(pairs), enumerate(hands), objectives, seeds, frictions, forces
    )
    for index, ((pi, pair), (hi, entry), objective, seed, mu, f_max) in enumerate(combos):
        obj, task, regions, sidecar, shift, pair_name, files, paths = pair
        hand_digests, hand_paths = hand_inputs[pi, hi]
        files = {**files, **hand_digests}
        paths = {**paths, **hand_paths}
        side = sidecar or entry.sidecar
        draft = Unit(
            uid="",
            index=index,
            pair=pi,
            pair_name=pair_name,
            object=str(obj),
            task=str(task),
            regions=None if regions is None else str(regions),
            hand_sidecar=None if side is None else str(side),
            shift_to_com=shift,
            hand=entry.hand,
            objective=objective,
            seed=seed,
            friction=mu,
            f_max=f_max,
            plan=plan,
            validate=validate,
            files=files,
            hand_body=entry.body,
            paths=paths,
        )
        try:
            identity = _canonical(draft.identity())
        except (TypeError, ValueError) as error:
            raise where.error("plan", f"expected numbers, strings and lists: {error}") from None
        uid = hashlib.sha256(identity.encode()).hexdigest()[:16]
        units.append(dataclasses.replace(draft, uid=uid))
    ids = sorted(u.uid for u in units)
    if len(set(ids)) != len(ids):
        dup = next(a for a, b in zip(ids, ids[1:]) if a == b)
        twins = [u.index for u in units if u.uid == dup]
        raise where.error(
            "pairs", f"units {twins} are the same combination twice (same inputs and parameters)"
        )
    sweep_id = hashlib.sha256(",".join(ids).encode()).hexdigest()[:16]
    return SweepSpec(name=name, source=source, units=units, sweep_id=sweep_id, document=dict(doc))


def load_spec(spec: str | Path | Mapping[str, Any] | SweepSpec) -> SweepSpec:
    """Read and expand a sweep spec.

    Parameters
    ----------
    spec : path, dict or SweepSpec
        A TOML file (relative paths inside it are relative to its folder), the dict such a file
        parses to (paths relative to the working directory), or a spec already loaded.

    Returns
    -------
    SweepSpec

    Raises
    ------
    ValueError
        Naming the spec and the key: an unknown key (top level, ``[plan]``, ``[[pairs]]``,
        ``[validate]``), a missing or empty list (an empty cross product), a bad value, a
        missing input file, invalid TOML (with its line).
    """
    if isinstance(spec, SweepSpec):
        return spec
    if isinstance(spec, Mapping):
        return _parse(spec, "<dict>", Path.cwd())
    path = Path(spec)
    if not path.is_file():
        raise ValueError(f"spec: no such file: {path}")
    try:
        doc = tomllib.loads(path.read_text())
    except UnicodeDecodeError as error:
        raise ValueError(f"{path}: not UTF-8 text: {error}") from None
    except tomllib.TOMLDecodeError as error:
        raise ValueError(f"{path}: invalid TOML: {error}") from None
    except RecursionError:
        # tomllib parses nested arrays and inline tables recursively.
        raise ValueError(
            f"{path}: invalid TOML: expected arrays and tables nested a few levels deep, got "
            "deeper than the parser can follow"
        ) from None
    return _parse(doc, str(path), path.resolve().parent)
