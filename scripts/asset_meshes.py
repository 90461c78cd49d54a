"""Mesh helpers shared by the asset generators (scripts/make_assets.py, make_task_assets.py).

Objects are closed, outward-wound triangle meshes in metres, built as lofts: a stack of
star-shaped cross-sections sampled at the same angles, consecutive sections joined by quads and
the two ends closed by fans. A step between two sections at the same station (a knife's bolster,
a hammer's head) is then an annulus, so each object is one watertight surface. Meshes are
written by the core's ``save_mesh`` as ASCII PLY with per-vertex colours (thumb regions painted
as in the paper's Fig. 8) beside a thumb-region sidecar; mass properties are the core's.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from taskwrench import _core

ROOT = Path(__file__).resolve().parent.parent

GREY = (200, 200, 200)  # unpainted: never a thumb site
GREEN = (0, 255, 0)
BLUE = (0, 0, 255)
WOOD = (224, 176, 128)


# --------------------------------------------------------------------------------------------
# meshes
# --------------------------------------------------------------------------------------------


def polygon_radius(angles: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """Distance from the centre to a convex polygon (corners (k, 2), counter-clockwise) along
    each angle: the ray-edge intersection, so any convex section can be sampled at any angles."""
    d = np.column_stack([np.cos(angles), np.sin(angles)])
    best = np.full(len(angles), np.inf)
    for a, b in zip(corners, np.roll(corners, -1, axis=0)):
        e = b - a
        # Solve t d = a + s e for t > 0, 0 <= s <= 1.
        den = d[:, 0] * (-e[1]) - d[:, 1] * (-e[0])
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (a[0] * (-e[1]) - a[1] * (-e[0])) / den
            s = (d[:, 0] * a[1] - d[:, 1] * a[0]) / den
        ok = (np.abs(den) > 1e-15) & (t > 0) & (s >= -1e-12) & (s <= 1 + 1e-12)
        best = np.where(ok & (t < best), t, best)
    assert np.all(np.isfinite(best))
    return best


def rectangle(half_u: float, half_v: float) -> np.ndarray:
    return np.array([[half_u, half_v], [-half_u, half_v], [-half_u, -half_v], [half_u, -half_v]])


def corner_angles(corners: np.ndarray) -> np.ndarray:
    return np.mod(np.arctan2(corners[:, 1], corners[:, 0]), 2 * np.pi)


def section_angles(shapes: list[np.ndarray], per_side: int) -> np.ndarray:
    """Angles holding every corner of every section (so faces stay flat) plus `per_side`
    subdivisions between consecutive corners (vertices inside faces are thumb sites)."""
    corners = np.unique(np.round(np.concatenate([corner_angles(c) for c in shapes]), 12))
    angles = []
    for a, b in zip(corners, np.append(corners[1:], corners[0] + 2 * np.pi)):
        angles.extend(a + (b - a) * np.arange(per_side) / per_side)
    return np.mod(np.array(angles), 2 * np.pi)


def loft(stations, angles: np.ndarray, axis: int, end_points=(None, None)):
    """A closed surface through sections. stations: list of (position along `axis`, corners of a
    convex section in the two other coordinates (cyclic order u, v), colour function or None).
    end_points: an optional apex position for the first/last end (a pencil's tip) instead of a
    flat cap. Returns vertices (V, 3), triangles (T, 3), the section index of each vertex."""
    u_axis, v_axis = [a for a in range(3) if a != axis]
    m = len(angles)
    vertices, section_of = [], []
    for k, (pos, corners) in enumerate(stations):
        r = polygon_radius(angles, corners)
        ring = np.zeros((m, 3))
        ring[:, axis] = pos
        ring[:, u_axis] = r * np.cos(angles)
        ring[:, v_axis] = r * np.sin(angles)
        vertices.append(ring)
        section_of.extend([k] * m)
    vertices = np.concatenate(vertices)
    triangles = []
    for k in range(len(stations) - 1):
        a0, b0 = k * m, (k + 1) * m
        for i in range(m):
            j = (i + 1) % m
            triangles.append([a0 + i, a0 + j, b0 + j])
            triangles.append([a0 + i, b0 + j, b0 + i])
    extra = []
    for end, base in ((0, 0), (1, (len(stations) - 1) * m)):
        pos = stations[0][0] if end == 0 else stations[-1][0]
        centre = np.zeros(3)
        centre[axis] = pos
        if end_points[end] is not None:
            centre = np.asarray(end_points[end], dtype=float)
        c = len(vertices) + len(extra)
        extra.append(centre)
        section_of.append(0 if end == 0 else len(stations) - 1)
        for i in range(m):
            j = (i + 1) % m
            triangles.append([c, base + j, base + i] if end == 0 else [c, base + i, base + j])
    vertices = np.concatenate([vertices, np.array(extra)])
    triangles = np.array(triangles, dtype=np.int64)
    if signed_volume(vertices, triangles) < 0:
        triangles = triangles[:, [0, 2, 1]]
    check_closed(vertices, triangles)
    return vertices, triangles, np.array(section_of)


def signed_volume(v: np.ndarray, t: np.ndarray) -> float:
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def mass_properties(v: np.ndarray, t: np.ndarray) -> _core.MassProperties:
    """The core's uniform-density mass properties of a closed mesh (metres)."""
    return _core.mass_properties(_core.TriangleMesh(v, t))


def centred(v: np.ndarray, t: np.ndarray) -> np.ndarray:
    """(V, 3) m: the vertices translated so the uniform-density centre of mass is the origin."""
    return v - np.asarray(mass_properties(v, t).center_of_mass)


def check_closed(v: np.ndarray, t: np.ndarray) -> None:
    """Every directed edge once and its reverse once: closed and consistently wound."""
    edges = {}
    for tri in t:
        for k in range(3):
            e = (int(tri[k]), int(tri[(k + 1) % 3]))
            edges[e] = edges.get(e, 0) + 1
    assert all(n == 1 for n in edges.values()), "an edge is used twice in one direction"
    assert all((b, a) in edges for a, b in edges), "an edge has no twin: the mesh is open"
    assert signed_volume(v, t) > 0


def write_object(
    folder: Path,
    name: str,
    v: np.ndarray,
    t: np.ndarray,
    colors: np.ndarray,
    comment: str,
    regions: list[dict],
    note: str,
    script: str,
) -> None:
    """Write a bundled object: ``<name>.ply`` and its thumb-region sidecar
    ``<name>.regions.json``.

    The mesh goes through ``_core.save_mesh`` as ASCII PLY, 7 significant digits declared
    ``float``, with per-vertex colours and comments saying what it is and which script made it:
    ASCII keeps the meshes readable and diffable, and the digits and the type are the ones every
    result was planned on.
    """
    _core.save_mesh(
        _core.TriangleMesh(v, t, np.asarray(colors, dtype=np.uint8)),
        str(folder / f"{name}.ply"),
        ascii=True,
        single_precision=True,
        significant_digits=7,
        comments=[comment, f"generated by scripts/{script}"],
    )
    doc = {
        "format": "taskwrench.thumb_regions/1",
        "mesh": f"{name}.ply",
        "note": note,
        "regions": regions,
    }
    (folder / f"{name}.regions.json").write_text(json.dumps(doc, indent=2) + "\n")


def region(name: str, color: tuple[int, int, int], *directions: str) -> dict:
    """One thumb region of a sidecar: the vertices painted ``color`` (RGB bytes), the thumb
    pointing along any of ``directions`` (``"+x"`` ...)."""
    return {
        "name": name,
        "color": "#{:02x}{:02x}{:02x}".format(*color),
        "directions": list(directions),
    }


def output_folders(argv: list[str] | None, doc: str) -> tuple[Path, Path]:
    """``(hands, objects)`` folders from a generator's command line (``--out ROOT``, default
    the repository's assets/), created."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "assets", help="assets folder")
    root = parser.parse_args(argv).out
    for folder in (root / "hands", root / "objects"):
        folder.mkdir(parents=True, exist_ok=True)
    return root / "hands", root / "objects"
