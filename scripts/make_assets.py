"""Regenerates the bundled hands and objects in assets/ from the numbers in FACTS.md.

    .venv/bin/python scripts/make_assets.py

Every file is authored here (numpy, and the core's save_mesh for the PLY files); nothing is copied
from another model. Outputs:

- assets/hands/barrett_bh8_280.urdf + .hand.json   Barrett BH8-280: capsule finger links with
  rounded pads, round knuckles, the palm plate as a convex hull (barrett_bh8_280_palm.ply)
- assets/hands/shadow_hand.urdf + .hand.json       Shadow Dexterous Hand (E series), 24 joints,
  capsule phalanges
- assets/hands/barrett_boxes.urdf, shadow_boxes.urdf (+ .hand.json)   the same hands with the
  box links of the first models, kept for comparison (bundled names barrett_boxes, shadow_boxes)
- assets/objects/{pencil,knife,hammer}.ply + .regions.json   painted thumb regions (Fig. 8)

The object meshes are lofts built with the helpers of scripts/asset_meshes.py.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from asset_meshes import (
    BLUE,
    GREEN,
    GREY,
    WOOD,
    centred,
    loft,
    mass_properties,
    output_folders,
    rectangle,
    region,
    section_angles,
    write_object,
)
from taskwrench import _core

SCRIPT = Path(__file__).name


def make_pencil(objects: Path):
    """Hexagonal pencil, 7 mm across flats, 175 mm long, axis z, sharpened (a hexagonal pyramid
    stands in for the cone) with its point at z = -0.0875 m, as python/taskwrench/examples.py
    assumes. Painted: the hexagonal body is green, the thumb pointing across the pencil (+-x,
    +-y, projected onto the surface: around the shaft), so the hand wraps the pencil as in the
    paper's Fig. 10(d-e); the sharpened wood and the far end are not thumb sites."""
    length, across_flats, cone = 0.175, 0.007, 0.020
    apothem = across_flats / 2
    circum = apothem / math.cos(math.pi / 6)
    hexagon = np.array(
        [[circum * math.cos(a), circum * math.sin(a)] for a in np.arange(6) * math.pi / 3]
    )
    angles = section_angles([hexagon], per_side=2)
    z0, z1 = -length / 2 + cone, length / 2
    zs = np.linspace(z0, z1, int(round((z1 - z0) / 0.005)) + 1)  # a section every 5 mm
    v, t, _ = loft(
        [(z, hexagon) for z in zs], angles, axis=2, end_points=((0.0, 0.0, -length / 2), None)
    )
    colors = np.tile(GREY, (len(v), 1))
    body = (
        (v[:, 2] >= z0 + 0.005 - 1e-9)
        & (v[:, 2] <= z1 - 0.015 + 1e-9)
        & (np.hypot(v[:, 0], v[:, 1]) > apothem - 1e-9)
    )
    colors[body] = GREEN
    colors[v[:, 2] < z0 + 1e-9] = WOOD
    write_object(
        objects,
        "pencil",
        v,
        t,
        colors,
        "taskwrench pencil: hexagonal, 7 mm across flats, 175 mm, axis z, tip at z = -0.0875",
        [region("body", GREEN, "+x", "-x", "+y", "-y")],
        "Thumb on the hexagonal body, pointing around the shaft so the hand wraps the pencil "
        "(paper Fig. 10(d-e)).",
        script=SCRIPT,
    )
    return v, t


def make_knife(objects: Path):
    """Table knife, 0.22 m along x: handle 0.10 m (15 mm thick in y, 20 mm tall in z), blade
    0.12 m (20 mm wide in z, 1.8 mm thick in y), edge at -z, spine at +z, so that cutting means
    pressing along -z and stroking along +x (paper Fig. 11) and butter spreading pushes on the
    blade faces (+-y). Translated so the uniform-density COM is the origin.
    Painted on the handle only (paper: 'the thumb placement is constrained to the handle'):
    sides (+-y faces) green with the thumb along +-z (wrapping the handle); the top (+z face)
    blue with the thumb along +-y or along the blade (+x)."""
    handle_len, blade_len = 0.10, 0.12
    handle = rectangle(0.0075, 0.010)  # (y, z) half sizes
    blade = rectangle(0.0009, 0.010)
    # The blade narrows over its last 20 mm to 0.4 of its section (a similar rectangle, so the
    # corners keep their angles and the taper is a frustum with flat faces).
    tip = 0.4 * blade
    angles = section_angles([handle, blade], per_side=3)
    xs_h = np.linspace(0.0, handle_len, 11)
    xs_b = np.linspace(handle_len, handle_len + blade_len - 0.02, 11)
    stations = (
        [(x, handle) for x in xs_h] + [(x, blade) for x in xs_b] + [(handle_len + blade_len, tip)]
    )
    v, t, _ = loft(stations, angles, axis=0)
    v = centred(v, t)
    colors = np.tile(GREY, (len(v), 1))
    x_end = v[:, 0].min() + handle_len
    on_handle = (v[:, 0] > v[:, 0].min() + 0.005 - 1e-9) & (v[:, 0] < x_end - 0.005 + 1e-9)
    side = on_handle & (np.abs(np.abs(v[:, 1]) - 0.0075) < 1e-7) & (np.abs(v[:, 2]) < 0.010 - 1e-7)
    top = on_handle & (np.abs(v[:, 2] - 0.010) < 1e-7)
    colors[side] = GREEN
    colors[top] = BLUE
    write_object(
        objects,
        "knife",
        v,
        t,
        colors,
        "taskwrench table knife: 0.22 m along x, blade 20 x 1.8 mm, handle 15 mm thick, edge at -z",
        [
            region("handle side", GREEN, "+z", "-z"),
            region("handle top", BLUE, "+y", "-y", "+x"),
        ],
        "Thumb on the handle only (paper sec. 3.1, knife tasks).",
        script=SCRIPT,
    )
    return v, t


def make_hammer(objects: Path):
    """Hammer: handle 0.28 m along x (30 mm tall in z, 22 mm thick in y), head at +x, 0.11 m
    along z, 25 mm thick in y, 30 mm along x; the striking face is the head's -z end, so the
    task's pressure is along +z (paper Fig. 12). Translated so the uniform-density COM is the
    origin. Painted like the paper's Fig. 8: handle sides (+-y) green, thumb along +-z; handle
    top and bottom (+-z) blue, thumb along +-y."""
    handle_len, head_x, head_z, head_y = 0.28, 0.030, 0.11, 0.025
    handle = rectangle(0.011, 0.015)  # (y, z)
    head = rectangle(head_y / 2, head_z / 2)
    angles = section_angles([handle, head], per_side=3)
    xs = np.linspace(0.0, handle_len, 29)  # a section every 10 mm
    stations = [(x, handle) for x in xs] + [(handle_len, head), (handle_len + head_x, head)]
    v, t, _ = loft(stations, angles, axis=0)
    v = centred(v, t)
    colors = np.tile(GREY, (len(v), 1))
    x0 = v[:, 0].min()
    on_handle = (v[:, 0] > x0 + 0.005) & (v[:, 0] < x0 + handle_len - 0.02)
    side = on_handle & (np.abs(np.abs(v[:, 1]) - 0.011) < 1e-7) & (np.abs(v[:, 2]) < 0.015 - 1e-7)
    top = on_handle & (np.abs(np.abs(v[:, 2]) - 0.015) < 1e-7)
    colors[side] = GREEN
    colors[top] = BLUE
    write_object(
        objects,
        "hammer",
        v,
        t,
        colors,
        "taskwrench hammer: handle 0.28 m along x, head 0.11 m along z at +x, striking face at -z",
        [
            region("handle side", GREEN, "+z", "-z"),
            region("handle top and bottom", BLUE, "+y", "-y"),
        ],
        "Like the paper's Fig. 8: green sides, thumb up/down; blue top, thumb front/back.",
        script=SCRIPT,
    )
    return v, t


# --------------------------------------------------------------------------------------------
# URDF
# --------------------------------------------------------------------------------------------


def fmt(values) -> str:
    return " ".join(f"{x:.10g}" for x in values)


class Urdf:
    def __init__(self, name: str, comment: str):
        self.lines = ['<?xml version="1.0"?>', f"<!-- {comment} -->", f'<robot name="{name}">']

    def link(self, name: str, boxes=(), cylinders=(), capsules=(), spheres=(), meshes=()):
        """boxes: (size xyz, centre xyz); cylinders and capsules: (radius, length, centre, rpy),
        a capsule's length between its cap centres (the pybullet / Drake ``<capsule>``, which
        the core's URDF reader takes); spheres: (radius, centre); meshes: (file, centre)."""
        self.lines.append(f'  <link name="{name}">')
        for size, centre in boxes:
            self.lines += [
                "    <collision>",
                f'      <origin xyz="{fmt(centre)}" rpy="0 0 0"/>',
                f'      <geometry><box size="{fmt(size)}"/></geometry>',
                "    </collision>",
            ]
        for radius, length, centre, rpy in cylinders:
            self.lines += [
                "    <collision>",
                f'      <origin xyz="{fmt(centre)}" rpy="{fmt(rpy)}"/>',
                f'      <geometry><cylinder radius="{radius:.10g}" length="{length:.10g}"/>'
                "</geometry>",
                "    </collision>",
            ]
        for radius, length, centre, rpy in capsules:
            self.lines += [
                "    <collision>",
                f'      <origin xyz="{fmt(centre)}" rpy="{fmt(rpy)}"/>',
                f'      <geometry><capsule radius="{radius:.10g}" length="{length:.10g}"/>'
                "</geometry>",
                "    </collision>",
            ]
        for radius, centre in spheres:
            self.lines += [
                "    <collision>",
                f'      <origin xyz="{fmt(centre)}" rpy="0 0 0"/>',
                f'      <geometry><sphere radius="{radius:.10g}"/></geometry>',
                "    </collision>",
            ]
        for filename, centre in meshes:
            self.lines += [
                "    <collision>",
                f'      <origin xyz="{fmt(centre)}" rpy="0 0 0"/>',
                f'      <geometry><mesh filename="{filename}"/></geometry>',
                "    </collision>",
            ]
        self.lines.append("  </link>")

    def joint(
        self,
        name,
        kind,
        parent,
        child,
        xyz,
        rpy=(0, 0, 0),
        axis=None,
        limits=None,
        mimic=None,
        effort=2.0,
        velocity=2.0,
    ):
        self.lines.append(f'  <joint name="{name}" type="{kind}">')
        self.lines.append(f'    <parent link="{parent}"/>')
        self.lines.append(f'    <child link="{child}"/>')
        self.lines.append(f'    <origin xyz="{fmt(xyz)}" rpy="{fmt(rpy)}"/>')
        if axis is not None:
            self.lines.append(f'    <axis xyz="{fmt(axis)}"/>')
        if limits is not None:
            self.lines.append(
                f'    <limit lower="{limits[0]:.10g}" upper="{limits[1]:.10g}" '
                f'effort="{effort:.10g}" velocity="{velocity:.10g}"/>'
            )
        if mimic is not None:
            self.lines.append(
                f'    <mimic joint="{mimic[0]}" multiplier="{mimic[1]:.12g}" '
                f'offset="{mimic[2]:.10g}"/>'
            )
        self.lines.append("  </joint>")

    def write(self, path: Path):
        path.write_text("\n".join(self.lines + ["</robot>"]) + "\n")


def deg(x: float) -> float:
    return math.radians(x)


# Barrett BH8-280 (FACTS.md). Palm frame: origin at the wrist mount, z out of the palm, F3 (the
# thumb) on the -y side, F1 (+x) and F2 (-x) on the +y side. Fingers straight along +z at zero
# (published models add joint offsets of a few degrees; we keep zero so that FK is hand-checkable).
BARRETT = {
    "pivot": (0.025, 0.0, 0.0415),  # spread pivots of F1/F2 (+-x)
    "knuckle": (0.0, 0.05, 0.0339),  # proximal joint from the pivot: 0.05 out, 0.0339 up
    "f3_knuckle": (0.0, -0.05, 0.0754),
    "proximal": 0.070,  # A2
    "distal": 0.050,  # A3
    "spread": (0.0, math.pi),
    "prox_limit": (0.0, deg(140)),
    "dist_limit": (0.0, deg(48)),
    "ratio": 1.0 / 3.0,
    "palm": (0.089, 0.1095, 0.066),
    "finger_width": 0.020,
    # The true-shape model (the default). FACTS.md gives the palm's extent (0.089 x 0.1095 m)
    # and the joint positions, not the shapes; the rest are assumptions, said here:
    # - the palm plate is round-ish: a stadium, two half discs of the 0.089 m width joined by the
    #   straight part that makes the 0.1095 m length (its convex hull, 10 segments per half
    #   disc), as tall as the box palm (0.066 m: the finger joints sit 9.4 mm above its top);
    # - each proximal joint sits in a round knuckle: a cylinder about the joint axis as wide as
    #   the finger (20 mm) and as thick as the proximal link (radius 9 mm); F3's is fixed to the
    #   palm, F1's and F2's turn with the spread;
    # - the finger links are capsules as thick as the box links (proximal 18 mm, distal 16 mm),
    #   their caps inside the joint-to-joint length, so the distal cap is the rounded fingertip
    #   pad ending at the tip frame. The thumb's pad point (sidecar) stays on the distal surface.
    "palm_segments": 10,
    "knuckle_radius": 0.009,
    "prox_radius": 0.009,
    "dist_radius": 0.008,
}


def stadium_prism(width: float, length: float, height: float, segments: int):
    """The palm plate: a stadium section in (x, y) (half discs of diameter `width` at +-y, the
    whole `length` along y) from z = 0 to `height`; a closed, outward-wound mesh whose vertices
    are all on its convex hull (the two cap centres aside). Returns vertices (V, 3), triangles."""
    r, half_straight = width / 2, (length - width) / 2
    theta = np.linspace(0.0, math.pi, segments + 1)
    ends = [
        np.column_stack([r * np.cos(t), sign * half_straight + r * np.sin(t)])
        for sign, t in ((+1, theta), (-1, theta + math.pi))
    ]
    corners = np.concatenate(ends)
    angles = section_angles([corners], per_side=1)
    v, t, _ = loft([(0.0, corners), (height, corners)], angles, axis=2)
    return v, t


def make_barrett(hands: Path, boxes: bool = False):
    """The Barrett BH8-280: true shapes (``barrett_bh8_280``) or the first box-link model
    (``barrett_boxes``, kept for comparison); the same kinematics and sidecar."""
    b = BARRETT
    stem = "barrett_boxes" if boxes else "barrett_bh8_280"
    u = Urdf(
        stem,
        (
            "Barrett BH8-280 with box links (the first bundled model, kept for comparison), "
            if boxes
            else "Barrett BH8-280, "
        )
        + "authored by scripts/make_assets.py from FACTS.md (no file copied). Units m, rad.",
    )
    px, py, pz = b["palm"]
    w = b["finger_width"]
    kx, ky, kz = b["knuckle"]
    # A cylinder along x (a finger joint's axis): z turned onto x.
    along_x = (0.0, math.pi / 2, 0.0)
    knuckle = (b["knuckle_radius"], w)
    if boxes:
        u.link("palm", boxes=[((px, py, pz), (0, 0, pz / 2))])
    else:
        palm_mesh = f"{stem}_palm.ply"
        v, t = stadium_prism(px, py, pz, b["palm_segments"])
        _core.save_mesh(
            _core.TriangleMesh(v, t),
            str(hands / palm_mesh),
            ascii=True,
            significant_digits=10,
            comments=[
                "Barrett BH8-280 palm plate (a stadium prism), metres",
                f"generated by scripts/{SCRIPT}",
            ],
        )
        f3 = b["f3_knuckle"]
        u.link(
            "palm",
            cylinders=[(*knuckle, f3, along_x)],
            meshes=[(palm_mesh, (0, 0, 0))],
        )
    fingers = [("f1", +1), ("f2", -1)]
    for name, side in fingers:
        pivot = (side * b["pivot"][0], b["pivot"][1], b["pivot"][2])
        if boxes:
            u.link(f"{name}_knuckle", boxes=[((w, 0.03, 0.014), (0, ky, kz - 0.007))])
        else:
            u.link(f"{name}_knuckle", cylinders=[(*knuckle, (kx, ky, kz), along_x)])
        # F1 spreads about -z (tip towards +x), F2 about +z (towards -x): one value, mirrored.
        u.joint(
            f"{name}_spread_joint",
            "revolute",
            "palm",
            f"{name}_knuckle",
            pivot,
            axis=(0, 0, -side),
            limits=b["spread"],
            effort=1.0,
            mimic=None if name == "f1" else ("f1_spread_joint", 1.0, 0.0),
        )
    chains = [
        ("f1", "f1_knuckle", b["knuckle"], (1, 0, 0)),
        ("f2", "f2_knuckle", b["knuckle"], (1, 0, 0)),
        ("f3", "palm", b["f3_knuckle"], (-1, 0, 0)),
    ]
    for name, parent, origin, axis in chains:
        # Positive proximal angle closes the finger towards the palm centre.
        if boxes:
            u.link(
                f"{name}_prox_link", boxes=[((w, 0.018, b["proximal"]), (0, 0, b["proximal"] / 2))]
            )
            u.link(
                f"{name}_dist_link",
                boxes=[((w * 0.9, 0.016, b["distal"]), (0, 0, b["distal"] / 2))],
            )
        else:
            for link, length, radius in (
                ("prox", b["proximal"], b["prox_radius"]),
                ("dist", b["distal"], b["dist_radius"]),
            ):
                u.link(
                    f"{name}_{link}_link",
                    capsules=[(radius, length - 2 * radius, (0, 0, length / 2), (0, 0, 0))],
                )
        u.link(f"{name}_tip")
        u.joint(
            f"{name}_prox_joint",
            "revolute",
            parent,
            f"{name}_prox_link",
            origin,
            axis=axis,
            limits=b["prox_limit"],
            effort=2.4,
        )
        u.joint(
            f"{name}_dist_joint",
            "revolute",
            f"{name}_prox_link",
            f"{name}_dist_link",
            (0, 0, b["proximal"]),
            axis=axis,
            limits=b["dist_limit"],
            effort=1.0,
            mimic=(f"{name}_prox_joint", b["ratio"], 0.0),
        )
        u.joint(
            f"{name}_tip_joint", "fixed", f"{name}_dist_link", f"{name}_tip", (0, 0, b["distal"])
        )
    u.write(hands / f"{stem}.urdf")
    sidecar = {
        "format": "taskwrench.hand/1",
        "name": "Barrett BH8-280, box links" if boxes else "Barrett BH8-280",
        "urdf": f"{stem}.urdf",
        "palm_link": "palm",
        "thumb": {
            "tip_link": "f3_tip",
            "note": "F3 has no spread joint; its pad faces +y of its links (the palm centre).",
            "contact_point": [0.0, 0.008, -0.012],
            "contact_normal": [0.0, 1.0, 0.0],
            "pointing": [0.0, 0.0, 1.0],
        },
        "fingers": [
            {"name": n, "tip_link": f"{n}_tip", "closing": {f"{n}_prox_joint": 1.0}}
            for n in ("f1", "f2", "f3")
        ],
        "grasp_types": {
            "power": {"palm_contact": True},
            "precision": {"fingertips_only": True},
        },
        "clutch": {
            "note": "TorqueSwitch breakaway: while free, distal = ratio * proximal (the URDF "
            "mimic); once the proximal link is stopped by contact, the distal joint "
            "keeps closing on its own up to distal_limit.",
            "pairs": [
                {"proximal": f"{n}_prox_joint", "distal": f"{n}_dist_joint"}
                for n in ("f1", "f2", "f3")
            ],
            "ratio": b["ratio"],
            "distal_limit": b["dist_limit"][1],
        },
    }
    (hands / f"{stem}.hand.json").write_text(json.dumps(sidecar, indent=2) + "\n")


# Shadow Dexterous Hand, E series (FACTS.md). Palm frame: z along the fingers, the palm's front
# (where the fingers close) at -y, first finger at +x. Fingers flex about +x (towards -y).
SHADOW = {
    "knuckles": {"ff": (0.033, 0.0, 0.095), "mf": (0.011, 0.0, 0.099), "rf": (-0.011, 0.0, 0.095)},
    "lf_metacarpal": (-0.033, 0.0, 0.0207),
    "lf_knuckle": (0.0, 0.0, 0.0658),
    "lf_axis": (0.574, 0.0, 0.819),
    "thumb_base": (0.034, -0.0086, 0.029),
    "proximal": 0.045,
    "middle": 0.025,
    "distal": 0.026,
    "th_proximal": 0.038,
    "th_middle": 0.032,
    "th_distal": 0.0275,  # not in FACTS.md: an authored estimate, about a finger's distal
    # The true-shape model (the default): capsule phalanges as thick as the box links were
    # (FACTS.md gives lengths, not thicknesses: these are assumptions), their caps inside each
    # joint-to-joint length so the distal cap is the rounded fingertip ending at the tip frame.
    # Radii, m: finger proximal, middle, distal; thumb proximal, middle, distal. The thumb's
    # distal radius keeps its pad point (sidecar, 8 mm off the axis) on the surface.
    "radii": {"proximal": 0.009, "middle": 0.008, "distal": 0.007},
    "th_radii": {"th_proximal": 0.009, "th_middle": 0.0085, "th_distal": 0.008},
    "forearm_to_wrist": (0.0, -0.010, 0.213),
    "wrist_to_palm": (0.0, 0.0, 0.034),
}


def phalanx(u: Urdf, name: str, length: float, radius: float) -> None:
    """A link along +z from its joint: a capsule within [0, length]."""
    u.link(name, capsules=[(radius, length - 2 * radius, (0, 0, length / 2), (0, 0, 0))])


def finger_chain(u: Urdf, f: str, parent: str, origin, j4_axis, boxes: bool, s=SHADOW):
    F = f.upper()
    if boxes:
        u.link(f"{f}knuckle", boxes=[((0.014, 0.014, 0.010), (0, 0, 0))])
        u.link(f"{f}proximal", boxes=[((0.018, 0.018, s["proximal"]), (0, 0, s["proximal"] / 2))])
        u.link(f"{f}middle", boxes=[((0.016, 0.016, s["middle"]), (0, 0, s["middle"] / 2))])
        u.link(f"{f}distal", boxes=[((0.015, 0.014, s["distal"]), (0, 0, s["distal"] / 2))])
    else:
        # The knuckle: a ball as wide as its box was (14 mm) at the joint.
        u.link(f"{f}knuckle", spheres=[(0.007, (0, 0, 0))])
        for part in ("proximal", "middle", "distal"):
            phalanx(u, f"{f}{part}", s[part], s["radii"][part])
    u.link(f"{f}tip")
    u.joint(
        f"{F}J4",
        "revolute",
        parent,
        f"{f}knuckle",
        origin,
        axis=j4_axis,
        limits=(deg(-20), deg(20)),
    )
    u.joint(
        f"{F}J3",
        "revolute",
        f"{f}knuckle",
        f"{f}proximal",
        (0, 0, 0),
        axis=(1, 0, 0),
        limits=(deg(-15), deg(90)),
    )
    u.joint(
        f"{F}J2",
        "revolute",
        f"{f}proximal",
        f"{f}middle",
        (0, 0, s["proximal"]),
        axis=(1, 0, 0),
        limits=(0.0, deg(90)),
    )
    # The real hand couples J1 and J2 through one tendon (J0 = J1 + J2); the mimic J1 = J2 is
    # the usual rigid stand-in.
    u.joint(
        f"{F}J1",
        "revolute",
        f"{f}middle",
        f"{f}distal",
        (0, 0, s["middle"]),
        axis=(1, 0, 0),
        limits=(0.0, deg(90)),
        mimic=(f"{F}J2", 1.0, 0.0),
    )
    u.joint(f"{F}tip", "fixed", f"{f}distal", f"{f}tip", (0, 0, s["distal"]))


SHADOW_SYNERGY_JOINTS = [
    "FFJ4",
    "FFJ3",
    "FFJ2",
    "MFJ4",
    "MFJ3",
    "MFJ2",
    "RFJ4",
    "RFJ3",
    "RFJ2",
    "LFJ5",
    "LFJ4",
    "LFJ3",
    "LFJ2",
    "THJ5",
    "THJ4",
    "THJ3",
    "THJ2",
    "THJ1",
]


def shadow_synergies():
    """Two postural synergies in the spirit of Santello et al. 1998 (authored, not fitted):
    1) flexion/extension: all fingers flex together, ulnar fingers a little more, the thumb
       rotates in and flexes; 2) abduction/adduction: the fingers spread apart while the thumb
       opens away from the palm and the proximal joints extend slightly. Orthonormal rows."""
    s1 = {
        "FFJ3": 0.8,
        "FFJ2": 0.8,
        "MFJ3": 0.9,
        "MFJ2": 0.9,
        "RFJ3": 1.0,
        "RFJ2": 1.0,
        "LFJ5": 0.4,
        "LFJ3": 1.1,
        "LFJ2": 1.1,
        "THJ5": 0.3,
        "THJ4": 0.6,
        "THJ2": 0.2,
        "THJ1": 0.6,
    }
    s2 = {
        "FFJ4": 1.0,
        "MFJ4": 0.3,
        "RFJ4": 0.8,
        "LFJ4": 1.0,
        "LFJ5": 0.3,
        "THJ5": -0.5,
        "THJ4": -0.8,
        "FFJ3": -0.2,
        "MFJ3": -0.2,
        "RFJ3": -0.2,
        "LFJ3": -0.2,
    }
    b = np.array([[d.get(j, 0.0) for j in SHADOW_SYNERGY_JOINTS] for d in (s1, s2)])
    b[0] /= np.linalg.norm(b[0])
    b[1] -= b[1].dot(b[0]) * b[0]
    b[1] /= np.linalg.norm(b[1])
    mean = {
        "FFJ3": 0.3,
        "FFJ2": 0.3,
        "MFJ3": 0.3,
        "MFJ2": 0.3,
        "RFJ3": 0.3,
        "RFJ2": 0.3,
        "LFJ5": 0.1,
        "LFJ3": 0.3,
        "LFJ2": 0.3,
        "THJ5": 0.4,
        "THJ4": 0.6,
        "THJ1": 0.3,
    }
    return [mean.get(j, 0.0) for j in SHADOW_SYNERGY_JOINTS], b.round(6).tolist()


def make_shadow(hands: Path, boxes: bool = False):
    """The Shadow hand: capsule phalanges (``shadow_hand``) or the first box-link model
    (``shadow_boxes``, kept for comparison); the same kinematics and sidecar."""
    s = SHADOW
    stem = "shadow_boxes" if boxes else "shadow_hand"
    u = Urdf(
        stem,
        "Shadow Dexterous Hand (E series)"
        + (" with box links (the first bundled model, kept for comparison)" if boxes else "")
        + ", authored by scripts/make_assets.py from FACTS.md (no file copied). Units m, rad.",
    )
    u.link("forearm", cylinders=[(0.04, 0.18, (0, 0, 0.09), (0, 0, 0))])
    if boxes:
        u.link("wrist", boxes=[((0.05, 0.03, 0.03), (0, 0, 0.015))])
    else:
        # The wrist: a capsule across the hand (x), its box's 50 mm width and 30 mm thickness.
        u.link("wrist", capsules=[(0.015, 0.02, (0, 0, 0.015), (0, math.pi / 2, 0))])
    # The palm is a flat plate on the real hand too: it stays a box (84 x 24 x 88 mm), and so
    # does the little finger's metacarpal, a movable part of that plate.
    u.link("palm", boxes=[((0.084, 0.024, 0.088), (0, 0, 0.044))])
    u.joint(
        "WRJ2",
        "revolute",
        "forearm",
        "wrist",
        s["forearm_to_wrist"],
        axis=(0, 1, 0),
        limits=(deg(-30), deg(10)),
        effort=10.0,
    )
    u.joint(
        "WRJ1",
        "revolute",
        "wrist",
        "palm",
        s["wrist_to_palm"],
        axis=(1, 0, 0),
        limits=(deg(-40), deg(28)),
        effort=30.0,
    )
    # Positive J4 spreads a finger away from the middle finger (MF's towards FF).
    for f, axis in (("ff", (0, 1, 0)), ("mf", (0, 1, 0)), ("rf", (0, -1, 0))):
        finger_chain(u, f, "palm", s["knuckles"][f], axis, boxes)
    u.link("lfmetacarpal", boxes=[((0.018, 0.018, 0.06), (0, 0, 0.03))])
    u.joint(
        "LFJ5",
        "revolute",
        "palm",
        "lfmetacarpal",
        s["lf_metacarpal"],
        axis=s["lf_axis"],
        limits=(0.0, deg(45)),
    )
    finger_chain(u, "lf", "lfmetacarpal", s["lf_knuckle"], (0, -1, 0), boxes)
    # Thumb: base rotated 45 degrees about y; THJ5 turns the thumb about its base axis, THJ4
    # and THJ3 swing it across the palm, THJ2 and THJ1 flex it (pad towards local -x).
    if boxes:
        u.link("thbase", boxes=[((0.012, 0.012, 0.012), (0, 0, 0))])
        u.link(
            "thproximal", boxes=[((0.018, 0.018, s["th_proximal"]), (0, 0, s["th_proximal"] / 2))]
        )
        u.link("thhub")
        u.link("thmiddle", boxes=[((0.017, 0.017, s["th_middle"]), (0, 0, s["th_middle"] / 2))])
        u.link("thdistal", boxes=[((0.016, 0.016, s["th_distal"]), (0, 0, s["th_distal"] / 2))])
    else:
        u.link("thbase", spheres=[(0.006, (0, 0, 0))])
        phalanx(u, "thproximal", s["th_proximal"], s["th_radii"]["th_proximal"])
        u.link("thhub")
        phalanx(u, "thmiddle", s["th_middle"], s["th_radii"]["th_middle"])
        phalanx(u, "thdistal", s["th_distal"], s["th_radii"]["th_distal"])
    u.link("thtip")
    u.joint(
        "THJ5",
        "revolute",
        "palm",
        "thbase",
        s["thumb_base"],
        rpy=(0, math.pi / 4, 0),
        axis=(0, 0, -1),
        limits=(deg(-60), deg(60)),
    )
    u.joint(
        "THJ4", "revolute", "thbase", "thproximal", (0, 0, 0), axis=(1, 0, 0), limits=(0.0, deg(70))
    )
    u.joint(
        "THJ3",
        "revolute",
        "thproximal",
        "thhub",
        (0, 0, s["th_proximal"]),
        axis=(1, 0, 0),
        limits=(deg(-12), deg(12)),
    )
    u.joint(
        "THJ2",
        "revolute",
        "thhub",
        "thmiddle",
        (0, 0, 0),
        axis=(0, -1, 0),
        limits=(deg(-40), deg(40)),
    )
    u.joint(
        "THJ1",
        "revolute",
        "thmiddle",
        "thdistal",
        (0, 0, s["th_middle"]),
        axis=(0, -1, 0),
        limits=(deg(-15), deg(90)),
    )
    u.joint("THtip", "fixed", "thdistal", "thtip", (0, 0, s["th_distal"]))
    u.write(hands / f"{stem}.urdf")

    mean, basis = shadow_synergies()
    sidecar = {
        "format": "taskwrench.hand/1",
        "name": "Shadow Dexterous Hand (E series)" + (", box links" if boxes else ""),
        "urdf": f"{stem}.urdf",
        "palm_link": "palm",
        "thumb": {
            "tip_link": "thtip",
            "note": "The thumb pad faces local -x of its distal link (THJ1 flexes towards it).",
            "contact_point": [-0.008, 0.0, -0.010],
            "contact_normal": [-1.0, 0.0, 0.0],
            "pointing": [0.0, 0.0, 1.0],
        },
        "fingers": [
            {
                "name": f,
                "tip_link": f"{f}tip",
                "closing": {f"{f.upper()}J3": 1.0, f"{f.upper()}J2": 1.0},
            }
            for f in ("ff", "mf", "rf", "lf")
        ]
        + [{"name": "th", "tip_link": "thtip", "closing": {"THJ4": 0.5, "THJ2": 0.3, "THJ1": 1.0}}],
        "grasp_types": {
            "power": {"palm_contact": True, "preshape": {"THJ4": 1.0, "THJ5": 0.5}},
            "precision": {
                "fingertips_only": True,
                "preshape": {"THJ4": 1.1, "THJ5": 0.7, "FFJ3": 0.4, "MFJ3": 0.4},
            },
        },
        "synergies": {
            "note": "Authored approximations of the first two postural synergies of Santello, "
            "Flanders and Soechting 1998 (flexion/extension, abduction/adduction); "
            "q = clamp(mean + basis^T c), rad. Not fitted to data.",
            "joints": SHADOW_SYNERGY_JOINTS,
            "mean": mean,
            "basis": basis,
        },
    }
    (hands / f"{stem}.hand.json").write_text(json.dumps(sidecar, indent=2) + "\n")


def main(argv: list[str] | None = None) -> None:
    hands, objects = output_folders(argv, __doc__)
    for boxes in (False, True):
        make_barrett(hands, boxes)
        make_shadow(hands, boxes)
    for make in (make_pencil, make_knife, make_hammer):
        v, t = make(objects)
        props = mass_properties(v, t)
        print(
            f"{make.__name__[5:]:>7}: {len(v)} vertices, {len(t)} triangles, "
            f"volume {props.volume * 1e6:.2f} cm^3, "
            f"COM {np.array2string(np.asarray(props.center_of_mass), precision=4)}"
        )


if __name__ == "__main__":
    main()
