"""The Bullet demonstration recorder through Python, against physics: a resting tool reads its
weight, a held push reads Hooke's law, the momentum balance of eq. 7 closes, the same input
repeats exactly, and bad input is refused by name."""

from __future__ import annotations

import numpy as np
import pytest

from taskwrench import _core, demos
from taskwrench.twc import STANDARD_GRAVITY

# A converged contact solve at rest returns the weight exactly; the remainder is the iterative
# solver's residual (well under 1 %).
RTOL_STATIC = 5e-3


def box_tool(half, mass):
    s = 2 * np.asarray(half, float)
    inertia = (
        mass / 12 * np.diag([s[1] ** 2 + s[2] ** 2, s[0] ** 2 + s[2] ** 2, s[0] ** 2 + s[1] ** 2])
    )
    return _core.ToolModel([_core.ShapePart.box(half)], mass, [0, 0, 0], inertia, 1.0)


def hold(p, q=(1, 0, 0, 0), duration=1.0):
    return demos.Trajectory([0.0, duration], [p, p], [q, q])


def table():
    return _core.Environment([_core.ShapePart.plane([0, 0, 1])])


def test_resting_tool_reads_its_weight():
    half, mass = (0.05, 0.025, 0.01), 0.2
    tool = box_tool(half, mass)
    rec = demos.record_trajectory(tool, table(), hold([0, 0, half[2]]), _core.Coupling())
    steady = slice(20, None)
    np.testing.assert_allclose(rec.contact[steady, 2], mass * STANDARD_GRAVITY, rtol=RTOL_STATIC)
    assert np.abs(rec.contact[steady, :2]).max() < RTOL_STATIC * mass * STANDARD_GRAVITY
    # Symmetric tool at rest: no contact torque about the COM.
    assert np.abs(rec.contact[steady, 3:]).max() < RTOL_STATIC * mass * STANDARD_GRAVITY * half[0]
    # The disturbance of eq. 7 (support + gravity) of a resting tool vanishes.
    assert np.abs(rec.disturbances[steady, :3]).max() < RTOL_STATIC * mass * STANDARD_GRAVITY


def test_pencil_mesh_resting_on_its_side_reads_its_weight():
    # The bundled pencil (compound hulls, mass properties of its mesh) lying on the table.
    pencil = demos.load_tool("pencil")
    q = np.array([np.cos(np.pi / 4), np.sin(np.pi / 4), 0, 0])  # axis horizontal
    across = 0.0035 / np.cos(np.pi / 6) + 2e-4  # hexagon corner + hull margin, below the axis
    rec = demos.record_trajectory(
        pencil, table(), hold([0, 0, across], tuple(q), 0.8), _core.Coupling()
    )
    weight = pencil.mass_properties.mass * STANDARD_GRAVITY
    world_f = np.array([_rotate(o, f) for o, f in zip(rec.orientations, rec.contact[:, :3])])
    np.testing.assert_allclose(world_f[-20:, 2], weight, rtol=2e-2)


def _rotate(q_wxyz, v):
    w, x, y, z = q_wxyz
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    return R @ v


def test_held_push_reads_hookes_law():
    # No gravity: a sphere held d into the wall x = 0 is pushed back with Kp d.
    r, d, kp, mass = 0.02, 0.004, 600.0, 0.1
    tool = _core.ToolModel(
        [_core.ShapePart.sphere(r)], mass, [0, 0, 0], np.eye(3) * 0.4 * mass * r * r
    )
    wall = _core.Environment([_core.ShapePart.plane([-1, 0, 0])], gravity=[0, 0, 0])
    rec = demos.record_trajectory(
        tool, wall, hold([-r + d, 0, 0]), _core.Coupling.for_tool(tool, kp)
    )
    np.testing.assert_allclose(rec.contact[50:, 0], -kp * d, rtol=1e-2)
    assert np.abs(rec.contact[50:, 1:]).max() < 1e-2 * kp * d


def test_momentum_balance_closes_in_a_task():
    # Whatever the task does, contact + non-contact = -(the hand's force) (Newton, eq. 7).
    task = demos.TASKS["mouse_sliding"]
    tool = demos.load_tool(task.tool)
    traj = task.generate(tool, np.random.default_rng([0, 0]))
    rec = demos.record_trajectory(tool, task.environment(tool), traj, task.coupling(tool))
    residual = rec.contact[:, :3] + rec.noncontact[:, :3] + rec.coupling[:, :3]
    assert np.abs(residual).max() < 1e-6
    assert np.linalg.norm(rec.contact[:, :3], axis=1).max() > 1.0


def test_same_seed_same_cluster_bit_for_bit():
    a = demos.record("mouse_sliding", demos=1, seed=3, progress=False)
    b = demos.record("mouse_sliding", demos=1, seed=3, progress=False)
    c = demos.record("mouse_sliding", demos=1, seed=4, progress=False)
    assert np.array_equal(a.wrenches, b.wrenches)
    assert np.array_equal(a.timestamps, b.timestamps)
    assert len(a) != len(c) or not np.array_equal(a.wrenches, c.wrenches)
    assert a.metadata.seed == 3


def test_recording_metadata():
    twc = demos.record("pencil", demos=2, seed=7, progress=False)
    m = twc.metadata
    assert (m.task, m.object, m.frame, m.source, m.seed) == (
        "pencil_writing",
        "pencil",
        "object",
        demos.SOURCE,
        7,
    )
    assert m.sample_rate == 100.0
    assert m.gravity == "included"
    assert m.demonstrations == ["pencil_writing-0", "pencil_writing-1"]
    assert set(np.unique(twc.labels)) == {0, 1}
    com = demos.load_tool("pencil").mass_properties.center_of_mass
    np.testing.assert_allclose(twc.reference_point, com)
    # Writing presses the tip down: the table pushes the pencil up, along its axis (+z object).
    assert np.median(twc.forces[:, 2]) > 0.3


@pytest.mark.parametrize(
    ("change", "name"),
    [
        (dict(orientations=[[1, 0.1, 0, 0], [1, 0, 0, 0]]), "orientations"),
        (dict(times=[0.0, 0.5, 0.4]), "times"),
        (dict(positions=[[0, 0, np.nan], [0, 0, 0]]), "positions"),
        (dict(times=[0.0]), "times"),
    ],
)
def test_bad_trajectory_is_refused_by_name(change, name):
    n = len(change.get("times", [0.0, 1.0]))
    args = dict(
        times=np.linspace(0, 1, n),
        positions=np.zeros((n, 3)),
        orientations=np.tile([1.0, 0, 0, 0], (n, 1)),
    )
    args.update(change)
    if "times" in change:
        args["positions"], args["orientations"] = np.zeros((n, 3)), np.tile([1.0, 0, 0, 0], (n, 1))
    with pytest.raises(ValueError, match=f"^{name}"):
        demos.Trajectory(**args)


def test_native_recorder_refuses_bad_input_by_name():
    tool = box_tool((0.05, 0.025, 0.01), 0.2)
    env = table()
    good = dict(times=[0, 0.1], positions=[[0, 0, 0.01]] * 2, orientations=[[1, 0, 0, 0]] * 2)
    run = _core.record_demonstration
    with pytest.raises(ValueError, match=r"^trajectory\.orientations\[0\]"):
        run(tool, env, good["times"], good["positions"], [[1, 0.1, 0, 0]] * 2, _core.Coupling())
    with pytest.raises(ValueError, match=r"^trajectory\.times"):
        run(tool, env, [0.1, 0.0], good["positions"], good["orientations"], _core.Coupling())
    with pytest.raises(ValueError, match=r"^tool\.mass"):
        bad = box_tool((0.05, 0.025, 0.01), 0.2)
        bad.mass = 0.0
        run(bad, env, good["times"], good["positions"], good["orientations"], _core.Coupling())
    with pytest.raises(ValueError, match=r"^positions"):
        run(tool, env, good["times"], [[0, 0]] * 2, good["orientations"], _core.Coupling())


def test_parts_hold_one_shape_in_half_sizes():
    box = _core.ShapePart.box([0.05, 0.025, 0.01], [0, 0, 0.1])
    assert box.shape.type == _core.ShapeType.Box
    np.testing.assert_array_equal(box.shape.half_sizes, [0.05, 0.025, 0.01])
    np.testing.assert_array_equal(box.position, [0, 0, 0.1])
    cyl = _core.ShapePart.cylinder(0.01, half_length=0.04)
    assert cyl.shape.type == _core.ShapeType.Cylinder
    np.testing.assert_array_equal(cyl.shape.half_sizes, [0.01, 0.04, 0.0])
    mesh = _core.ShapePart.triangle_mesh(np.eye(3), [[0, 1, 2]])
    assert mesh.shape.type == _core.ShapeType.TriangleMesh
    np.testing.assert_array_equal(mesh.shape.triangles, [[0, 1, 2]])
    assert repr(_core.ShapePart.plane([0, 0, 1])) == "<ShapePart plane>"
    with pytest.raises(ValueError, match=r"^radius: expected a finite value > 0"):
        _core.ShapePart.sphere(-0.01)
    with pytest.raises(ValueError, match=r"^half_extents"):
        _core.ShapePart.box([0.01, 0.0, 0.01])
    with pytest.raises(ValueError, match=r"^triangles: expected indices in \[0, 3\)"):
        _core.ShapePart.triangle_mesh(np.eye(3), [[0, 1, 3]])
