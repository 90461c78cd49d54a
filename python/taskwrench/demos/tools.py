"""The demonstration tools: meshes, mass properties and compound convex collision parts.

Each tool is a bundled mesh (``assets/objects/<name>.ply``, metres, the object frame of its TWC)
with a uniform density, so that its mass properties are those of the mesh (exact polyhedral
integrals) and its centre of mass is where the assets put it (the origin). Collision parts are
convex pieces cut from the mesh's own vertices (the convex hull of the vertices of one convex
section of the tool), or primitives of the same size where the mesh is a box.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from taskwrench import _core
from taskwrench.assets import asset_path

__all__ = ["TOOLS", "MassProperties", "Tool", "load_tool", "mass_properties", "read_ply"]


def read_ply(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (V, 3) float and triangles (T, 3) int of an ASCII PLY (the assets' format).

    Raises
    ------
    ValueError
        Missing file, binary PLY, or faces that are not triangles.
    """
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"path: expected a PLY file, got no such file {p}")
    lines = p.read_text().splitlines()
    if not lines or lines[0].strip() != "ply":
        raise ValueError(f"path: expected a PLY file, got {p} without the 'ply' magic line")
    n_vertex = n_face = 0
    end = None
    for i, line in enumerate(lines):
        words = line.split()
        if words[:2] == ["format", "binary_little_endian"] or words[:2] == ["format",
                                                                             "binary_big_endian"]:
            raise ValueError(f"path: expected an ASCII PLY, got binary {p}")
        if words[:2] == ["element", "vertex"]:
            n_vertex = int(words[2])
        elif words[:2] == ["element", "face"]:
            n_face = int(words[2])
        elif words == ["end_header"]:
            end = i + 1
            break
    if end is None:
        raise ValueError(f"path: {p} has no end_header")
    v = np.array([[float(x) for x in lines[end + i].split()[:3]] for i in range(n_vertex)])
    faces = [lines[end + n_vertex + i].split() for i in range(n_face)]
    if any(f[0] != "3" for f in faces):
        raise ValueError(f"path: expected triangles only in {p}")
    t = np.array([[int(x) for x in f[1:4]] for f in faces], dtype=np.int64)
    return v, t


@dataclass(frozen=True)
class MassProperties:
    """Mass properties of a uniform solid.

    Attributes
    ----------
    mass : float, kg
    center_of_mass : (3,) float, m
    inertia : (3, 3) float, kg m^2 about the COM, mesh axes
    volume : float, m^3
    """

    mass: float
    center_of_mass: np.ndarray
    inertia: np.ndarray
    volume: float


def mass_properties(vertices: np.ndarray, triangles: np.ndarray, density: float) -> MassProperties:
    """Mass, COM and inertia of the solid a closed, outward-wound triangle mesh bounds.

    Exact integrals over the signed tetrahedra (origin, a, b, c); the same quantities as the C++
    ``mass_properties`` (mass_properties.hpp), which the Python package does not bind yet.
    """
    if not (np.isfinite(density) and density > 0):
        raise ValueError(f"density: expected a number > 0 (kg/m^3), got {density!r}")
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    det = np.einsum("ij,ij->i", a, np.cross(b, c))  # 6 x signed tetrahedron volume
    volume = det.sum() / 6.0
    if not volume > 0:
        raise ValueError(f"triangles: expected a closed outward-wound mesh, got volume {volume}")
    com = (det[:, None] * (a + b + c)).sum(0) / 24.0 / volume
    # Second moments of each tetrahedron about the origin: int x_i x_j dV =
    # det / 120 * (sum_k v_k,i v_k,j + (sum_k v_k,i)(sum_k v_k,j)).
    s = a + b + c
    second = (np.einsum("n,ni,nj->ij", det, a, a) + np.einsum("n,ni,nj->ij", det, b, b)
              + np.einsum("n,ni,nj->ij", det, c, c) + np.einsum("n,ni,nj->ij", det, s, s)) / 120.0
    second *= density
    mass = density * volume
    second_com = second - mass * np.outer(com, com)
    inertia = np.trace(second_com) * np.eye(3) - second_com
    return MassProperties(float(mass), com, 0.5 * (inertia + inertia.T), float(volume))


@dataclass
class Tool:
    """A tool ready for the recorder.

    Attributes
    ----------
    name : str
    model : taskwrench._core.ToolModel
        Collision parts and mass properties in the object frame.
    mass_properties : MassProperties
    density : float, kg/m^3
    mesh : str
        The bundled mesh it was made from.
    """

    name: str
    model: _core.ToolModel
    mass_properties: MassProperties
    density: float
    mesh: str
    notes: dict = field(default_factory=dict)


def _hull(v: np.ndarray, mask: np.ndarray, margin: float = 2e-4) -> _core.ShapePart:
    part = _core.ShapePart.convex_hull(np.ascontiguousarray(v[mask]))
    part.margin = margin
    return part


_EPS = 1e-7


def _pencil_parts(v):
    # Hexagonal body (one prism) and the sharpened tip (a pyramid from the first ring to the
    # point): each convex.
    z_cone = -0.0675
    return [_hull(v, v[:, 2] >= z_cone - _EPS), _hull(v, v[:, 2] <= z_cone + _EPS)]


def _knife_parts(v):
    x_h = v[:, 0].min() + 0.10  # handle/blade step
    handle = v[:, 0] <= x_h + _EPS  # the blade ring at the step lies inside the handle
    blade = (v[:, 0] >= x_h - _EPS) & (np.abs(v[:, 1]) <= 0.0009 + _EPS)
    return [_hull(v, handle), _hull(v, blade, margin=1e-4)]


def _hammer_parts(v):
    x_h = v[:, 0].min() + 0.28
    handle = v[:, 0] <= x_h + _EPS
    handle &= (np.abs(v[:, 2]) <= 0.015 + _EPS) & (np.abs(v[:, 1]) <= 0.011 + _EPS)
    return [_hull(v, handle), _hull(v, v[:, 0] >= x_h - _EPS)]


def _screwdriver_parts(v):
    z0 = v[:, 2].min()
    r = np.hypot(v[:, 0], v[:, 1])
    tip = v[:, 2] <= z0 + 0.015 + _EPS
    shaft = (v[:, 2] >= z0 + 0.015 - _EPS) & (v[:, 2] <= z0 + 0.14 + _EPS) & (r < 0.0031)
    handle = (v[:, 2] >= z0 + 0.14 - _EPS) & (r > 0.0031)
    return [_hull(v, tip, margin=1e-4), _hull(v, shaft), _hull(v, handle)]


def _mouse_parts(v):
    return [_hull(v, np.ones(len(v), bool))]  # the mouse's loft of convex domes is convex


def _plug_parts(v):
    # The body box (its bottom ring lies on the perimeter of the -z face) and the two blades.
    z_face = v[:, 2].min() + 0.0159
    perimeter = (np.abs(v[:, 0]) > 0.0196) | (np.abs(v[:, 1]) > 0.0146)
    parts = [_hull(v, (v[:, 2] >= z_face - _EPS) & perimeter)]
    for sign in (-1, 1):
        blade = (v[:, 2] <= z_face + _EPS) & (sign * v[:, 0] > 0.003) & \
                (np.abs(v[:, 1]) < 0.001) & (np.abs(v[:, 0]) < 0.0096)
        parts.append(_hull(v, blade, margin=1e-4))
    return parts


def _bulb_parts(v):
    z0 = v[:, 2].min()
    base = v[:, 2] <= z0 + 0.025 + _EPS
    glass = v[:, 2] >= z0 + 0.025 - _EPS
    return [_hull(v, base), _hull(v, glass)]


# name: (mesh, density kg/m^3, friction, parts builder). Densities give everyday masses with a
# uniform solid (the assets are centred on the uniform-density COM): a 4 g pencil, a 70 g knife,
# a 0.45 kg hammer, a 0.1 kg mouse, a 50 g adapter, a 30 g bulb (hollow glass: a low density).
TOOLS = {
    "pencil": ("pencil.ply", 650.0, 0.6, _pencil_parts),
    "knife": ("knife.ply", 2000.0, 0.6, _knife_parts),
    "hammer": ("hammer.ply", 1700.0, 0.6, _hammer_parts),
    "screwdriver": ("screwdriver.ply", 1200.0, 0.8, _screwdriver_parts),
    "mouse": ("mouse.ply", 600.0, 0.6, _mouse_parts),
    "plug": ("plug.ply", 800.0, 0.5, _plug_parts),
    "bulb": ("bulb.ply", 200.0, 0.7, _bulb_parts),
}


def load_tool(name: str) -> Tool:
    """The named tool with its collision parts and mass properties (object frame).

    Raises
    ------
    ValueError
        Unknown tool name (the message lists the known ones).
    """
    if name not in TOOLS:
        raise ValueError(f"tool: expected one of {', '.join(sorted(TOOLS))}, got {name!r}")
    mesh, density, friction, parts = TOOLS[name]
    v, t = read_ply(asset_path("objects", mesh))
    mp = mass_properties(v, t, density)
    model = _core.ToolModel(parts(v), mp.mass, mp.center_of_mass, mp.inertia, friction)
    return Tool(name, model, mp, density, mesh)
