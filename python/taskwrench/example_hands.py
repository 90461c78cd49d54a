"""Generated third-party-style hands, for tests, benchmarks and the README's worked example.

Real hand files come in shapes the bundled ones do not: mesh collisions, no ``<mimic>`` tags,
other joint names, MJCF scenes with the hand mounted somewhere. These writers make such files
from the Barrett BH8-280 dimensions of FACTS.md (no file is copied from anywhere), so every test
can run the newcomer's path (``hand init`` then ``plan``) without a download.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull

from taskwrench import _core

__all__ = [
    "rounded_box_mesh",
    "write_barrett_urdf",
    "write_capsule_hand_mjcf",
    "write_parallel_gripper",
]

# Barrett BH8-280 links (FACTS.md; the same numbers as the box model, assets/hands/barrett_boxes.urdf).
PALM_BOX = ((0.089, 0.1095, 0.066), (0.0, 0.0, 0.033))  # full size, centre in the palm frame
KNUCKLE_BOX = ((0.02, 0.03, 0.014), (0.0, 0.05, 0.0269))
PROX_BOX = ((0.02, 0.018, 0.07), (0.0, 0.0, 0.035))
DIST_BOX = ((0.018, 0.016, 0.05), (0.0, 0.0, 0.025))


def rounded_box_mesh(
    size: tuple[float, float, float], radius: float = 0.002, points: int = 400
) -> tuple[np.ndarray, np.ndarray]:
    """A closed, outward-wound box of full ``size`` with edges rounded by ``radius``: the
    Minkowski sum of a smaller box and a ball, one vertex per direction of a Fibonacci sphere of
    ``points`` directions, so every vertex lies on the convex hull (as in a CAD link's mesh).

    Returns
    -------
    vertices : (points, 3) float, metres, centred at the origin
    triangles : (T, 3) int
    """
    half = np.asarray(size, dtype=float) / 2
    if np.any(half <= radius) or radius <= 0:
        raise ValueError(f"radius: expected 0 < radius < every half size {half}, got {radius}")
    i = np.arange(points) + 0.5
    phi, theta = np.arccos(1 - 2 * i / points), np.pi * (1 + 5**0.5) * i
    n = np.column_stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)])
    hull = ConvexHull(n)
    tri = hull.simplices.copy()
    # Outward winding: the normal of each triangle must point away from the centre.
    a, b, c = n[tri[:, 0]], n[tri[:, 1]], n[tri[:, 2]]
    flip = np.einsum("ij,ij->i", np.cross(b - a, c - a), a) < 0
    tri[flip] = tri[flip][:, ::-1]
    vertices = (half - radius) * np.sign(n) + radius * n
    return vertices, tri.astype(np.int32)


def _save(path: Path, vertices: np.ndarray, triangles: np.ndarray) -> None:
    _core.save_mesh(_core.TriangleMesh(vertices, triangles), str(path))


def _xyz(v) -> str:
    return " ".join(f"{float(x):.6g}" for x in v)


def write_barrett_urdf(
    folder: str | Path,
    *,
    shapes: str = "mesh",
    mimic: bool = False,
    radius: float = 0.002,
    points: int = 400,
    name: str = "bh8_mesh",
) -> Path:
    """A third-party-style Barrett BH8-280 URDF, by default with STL mesh collisions.

    Joint and link names follow the ``bh_j11_joint`` style of public Barrett models; each link is
    a finely meshed rounded box (``points`` hull vertices) of the bundled box's size.

    Parameters
    ----------
    folder : path
        Where the URDF and its ``meshes/`` go (created).
    shapes : {"mesh", "box"}
        "box" writes the same hand with box collisions of the same sizes (the reference the mesh
        hand's speed is measured against).
    mimic : bool, default False
        Write ``<mimic>`` tags (distal = proximal / 3, F2 spread = F1 spread). Without them every
        joint is a DOF of its own, as in the public model that has none.
    radius : float, m
        Edge rounding of the link meshes.
    points : int
        Vertices per link mesh (all on its convex hull).

    Returns
    -------
    Path of the URDF.
    """
    if shapes not in ("mesh", "box"):
        raise ValueError(f"shapes: expected 'mesh' or 'box', got {shapes!r}")
    folder = Path(folder)
    (folder / "meshes").mkdir(parents=True, exist_ok=True)
    boxes = {"palm": PALM_BOX, "knuckle": KNUCKLE_BOX, "prox": PROX_BOX, "dist": DIST_BOX}
    meshes = {}
    for key, (size, _) in {
        "palm": PALM_BOX,
        "knuckle": KNUCKLE_BOX,
        "prox": PROX_BOX,
        "dist": DIST_BOX,
    }.items():
        v, t = rounded_box_mesh(size, radius, points)
        _save(folder / "meshes" / f"{key}.stl", v, t)
        meshes[key] = f"meshes/{key}.stl"

    def link(name: str, key: str | None, centre=None) -> str:
        if key is None:
            return f'  <link name="{name}"/>\n'
        if shapes == "box":
            return (
                f'  <link name="{name}">\n    <collision>\n      <origin xyz="{_xyz(centre)}"/>\n'
                f'      <geometry><box size="{_xyz(boxes[key][0])}"/></geometry>\n'
                "    </collision>\n  </link>\n"
            )
        return (
            f'  <link name="{name}">\n    <collision>\n      <origin xyz="{_xyz(centre)}"/>\n'
            f'      <geometry><mesh filename="{meshes[key]}"/></geometry>\n'
            "    </collision>\n  </link>\n"
        )

    def joint(name, kind, parent, child, xyz, axis=None, lo=0.0, hi=0.0, follows=None, r=1.0):
        s = f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n'
        s += f'    <child link="{child}"/>\n    <origin xyz="{_xyz(xyz)}"/>\n'
        if axis is not None:
            s += f'    <axis xyz="{_xyz(axis)}"/>\n'
            s += f'    <limit lower="{lo}" upper="{hi}" effort="2" velocity="2"/>\n'
        if mimic and follows:
            s += f'    <mimic joint="{follows}" multiplier="{r}" offset="0"/>\n'
        return s + "  </joint>\n"

    body = link("bh_base_link", "palm", PALM_BOX[1])
    fingers = {1: (0.025, [0, 0, -1]), 2: (-0.025, [0, 0, 1]), 3: None}
    for f, spread in fingers.items():
        if spread is not None:
            body += link(f"bh_finger_{f}1_link", "knuckle", KNUCKLE_BOX[1])
            body += joint(
                f"bh_j{f}1_joint",
                "revolute",
                "bh_base_link",
                f"bh_finger_{f}1_link",
                [spread[0], 0, 0.0415],
                spread[1],
                0,
                3.141592654,
                follows="bh_j11_joint" if f == 2 else None,
            )
            parent, knuckle_xyz = f"bh_finger_{f}1_link", [0, 0.05, 0.0339]
        else:
            parent, knuckle_xyz = "bh_base_link", [0, -0.05, 0.0754]
        body += link(f"bh_finger_{f}2_link", "prox", PROX_BOX[1])
        body += link(f"bh_finger_{f}3_link", "dist", DIST_BOX[1])
        body += link(f"bh_finger_{f}_tip_link", None)
        # F3 faces F1 and F2 across the palm: its knuckle is turned half a turn about z.
        axis = [1, 0, 0] if spread is not None else [-1, 0, 0]
        body += joint(
            f"bh_j{f}2_joint",
            "revolute",
            parent,
            f"bh_finger_{f}2_link",
            knuckle_xyz,
            axis,
            0,
            2.443460953,
        )
        body += joint(
            f"bh_j{f}3_joint",
            "revolute",
            f"bh_finger_{f}2_link",
            f"bh_finger_{f}3_link",
            [0, 0, 0.07],
            axis,
            0,
            0.837758041,
            follows=f"bh_j{f}2_joint",
            r=1 / 3,
        )
        body += joint(
            f"bh_finger_{f}_tip_joint",
            "fixed",
            f"bh_finger_{f}3_link",
            f"bh_finger_{f}_tip_link",
            [0, 0, 0.05],
        )
    path = folder / f"{name}.urdf"
    path.write_text(f'<?xml version="1.0"?>\n<robot name="{name}">\n{body}</robot>\n')
    return path


def write_capsule_hand_mjcf(
    folder: str | Path, name: str = "capsule_hand", mount_joint: bool = False
) -> Path:
    """An MJCF scene with a three-finger capsule hand mounted on a post above a table, a free
    box on the table, and each finger's distal joint coupled to its proximal one by an actuated
    fixed tendon (as MJCF hands couple underactuated joints). ``mount_joint`` adds an arm's last two
    joints above the palm (a yaw at the post, a pitch in a wrist body).

    Returns
    -------
    Path of the ``.xml`` file.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    fingers = ""
    tendons = ""
    actuators = ""
    for k, (x, y, yaw) in enumerate([(0.025, 0.065, 0), (-0.025, 0.065, 0), (0.0, -0.065, 180)]):
        n = f"f{k + 1}"
        fingers += f"""
        <body name="{n}_prox" pos="{x} {y} 0.07" euler="0 0 {yaw}">
          <joint name="{n}_j1" type="hinge" axis="1 0 0" range="0 100"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.06" size="0.009"/>
          <body name="{n}_dist" pos="0 0 0.06">
            <joint name="{n}_j2" type="hinge" axis="1 0 0" range="0 90"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.04" size="0.008"/>
            <body name="{n}_tip" pos="0 0 0.048"/>
          </body>
        </body>"""
        tendons += f"""
    <fixed name="{n}_flex"><joint joint="{n}_j1" coef="1"/><joint joint="{n}_j2" coef="2"/></fixed>"""
        actuators += f"""
    <position name="{n}_act" tendon="{n}_flex" kp="5" ctrlrange="0 3.9"/>"""
    xml = f"""<mujoco model="{name}">
  <compiler angle="degree"/>
  <worldbody>
    <geom name="table" type="box" size="0.4 0.4 0.02" pos="0 0 -0.02"/>
    <body name="object" pos="0.2 0 0.05">
      <freejoint/>
      <geom type="box" size="0.02 0.02 0.05"/>
    </body>
    <body name="post" pos="0 0 0.3">{{mount}}
      <geom type="cylinder" size="0.02 0.1" contype="0" conaffinity="0"/>
      <body name="palm" pos="0 0 0.1" euler="180 0 0">
        <geom type="box" size="0.045 0.075 0.035" pos="0 0 0.035"/>
        <geom type="box" size="0.03 0.03 0.01" pos="0 0 -0.01" contype="0" conaffinity="0"/>{fingers}
      </body>
    </body>
  </worldbody>
  <tendon>{tendons}
  </tendon>
  <actuator>{actuators}
  </actuator>
</mujoco>
"""
    if mount_joint:
        # An arm's last two joints: a yaw at the post and a pitch in a wrist body that carries
        # the palm (the post's own joint is dropped with the root; the wrist's is not).
        xml = xml.replace("{mount}", '\n      <joint name="post_yaw" axis="0 0 1" range="-90 90"/>')
        xml = xml.replace(
            '<body name="palm" pos="0 0 0.1" euler="180 0 0">',
            '<body name="wrist" pos="0 0 0.1"><joint name="wrist_pitch" axis="1 0 0" '
            'range="-45 45"/><geom type="sphere" size="0.015" contype="0" conaffinity="0"/>'
            '<inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>\n'
            '      <body name="palm" pos="0 0 0" euler="180 0 0">',
        )
        xml = xml.replace("    </body>\n  </worldbody>", "    </body></body>\n  </worldbody>")
    path = folder / f"{name}.xml"
    path.write_text(xml.replace("{mount}", ""))
    return path


# A generated parallel gripper: a four-bar (parallelogram) linkage per jaw, the jaws on one motor.
GRIPPER_BASE = (0.07, 0.03, 0.04)  # full size, centred at (0, 0, 0.02) in the base frame
GRIPPER_BAR = 0.05  # m, driver and spring-link length (pivot to pivot)
GRIPPER_DRIVER_X = 0.02  # m, driver pivots at (+-x, 0, 0.04)
GRIPPER_SPRING_X = 0.008  # m, spring-link pivots, inside the drivers
GRIPPER_RANGE = (-0.5, 0.38)  # rad, open (the bars tilted outwards) to closed
GRIPPER_PAD = (0.008, 0.022, 0.04)  # full size of a pad, above its carrier's pivot


def write_parallel_gripper(folder: str | Path, *, kind: str = "urdf", name: str = "") -> Path:
    """A two-jaw parallel gripper whose jaws each ride on a four-bar (parallelogram) linkage, both
    on one motor: the structure of the Robotiq 2F-85, with its own dimensions.

    Per jaw: a *driver* bar turns on the base; the *follower* (the pad's carrier) turns at the
    driver's top; a *spring link* from the base closes the parallelogram, so the pad keeps its
    orientation while it moves in an arc (the follower turns back by the driver's angle, the
    spring link turns with it). The files state this the way third-party files do:

    * ``kind="urdf"``: the loop is cut (the spring link dangles) and written with ``<mimic>``
      tags: follower = -1 x driver, spring link = driver, and the two drivers mimic *each other*
      (a mimic cycle, as in a public 2F-85 URDF);
    * ``kind="mjcf"``: the loops are closed by ``connect`` equalities between each follower and
      its spring link, the drivers coupled by a joint equality, one position actuator on a
      tendon splitting its pull between them (as MuJoCo Menagerie's 2F-85 does); the followers
      and spring links are passive joints.

    Parameters
    ----------
    folder : path
        Created if missing.
    kind : {"urdf", "mjcf"}
    name : str, optional
        Model name; default ``fourbar_gripper`` (URDF) or ``fourbar_gripper_mjcf``.

    Returns
    -------
    Path of the ``.urdf`` or ``.xml`` file. The thumb is ``left_pad``.
    """
    if kind not in ("urdf", "mjcf"):
        raise ValueError(f"kind: expected 'urdf' or 'mjcf', got {kind!r}")
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    lo, hi = GRIPPER_RANGE
    bar, dx, sx = GRIPPER_BAR, GRIPPER_DRIVER_X, GRIPPER_SPRING_X
    link = dx - sx  # the coupler: follower pivot to the spring link's top
    pad = np.asarray(GRIPPER_PAD)
    if kind == "urdf":
        name = name or "fourbar_gripper"

        def box(size, xyz) -> str:
            return (
                f'    <collision>\n      <origin xyz="{_xyz(xyz)}"/>\n'
                f'      <geometry><box size="{_xyz(size)}"/></geometry>\n    </collision>\n'
            )

        def joint(jname, parent, child, xyz, axis, lo_, hi_, mimic=None, r=1.0) -> str:
            s = f'  <joint name="{jname}" type="revolute">\n    <parent link="{parent}"/>\n'
            s += f'    <child link="{child}"/>\n    <origin xyz="{_xyz(xyz)}"/>\n'
            s += f'    <axis xyz="{_xyz(axis)}"/>\n'
            s += f'    <limit lower="{lo_}" upper="{hi_}" effort="20" velocity="1"/>\n'
            if mimic:
                s += f'    <mimic joint="{mimic}" multiplier="{r}" offset="0"/>\n'
            return s + "  </joint>\n"

        body = (
            '  <link name="gripper_base">\n'
            + box(GRIPPER_BASE, (0, 0, GRIPPER_BASE[2] / 2))
            + "  </link>\n"
        )
        for side, sgn in (("right", 1.0), ("left", -1.0)):
            axis = (0, -sgn, 0)  # positive turns the bar's top towards the centre
            other = "left" if side == "right" else "right"
            body += f'  <link name="{side}_driver">\n'
            body += box((0.01, 0.02, bar), (0, 0, bar / 2)) + "  </link>\n"
            body += f'  <link name="{side}_spring_link">\n'
            body += box((0.006, 0.012, bar * 0.8), (0, 0, bar / 2)) + "  </link>\n"
            body += f'  <link name="{side}_follower">\n'
            body += box((link, 0.012, 0.006), (-sgn * link / 2, 0, 0)) + "  </link>\n"
            body += f'  <link name="{side}_pad">\n'
            body += box(pad, (0, 0, pad[2] / 2)) + "  </link>\n"
            body += joint(
                f"{side}_driver_joint",
                "gripper_base",
                f"{side}_driver",
                (sgn * dx, 0, GRIPPER_BASE[2]),
                axis,
                lo,
                hi,
                mimic=f"{other}_driver_joint",
            )
            body += joint(
                f"{side}_spring_link_joint",
                "gripper_base",
                f"{side}_spring_link",
                (sgn * sx, 0, GRIPPER_BASE[2]),
                axis,
                lo,
                hi,
                mimic=f"{side}_driver_joint",
            )
            body += joint(
                f"{side}_follower_joint",
                f"{side}_driver",
                f"{side}_follower",
                (0, 0, bar),
                axis,
                -hi,
                -lo,
                mimic=f"{side}_driver_joint",
                r=-1.0,
            )
            body += (
                f'  <joint name="{side}_pad_joint" type="fixed">\n'
                f'    <parent link="{side}_follower"/>\n    <child link="{side}_pad"/>\n'
                f'    <origin xyz="{_xyz((-sgn * (pad[0] / 2 + 0.001), 0, 0.003))}"/>\n'
                "  </joint>\n"
            )
        path = folder / f"{name}.urdf"
        path.write_text(f'<?xml version="1.0"?>\n<robot name="{name}">\n{body}</robot>\n')
        return path
    name = name or "fourbar_gripper_mjcf"
    bodies, eqs = "", ""
    for side, sgn in (("right", 1.0), ("left", -1.0)):
        axis = f"0 {-sgn:g} 0"
        px = -sgn * (pad[0] / 2 + 0.001)
        bodies += f"""
      <body name="{side}_driver" pos="{sgn * dx:g} 0 {GRIPPER_BASE[2]:g}">
        <joint name="{side}_driver_joint" axis="{axis}" range="{lo} {hi}"/>
        <geom type="box" size="0.005 0.01 {bar / 2:g}" pos="0 0 {bar / 2:g}"/>
        <body name="{side}_follower" pos="0 0 {bar:g}">
          <joint name="{side}_follower_joint" axis="{axis}" range="{-hi} {-lo}"/>
          <geom type="box" size="{link / 2:g} 0.006 0.003" pos="{-sgn * link / 2:g} 0 0"/>
          <body name="{side}_pad" pos="{px:g} 0 0.003">
            <geom type="box" size="{pad[0] / 2:g} {pad[1] / 2:g} {pad[2] / 2:g}" pos="0 0 {pad[2] / 2:g}"/>
          </body>
        </body>
      </body>
      <body name="{side}_spring_link" pos="{sgn * sx:g} 0 {GRIPPER_BASE[2]:g}">
        <joint name="{side}_spring_link_joint" axis="{axis}" range="{lo} {hi}"/>
        <geom type="box" size="0.003 0.006 {bar * 0.4:g}" pos="0 0 {bar / 2:g}"/>
      </body>"""
        eqs += f"""
    <connect body1="{side}_follower" body2="{side}_spring_link" anchor="{-sgn * link:g} 0 0"/>"""
    xml = f"""<mujoco model="{name}">
  <compiler angle="radian"/>
  <worldbody>
    <body name="gripper_base" pos="0 0 0.3">
      <geom type="box" size="{GRIPPER_BASE[0] / 2:g} {GRIPPER_BASE[1] / 2:g} {GRIPPER_BASE[2] / 2:g}" pos="0 0 {GRIPPER_BASE[2] / 2:g}"/>{bodies}
    </body>
  </worldbody>
  <tendon>
    <fixed name="split">
      <joint joint="right_driver_joint" coef="0.5"/>
      <joint joint="left_driver_joint" coef="0.5"/>
    </fixed>
  </tendon>
  <equality>{eqs}
    <joint joint1="right_driver_joint" joint2="left_driver_joint" polycoef="0 1 0 0 0"/>
  </equality>
  <actuator>
    <position name="jaws" tendon="split" kp="10" ctrlrange="{lo} {hi}"/>
  </actuator>
</mujoco>
"""
    path = folder / f"{name}.xml"
    path.write_text(xml)
    return path
