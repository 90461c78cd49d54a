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

__all__ = ["BUNDLED_HANDS", "default_preshapes", "load_hand", "load_object"]

#: Names :func:`load_hand` resolves to the bundled URDFs (assets/hands/).
BUNDLED_HANDS = {"barrett": "barrett_bh8_280.urdf", "shadow": "shadow_hand.urdf"}

# Thumb flexion presets as fractions of each thumb DOF's range. The thumb is placed, not closed
# (its pad sits on the site), so its flexion must come from the preshape; 0.2 to 0.55 of the
# Barrett F3 range (0.49 to 1.34 rad) curls the thumb round a pencil-sized shaft.
THUMB_FRACTIONS = (0.2, 0.55)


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


def load_hand(hand: str | Path, sidecar: str | Path | None = None) -> _core.HandModel:
    """Load a hand: a bundled name ("barrett", "shadow") or a URDF path.

    Parameters
    ----------
    hand : str or path
        "barrett" (Barrett BH8-280), "shadow" (Shadow Dexterous Hand), or a URDF file.
    sidecar : path, optional
        The hand sidecar (thumb chain, fingers, grasp types, synergies); default
        ``<urdf stem>.hand.json`` beside the URDF.

    Raises
    ------
    ValueError
        An unknown name or missing file; a URDF or sidecar that does not parse, a missing link, a
        broken mimic or no thumb chain (the native loader names the file).
    """
    if isinstance(hand, _core.HandModel):
        return hand
    name = str(hand)
    if name.lower() in BUNDLED_HANDS:
        path = asset_path("hands", BUNDLED_HANDS[name.lower()])
    else:
        path = Path(name)
        if path.suffix.lower() != ".urdf" or not path.is_file():
            raise ValueError(
                f"hand: expected {' or '.join(map(repr, BUNDLED_HANDS))} or an existing .urdf "
                f"file, got {name!r}"
            )
    if sidecar is not None and not Path(sidecar).is_file():
        raise ValueError(f"sidecar: no such hand sidecar: {sidecar}")
    return _core.load_hand(str(path), None if sidecar is None else str(sidecar))


def free_dofs(hand: _core.HandModel) -> list[int]:
    """DOFs that neither a non-thumb finger closes nor the thumb chain holds (e.g. the Barrett
    spread): the search must choose them, since closing never moves them."""
    thumb = set(hand.thumb_dofs)
    closed: set[int] = set()
    for finger in hand.fingers:
        dofs = set(np.flatnonzero(np.asarray(finger["closing"]) != 0).tolist())
        if dofs & thumb:
            continue  # the thumb's own closing rule does not count: it is placed, not closed
        closed |= dofs
    return [i for i in range(hand.n_dofs) if i not in closed and i not in thumb]


def default_preshapes(
    hand: _core.HandModel,
    n_free: int = 3,
    n_thumb: int = 3,
    n_synergy: int = 3,
    synergy_range: tuple[float, float] = (-1.0, 1.0),
    thumb_values: Sequence[float] | None = None,
) -> np.ndarray:
    """A grid over the hand DOFs the search must choose (paper 2.6: "the remaining hand DOFs").

    Rule:

    * a hand with postural synergies (Shadow): the product grid of the first two synergy
      coefficients, ``n_synergy`` values each over ``synergy_range``, turned into postures by
      ``hand.synergy_posture`` (clamped to the limits);
    * otherwise: every *free* DOF (one no non-thumb finger closes, e.g. the Barrett spread) on
      ``n_free`` evenly spaced values over its range, times every thumb DOF on ``n_thumb`` values
      (the thumb is placed, not closed, so its flexion must be preset). Thumb values default to
      ``linspace`` over 0.2 to 0.55 of the thumb DOF's range (Barrett F3: 0.49, 0.92, 1.34 rad).
      DOFs the fingers close start at their lower limit.

    Parameters
    ----------
    hand : HandModel
    n_free, n_thumb, n_synergy : int >= 1
        Grid sizes (values per free DOF, per thumb DOF, per synergy coefficient).
    synergy_range : (lo, hi)
        Range of each synergy coefficient (the basis rows are unit vectors in joint space, rad).
    thumb_values : sequence of float, rad, optional
        Explicit thumb values (used for every thumb DOF) instead of the fractions.

    Returns
    -------
    (P, n_dofs) float
        Actuated DOF values, rad or m, inside the joint limits.
    """
    for name, n in (("n_free", n_free), ("n_thumb", n_thumb), ("n_synergy", n_synergy)):
        if int(n) != n or n < 1:
            raise ValueError(f"{name}: expected an integer >= 1, got {n!r}")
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
        return np.unique(np.array(rows), axis=0) if len(rows) > 1 else np.array(rows)
    axes: list[tuple[int, np.ndarray]] = []
    for i in free_dofs(hand):
        axes.append((i, np.linspace(lo[i], hi[i], int(n_free))))
    for i in hand.thumb_dofs:
        if thumb_values is not None:
            vals = np.clip(np.asarray(thumb_values, dtype=float), lo[i], hi[i])
        else:
            vals = lo[i] + (hi[i] - lo[i]) * np.linspace(*THUMB_FRACTIONS, int(n_thumb))
        axes.append((i, vals))
    base = lo.copy()
    rows = []
    for combo in itertools.product(*(v for _, v in axes)):
        q = base.copy()
        for (i, _), value in zip(axes, combo, strict=True):
            q[i] = value
        rows.append(q)
    return np.array(rows).reshape(-1, hand.n_dofs)


def hand_summary(hand: _core.HandModel) -> dict[str, Any]:
    """Name, DOFs and thumb chain of a hand, for results and reports."""
    return {
        "name": hand.name,
        "urdf": hand.urdf_path,
        "dof_names": list(hand.dof_names),
        "thumb_dofs": list(hand.thumb_dofs),
    }
