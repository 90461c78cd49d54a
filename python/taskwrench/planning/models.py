"""Loading what a plan needs: the object (mesh, thumb regions, mass) and the hand, and the hand's
default preshapes (the search's remaining DOFs, paper section 2.6)."""

from __future__ import annotations

import itertools
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.assets import asset_path

__all__ = [
    "BUNDLED_HANDS",
    "load_hand_kinematics",
    "DEFAULT_PRESHAPES",
    "default_preshapes",
    "load_hand",
    "load_object",
    "preshape_grid_size",
]

#: Names :func:`load_hand` resolves to the bundled URDFs (assets/hands/).
BUNDLED_HANDS = {"barrett": "barrett_bh8_280.urdf", "shadow": "shadow_hand.urdf"}

# Thumb flexion presets as fractions of each thumb DOF's range. The thumb is placed, not closed
# (its pad sits on the site), so its flexion must come from the preshape; 0.2 to 0.55 of the
# Barrett F3 range (0.49 to 1.34 rad) curls the thumb round a pencil-sized shaft.
THUMB_FRACTIONS = (0.2, 0.55)

# Preshapes the search uses when the full grid (3 values per free DOF) is larger: a seeded
# low-discrepancy sample of this size. 27 = 3^3, the grid of a hand with three free DOFs.
DEFAULT_PRESHAPES = 27
# More preshapes than this multiply every thumb site, direction and pitch into a search that
# takes hours on a hand with mesh links: warn, naming the count and the knob.
PRESHAPE_WARNING = 200


def load_object(
    mesh: str | Path | _core.TriangleMesh,
    regions: str | Path | None = None,
    unit: str = "m",
    density: float = 1000.0,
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
    density : float, kg/m^3, default 1000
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
    max_hull_vertices: int = 48,
    hull_tolerance: float = 0.5e-3,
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
    max_hull_vertices : int >= 4, default 48
    hull_tolerance : float, m, default 0.5e-3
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


def _dofs_below_palm(hand: _core.HandModel) -> set[int]:
    """DOFs that move a link below the palm (a wrist or arm above it only moves the palm, and
    the wrist pose follows from the thumb anyway)."""
    joints = list(hand.joints)
    parent = {j["child_link"]: j for j in joints}
    palm = list(hand.link_names).index(hand.palm_link)
    dofs: set[int] = set()
    for j in joints:
        link = j["child_link"]
        while link in parent and link != palm:
            link = parent[link]["parent_link"]
        if link != palm or j["child_link"] == palm:
            continue
        if j["dof"] >= 0:
            dofs.add(j["dof"])
        elif j["mimic"] is not None:
            dofs.add(joints[[k["name"] for k in joints].index(j["mimic"])]["dof"])
    return dofs


def free_dofs(hand: _core.HandModel) -> list[int]:
    """DOFs below the palm that neither a non-thumb finger closes nor the thumb chain holds (e.g.
    the Barrett spread): the search must choose them, since closing never moves them."""
    thumb = set(hand.thumb_dofs)
    closed: set[int] = set()
    for finger in hand.fingers:
        dofs = set(np.flatnonzero(np.asarray(finger["closing"]) != 0).tolist())
        if dofs & thumb:
            continue  # the thumb's own closing rule does not count: it is placed, not closed
        closed |= dofs
    below = _dofs_below_palm(hand)
    return [i for i in range(hand.n_dofs) if i not in closed and i not in thumb and i in below]


def _closing_rates(hand: _core.HandModel) -> np.ndarray:
    """(n_dofs,) the closing rate of each DOF summed over the non-thumb fingers."""
    rate = np.zeros(hand.n_dofs)
    thumb = set(hand.thumb_dofs)
    for finger in hand.fingers:
        r = np.asarray(finger["closing"], dtype=float)
        if set(np.flatnonzero(r).tolist()) & thumb:
            continue
        rate += r
    return rate


def _preshape_axes(
    hand: _core.HandModel, n_free: int, n_thumb: int, thumb_values: Sequence[float] | None
) -> list[tuple[int, np.ndarray]]:
    lo, hi = np.asarray(hand.lower_limits), np.asarray(hand.upper_limits)
    axes: list[tuple[int, np.ndarray]] = []
    for i in free_dofs(hand):
        axes.append((i, np.linspace(lo[i], hi[i], int(n_free))))
    for i in hand.thumb_dofs:
        if thumb_values is not None:
            vals = np.clip(np.asarray(thumb_values, dtype=float), lo[i], hi[i])
        else:
            vals = lo[i] + (hi[i] - lo[i]) * np.linspace(*THUMB_FRACTIONS, int(n_thumb))
        axes.append((i, vals))
    return axes


def preshape_grid_size(hand: _core.HandModel, n_free: int = 3, n_thumb: int = 3) -> int:
    """Postures in the full preshape grid of a hand without synergies (``n_free`` values per
    free DOF times ``n_thumb`` per thumb DOF); 9 for a hand with synergies (3 x 3)."""
    if np.asarray(hand.synergy_basis).shape[0] > 0:
        return 9
    return int(np.prod([len(v) for _, v in _preshape_axes(hand, n_free, n_thumb, None)]))


def default_preshapes(
    hand: _core.HandModel,
    n_free: int = 3,
    n_thumb: int = 3,
    n_synergy: int = 3,
    synergy_range: tuple[float, float] = (-1.0, 1.0),
    thumb_values: Sequence[float] | None = None,
    n_preshapes: int = DEFAULT_PRESHAPES,
    seed: int = 0,
) -> np.ndarray:
    """The postures over the hand DOFs the search must choose (paper 2.6: "the remaining hand
    DOFs"): a grid, or a seeded low-discrepancy sample when the grid would be larger.

    Rule:

    * a hand with postural synergies (Shadow): the product grid of the first two synergy
      coefficients, ``n_synergy`` values each over ``synergy_range``, turned into postures by
      ``hand.synergy_posture`` (clamped to the limits);
    * otherwise: every *free* DOF (one no non-thumb finger closes, e.g. the Barrett spread) on
      ``n_free`` evenly spaced values over its range, times every thumb DOF on ``n_thumb`` values
      (the thumb is placed, not closed, so its flexion must be preset). Thumb values default to
      ``linspace`` over 0.2 to 0.55 of the thumb DOF's range (Barrett F3: 0.49, 0.92, 1.34 rad).
      DOFs the fingers close start open: at the lower limit when they close upwards, at the
      upper when they close downwards; DOFs above the palm (a wrist) stay as near 0 as their
      limits allow, since they only move the palm;
    * when that grid has more than ``n_preshapes`` postures (``n_free ** F * n_thumb ** T``
      grows as 3^n: 6,561 for eight free DOFs), a scrambled Halton sample of ``n_preshapes``
      points over the same box (each DOF between its grid's smallest and largest value), seeded
      by ``seed``, instead. Halton points fill the box evenly at any count.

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
    """
    for name, n in (
        ("n_free", n_free),
        ("n_thumb", n_thumb),
        ("n_synergy", n_synergy),
        ("n_preshapes", n_preshapes),
    ):
        if int(n) != n or n < 1:
            raise ValueError(f"{name}: expected an integer >= 1, got {n!r}")
    if int(seed) != seed or seed < 0:
        raise ValueError(f"seed: expected an integer >= 0, got {seed!r}")
    lo, hi = np.asarray(hand.lower_limits), np.asarray(hand.upper_limits)
    basis = np.asarray(hand.synergy_basis)
    if basis.shape[0] > 0:
        a, b = (float(v) for v in synergy_range)
        if not (np.isfinite(a) and np.isfinite(b) and a <= b):
            raise ValueError(
                f"synergy_range: expected finite (lo, hi) with lo <= hi, got {synergy_range!r}"
            )
        values = np.linspace(a, b, int(n_synergy))
        dims = min(2, basis.shape[0])
        rows = [hand.synergy_posture(np.array(c)) for c in itertools.product(values, repeat=dims)]
        out = np.unique(np.array(rows), axis=0) if len(rows) > 1 else np.array(rows)
        _warn_count(len(out), "n_synergy")
        return out
    axes = _preshape_axes(hand, n_free, n_thumb, thumb_values)
    rate = _closing_rates(hand)
    base = np.where(rate < 0, hi, lo)
    # DOFs above the palm (a wrist, an arm) only move the palm: they stay as near 0 as their
    # limits allow.
    below = _dofs_below_palm(hand)
    above = np.array([i not in below for i in range(hand.n_dofs)], dtype=bool)
    base = np.where(above, np.clip(0.0, lo, hi), base)
    base = np.where(np.isfinite(base), base, 0.0)
    grid = int(np.prod([len(v) for _, v in axes]))
    if grid <= n_preshapes:
        rows = []
        for combo in itertools.product(*(v for _, v in axes)):
            q = base.copy()
            for (i, _), value in zip(axes, combo, strict=True):
                q[i] = value
            rows.append(q)
        out = np.array(rows).reshape(-1, hand.n_dofs)
        _warn_count(len(out), "n_free and n_thumb")
        return out
    from scipy.stats import qmc

    unit = qmc.Halton(d=len(axes), scramble=True, seed=int(seed)).random(int(n_preshapes))
    out = np.tile(base, (int(n_preshapes), 1))
    for k, (i, values) in enumerate(axes):
        out[:, i] = values.min() + unit[:, k] * (values.max() - values.min())
    _warn_count(len(out), "n_preshapes (--preshapes N)")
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
