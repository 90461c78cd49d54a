"""The demonstration tools: meshes, mass properties and compound convex collision parts.

Each tool is a bundled mesh (``assets/objects/<name>.ply``, metres, the object frame of its TWC)
with a uniform density, so that its mass properties are those of the mesh (exact polyhedral
integrals) and its centre of mass is where the assets put it (the origin). Collision parts are
convex pieces cut from the mesh's own vertices (the convex hull of the vertices of one convex
section of the tool), or primitives of the same size where the mesh is a box.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from taskwrench import _core
from taskwrench.assets import asset_path

__all__ = ["TOOLS", "Tool", "load_tool"]


@dataclass
class Tool:
    """A tool ready for the recorder.

    Attributes
    ----------
    name : str
    model : taskwrench._core.ToolModel
        Collision parts and mass properties in the object frame.
    mass_properties : taskwrench._core.MassProperties
        From the C++ core (exact polyhedral integrals of the mesh at ``density``).
    density : float, kg/m^3
    mesh : str
        The bundled mesh it was made from.
    """

    name: str
    model: _core.ToolModel
    mass_properties: _core.MassProperties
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
        blade = (
            (v[:, 2] <= z_face + _EPS)
            & (sign * v[:, 0] > 0.003)
            & (np.abs(v[:, 1]) < 0.001)
            & (np.abs(v[:, 0]) < 0.0096)
        )
        parts.append(_hull(v, blade, margin=1e-4))
    return parts


def _bulb_parts(v):
    z0 = v[:, 2].min()
    base = v[:, 2] <= z0 + 0.025 + _EPS
    glass = v[:, 2] >= z0 + 0.025 - _EPS
    return [_hull(v, base), _hull(v, glass)]


#: The bundled tools: name -> (mesh, density kg/m^3, friction, parts builder). Densities give
#: everyday masses with a uniform solid (the assets are centred on the uniform-density COM): a
#: 4 g pencil, a 70 g knife, a 0.45 kg hammer, a 0.1 kg mouse, a 50 g adapter, a 30 g bulb
#: (hollow glass: a low density).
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
    loaded = _core.load_mesh(str(asset_path("objects", mesh)))
    v = np.asarray(loaded.vertices)
    mp = _core.mass_properties(loaded, density)
    model = _core.ToolModel(parts(v), mp.mass, mp.center_of_mass, mp.inertia, friction)
    return Tool(name, model, mp, density, mesh)
