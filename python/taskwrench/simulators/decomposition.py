"""The object's collision geometry in MuJoCo: its convex hull, or a convex decomposition (CoACD).

MuJoCo collides convex shapes only: a mesh geom is replaced by its convex hull. For a convex tool
(pencil, bulb, handles) that is exact; for a concave one it fills the concavities -- the gap
between a plug's blades, a hammer's head-handle corner, a mouse's hollow underside -- so a finger
planned into such a region meets material that is not there. The planner collides links with the
object's triangles (exact), so a decomposition brings execution closer to the planner's geometry.

:func:`convex_pieces` decomposes a mesh with CoACD (approximate convex decomposition, from PyPI),
seeded, so the same mesh and settings give the same pieces; results are cached in memory per mesh
and settings, since a decomposition takes seconds and every trial of a run builds its own scene.
"""

from __future__ import annotations

import hashlib
import threading

import numpy as np

from taskwrench._extras import import_extra

__all__ = ["COACD_DEFAULTS", "OBJECT_COLLISIONS", "convex_pieces"]

OBJECT_COLLISIONS = ("hull", "coacd")
#: CoACD's concavity threshold (its own default, 0.05 of the mesh's size) and seed.
COACD_DEFAULTS = {"threshold": 0.05, "seed": 0}

_cache: dict[str, list[np.ndarray]] = {}
_lock = threading.Lock()


def _key(vertices: np.ndarray, faces: np.ndarray, threshold: float, seed: int) -> str:
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(faces, dtype=np.int64).tobytes())
    h.update(f"{threshold!r}/{seed}".encode())
    return h.hexdigest()


def convex_pieces(
    vertices: np.ndarray,
    faces: np.ndarray,
    threshold: float = COACD_DEFAULTS["threshold"],
    seed: int = COACD_DEFAULTS["seed"],
) -> list[np.ndarray]:
    """The convex pieces of a closed triangle mesh (CoACD), as vertex arrays.

    Parameters
    ----------
    vertices : (V, 3) float, m
    faces : (F, 3) int
    threshold : float in (0, 1]
        CoACD's concavity threshold (a fraction of the mesh's size): smaller gives more, finer
        pieces.
    seed : int >= 0
        CoACD's random seed (its tree search samples cuts): the same seed gives the same pieces.

    Returns
    -------
    list of (P_i, 3) float, m
        The vertices of each piece (MuJoCo takes their hull); cached per mesh and settings.

    Raises
    ------
    ValueError
        Bad arrays or settings, or a decomposition without any piece.
    """
    v = np.asarray(vertices, dtype=float)
    f = np.asarray(faces)
    if v.ndim != 2 or v.shape[1] != 3 or v.shape[0] < 4 or not np.all(np.isfinite(v)):
        raise ValueError(f"vertices: expected (V >= 4, 3) finite floats, got shape {v.shape}")
    if f.ndim != 2 or f.shape[1] != 3 or f.shape[0] < 4 or not np.issubdtype(f.dtype, np.integer):
        raise ValueError(f"faces: expected (F >= 4, 3) integers, got {f.dtype} {f.shape}")
    if f.min() < 0 or f.max() >= v.shape[0]:
        raise ValueError(
            f"faces: expected indices in [0, {v.shape[0]}), got [{f.min()}, {f.max()}]"
        )
    if isinstance(threshold, bool) or not (0.0 < float(threshold) <= 1.0):
        raise ValueError(f"coacd_threshold: expected a number in (0, 1], got {threshold!r}")
    if isinstance(seed, bool) or int(seed) != seed or seed < 0:
        raise ValueError(f"coacd_seed: expected an integer >= 0, got {seed!r}")
    key = _key(v, f, float(threshold), int(seed))
    with _lock:
        if key in _cache:
            return [p.copy() for p in _cache[key]]
    coacd = import_extra("coacd", "mujoco", "the CoACD object decomposition")

    coacd.set_log_level("error")
    parts = coacd.run_coacd(
        coacd.Mesh(v, f.astype(np.int64)), threshold=float(threshold), seed=int(seed)
    )
    pieces = [np.asarray(pv, dtype=float) for pv, _ in parts if len(pv) >= 4]
    if not pieces:
        raise ValueError("object: CoACD returned no convex piece with 4 or more vertices")
    with _lock:
        _cache[key] = pieces
    return [p.copy() for p in pieces]
