"""Authors the tools of the demonstration tasks that scripts/make_assets.py does not make.

    .venv/bin/python scripts/make_task_assets.py

Writes assets/objects/{screwdriver,mouse,plug,bulb}.ply + .regions.json, in the format of the
pencil (ASCII PLY in metres with per-vertex colours; thumb regions painted green/blue as in the
paper's Fig. 8, grey elsewhere). Sizes come from FACTS.md. Every mesh is closed and outward-wound
(checked), built with the loft helpers of scripts/asset_meshes.py, and
translated so that its uniform-density centre of mass is the origin. A tool made of several
closed pieces (the plug's body and blades) is one PLY holding each closed piece.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import asset_meshes as ma

SCRIPT = Path(__file__).name
GREY, GREEN, BLUE = ma.GREY, ma.GREEN, ma.BLUE
STEEL = (170, 170, 190)


def regular(n: int, radius: float, phase: float = 0.0) -> np.ndarray:
    """A regular n-gon (corners, counter-clockwise) of circumradius `radius`."""
    a = phase + 2 * np.pi * np.arange(n) / n
    return np.column_stack([radius * np.cos(a), radius * np.sin(a)])


def merge(pieces):
    """One vertex/triangle list from several closed pieces."""
    vs, ts, off = [], [], 0
    for v, t in pieces:
        vs.append(v)
        ts.append(t + off)
        off += len(v)
    return np.concatenate(vs), np.concatenate(ts)


def box_piece(lo, hi):
    """A closed box from corner lo to corner hi, as a loft along z (so it is wound like the rest)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    c = (lo + hi) / 2
    half = (hi - lo) / 2
    rect = ma.rectangle(half[0], half[1])
    angles = ma.section_angles([rect], per_side=2)
    v, t, _ = ma.loft([(lo[2], rect), (hi[2], rect)], angles, axis=2)
    v[:, 0] += c[0]
    v[:, 1] += c[1]
    return v, t


def check_pieces(pieces):
    for v, t in pieces:
        ma.check_closed(v, t)


def make_screwdriver(objects: Path):
    """Flat-blade screwdriver, 0.24 m along z, tip (6 x 1 mm blade) at -z: handle 100 mm long,
    30 mm across (16-gon), shaft 6 mm across, 125 mm, tapering to the blade over the last 15 mm.
    Driving a screw = pushing along -z (the environment pushes back along +z) while twisting about
    z. Painted: the handle's side green, thumb along the axis (+-z), the way a power grasp wraps a
    handle; the shaft and the butt are not thumb sites."""
    handle = regular(16, 0.015)
    shaft = regular(16, 0.003)
    blade = ma.rectangle(0.003, 0.0005)
    angles = ma.section_angles([handle, shaft, blade], per_side=1)
    stations = [
        (0.0, blade),
        (0.015, shaft),
        (0.14, shaft),
        (0.14, handle * 0.8),
        (0.15, handle),
        (0.23, handle),
        (0.24, handle * 0.8),
    ]
    v, t, _ = ma.loft(stations, angles, axis=2)
    v = ma.centred(v, t)
    colors = np.tile(GREY, (len(v), 1))
    z0 = v[:, 2].min()
    on_handle = (v[:, 2] > z0 + 0.15 - 1e-9) & (v[:, 2] < z0 + 0.23 + 1e-9)
    colors[on_handle & (np.hypot(v[:, 0], v[:, 1]) > 0.0149 * math.cos(math.pi / 16))] = GREEN
    ma.write_object(
        objects,
        "screwdriver",
        v,
        t,
        colors,
        "taskwrench screwdriver: 0.24 m along z, 6 x 1 mm blade tip at -z, 30 mm handle",
        [ma.region("handle", GREEN, "+z", "-z")],
        "Thumb on the handle, along the axis (power grasp around the handle).",
        script=SCRIPT,
    )
    return v, t


def make_mouse(objects: Path):
    """Computer mouse, 0.117 (x, forward) x 0.063 (y) x 0.039 (z) m, flat base at -z: a loft of
    dome sections (flat bottom, elliptic top) whose width and height follow an egg-shaped plan,
    highest behind the middle like a palm rest. Painted: the two sides (+-y) green, thumb along
    +-x (gripping the sides, as in the paper's Fig. 15); the top (buttons, palm) blue, thumb
    along +-y."""
    length, width, height = 0.117, 0.063, 0.039
    base = -0.012  # the base plane in section coordinates (the section origin must be inside)
    xs = np.linspace(-length / 2, length / 2, 15)
    u = xs / (length / 2)
    plan = np.sqrt(np.clip(1 - u**2, 0, None)) ** 0.6 * (1 - 0.12 * u)  # wider at the back
    plan = np.maximum(plan, 0.35)
    top = height * (0.55 + 0.45 * np.sqrt(np.clip(1 - ((u + 0.15) / 1.15) ** 2, 0, None)))
    stations = []
    for x, w, h in zip(xs, plan, top):
        half_w = width / 2 * w
        k = np.linspace(0, np.pi, 9)
        dome = np.column_stack([half_w * np.cos(k), base + (h - 0.004) * np.sin(k) + 0.004])
        corners = np.vstack([dome, [[-half_w, base], [half_w, base]]])
        stations.append((x, corners))
    angles = ma.section_angles([s[1] for s in stations[:1]], per_side=2)
    v, t, _ = ma.loft(
        stations,
        np.sort(
            np.mod(
                np.concatenate([angles, np.linspace(0, 2 * np.pi, 24, endpoint=False)]), 2 * np.pi
            )
        ),
        axis=0,
    )
    v = ma.centred(v, t)
    colors = np.tile(GREY, (len(v), 1))
    zmin, zmax = v[:, 2].min(), v[:, 2].max()
    interior = np.abs(v[:, 0]) < length / 2 - 0.01
    side = interior & (v[:, 2] > zmin + 0.004) & (v[:, 2] < zmin + 0.6 * (zmax - zmin))
    side &= np.abs(v[:, 1]) > 0.5 * np.abs(v[:, 1]).max()
    topm = interior & (v[:, 2] > zmin + 0.75 * (zmax - zmin))
    colors[side] = GREEN
    colors[topm] = BLUE
    ma.write_object(
        objects,
        "mouse",
        v,
        t,
        colors,
        "taskwrench computer mouse: 0.117 x 0.063 x 0.039 m, x forward, base at -z",
        [
            ma.region("sides", GREEN, "+x", "-x"),
            ma.region("top", BLUE, "+y", "-y"),
        ],
        "Thumb on a side face (paper Fig. 15) or on the top.",
        script=SCRIPT,
    )
    return v, t


def make_plug(objects: Path):
    """Wall power adapter (NEMA 1-15): body 40 (x) x 30 (y) x 50 (z) mm, two blades 15.9 mm long
    (along -z), 6.3 mm wide (x), 1.5 mm thick (y), 12.7 mm apart, on the body's -z face.
    Inserting = pushing along -z. Three closed pieces in one PLY (the blades touch the body face).
    Painted: the body's large faces (+-y) green, thumb along +-x; its narrow faces (+-x) blue,
    thumb along +-y."""
    body = box_piece((-0.020, -0.015, 0.0), (0.020, 0.015, 0.050))
    blades = [
        box_piece((cx - 0.00315, -0.00075, -0.0159), (cx + 0.00315, 0.00075, 0.0))
        for cx in (-0.00635, 0.00635)
    ]
    pieces = [body] + blades
    check_pieces(pieces)
    v, t = merge(pieces)
    v = ma.centred(v, t)
    colors = np.tile(GREY, (len(v), 1))
    zb = v[:, 2].min() + 0.0159
    on_body = v[:, 2] > zb + 0.005
    colors[on_body & (np.abs(np.abs(v[:, 1]) - 0.015) < 1e-7)] = GREEN
    colors[on_body & (np.abs(np.abs(v[:, 0]) - 0.020) < 1e-7)] = BLUE
    colors[v[:, 2] < zb + 1e-9] = STEEL
    ma.write_object(
        objects,
        "plug",
        v,
        t,
        colors,
        "taskwrench power adapter (NEMA 1-15): body 40 x 30 x 50 mm, blades along -z",
        [
            ma.region("large faces", GREEN, "+x", "-x"),
            ma.region("narrow faces", BLUE, "+y", "-y"),
        ],
        "Thumb on the body, never on the blades.",
        script=SCRIPT,
    )
    return v, t


def bulb_profile(z: np.ndarray) -> np.ndarray:
    """Radius of the A19 bulb at height z (m, base at 0): E26 base 26 mm across for 25 mm, a neck
    widening to the 60 mm glass sphere centred at z = 0.080, closed at 0.110."""
    r = np.empty_like(z)
    base = z <= 0.025
    r[base] = 0.013
    neck = (z > 0.025) & (z <= 0.060)
    s = (z[neck] - 0.025) / 0.035
    r[neck] = 0.013 + (0.030 * math.sqrt(1 - (20 / 30) ** 2) - 0.013) * s**1.5
    glass = z > 0.060
    r[glass] = np.sqrt(np.clip(0.030**2 - (z[glass] - 0.080) ** 2, 0, None))
    return r


def make_bulb(objects: Path):
    """A19 light bulb, 110 mm along z, E26 screw base (26 mm across, 25 mm long) at -z, 60 mm glass.
    Screwing = twisting about z while pushing along -z. Painted: the glass's widest band green,
    thumb along +-z (fingertips around the equator, as in the paper's bulb task); the base is not a
    thumb site."""
    n = 24
    zs = np.concatenate([[0.0, 0.025], np.linspace(0.03, 0.06, 4), np.linspace(0.065, 0.105, 9)])
    stations = [(z, regular(n, r / math.cos(math.pi / n))) for z, r in zip(zs, bulb_profile(zs))]
    angles = ma.section_angles([stations[0][1]], per_side=1)
    v, t, _ = ma.loft(stations, angles, axis=2, end_points=(None, (0.0, 0.0, 0.110)))
    v = ma.centred(v, t)
    colors = np.tile(GREY, (len(v), 1))
    z_base = v[:, 2].min()
    band = np.abs(v[:, 2] - (z_base + 0.080)) < 0.0151
    colors[band] = GREEN
    ma.write_object(
        objects,
        "bulb",
        v,
        t,
        colors,
        "taskwrench A19 light bulb: 110 mm along z, E26 base (26 mm) at -z, 60 mm glass",
        [
            ma.region("glass equator", GREEN, "+z", "-z"),
        ],
        "Thumb on the glass near its equator; never on the screw base.",
        script=SCRIPT,
    )
    return v, t


def main(argv: list[str] | None = None) -> None:
    _, objects = ma.output_folders(argv, __doc__)
    for make in (make_screwdriver, make_mouse, make_plug, make_bulb):
        v, t = make(objects)
        print(
            f"{make.__name__[5:]:>11}: {len(v)} vertices, {len(t)} triangles, "
            f"volume {ma.mass_properties(v, t).volume * 1e6:.2f} cm^3, "
            f"extent {np.array2string(v.max(0) - v.min(0), precision=4)} m"
        )


if __name__ == "__main__":
    main()
