"""Loading what a plan needs: the object (mesh, thumb regions, mass) and the hand, and the hand's
default preshapes (the search's remaining DOFs, paper section 2.6)."""

from __future__ import annotations

import hashlib
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.assets import asset_path

__all__ = [
    "BUNDLED_HANDS",
    "DEFAULT_PRESHAPES",
    "bundled_hand",
    "default_preshapes",
    "hand_files",
    "load_hand",
    "load_hand_kinematics",
    "load_object",
    "load_recorded_hand",
    "preshape_grid_size",
]

#: Names :func:`load_hand` resolves to the bundled URDFs (assets/hands/): the hands with their
#: true link shapes (capsules, the Barrett's round palm plate and knuckles) and, for comparison,
#: the first box-link models of the same kinematics (``*_boxes``).
BUNDLED_HANDS = {
    "barrett": "barrett_bh8_280.urdf",
    "shadow": "shadow_hand.urdf",
    "barrett_boxes": "barrett_boxes.urdf",
    "shadow_boxes": "shadow_boxes.urdf",
}

# The native defaults of the preshape rule (preshapes.hpp), read once.
_DEFAULTS = _core.PreshapeOptions()
#: Thumb flexion presets as fractions of each thumb DOF's range: the thumb is placed, not closed
#: (its pad sits on the site), so its flexion comes from the preshape; 0.2 to 0.55 of the
#: Barrett F3 range (0.49 to 1.34 rad) curls the thumb round a pencil-sized shaft.
THUMB_FRACTIONS = tuple(_DEFAULTS.thumb_fractions)
#: Preshapes the search uses when the full grid (3 values per free DOF) is larger: a seeded
#: low-discrepancy sample of this size. 27 = 3^3, the grid of a hand with three free DOFs.
DEFAULT_PRESHAPES = int(_DEFAULTS.n_preshapes)
# More preshapes than this multiply every thumb site, direction and pitch into a search that
# takes hours on a hand with mesh links: warn, naming the count and the knob.
PRESHAPE_WARNING = 200


def load_object(
    mesh: str | Path | _core.TriangleMesh,
    regions: str | Path | None = None,
    unit: str = "m",
    density: float = _core.DEFAULT_DENSITY,
) -> _core.PlanningObject:
    """Load an object for planning: mesh, thumb regions, mass properties and collision mesh.

    Parameters
    ----------
    mesh : path or TriangleMesh
        PLY, OBJ, STL, DAE or glTF file (read with assimp), or a mesh already loaded.
    regions : path, optional
        Thumb-region sidecar (colour -> thumb directions). Default: ``<stem>.regions.json``
        beside the mesh if it exists, else none (every vertex allowed, with a warning).
    unit : {"m", "cm", "mm"}, default "m"
        Length unit of the mesh file.
    density : float, kg/m^3, default ``_core.DEFAULT_DENSITY`` (1000)
        For the mass properties (the COM is the torque reference point; rho the largest
        COM-to-surface distance).

    Returns
    -------
    PlanningObject

    Warns
    -----
    UserWarning
        When no thumb region is painted (every vertex becomes a site), or the mesh is not a closed
        solid (the mass properties then use the documented fallback).

    Raises
    ------
    ValueError
        A mesh that is missing, does not parse or is empty; a sidecar colour matching no vertex;
        a density that is not a finite number > 0 (each message names the file or argument).
    """
    density = float(density)
    if not np.isfinite(density) or density <= 0:
        raise ValueError(f"density: expected a finite number > 0 (kg/m^3), got {density}")
    if isinstance(mesh, _core.TriangleMesh):
        tri = mesh
    else:
        path = Path(mesh)
        if not path.is_file():
            raise ValueError(f"mesh: no such file: {path}")
        tri = _core.load_mesh(str(path), unit=unit)
        if regions is None:
            guess = path.with_name(path.stem + ".regions.json")
            regions = guess if guess.is_file() else None
    if regions is not None and not Path(regions).is_file():
        raise ValueError(f"regions: no such thumb-region sidecar: {regions}")
    thumb = _core.load_thumb_regions(tri, None if regions is None else str(regions))
    obj = _core.PlanningObject(tri, thumb, density)
    source = tri.source or "<in-memory mesh>"
    if not thumb.painted or thumb.warning:
        warnings.warn(f"{source}: {thumb.warning or 'no painted thumb region'}", stacklevel=2)
    if obj.mass.warning:
        warnings.warn(f"{source}: {obj.mass.warning}", stacklevel=2)
    return obj


HAND_SUFFIXES = (".urdf", ".xml")


def bundled_hand(name: str) -> str | None:
    """The :data:`BUNDLED_HANDS` key of a bundled hand's name: the key itself or the name its
    model file carries (its stem: ``barrett_bh8_280``), any case; None for another name."""
    key = str(name).lower()
    stems = {Path(f).stem: k for k, f in BUNDLED_HANDS.items()}
    return key if key in BUNDLED_HANDS else stems.get(key)


def _hand_path(hand: str | Path) -> Path:
    name = str(hand)
    if name.lower() in BUNDLED_HANDS:
        return asset_path("hands", BUNDLED_HANDS[name.lower()])
    path = Path(name)
    if path.suffix.lower() not in HAND_SUFFIXES or not path.is_file():
        raise ValueError(
            f"hand: expected {' or '.join(map(repr, BUNDLED_HANDS))}, an existing .urdf file or "
            f"an MJCF .xml file, got {name!r}"
        )
    return path


def _sidecar_path(path: Path, sidecar: str | Path | None) -> Path:
    if sidecar is None:
        return path.with_name(path.stem + ".hand.json")
    if not Path(sidecar).is_file():
        raise ValueError(f"sidecar: no such hand sidecar: {sidecar}")
    return Path(sidecar)


def _mjcf_body(sidecar: Path) -> str | None:
    """The ``mjcf_body`` a sidecar records (the native loader checks the rest of it)."""
    import json

    try:
        doc = json.loads(sidecar.read_text())
    except (OSError, ValueError):
        return None  # the native loader reports the file with its line
    body = doc.get("mjcf_body") if isinstance(doc, dict) else None
    if body is not None and not isinstance(body, str):
        raise ValueError(f"hand sidecar '{sidecar}': mjcf_body: expected a body name, got {body!r}")
    return body


def load_hand(
    hand: str | Path,
    sidecar: str | Path | None = None,
    *,
    body: str | None = None,
    max_hull_vertices: int = _core.HullOptions().max_vertices,
    hull_tolerance: float = _core.HullOptions().tolerance,
) -> _core.HandModel:
    """Load a hand: a bundled name ("barrett", "shadow"), a URDF or an MJCF file, with its
    sidecar.

    Parameters
    ----------
    hand : str or path
        "barrett" (Barrett BH8-280), "shadow" (Shadow Dexterous Hand), a ``.urdf`` file or an
        MJCF ``.xml`` file (read with ``mujoco``; see :mod:`taskwrench.planning.mjcf`).
    sidecar : path, optional
        The hand sidecar (palm, thumb chain, fingers, grasp types, couplings, ...); default
        ``<stem>.hand.json`` beside the hand file. ``taskwrench hand init`` drafts one.
    body : str, optional
        MJCF only: the body the hand hangs from; default the sidecar's ``mjcf_body``, else the
        reader's default (the parent of the first body with joints).
    max_hull_vertices : int >= 4, default 48 (``_core.HullOptions()``)
    hull_tolerance : float, m, default 0.5e-3 (``_core.HullOptions()``)
        Mesh collision shapes become their convex hull, reduced to at most
        ``max_hull_vertices`` vertices (farthest first) once all are within ``hull_tolerance``.

    Raises
    ------
    ValueError
        An unknown name or missing file; a model or sidecar that does not parse, a missing link,
        a broken mimic or coupling, no thumb chain (the native loader names the file).
    """
    if isinstance(hand, _core.HandModel):
        return hand
    path = _hand_path(hand)
    side = _sidecar_path(path, sidecar)
    if path.suffix.lower() == ".xml":
        from taskwrench.planning.mjcf import read_mjcf

        if body is None and side.is_file():
            body = _mjcf_body(side)
        desc = read_mjcf(path, body=body).description
        return _core.build_hand(desc, str(side), max_hull_vertices, hull_tolerance)
    return _core.load_hand(
        str(path),
        str(side),
        max_hull_vertices=max_hull_vertices,
        hull_tolerance=hull_tolerance,
    )


def load_hand_kinematics(
    hand: str | Path, *, body: str | None = None
) -> tuple[_core.HandModel, dict[str, dict[str, Any]], str | None]:
    """A hand's kinematic model without a sidecar, for drafting one.

    Parameters
    ----------
    hand : str or path
        As in :func:`load_hand`.
    body : str, optional
        MJCF only: the body the hand hangs from.

    Returns
    -------
    hand : HandModel
        Kinematics only (no palm, thumb or fingers), with the proposed couplings applied.
    couplings : dict
        Proposed couplings (MJCF actuated tendons) to record in the sidecar.
    root_body : str or None
        MJCF: the body the hand hangs from, to record in the sidecar.
    """
    path = _hand_path(hand)
    if path.suffix.lower() == ".xml":
        from taskwrench.planning.mjcf import read_mjcf

        read = read_mjcf(path, body=body)
        desc = read.description
        for joint in desc["joints"]:
            c = read.couplings.get(joint["name"])
            if c is not None:
                joint["mimic"] = {
                    "joint": c["follows"],
                    "multiplier": c["ratio"],
                    "offset": c["offset"],
                }
        return _core.build_hand(desc, None), read.couplings, read.root_body
    if body is not None:
        raise ValueError(f"body: only MJCF hands have bodies to choose, got {body!r} for {path}")
    return _core.load_hand(str(path), kinematics_only=True), {}, None


def free_dofs(hand: _core.HandModel) -> list[int]:
    """DOFs below the palm that neither a non-thumb finger closes nor the thumb chain holds (e.g.
    the Barrett spread): the search must choose them, since closing never moves them.
    (``_core.free_dofs``.)"""
    return list(_core.free_dofs(hand))


def _options(**fields: Any) -> _core.PreshapeOptions:
    options = _core.PreshapeOptions()
    for name, value in fields.items():
        setattr(options, name, value)  # the native setters check the types, naming the field
    return options


def preshape_grid_size(
    hand: _core.HandModel, n_free: int = _DEFAULTS.n_free, n_thumb: int = _DEFAULTS.n_thumb
) -> int:
    """Postures in the full preshape grid of a hand without synergies (``n_free`` values per
    free DOF times ``n_thumb`` per thumb DOF); 9 for a hand with synergies (3 x 3).
    (``_core.preshape_grid_size``.)"""
    return int(_core.preshape_grid_size(hand, _options(n_free=n_free, n_thumb=n_thumb)))


def default_preshapes(
    hand: _core.HandModel,
    n_free: int = _DEFAULTS.n_free,
    n_thumb: int = _DEFAULTS.n_thumb,
    n_synergy: int = _DEFAULTS.n_synergy,
    synergy_range: tuple[float, float] = _DEFAULTS.synergy_range,
    thumb_values: Sequence[float] | None = None,
    n_preshapes: int = DEFAULT_PRESHAPES,
    seed: int = 0,
) -> np.ndarray:
    """The postures over the hand DOFs the search must choose (paper 2.6: "the remaining hand
    DOFs"): a grid, or a seeded low-discrepancy sample when the grid would be larger.

    This is the native planner's own default (``_core.default_preshapes``, the rule in
    ``preshapes.hpp``): a request without preshapes searches exactly these, with the request's
    seed. Rule:

    * a hand with postural synergies (Shadow): the product grid of the first two synergy
      coefficients, ``n_synergy`` values each over ``synergy_range`` (further coefficients 0),
      turned into postures by ``hand.synergy_posture`` (clamped to the limits); duplicates
      dropped, rows sorted;
    * otherwise: every *free* DOF (one no non-thumb finger closes, e.g. the Barrett spread) on
      ``n_free`` evenly spaced values over its range, times every thumb DOF on ``n_thumb`` values
      (the thumb is placed, not closed, so its flexion must be preset). Thumb values default to
      ``linspace`` over :data:`THUMB_FRACTIONS` (0.2 to 0.55) of the thumb DOF's range (Barrett
      F3: 0.49, 0.92, 1.34 rad). DOFs the fingers close start open: at the lower limit when
      they close upwards, at the upper when they close downwards; DOFs above the palm (a wrist)
      stay as near 0 as their limits allow, since they only move the palm;
    * when that grid has more than ``n_preshapes`` postures (``n_free ** F * n_thumb ** T``
      grows as 3^n: 6,561 for eight free DOFs), ``n_preshapes`` points of a scrambled Halton
      sequence over the same box (each DOF between its grid's smallest and largest value),
      seeded by ``seed``, instead. Halton points fill the box evenly at any count. The sequence
      is the core's own (``_core.scrambled_halton``: prime bases, a seeded random permutation
      of the digits per dimension and digit position); it is not scipy's ``qmc.Halton``, so
      the sampled postures differ from those of versions that used scipy (the grids do not).

    Parameters
    ----------
    hand : HandModel
    n_free, n_thumb, n_synergy : int >= 1
        Grid sizes (values per free DOF, per thumb DOF, per synergy coefficient).
    synergy_range : (lo, hi)
        Range of each synergy coefficient (the basis rows are unit vectors in joint space, rad).
    thumb_values : sequence of float, rad, optional
        Explicit thumb values (used for every thumb DOF) instead of the fractions.
    n_preshapes : int >= 1, default 27
        Largest grid used as it is; above it, the sample size (``--preshapes N``).
    seed : int >= 0, default 0
        Seed of the sample.

    Returns
    -------
    (P, n_dofs) float
        Actuated DOF values, rad or m, inside the joint limits.

    Warns
    -----
    UserWarning
        When more than 200 preshapes are returned (each multiplies the whole search), with the
        count and the argument that changes it.

    Raises
    ------
    ValueError
        An argument of the wrong type or out of range, naming it.
    """
    options = _options(
        n_free=n_free,
        n_thumb=n_thumb,
        n_synergy=n_synergy,
        synergy_range=synergy_range,
        thumb_values=thumb_values,
        n_preshapes=n_preshapes,
        seed=seed,
    )
    out = np.asarray(_core.default_preshapes(hand, options))
    if np.asarray(hand.synergy_basis).shape[0] > 0:
        knob = "n_synergy"
    elif _core.preshape_grid_size(hand, options) <= n_preshapes:
        knob = "n_free and n_thumb"
    else:
        knob = "n_preshapes (--preshapes N)"
    _warn_count(len(out), knob)
    return out


def _warn_count(count: int, knob: str) -> None:
    if count > PRESHAPE_WARNING:
        warnings.warn(
            f"{count:,} preshapes: each one repeats the whole search over thumb sites, "
            f"directions and pitches; reduce {knob}",
            stacklevel=3,
        )


def hand_summary(hand: _core.HandModel) -> dict[str, Any]:
    """Name, DOFs and thumb chain of a hand, for results and reports."""
    return {
        "name": hand.name,
        "urdf": hand.urdf_path,
        "dof_names": list(hand.dof_names),
        "thumb_dofs": list(hand.thumb_dofs),
    }


# ----------------------------------------------------------------------- the hand of a plan
#: What a plan records about its hand's files (``PlanResult.hand_files``).
HAND_FILE_FIELDS = ("model", "model_sha256", "sidecar", "sidecar_sha256", "mjcf_body")


def file_sha256(path: str | Path) -> str:
    """The SHA-256 digest of a file's bytes, as lowercase hex."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def hand_files(hand: _core.HandModel) -> dict[str, str | None]:
    """The files a hand was loaded from, as a plan records them (see :func:`load_recorded_hand`).

    Returns
    -------
    dict
        ``model``: the URDF or MJCF file (absolute path); ``model_sha256``: its SHA-256;
        ``sidecar``, ``sidecar_sha256``: the same for the hand sidecar (None for a
        kinematics-only model); ``mjcf_body``: for an MJCF hand, the body it hangs from (its
        root link), else None. A path that is no file (a hand built in memory) has digest None.
    """
    out: dict[str, str | None] = {}
    for key, name in (("model", hand.urdf_path), ("sidecar", hand.sidecar_path)):
        path = Path(name) if name else None
        is_file = path is not None and path.is_file()
        out[key] = None if path is None else str(path.resolve() if is_file else path)
        out[f"{key}_sha256"] = file_sha256(path) if is_file else None
    model = out["model"] or ""
    out["mjcf_body"] = str(hand.link_names[0]) if model.lower().endswith(".xml") else None
    return out


def _check_record(record: Any, what: str) -> dict[str, str | None]:
    if not isinstance(record, dict) or set(record) != set(HAND_FILE_FIELDS):
        got = sorted(record) if isinstance(record, dict) else type(record).__name__
        raise ValueError(
            f"{what}: hand_files: expected the fields {list(HAND_FILE_FIELDS)}, got {got}"
        )
    for key in HAND_FILE_FIELDS:
        if record[key] is not None and not isinstance(record[key], str):
            raise ValueError(
                f"{what}: hand_files.{key}: expected a string or null, got {record[key]!r}"
            )
    if record["model"] is None:
        raise ValueError(f"{what}: hand_files.model: expected the hand's file, got null")
    return record


def _checked_file(record: dict[str, str | None], key: str, what: str) -> str:
    path = str(record[key])
    if not Path(path).is_file():
        raise ValueError(
            f"hand: {what} was planned with the hand {key} file {path}, which is missing; "
            f"pass --hand FILE (and --hand-sidecar FILE) to name the hand"
        )
    want, got = record[f"{key}_sha256"], file_sha256(path)
    if want is not None and got != want:
        raise ValueError(
            f"hand: the {key} file {path} changed since {what} was planned (sha256 "
            f"{want[:12]}... recorded, {got[:12]}... now): re-plan, or pass --hand FILE "
            "(and --hand-sidecar FILE) to validate with the hand as it is now"
        )
    return path


def load_recorded_hand(
    record: dict[str, str | None] | None,
    name: str = "",
    *,
    model: str | Path | None = None,
    sidecar: str | Path | None = None,
    what: str = "the plan",
) -> _core.HandModel:
    """The hand a plan was made with, from its :func:`hand_files` record.

    Each recorded file must still exist with the recorded digest; ``model`` and ``sidecar``
    replace the recorded files (and their checks), as ``validate --hand FILE --hand-sidecar
    FILE`` does. A plan written before plans recorded their hand's files (``record`` None)
    names its hand only: a bundled hand's name (``barrett``, ``shadow``, or the name their
    models carry) still resolves; any other needs ``model``.

    Parameters
    ----------
    record : dict or None
        ``PlanResult.hand_files``.
    name : str
        ``PlanResult.hand``, for plans without a record.
    model, sidecar : path, optional
        The hand file (a bundled name, a URDF or an MJCF file) and its sidecar, overriding the
        record.
    what : str
        The plan, for messages (e.g. its file name).

    Raises
    ------
    ValueError
        A recorded file that is missing or whose digest changed (naming the file and the plan),
        a plan that names a hand no file is known for, and every error of :func:`load_hand`.
    """
    if model is not None:
        return load_hand(bundled_hand(str(model)) or model, sidecar=sidecar)
    if record is None:
        key = bundled_hand(name)
        if key is not None:
            return load_hand(key, sidecar=sidecar)
        raise ValueError(
            f"hand: {what} names its hand {name!r} only (it was written before plans recorded "
            f"the hand's files); pass --hand FILE (and --hand-sidecar FILE) to name it"
        )
    record = _check_record(record, what)
    path = _checked_file(record, "model", what)
    if sidecar is None and record["sidecar"] is not None:
        sidecar = _checked_file(record, "sidecar", what)
    return load_hand(path, sidecar=sidecar, body=record["mjcf_body"])
