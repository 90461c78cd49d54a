"""Pictures of planned grasps: a static matplotlib view, an interactive plotly view, Q-k curves.

All views draw in the object frame, in millimetres: the object mesh, the hand's collision shapes
at the grasp pose (boxes, cylinders and capsules as polygons, meshes as light translucent hulls
without edges), the contacts and their inward normals and the thumb site, drawn on top of
everything. A grasp PNG has three views (front: along +y; side: along -x; along the approach:
from the wrist towards the thumb site), each framed on the whole object and the contacts. The
HTML view draws the object from a copy decimated to at most ``HTML_TRIANGLES`` triangles
(vertex clustering) and loads plotly.js from a ``plotly.min.js`` written once beside it, so it
opens offline and stays small.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench._extras import import_extra
from taskwrench.io import atomic_write, save_figure
from taskwrench.planning.result import GraspResult, PlanResult

__all__ = [
    "decimate_mesh",
    "grasp_html",
    "grasp_views",
    "hand_polygons",
    "plot_grasp",
    "plot_hand_check",
    "plot_q_k",
]

MM = 1000.0  # figures are in millimetres: hand-sized objects read better than in metres
NORMAL_LENGTH = 0.015  # m, drawn length of a contact normal
VIEW_MARGIN = 0.03  # m, room around the contacts in the default view
HAND_FACE = "#7fa7d1"
HAND_EDGE = "#2f4f6f"
CHECK_FACE = "#c9dcf0"  # check pictures: light solids, so the pad frame and arrows read
CHECK_EDGE = "#8fa9c4"
HTML_TRIANGLES = 6000  # the object's triangles in the HTML view, at most


def decimate_mesh(
    vertices: np.ndarray, triangles: np.ndarray, max_triangles: int = HTML_TRIANGLES
) -> tuple[np.ndarray, np.ndarray]:
    """A display copy of a mesh with at most ``max_triangles`` triangles, by vertex clustering:
    vertices snap to the mean of their cell of a cubic grid (the cell grows until few enough
    triangles survive), triangles whose corners share a cell vanish.

    Parameters
    ----------
    vertices : (V, 3) float
    triangles : (T, 3) int
    max_triangles : int >= 1

    Returns
    -------
    vertices : (V', 3) float
    triangles : (T', 3) int, T' <= max_triangles (the input itself when it has few enough)
    """
    v = np.asarray(vertices, dtype=float)
    t = np.asarray(triangles, dtype=np.int64)
    if len(t) <= max_triangles or len(v) == 0:
        return v, t
    size = float(np.ptp(v, axis=0).max()) or 1.0
    cell = size / np.sqrt(max_triangles / 2.0)
    while True:
        keys = np.floor((v - v.min(axis=0)) / cell).astype(np.int64)
        _, cluster = np.unique(keys, axis=0, return_inverse=True)
        cluster = cluster.ravel()
        tri = cluster[t]
        keep = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
        tri = tri[keep]
        first = np.unique(np.sort(tri, axis=1), axis=0, return_index=True)[1]
        tri = tri[np.sort(first)]
        if len(tri) <= max_triangles:
            break
        cell *= 1.25
    counts = np.bincount(cluster, minlength=cluster.max() + 1).astype(float)
    centres = (
        np.column_stack(
            [np.bincount(cluster, weights=v[:, i], minlength=len(counts)) for i in range(3)]
        )
        / np.maximum(counts, 1.0)[:, None]
    )
    return centres, tri


def _as_grasp(item: GraspResult | PlanResult) -> GraspResult:
    if isinstance(item, PlanResult):
        return item.best
    if isinstance(item, GraspResult):
        return item
    raise ValueError(f"grasp: expected a GraspResult or PlanResult, got {type(item).__name__}")


def _box_faces(half_sizes: np.ndarray) -> list[np.ndarray]:
    h = np.asarray(half_sizes[:3])
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * h
    quads = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [corners[list(q)] for q in quads]


def _cylinder_faces(radius: float, half_length: float, segments: int = 16) -> list[np.ndarray]:
    a = np.linspace(0, 2 * np.pi, segments + 1)
    ring = np.column_stack([radius * np.cos(a), radius * np.sin(a)])
    z0, z1 = -half_length, half_length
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


def _capsule_faces(radius: float, half_length: float, segments: int = 12) -> list[np.ndarray]:
    # A cylinder side and two hemispheres of latitude rings: the rings share their points, so
    # the picture shows one smooth surface.
    a = np.linspace(0, 2 * np.pi, segments + 1)
    lat = np.linspace(0, np.pi / 2, segments // 3 + 1)
    faces = []
    for sign in (-1.0, 1.0):
        for i in range(len(lat) - 1):
            r0, r1 = radius * np.cos(lat[i]), radius * np.cos(lat[i + 1])
            z0 = sign * (half_length + radius * np.sin(lat[i]))
            z1 = sign * (half_length + radius * np.sin(lat[i + 1]))
            for j in range(segments):
                faces.append(
                    np.array(
                        [
                            [r0 * np.cos(a[j]), r0 * np.sin(a[j]), z0],
                            [r0 * np.cos(a[j + 1]), r0 * np.sin(a[j + 1]), z0],
                            [r1 * np.cos(a[j + 1]), r1 * np.sin(a[j + 1]), z1],
                            [r1 * np.cos(a[j]), r1 * np.sin(a[j]), z1],
                        ]
                    )
                )
    side = _cylinder_faces(radius, half_length, segments)[:segments]
    return side + faces


def _hull_faces(points: np.ndarray) -> list[np.ndarray]:
    from scipy.spatial import ConvexHull

    if len(points) < 4:
        return []
    hull = ConvexHull(points)
    return [points[s] for s in hull.simplices]


def _shape_faces(shape: dict[str, Any]) -> list[np.ndarray]:
    kind, h = shape["type"], np.asarray(shape["half_sizes"], dtype=float)
    if kind == "box":
        return _box_faces(h)
    if kind == "cylinder":
        return _cylinder_faces(h[0], h[1])
    if kind == "sphere":
        return _sphere_faces(h[0])
    if kind == "capsule":
        return _capsule_faces(h[0], h[1])
    return _hull_faces(np.asarray(shape["points"], dtype=float))


def hand_polygons_at(
    hand: _core.HandModel, joints: np.ndarray, wrist: np.ndarray | None = None
) -> list[tuple[str, np.ndarray, str]]:
    """The hand's collision shapes for the values of every joint and a wrist pose.

    Parameters
    ----------
    hand : HandModel
    joints : (n_joints,) float, rad or m
        Every joint's value (``hand.joint_positions(q)`` for actuated values q).
    wrist : (4, 4) float, optional
        Root pose (default identity).

    Returns
    -------
    list of (link name, (k, 3) float in m, shape type)
        One planar polygon per face.
    """
    poses = hand.link_poses_from_joints(np.asarray(joints, dtype=float), wrist)
    out = []
    for shape in hand.collision_shapes:
        T = poses[shape["link_index"]] @ np.asarray(shape["origin"])
        for f in _shape_faces(shape):
            out.append((shape["link"], f @ T[:3, :3].T + T[:3, 3], shape["type"]))
    return out


def hand_polygons(hand: _core.HandModel, grasp: GraspResult) -> list[tuple[str, np.ndarray]]:
    """The hand's collision shapes at the grasp pose as polygons in the object frame.

    Returns
    -------
    list of (link name, (k, 3) float, m)
        One planar polygon per face (box faces, cylinder side quads and caps, capsule and sphere
        patches, convex hull triangles).
    """
    return [
        (link, poly)
        for link, poly, _ in hand_polygons_at(hand, np.asarray(grasp.joints), grasp.wrist)
    ]


def _draw_hand(
    ax: Any,
    polys: list[tuple[str, np.ndarray, str]],
    alpha: float = 0.35,
    face: str = HAND_FACE,
    edge: str = HAND_EDGE,
) -> None:
    """Primitive shapes with thin edges; mesh hulls as light translucent surfaces without edges
    (their many small triangles would otherwise hide everything behind a dense wireframe)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    prim = [p * MM for _, p, kind in polys if kind != "convex_hull"]
    mesh = [p * MM for _, p, kind in polys if kind == "convex_hull"]
    if prim:
        ax.add_collection3d(
            Poly3DCollection(
                prim,
                facecolor=face,
                edgecolor=edge,
                linewidth=0.3,
                alpha=alpha,
                zorder=1,
            )
        )
    if mesh:
        ax.add_collection3d(
            Poly3DCollection(mesh, facecolor=face, edgecolor="none", alpha=0.25, zorder=1)
        )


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


def grasp_views(grasp: GraspResult) -> list[tuple[str, float, float]]:
    """The three views of a grasp picture: (name, elevation, azimuth) in degrees, matplotlib's
    convention (the camera sits at azimuth and elevation around the centre).

    Front looks along +y, side along -x; "along the approach" looks from the wrist towards the
    thumb site (from behind the hand, as the arm brings it)."""
    d = np.asarray(grasp.thumb_site, dtype=float) - np.asarray(grasp.wrist)[:3, 3]
    d = d / np.linalg.norm(d) if np.linalg.norm(d) > 1e-9 else np.array([0.0, 0.0, -1.0])
    elev = float(np.degrees(np.arcsin(np.clip(-d[2], -1, 1))))
    azim = float(np.degrees(np.arctan2(-d[1], -d[0])))
    return [("front", 0.0, -90.0), ("side", 0.0, 0.0), ("along the approach", elev, azim)]


def _margin_text(g: Any) -> str:
    """The contact margin and the robust scores of a grasp for a picture's title ("" when the
    plan recorded neither): a margin near the contact distance marks a grazing link."""
    text = ""
    if getattr(g, "contact_margin", None) is not None:
        text += f"\ncontact margin {1000 * g.contact_margin:+.2f} mm"
    if getattr(g, "robust_q", None) is not None:
        text += (
            f", robust Q {g.robust_q:.3f} (p10 {g.robust_q_p10:.3f}), "
            f"FC {100 * g.robust_fc:.0f} % of {g.robust_samples}"
        )
    return text


def plot_grasp(
    grasp: GraspResult | PlanResult,
    hand: _core.HandModel,
    obj: _core.PlanningObject,
    path: str | Path | None = None,
    *,
    title: str | None = None,
    dpi: int = 110,
) -> Any:
    """A static 3-D picture of a grasp in three views (:func:`grasp_views`): object, hand
    collision shapes, contacts, inward normals, each view framed on the whole object and the
    contacts.

    Parameters
    ----------
    grasp : GraspResult or PlanResult (its best grasp)
    hand : HandModel
    obj : PlanningObject
    path : path, optional
        Where to write the PNG (the figure is closed then); otherwise the figure is returned.
    title : str, optional
    dpi : int

    Returns
    -------
    matplotlib Figure (one 3-D axes per view), or the path written.
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    g = _as_grasp(grasp)
    fig = _new_figure(path, (13.5, 4.9), dpi)
    v = np.asarray(obj.mesh.vertices) * MM
    tri = np.asarray(obj.mesh.triangles)
    polys = hand_polygons_at(hand, np.asarray(g.joints), g.wrist)
    p = g.contact_points * MM
    n = g.contact_normals * NORMAL_LENGTH * MM
    site = g.thumb_site * MM
    # Framed on the whole object and the contacts (and the thumb site), with a margin; the
    # hand runs on past the frame where it is larger.
    focus = np.vstack([v, p, site[None, :]])
    lo, hi = focus.min(axis=0), focus.max(axis=0)
    centre = (lo + hi) / 2
    half = max((hi - lo).max() / 2, 1.0) + 0.25 * VIEW_MARGIN * MM
    for k, (name, elev, azim) in enumerate(grasp_views(g)):
        # Drawing order, not depth, decides what is on top: contacts and the site always show.
        ax = fig.add_subplot(1, 3, k + 1, projection="3d", computed_zorder=False)
        # The limits are set once (_set_equal); matplotlib's 3-D autoscaling on every added
        # collection is not needed and can overflow on its empty initial bounds.
        ax.set_autoscale_on(False)
        ax.add_collection3d(
            Poly3DCollection(v[tri], facecolor="#d8b365", edgecolor="none", alpha=0.55, zorder=0)
        )
        _draw_hand(ax, polys)
        if len(p):
            # Arrows end at the contact: the finger pushes along the inward normal.
            ax.quiver(
                *(p - n).T, *n.T, color="#c0392b", linewidth=1.0, arrow_length_ratio=0.25, zorder=5
            )
            ax.scatter(*p.T, color="#c0392b", s=16, depthshade=False, label="contacts", zorder=6)
        ax.scatter(
            *site, color="#27ae60", marker="*", s=80, depthshade=False, label="thumb site",
            zorder=7,
        )  # fmt: skip
        _set_equal(ax, np.vstack([centre - half, centre + half]))
        ax.view_init(elev=elev, azim=azim)
        ax.set_xlabel("x (mm)", fontsize=7)
        ax.set_ylabel("y (mm)", fontsize=7)
        ax.set_zlabel("z (mm)", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.set_title(name, fontsize=8)
        if k == 0:
            ax.legend(fontsize=7, loc="upper left")
    fig.subplots_adjust(left=0.01, right=0.97, bottom=0.03, top=0.9, wspace=0.08)
    km = f"{g.k_m:.2f} N" if np.isfinite(g.k_m) else "inf"
    fig.suptitle(
        title
        or f"{g.hand}, #{g.position}: Q({g.k:.2f} N) = {g.q:.3f}, "
        f"eps = {g.epsilon:.3f}, k_m = {km}{_margin_text(g)}",
        fontsize=9,
    )
    if path is None:
        return fig
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    return save_figure(fig, out)


def _check_postures(hand: _core.HandModel) -> tuple[np.ndarray, np.ndarray]:
    """Open and closed postures for the check picture: the fingers' closing DOFs at their open
    end and 60 % of the way to the other end; the thumb DOFs at the ends of the thumb presets."""
    from taskwrench.planning.models import THUMB_FRACTIONS

    lo, hi = np.asarray(hand.lower_limits), np.asarray(hand.upper_limits)
    lo_f, hi_f = np.where(np.isfinite(lo), lo, -np.pi / 2), np.where(np.isfinite(hi), hi, np.pi / 2)
    rate = _core.finger_closing_rates(hand)
    start = np.clip(np.zeros(hand.n_dofs), lo_f, hi_f)
    start = np.where(rate > 0, lo_f, np.where(rate < 0, hi_f, start))
    end = np.where(rate > 0, hi_f, np.where(rate < 0, lo_f, start))
    closed = start + 0.6 * (end - start)
    opened = start.copy()
    for i in hand.thumb_dofs:
        opened[i] = lo_f[i] + THUMB_FRACTIONS[0] * (hi_f[i] - lo_f[i])
        closed[i] = lo_f[i] + THUMB_FRACTIONS[1] * (hi_f[i] - lo_f[i])
    return opened, closed


def plot_hand_check(hand: _core.HandModel, path: str | Path | None = None, dpi: int = 110) -> Any:
    """The picture ``taskwrench hand init`` writes beside a drafted sidecar: the hand at an open
    and at a closed preshape, the thumb pad frame (pad point, its normal in red, ``pointing`` in
    green) and each finger's closing direction (blue arrows at the fingertips), palm frame, mm.

    Parameters
    ----------
    hand : HandModel
        A hand loaded with its sidecar.
    path : path, optional
        PNG to write (the path is returned); else the Figure.
    """
    from taskwrench.planning.draft import HandGeometry

    geo = HandGeometry.of(hand)
    names = list(hand.link_names)
    palm = names.index(hand.palm_link)
    fig = _new_figure(path, (10.0, 5.2), dpi)
    frame = np.asarray(hand.thumb_contact_frame)
    postures = _check_postures(hand)
    # One scale for both panels: the limits hold the hand in either posture.
    drawn = []
    for q in postures:
        poses = np.asarray(hand.link_poses(q))
        root = np.linalg.inv(poses[palm])  # draw in the palm frame
        drawn.append((q, poses, root, hand_polygons_at(hand, hand.joint_positions(q), root)))
    everything = [p * MM for *_, polys in drawn for _, p, _ in polys]
    cloud = np.vstack(everything) if everything else np.zeros((1, 3))
    # Pad frame and closing arrows scale with the hand: a quarter of its size, at least 20 mm.
    arrow = max(0.25 * float(np.ptp(cloud, axis=0).max()), 0.02 * MM)
    for k, (label, (q, poses, root, polys)) in enumerate(zip(("open", "closed"), drawn)):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d", computed_zorder=False)
        ax.set_autoscale_on(False)  # limits from _set_equal, as in plot_grasp
        _draw_hand(ax, polys, alpha=0.18, face=CHECK_FACE, edge=CHECK_EDGE)
        tip = root @ poses[names.index(hand.thumb_tip_link)] @ frame
        o = tip[:3, 3] * MM
        for col, color, name in ((0, "#c0392b", "pad normal"), (2, "#27ae60", "pointing")):
            d = tip[:3, col] * arrow
            ax.quiver(
                *o, *d, color=color, linewidth=2.2, arrow_length_ratio=0.2, zorder=6, label=name
            )
        ax.scatter(*o, color="#c0392b", s=20, depthshade=False, zorder=7)
        for finger in hand.fingers:
            chain = geo.chain(palm, names.index(finger["tip_link"])) or []
            if not chain:
                continue
            link = geo.geometry_link(chain)
            c = geo.centre(link)
            rate = np.asarray(finger["closing"])
            a = (root @ poses[link])[:3, :3] @ c + (root @ poses[link])[:3, 3]
            b_pose = root @ np.asarray(hand.link_poses(hand.clamp(q + 1e-3 * rate)))[link]
            b = b_pose[:3, :3] @ c + b_pose[:3, 3]
            d = b - a
            if np.linalg.norm(d) > 1e-12:
                d = d / np.linalg.norm(d) * 0.6 * arrow
                ax.quiver(
                    *(a * MM), *d, color="#2c5fa8", linewidth=1.2, arrow_length_ratio=0.3, zorder=5
                )
        _set_equal(ax, cloud)
        ax.view_init(elev=25, azim=-60)
        ax.set_title(f"{hand.name}: {label} preshape", fontsize=8)
        ax.set_xlabel("x (mm)", fontsize=7)
        ax.set_ylabel("y (mm)", fontsize=7)
        ax.set_zlabel("z (mm)", fontsize=7)
        if k == 0:
            ax.legend(fontsize=7, loc="upper left")
    fig.text(
        0.5,
        0.02,
        "blue: closing direction of each fingertip; red dot: thumb pad point",
        ha="center",
        fontsize=7,
    )
    if path is None:
        return fig
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    return save_figure(fig, out)


def grasp_html(
    grasp: GraspResult | PlanResult,
    hand: _core.HandModel,
    obj: _core.PlanningObject,
    path: str | Path | None = None,
    *,
    title: str | None = None,
) -> Any:
    """An interactive plotly view of a grasp (object, hand, contacts, normals).

    Needs plotly (in the ``test`` extras). Writes an HTML file when ``path`` is given and
    returns the path; else the Figure. The object is drawn from a decimated copy
    (:func:`decimate_mesh`), and the file loads plotly.js from ``plotly.min.js`` in its folder
    (written there once), so it opens offline and stays well under 1 MB.
    """
    go = import_extra("plotly.graph_objects", "interactive", "an interactive grasp view")

    g = _as_grasp(grasp)
    v, t = decimate_mesh(np.asarray(obj.mesh.vertices) * MM, np.asarray(obj.mesh.triangles))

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
        f"epsilon = {g.epsilon:.3f}, k_m = {km}{_margin_text(g).replace(chr(10), '<br>')}",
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
    # plotly.js (3.5 MB) once beside the views, not inside each; written whole to a temporary
    # file and renamed, like every output.
    script = out.parent / "plotly.min.js"
    if not script.exists():
        from plotly.offline import get_plotlyjs

        atomic_write(script, get_plotlyjs())
    return atomic_write(out, fig.to_html(include_plotlyjs="directory", full_html=True))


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
    return save_figure(fig, out)
