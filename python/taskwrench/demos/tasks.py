"""Scripted demonstrations of the paper's tasks, with human-like variability, all seeded.

Each task is a tool, a static environment, coupling gains and a generator of operator
trajectories. A generator draws, from its own random stream, what a person varies between and
within demonstrations: speed (a random time warp), pressure (a pressing depth behind the contact
surface, so force = Kp * depth by the coupling spring, modulated by slow noise), path noise (slow
tremor on position and orientation) and pauses. Demonstration i of seed S always uses the stream
``numpy.random.default_rng([S, i])``, so it does not depend on how many demonstrations are asked.

Frames follow the assets: the pencil's and screwdriver's tips at -z, the knife along x with its
edge at -z, the hammer's striking face at -z on its head at +x, the mouse's base, the plug's
blades and the bulb's base at -z. World: z up, the working surface at z = 0.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from taskwrench import _core
from taskwrench.demos.operator_path import (
    KNOT_RATE,
    OperatorPath,
    ease,
    path_trajectory,
    place,
    time_warp,
)
from taskwrench.demos.stroke_font import WORDS, resample_polyline, word_polyline
from taskwrench.demos.tools import Tool
from taskwrench.demos.trajectory import Trajectory, smooth_noise

__all__ = ["TASKS", "Task", "resolve_task"]


@dataclass(frozen=True)
class Task:
    """A demonstration task.

    Attributes
    ----------
    name : str
    tool : str
        Name of the tool (taskwrench.demos.tools.TOOLS).
    description : str
    stiffness : float, N/m
        Linear coupling stiffness Kp: a pressing depth d gives about Kp d of force.
    angular_frequency : float, rad/s
        Natural frequency of the rotational coupling (Kr = omega^2 I, Coupling.for_tool); high
        enough that the contact torques tilt the tool only a few degrees, and omega h << 2 for
        the explicit 1 kHz loop.
    environment : callable(Tool) -> taskwrench._core.Environment
    generate : callable(Tool, numpy.random.Generator) -> Trajectory
    paper_force : float or None, N
        The force scale the paper reports (FACTS.md), for comparison.
    """

    name: str
    tool: str
    description: str
    stiffness: float
    angular_frequency: float
    environment: Callable[[Tool], _core.Environment]
    generate: Callable[[Tool, np.random.Generator], Trajectory]
    paper_force: float | None = None
    parameters: dict = field(default_factory=dict)

    def coupling(self, tool: Tool) -> _core.Coupling:
        """The coupling gains for ``tool`` (critically damped, inertia-scaled rotation)."""
        return _core.Coupling.for_tool(tool.model, self.stiffness, self.angular_frequency)


# ------------------------------------------------------------------------------ helpers
def _bounds(tool: Tool) -> tuple[np.ndarray, np.ndarray]:
    pts = np.concatenate([np.asarray(p.shape.points) for p in tool.model.parts])
    return pts.min(0), pts.max(0)


def _contact_stiffness(
    task: Task, tool: Tool, local, R: Rotation, direction=(0.0, 0.0, 1.0)
) -> float:
    """Stiffness (N/m) the coupling offers at an object point pushed along a world direction.

    The linear spring Kp and the rotational spring Kr (a push at lever r turns the tool by
    Kr^-1 (r x n) (r x n)) act in series: 1 / k = 1 / Kp + (r x n)^T Kr_world^-1 (r x n). A
    pressing depth of force / k then gives the intended force at a contact far from the COM
    (a knife's edge, a hammer's face), where the rotational spring dominates.
    """
    c = task.coupling(tool)
    Rm = R.as_matrix()
    r = Rm @ (np.asarray(local, float) - np.asarray(tool.model.center_of_mass))
    n = np.asarray(direction, float) / np.linalg.norm(direction)
    m = np.cross(r, n)
    kr_world = Rm @ np.asarray(c.angular_stiffness) @ Rm.T
    return 1.0 / (1.0 / c.linear_stiffness + m @ np.linalg.solve(kr_world, m))


# ------------------------------------------------------------------------------ pencil


def _pencil_env(tool: Tool) -> _core.Environment:
    paper = _core.ShapePart.plane([0, 0, 1])
    paper.friction = 0.5  # x the pencil's 0.6: graphite on paper, mu about 0.3
    return _core.Environment([paper])


def _pencil(tool: Tool, rng: np.random.Generator) -> Trajectory:
    tip = np.array([0.0, 0.0, _bounds(tool)[0][2]])
    tilt = math.radians(rng.uniform(25, 40))
    heading = math.radians(rng.uniform(-15, 15))
    R = Rotation.from_euler("zx", [heading, tilt])  # leaning back toward the writer (-y)
    height = rng.uniform(0.006, 0.010)
    speed = rng.uniform(0.025, 0.045)  # m/s along the stroke
    force = rng.uniform(1.6, 2.1)  # N, this writer's habitual pressure
    # The tip is held by friction while it writes, which pins the lever the rotational spring
    # would otherwise add in series: the linear stiffness sets the pressure.
    kp = TASKS["pencil_writing"].stiffness
    path = OperatorPath([0, 0, 0.004], R, depth=-0.003)
    x0 = 0.0
    for _ in range(rng.integers(2, 4)):
        word = WORDS[rng.integers(len(WORDS))]
        poly = word_polyline(word, height, slant=rng.uniform(0.1, 0.3))
        poly[:, 0] += x0
        pts = resample_polyline(poly, 0.0005)
        path.move(rng.uniform(0.3, 0.5), point=[pts[0, 0], pts[0, 1], 0.0])
        path.move(0.15, depth=force / kp)  # pen down
        dist = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
        duration = dist[-1] / speed
        u = time_warp(rng, duration)
        times = u * duration
        xy = np.column_stack([np.interp(u * dist[-1], dist, pts[:, k]) for k in range(2)])
        # Pressure rises on down-strokes (the hand pushes as it pulls the pencil toward itself).
        down = np.gradient(xy[:, 1]) < 0
        depth = force / kp * (1.0 + 0.25 * down)
        path.follow(times[1:], np.column_stack([xy[1:], np.zeros(len(xy) - 1)]), depth[1:])
        path.move(0.15, depth=-0.003)  # pen up
        path.pause(rng.uniform(0.1, 0.5))
        x0 = poly[:, 0].max() + rng.uniform(0.005, 0.010)
    return path_trajectory(path, tip, rng, noise_m=0.0002, noise_rad=0.02, pressure_noise=0.2)


# ------------------------------------------------------------------------------ knife
def _knife_geometry(tool: Tool):
    lo, hi = _bounds(tool)
    return lo[0] + 0.10, hi[0]  # handle/blade step, tip (object x)


def _knife_cut_env(tool: Tool) -> _core.Environment:
    # A cutting board (z = 0) and the food on it, with the kerf the blade has cut so far: two
    # walls 2.6 mm apart around the 1.8 mm blade. The knife is pitched tip down, so it bears on
    # the end of its full-height edge (object x = x_h + 0.10), the point _knife_cut steers over
    # world x in [-0.02, 0.02]; the blade then spans [x - 0.10, x] and the walls, over
    # [-0.07, -0.025], stay clear of the handle's face and the blade's end.
    xc, half = -0.0475, 0.0225
    board = _core.ShapePart.plane([0, 0, 1])
    board.friction = 0.9  # x 0.6: the blade drags through fibre, mu about 0.55
    parts = [board]
    for side in (-1, 1):
        wall = _core.ShapePart.box([half, 0.02, 0.0075], [xc, side * (0.0013 + 0.02), 0.0075])
        wall.friction = 0.5
        parts.append(wall)
    return _core.Environment(parts)


def _knife_cut(tool: Tool, rng: np.random.Generator) -> Trajectory:
    x_h, x_tip = _knife_geometry(tool)
    edge = np.array([x_h + 0.10, 0.0, -0.010])  # end of the full-height edge (_knife_cut_env)
    # Pitched tip down by 2-5 degrees (the handle clears the board), rolled a little.
    R0 = Rotation.from_euler(
        "yx", [math.radians(rng.uniform(2, 5)), math.radians(rng.uniform(-1.5, 1.5))]
    )
    kp = _contact_stiffness(TASKS["knife_cutting"], tool, edge, R0)
    force = rng.uniform(4.5, 5.5)  # N of edge pressure on the forward (cutting) stroke
    stroke = rng.uniform(0.03, 0.04)  # from x = -0.02: within the kerf's +-20 mm reach
    path = OperatorPath([-0.02, 0, 0.003], R0, depth=-0.002)
    path.move(0.3, depth=0.3 * force / kp)
    for _ in range(rng.integers(5, 9)):
        speed = rng.uniform(0.08, 0.15)
        # Cutting stroke forward (+x) pressing hard, then back lightly.
        path.move(
            stroke / speed, point=[-0.02 + stroke, 0, 0], depth=force * rng.uniform(0.85, 1.1) / kp
        )
        path.move(0.5 * stroke / speed, point=[-0.02, 0, 0], depth=0.25 * force / kp)
        if rng.random() < 0.4:
            path.pause(rng.uniform(0.1, 0.4))
    path.move(0.3, depth=-0.002)
    return path_trajectory(path, edge, rng, noise_m=0.0002, noise_rad=0.005)


def _butter_env(tool: Tool) -> _core.Environment:
    # A slice of bread under the blade (its top at z = 0); the handle, 6.6 mm thicker than the
    # blade on each face, stays beyond the slice's edge.
    # _butter puts the blade point x = (x_h + x_tip) / 2 + 0.01 at world x = 0, so the blade
    # spans world x in [-0.07, 0.05] and the slice covers [-0.05, 0.06].
    x_h, x_tip = _knife_geometry(tool)
    bread = _core.ShapePart.box([0.5 * (x_tip - x_h) - 0.005, 0.08, 0.01], [0.005, 0.0, -0.01])
    bread.friction = 0.5  # x 0.6 = 0.3: buttered bread
    return _core.Environment([bread])


def _butter(tool: Tool, rng: np.random.Generator) -> Trajectory:
    x_h, x_tip = _knife_geometry(tool)
    force = rng.uniform(1.1, 1.5)
    face = rng.choice([-1.0, 1.0])
    path = None
    for _ in range(rng.integers(4, 7)):
        # The +y face down is Rx(-90 deg); the -y face down is Rx(+90 deg). Object +z then
        # points along world +y or -y: the spreading stroke slides along the object's +z.
        R = Rotation.from_euler("xy", [-face * 90.0, rng.uniform(-0.5, 0.5)], degrees=True)
        contact = np.array([0.5 * (x_h + x_tip) + 0.01, face * 0.0009, 0.0])
        kp = _contact_stiffness(TASKS["butter_spreading"], tool, contact, R)
        y0 = -face * 0.04
        if path is None:
            path = OperatorPath([0, y0, 0.004], R, depth=-0.004)
        else:
            path.move(0.6, point=[0, y0, 0.004], depth=-0.004, rotation=R)  # lift and turn over
        path.move(0.25, point=[0, y0, 0.0], depth=force / kp)
        speed = rng.uniform(0.06, 0.12)
        length = rng.uniform(0.05, 0.08)
        path.move(
            length / speed,
            point=[0, y0 + face * length, 0.0],
            depth=force * rng.uniform(0.9, 1.15) / kp,
        )
        path.move(0.2, depth=-0.004)
        path.pause(rng.uniform(0.05, 0.3))
        face = -face
    return _butter_trajectory(path, x_h, x_tip, rng)


def _butter_trajectory(path: OperatorPath, x_h, x_tip, rng) -> Trajectory:
    t, p, d, R = path.arrays()
    wobble = 1.0 + 0.12 * smooth_noise(rng, t, 1.0, 2.0)[:, 0]
    d = np.where(d > 0, d * np.clip(wobble, 0.3, None), d)
    # The face that is down is the one whose outward normal (object +-y) points to world -z.
    down_y = np.sign(-R.apply([0.0, 1.0, 0.0])[:, 2])
    local = np.column_stack(
        [np.full(len(t), 0.5 * (x_h + x_tip) + 0.01), down_y * 0.0009, np.zeros(len(t))]
    )
    target = p - np.outer(d, [0, 0, 1]) + smooth_noise(rng, t, 0.0002, 3.0, 3)
    R = Rotation.from_rotvec(smooth_noise(rng, t, 0.004, 2.0, 3)) * R
    return Trajectory.from_rotations(t, place(R, local, target), R)


# ------------------------------------------------------------------------------ hammer
def _hammer_env(tool: Tool) -> _core.Environment:
    # A wooden board: compliant contact, so a blow is a force pulse of a few ms rather than one
    # rigid-body impulse step.
    board = _core.ShapePart.plane([0, 0, 1])
    board.friction = 0.6
    board.contact_stiffness = 2.0e4
    board.contact_damping = 60.0
    return _core.Environment([board])


def _hammer(tool: Tool, rng: np.random.Generator) -> Trajectory:
    lo, hi = _bounds(tool)
    face = np.array([hi[0] - 0.015, 0.0, lo[2]])  # centre of the striking face
    pivot_local = np.array([lo[0] + 0.03, 0.0, 0.0])  # the wrist, near the handle's end
    lever = np.linalg.norm(face - pivot_local)
    yaw = Rotation.from_euler("z", rng.uniform(-10, 10), degrees=True)
    kp = _contact_stiffness(TASKS["hammer_striking"], tool, face, yaw)
    # Knots of the swing angle phi about the wrist (head raised for phi > 0); the follow-through
    # to phi = -depth / lever drives the face below the board, which sets the press after the blow.
    t, phi = [0.0], [math.radians(5)]

    def seg(duration, phi1, profile=ease):
        n = max(int(round(duration * KNOT_RATE)), 2)
        w = profile(np.linspace(0, 1, n)[1:])
        a0 = phi[-1]
        for wi in w:
            t.append(t[-1] + duration / (n - 1))
            phi.append(a0 + wi * (phi1 - a0))

    for _ in range(rng.integers(6, 10)):
        raise_to = math.radians(rng.uniform(8, 15))
        seg(rng.uniform(0.3, 0.5), raise_to)
        seg(rng.uniform(0.05, 0.25), raise_to)  # aim
        # The blow: accelerating down (s^2 profile, fast at impact) through the contact angle.
        force = rng.uniform(6.0, 10.0)
        depth = force / kp
        seg(rng.uniform(0.16, 0.25), -depth / lever, profile=lambda s: s**2)
        seg(rng.uniform(0.15, 0.35), -depth / lever)  # press on the nail
        seg(0.15, math.radians(3))
    t, phi = np.array(t), np.array(phi)
    R = yaw * Rotation.from_euler("y", -phi[:, None])
    # The face touches the board (z = 0) at phi = 0; phi < 0 drives it below (the press).
    pivot_world = -yaw.apply(face - pivot_local)
    local = np.tile(pivot_local, (len(t), 1))
    target = np.tile(pivot_world, (len(t), 1)) + smooth_noise(rng, t, 0.0005, 2.0, 3)
    R = Rotation.from_rotvec(smooth_noise(rng, t, 0.01, 2.0, 3)) * R
    return Trajectory.from_rotations(t, place(R, local, target), R)


# ------------------------------------------------------------------------------ screwdriver
_SLOT_HALF = 0.0008  # half width of the screw's slot (the blade is 1 mm thick)
_SLOT_DEPTH = 0.001


def _screw_env(tool: Tool) -> _core.Environment:
    # A slotted screw head that does not turn (a tight screw): the slot's bottom takes the axial
    # push, its walls the driving torque.
    bottom = _core.ShapePart.plane([0, 0, 1], [0, 0, -_SLOT_DEPTH])
    bottom.friction = 0.5
    parts = [bottom]
    for side in (-1, 1):
        wall = _core.ShapePart.box(
            [0.006, 0.005, _SLOT_DEPTH / 2], [0, side * (_SLOT_HALF + 0.005), -_SLOT_DEPTH / 2]
        )
        wall.friction = 0.3
        parts.append(wall)
    return _core.Environment(parts)


def _screwdriver(tool: Tool, rng: np.random.Generator) -> Trajectory:
    tip = np.array([0.0, 0.0, _bounds(tool)[0][2]])
    kp = _contact_stiffness(TASKS["screwdriver_driving"], tool, tip, Rotation.identity())
    force = rng.uniform(5.0, 7.0)
    t, angle, depth = [0.0], [0.0], [-0.002]

    def seg(duration, a1, d1):
        n = max(int(round(duration * KNOT_RATE)), 2)
        w = ease(np.linspace(0, 1, n)[1:])
        a0, d0 = angle[-1], depth[-1]
        for wi in w:
            t.append(t[-1] + duration / (n - 1))
            angle.append(a0 + wi * (a1 - a0))
            depth.append(d0 + wi * (d1 - d0))

    seg(0.3, 0.0, force / kp)
    for _ in range(rng.integers(5, 9)):
        twist = math.radians(rng.uniform(15, 35))
        f = force * rng.uniform(0.85, 1.15)
        seg(rng.uniform(0.3, 0.5), twist, f / kp)  # twist against the screw
        seg(rng.uniform(0.1, 0.3), twist, f / kp)  # hold
        seg(rng.uniform(0.15, 0.3), 0.0, 0.4 * f / kp)  # regrip: ease off and turn back
    seg(0.3, 0.0, -0.002)
    t, angle, depth = np.array(t), np.array(angle), np.array(depth)
    R = Rotation.from_rotvec(smooth_noise(rng, t, 0.015, 2.0, 3)) * Rotation.from_euler(
        "z", angle[:, None]
    )
    wobble = 1.0 + 0.1 * smooth_noise(rng, t, 1.0, 2.0)[:, 0]
    depth = np.where(depth > 0, depth * wobble, depth)
    target = np.column_stack([np.zeros((len(t), 2)), -_SLOT_DEPTH - depth])
    target[:, :2] += smooth_noise(rng, t, 0.0001, 2.0, 2)
    return Trajectory.from_rotations(t, place(R, np.tile(tip, (len(t), 1)), target), R)


# ------------------------------------------------------------------------------ mouse
def _mouse_env(tool: Tool) -> _core.Environment:
    pad = _core.ShapePart.plane([0, 0, 1])
    pad.friction = 0.6  # x the mouse's 0.6: PTFE feet on cloth, mu about 0.36
    return _core.Environment([pad])


def _mouse(tool: Tool, rng: np.random.Generator) -> Trajectory:
    base = np.array([0.0, 0.0, _bounds(tool)[0][2]])
    side = rng.uniform(0.08, 0.12)
    force = rng.uniform(1.5, 2.3)  # N of downward push on top of the mouse's weight
    R = Rotation.from_euler("z", rng.uniform(-8, 8), degrees=True)
    kp = _contact_stiffness(TASKS["mouse_sliding"], tool, base, R)
    corners = np.array([[0, 0], [side, 0], [side, side], [0, side]])
    path = OperatorPath([0, 0, 0.003], R, depth=-0.002)
    path.move(0.3, point=[0, 0, 0], depth=force / kp)
    for _ in range(rng.integers(1, 3)):
        for k in range(1, 5):
            c = corners[k % 4]
            speed = rng.uniform(0.08, 0.2)
            path.move(
                side / speed, point=[c[0], c[1], 0.0], depth=force * rng.uniform(0.85, 1.2) / kp
            )
            path.pause(rng.uniform(0.05, 0.4))
    path.move(0.3, depth=-0.002)
    return path_trajectory(path, base, rng, noise_m=0.0003, noise_rad=0.01)


# ------------------------------------------------------------------------------ plug
_BLADE_X = 0.00635


def _plug_env(tool: Tool) -> _core.Environment:
    # A power strip's top (z = 0, 20 mm thick) with two slots 0.5 mm (width) and 0.3 mm
    # (thickness) wider per side than the 6.3 x 1.5 mm blades, built from boxes around them.
    sx, sy, h = 0.00315 + 0.0005, 0.00075 + 0.0003, 0.01
    xs = [-0.04, -_BLADE_X - sx, -_BLADE_X + sx, _BLADE_X - sx, _BLADE_X + sx, 0.04]
    parts = []
    for k, (a, b) in enumerate(zip(xs[:-1], xs[1:])):
        if k in (1, 3):  # the columns the slots are in: material on both sides of the slot
            for side in (-1, 1):
                parts.append(
                    _core.ShapePart.box(
                        [(b - a) / 2, (0.03 - sy) / 2, h], [(a + b) / 2, side * (sy + 0.03) / 2, -h]
                    )
                )
        else:
            parts.append(_core.ShapePart.box([(b - a) / 2, 0.03, h], [(a + b) / 2, 0, -h]))
    floor = _core.ShapePart.plane([0, 0, 1], [0, 0, -2 * h])
    parts.append(floor)
    for part in parts:
        part.friction = 0.5
    return _core.Environment(parts)


def _plug(tool: Tool, rng: np.random.Generator) -> Trajectory:
    lo, _ = _bounds(tool)
    face = np.array([0.0, 0.0, lo[2] + 0.0159])  # the body's face the blades stand on
    kp = _contact_stiffness(TASKS["plug_insertion"], tool, face, Rotation.identity())
    path = OperatorPath([0, 0, 0.0205], Rotation.identity(), depth=0.0)
    for _ in range(rng.integers(2, 4)):
        force = rng.uniform(4.5, 6.0)
        speed = rng.uniform(0.02, 0.04)
        # Line up above the slots, push the blades in (rocking a little), press home, pull out.
        path.move(rng.uniform(0.3, 0.5), point=[0, 0, 0.0205])
        rock = Rotation.from_euler("y", rng.uniform(-1.0, 1.0), degrees=True)
        path.move(0.0205 / speed, point=[0, 0, 0.0], rotation=rock)
        path.move(0.2, depth=force / kp, rotation=Rotation.identity())
        path.pause(rng.uniform(0.2, 0.6))
        path.move(0.0205 / speed * 0.8, point=[0, 0, 0.0205], depth=0.0)
        path.pause(rng.uniform(0.1, 0.3))
    return path_trajectory(path, face, rng, noise_m=0.0001, noise_rad=0.004)


# ------------------------------------------------------------------------------ bulb
def _bulb_env(tool: Tool) -> _core.Environment:
    # An E26 socket: a 24-sided shell 0.3 mm wider than the base, 25 mm deep, around a sprung
    # centre contact (a compliant floor): its spring sets the axial force as the bulb screws in.
    n, r = 12, 0.013 + 0.0003
    parts = []
    for k in range(n):
        a = 2 * math.pi * k / n
        half_t = r * math.tan(math.pi / n) + 0.002
        c = np.array([(r + 0.003) * math.cos(a), (r + 0.003) * math.sin(a), -0.0125])
        q = Rotation.from_euler("z", a).as_quat()
        wall = _core.ShapePart.box([0.003, half_t, 0.0125], c, [q[3], q[0], q[1], q[2]])
        wall.friction = 0.6
        parts.append(wall)
    floor = _core.ShapePart.plane([0, 0, 1], [0, 0, -0.025])
    floor.friction = 0.8
    floor.contact_stiffness = 4.0e3
    floor.contact_damping = 20.0
    parts.append(floor)
    return _core.Environment(parts)


def _bulb(tool: Tool, rng: np.random.Generator) -> Trajectory:
    lo, _ = _bounds(tool)
    end = np.array([0.0, 0.0, lo[2]])
    kp = TASKS["bulb_screwing"].stiffness
    k_eff = kp * 4.0e3 / (kp + 4.0e3)  # the coupling spring in series with the sprung contact
    t, angle, press = [0.0], [0.0], [0.0]

    def seg(duration, a1, f1):
        n = max(int(round(duration * KNOT_RATE)), 2)
        w = ease(np.linspace(0, 1, n)[1:])
        a0, f0 = angle[-1], press[-1]
        for wi in w:
            t.append(t[-1] + duration / (n - 1))
            angle.append(a0 + wi * (a1 - a0))
            press.append(f0 + wi * (f1 - f0))

    turns = rng.integers(5, 8)
    final = rng.uniform(3.0, 3.8)
    seg(0.3, 0.0, 0.5)
    for k in range(turns):
        f = final * (k + 1) / turns  # the thread draws the base onto the spring: force grows
        seg(rng.uniform(0.4, 0.7), angle[-1] + math.radians(rng.uniform(60, 100)), f)
        seg(rng.uniform(0.1, 0.3), angle[-1], f)  # regrip
    seg(0.3, angle[-1], 0.0)
    t, angle, press = np.array(t), np.array(angle), np.array(press)
    R = Rotation.from_rotvec(smooth_noise(rng, t, 0.005, 2.0, 3)) * Rotation.from_euler(
        "z", angle[:, None]
    )
    depth = press / k_eff * (1.0 + 0.08 * smooth_noise(rng, t, 1.0, 2.0)[:, 0])
    target = np.column_stack([smooth_noise(rng, t, 0.0001, 2.0, 2), -0.025 - depth])
    return Trajectory.from_rotations(t, place(R, np.tile(end, (len(t), 1)), target), R)


# ------------------------------------------------------------------------------ registry
#: The bundled tasks by name: the tool, environment, coupling and scripted operator motion of
#: each (:class:`Task`).
TASKS: dict[str, Task] = {
    task.name: task
    for task in (
        Task(
            "pencil_writing",
            "pencil",
            "writing words on paper: strokes of letters, pressing",
            1000.0,
            300.0,
            _pencil_env,
            _pencil,
            2.6,
        ),
        Task(
            "knife_cutting",
            "knife",
            "sawing through food in a kerf: pressure along -z, cutting strokes along +x",
            2000.0,
            700.0,
            _knife_cut_env,
            _knife_cut,
            8.04,
        ),
        Task(
            "butter_spreading",
            "knife",
            "spreading with both blade faces (+-y) on bread, sliding along +z",
            1000.0,
            300.0,
            _butter_env,
            _butter,
            3.25,
        ),
        Task(
            "hammer_striking",
            "hammer",
            "striking a wooden board with the head's face",
            3000.0,
            150.0,
            _hammer_env,
            _hammer,
            20.0,
        ),
        Task(
            "screwdriver_driving",
            "screwdriver",
            "driving a tight slotted screw: axial push, twists resisted about the axis",
            2000.0,
            300.0,
            _screw_env,
            _screwdriver,
            None,
        ),
        Task(
            "mouse_sliding",
            "mouse",
            "sliding a mouse along a square path on a pad",
            1000.0,
            200.0,
            _mouse_env,
            _mouse,
            3.4,
        ),
        Task(
            "plug_insertion",
            "plug",
            "inserting an adapter's blades into a power strip",
            1500.0,
            200.0,
            _plug_env,
            _plug,
            6.2,
        ),
        Task(
            "bulb_screwing",
            "bulb",
            "screwing a bulb into a socket onto its sprung contact",
            1500.0,
            200.0,
            _bulb_env,
            _bulb,
            4.6,
        ),
    )
}


def resolve_task(name: str) -> Task:
    """The task called ``name`` (case, spaces and hyphens ignored; the tool's name alone also
    works when it has one task, e.g. "pencil")."""
    key = str(name).strip().lower().replace("-", "_").replace(" ", "_")
    if key in TASKS:
        return TASKS[key]
    by_tool = [t for t in TASKS.values() if t.tool == key]
    if len(by_tool) == 1:
        return by_tool[0]
    raise ValueError(f"task: expected one of {', '.join(TASKS)}, got {name!r}")
