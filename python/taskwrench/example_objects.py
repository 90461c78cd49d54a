"""Generated third-party-style objects and a push task, for tests and benchmarks.

The objects a newcomer brings are STL files of everyday shapes, with their own tessellation and
no thumb regions painted. These writers make three such files (a cylinder handle r 16 mm x
110 mm, a bottle of two radii with a neck, a rounded 50 x 35 x 90 mm block), COM near the origin,
and a seeded push task to plan and execute them under, so that the tests and
``benchmarks/bench_agreement.py`` run the user's world without a download.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from taskwrench import _core
from taskwrench.example_hands import rounded_box_mesh
from taskwrench.twc import TaskWrenchCluster

__all__ = ["OBJECTS", "push_task", "revolved_mesh", "write_objects"]

#: The names :func:`write_objects` writes, each as ``NAME.stl``.
OBJECTS = ("handle", "bottle", "block")


def revolved_mesh(
    radii: list[tuple[float, float]], segments: int = 40
) -> tuple[np.ndarray, np.ndarray]:
    """A closed surface of revolution about z through (radius, z) rings (m), bottom to top, each
    ring of ``segments`` vertices, the two ends closed by a centre vertex each.

    Returns
    -------
    (vertices (len(radii) * segments + 2, 3) float, triangles (T, 3) int), wound outward.

    Raises
    ------
    ValueError
        Fewer than two rings, a radius not finite and > 0, heights not finite and increasing, or
        ``segments`` not an integer >= 3.
    """
    rings = np.asarray(radii, dtype=float)
    if rings.ndim != 2 or rings.shape[1] != 2 or len(rings) < 2:
        raise ValueError(f"radii: expected at least two (radius, z) pairs, got shape {rings.shape}")
    if not (np.all(np.isfinite(rings)) and np.all(rings[:, 0] > 0)):
        raise ValueError(f"radii: expected finite radii > 0 and finite z, got {rings.tolist()}")
    if not np.all(np.diff(rings[:, 1]) > 0):
        raise ValueError(f"radii: expected z increasing bottom to top, got {rings[:, 1].tolist()}")
    if isinstance(segments, bool) or int(segments) != segments or segments < 3:
        raise ValueError(f"segments: expected an integer >= 3, got {segments!r}")
    segments = int(segments)
    a = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    v = [np.column_stack([r * np.cos(a), r * np.sin(a), np.full(segments, z)]) for r, z in radii]
    v = np.vstack([*v, [[0, 0, radii[0][1]], [0, 0, radii[-1][1]]]])
    tri, n = [], segments
    for i in range(len(radii) - 1):
        for j in range(n):
            p, q = i * n + j, i * n + (j + 1) % n
            tri += [[p, q, q + n], [p, q + n, p + n]]
    bottom, top = len(v) - 2, len(v) - 1
    for j in range(n):
        tri.append([bottom, (j + 1) % n, j])
        tri.append([top, (len(radii) - 1) * n + j, (len(radii) - 1) * n + (j + 1) % n])
    return v, np.asarray(tri)


def write_objects(folder: str | Path) -> dict[str, Path]:
    """Write the generated objects into ``folder`` as binary STL files (m, COM near the origin).

    Returns
    -------
    dict
        {name: path} for every name of :data:`OBJECTS`.
    """
    folder = Path(folder)
    out = {}
    z = np.linspace(-0.055, 0.055, 12)
    shapes = {
        "handle": revolved_mesh([(0.016, zz) for zz in z]),
        "bottle": revolved_mesh(
            [(0.032, -0.06), (0.032, 0.0), (0.024, 0.02), (0.014, 0.04), (0.014, 0.07)]
        ),
    }
    v, t = rounded_box_mesh((0.05, 0.035, 0.09), radius=0.004, points=600)
    shapes["block"] = (v, t)
    for name, (v, t) in shapes.items():
        path = folder / f"{name}.stl"
        _core.save_mesh(_core.TriangleMesh(np.asarray(v, float), np.asarray(t)), str(path))
        out[name] = path
    return out


def push_task(seed: int, center, n: int = 200) -> TaskWrenchCluster:
    """A seeded push about ``center`` (3,) m, the object's COM: ``n`` wrenches whose forces
    scatter ~1 N about a 2 N downward mean, with torques of ~0.01 N m (gravity removed)."""
    rng = np.random.default_rng(seed)
    w = np.zeros((n, 6))
    w[:, :3] = rng.normal(scale=1.0, size=(n, 3)) + [0, 0, -2.0]
    w[:, 3:] = rng.normal(scale=0.01, size=(n, 3))
    return TaskWrenchCluster(
        w, reference_point=tuple(center), task="push", sample_rate=100.0, gravity="removed"
    )
