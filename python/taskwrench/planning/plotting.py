"""Pictures of planned grasps: a static matplotlib view, an interactive plotly view, Q-k curves.

All views draw in the object frame, in millimetres: the object mesh, the hand's collision shapes
at the grasp pose (boxes and cylinders as polygons), the contacts and their inward normals.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.planning.result import GraspResult, PlanResult

__all__ = ["grasp_html", "hand_polygons", "plot_grasp", "plot_q_k"]

MM = 1000.0  # figures are in millimetres: hand-sized objects read better than in metres
NORMAL_LENGTH = 0.015  # m, drawn length of a contact normal


def _as_grasp(item: GraspResult | PlanResult) -> GraspResult:
    if isinstance(item, PlanResult):
        return item.best
    if isinstance(item, GraspResult):
        return item
    raise ValueError(f"grasp: expected a GraspResult or PlanResult, got {type(item).__name__}")


def _box_faces(size: np.ndarray) -> list[np.ndarray]:
    h = np.asarray(size[:3]) / 2
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * h
    quads = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [corners[list(q)] for q in quads]


def _cylinder_faces(radius: float, length: float, segments: int = 16) -> list[np.ndarray]:
    a = np.linspace(0, 2 * np.pi, segments + 1)
    ring = np.column_stack([radius * np.cos(a), radius * np.sin(a)])
    z0, z1 = -length / 2, length / 2
    faces = []
    for i in range(segments):
        (x0, y0), (x1, y1) = ring[i], ring[i + 1]
        faces.append(np.array([[x0, y0, z0], [x1, y1, z0], [x1, y1, z1], [x0, y0, z1]]))
    for z in (z0, z1):
        faces.append(np.column_stack([ring[:-1], np.full(segments, z)]))
    return faces


def _sphere_faces(radius: float, segments: int = 8) -> list[np.ndarray]:
    th = np.linspace(0, np.pi, segments + 1)
    ph = np.linspace(0, 2 * np.pi, 2 * segments + 1)

    def p(t: float, f: float) -> list[float]:
        return [radius * np.sin(t) * np.cos(f), radius * np.sin(t) * np.sin(f), radius * np.cos(t)]

    return [
        np.array(
            [p(th[i], ph[j]), p(th[i + 1], ph[j]), p(th[i + 1], ph[j + 1]), p(th[i], ph[j + 1])]
        )
        for i in range(segments)
        for j in range(2 * segments)
    ]


def _hull_faces(points: np.ndarray) -> list[np.ndarray]:
    from scipy.spatial import ConvexHull

    if len(points) < 4:
        return []
    hull = ConvexHull(points)
    return [points[s] for s in hull.simplices]


def hand_polygons(hand: _core.HandModel, grasp: GraspResult) -> list[tuple[str, np.ndarray]]:
    """The hand's collision shapes at the grasp pose as polygons in the object frame.

    Returns
    -------
    list of (link name, (k, 3) float, m)
        One planar polygon per face (box faces, cylinder side quads and caps, sphere patches,
        convex-mesh hull triangles).
    """
    poses = hand.link_poses_from_joints(np.asarray(grasp.joints), np.asarray(grasp.wrist))
    out = []
    for shape in hand.collision_shapes:
        kind, size = shape["type"], np.asarray(shape["size"], dtype=float)
        if kind == "box":
            faces = _box_faces(size)
        elif kind == "cylinder":
            faces = _cylinder_faces(size[0], size[1])
        elif kind == "sphere":
            faces = _sphere_faces(size[0])
        else:
            faces = _hull_faces(np.asarray(shape["points"], dtype=float))
        T = poses[shape["link_index"]] @ np.asarray(shape["origin"])
        for f in faces:
            out.append((shape["link"], f @ T[:3, :3].T + T[:3, 3]))
    return out


def _new_figure(path: Any, figsize: tuple[float, float], dpi: int) -> Any:
    """A figure that never touches pyplot's backend when it is only written to a file (Agg via
    FigureCanvasAgg), and a pyplot figure when the caller wants it back (notebooks)."""
    if path is not None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=figsize, dpi=dpi)
        FigureCanvasAgg(fig)
        return fig
    import matplotlib.pyplot as plt

    return plt.figure(figsize=figsize, dpi=dpi)


def _set_equal(ax: Any, points: np.ndarray) -> None:
    points = points[np.all(np.isfinite(points), axis=1)]
    if len(points) == 0:
        raise ValueError("grasp: nothing finite to draw (object and hand poses are not finite)")
    lo, hi = points.min(axis=0), points.max(axis=0)
    c, r = (lo + hi) / 2, max((hi - lo).max() / 2, 1e-3)
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1))


def plot_grasp(
    grasp: GraspResult | PlanResult,
    hand: _core.HandModel,
    obj: _core.PlanningObject,
    path: str | Path | None = None,
    *,
    title: str | None = None,
    elev: float = 20.0,
    azim: float = -60.0,
    dpi: int = 110,
) -> Any:
    """A static 3-D picture of a grasp: object, hand collision shapes, contacts, inward normals.

    Parameters
    ----------
    grasp : GraspResult or PlanResult (its best grasp)
    hand : HandModel
    obj : PlanningObject
    path : path, optional
        Where to write the PNG (the figure is closed then); otherwise the figure is returned.
    title : str, optional
    elev, azim : float, degrees
        View direction.
    dpi : int

    Returns
    -------
    matplotlib Figure, or the path written.
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    g = _as_grasp(grasp)
    fig = _new_figure(path, (5.5, 5.5), dpi)
    ax = fig.add_subplot(projection="3d")
    v = np.asarray(obj.mesh.vertices) * MM
    tri = np.asarray(obj.mesh.triangles)
    ax.add_collection3d(Poly3DCollection(v[tri], facecolor="#d8b365", edgecolor="none", alpha=0.55))
    polys = hand_polygons(hand, g)
    ax.add_collection3d(
        Poly3DCollection(
            [p * MM for _, p in polys],
            facecolor="#7fa7d1",
            edgecolor="#2f4f6f",
            linewidth=0.3,
            alpha=0.35,
        )
    )
    p = g.contact_points * MM
    n = g.contact_normals * NORMAL_LENGTH * MM
    if len(p):
        ax.scatter(*p.T, color="#c0392b", s=14, depthshade=False, label="contacts")
        # Arrows end at the contact: the finger pushes along the inward normal into the object.
        ax.quiver(*(p - n).T, *n.T, color="#c0392b", linewidth=1.0, arrow_length_ratio=0.25)
    site = g.thumb_site * MM
    ax.scatter(*site, color="#27ae60", marker="*", s=60, depthshade=False, label="thumb site")
    everything = np.vstack([v, *[q * MM for _, q in polys]])
    _set_equal(ax, everything)
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    km = f"{g.k_m:.2f} N" if np.isfinite(g.k_m) else "inf"
    ax.set_title(
        title
        or f"{g.hand}, #{g.position}: Q({g.k:.2f} N) = {g.q:.3f}, "
        f"eps = {g.epsilon:.3f}, k_m = {km}",
        fontsize=8,
    )
    ax.legend(fontsize=7, loc="upper left")
    if path is None:
        return fig
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    return out


def grasp_html(
    grasp: GraspResult | PlanResult,
    hand: _core.HandModel,
    obj: _core.PlanningObject,
    path: str | Path | None = None,
    *,
    title: str | None = None,
) -> Any:
    """An interactive plotly view of a grasp (object, hand, contacts, normals).

    Needs plotly (in the ``test`` extras). Writes a self-contained HTML file when ``path`` is
    given (plotly.js embedded, so it opens offline) and returns the path; else the Figure.
    """
    try:
        import plotly.graph_objects as go
    except ImportError as error:  # plotly is optional
        raise ImportError("grasp_html needs plotly: pip install plotly") from error

    g = _as_grasp(grasp)
    v = np.asarray(obj.mesh.vertices) * MM
    t = np.asarray(obj.mesh.triangles)

    def mesh3d(vertices: np.ndarray, triangles: np.ndarray, **style: Any) -> Any:
        x, y, z = vertices.T
        i, j, k = triangles.T
        return go.Mesh3d(x=x, y=y, z=z, i=i, j=j, k=k, **style)

    data = [mesh3d(v, t, color="#d8b365", opacity=0.6, name="object")]
    # Each hand face becomes a fan of triangles; all of them go into one mesh trace.
    verts, faces, base = [], [], 0
    for _, poly in hand_polygons(hand, g):
        verts.append(poly * MM)
        faces += [(base, base + i, base + i + 1) for i in range(1, len(poly) - 1)]
        base += len(poly)
    data.append(
        mesh3d(
            np.vstack(verts),
            np.array(faces),
            color="#7fa7d1",
            opacity=0.4,
            name="hand",
            flatshading=True,
        )
    )
    p = g.contact_points * MM
    if len(p):
        tail = p - g.contact_normals * NORMAL_LENGTH * MM
        lines = np.full((3 * len(p), 3), np.nan)
        lines[0::3], lines[1::3] = tail, p
        data.append(
            go.Scatter3d(
                x=p[:, 0],
                y=p[:, 1],
                z=p[:, 2],
                mode="markers",
                marker={"size": 4, "color": "#c0392b"},
                name="contacts",
                text=list(g.contact_link_names),
            )
        )
        data.append(
            go.Scatter3d(
                x=lines[:, 0],
                y=lines[:, 1],
                z=lines[:, 2],
                mode="lines",
                line={"color": "#c0392b", "width": 4},
                name="inward normals",
            )
        )
        data.append(
            go.Cone(
                x=p[:, 0],
                y=p[:, 1],
                z=p[:, 2],
                u=g.contact_normals[:, 0],
                v=g.contact_normals[:, 1],
                w=g.contact_normals[:, 2],
                sizemode="absolute",
                sizeref=3,
                anchor="tip",
                showscale=False,
                colorscale=[[0, "#c0392b"], [1, "#c0392b"]],
                name="normal",
            )
        )
    km = f"{g.k_m:.2f} N" if np.isfinite(g.k_m) else "inf"
    fig = go.Figure(data=data)
    fig.update_layout(
        title=title
        or f"{g.hand}, #{g.position}: Q({g.k:.2f} N) = {g.q:.3f}, "
        f"epsilon = {g.epsilon:.3f}, k_m = {km}",
        scene={
            "aspectmode": "data",
            "xaxis_title": "x (mm)",
            "yaxis_title": "y (mm)",
            "zaxis_title": "z (mm)",
        },
    )
    if path is None:
        return fig
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.write_html(out, include_plotlyjs=True, full_html=True)
    return out


def plot_q_k(
    grasps: PlanResult | Sequence[GraspResult],
    path: str | Path | None = None,
    *,
    labels: Sequence[str] | None = None,
    title: str = "Task coverage Q(k)",
    dpi: int = 120,
) -> Any:
    """Q-k curves of several grasps with k0 marked (a dashed line at each grasp's ``k``).

    Parameters
    ----------
    grasps : PlanResult (all its grasps) or sequence of GraspResult
    path : path, optional
        PNG to write (the figure is then closed and the path returned); else the Figure.
    labels : sequence of str, optional
        Legend entries (default: "rank r: Q = ...").
    """
    items = list(grasps.grasps if isinstance(grasps, PlanResult) else grasps)
    if not items:
        raise ValueError("grasps: expected at least one grasp, got none")
    if labels is not None and len(labels) != len(items):
        raise ValueError(f"labels: expected {len(items)} labels, got {len(labels)}")
    fig = _new_figure(path, (5.5, 3.6), dpi)
    ax = fig.add_subplot()
    for i, g in enumerate(items):
        label = labels[i] if labels is not None else f"#{g.position}: Q = {g.q:.3f}"
        ax.plot(g.curve_ks, g.curve_q, label=label)
    for k0 in sorted({round(g.k, 12) for g in items}):
        ax.axvline(k0, color="grey", linestyle="--", linewidth=1)
        ax.annotate(
            f"k0 = {k0:.2f} N",
            (k0, 1.0),  # at the top: the legend takes the lower right, where curves are low
            xytext=(3, -10),
            textcoords="offset points",
            fontsize=8,
            color="grey",
        )
    ax.set_xlabel("k (N)")
    ax.set_ylabel("Q(k)")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    if path is None:
        return fig
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    return out
