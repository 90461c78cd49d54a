"""MuJoCo execution of a hand loaded from MJCF, and the object's convex decomposition (CoACD)."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
from conftest import require
from scipy.spatial import ConvexHull, Delaunay
from test_own_hand import handle_object

from taskwrench import _core
from taskwrench.cli import main
from taskwrench.example_hands import write_capsule_hand_mjcf
from taskwrench.planning import PlanRequest, load_object, plan
from taskwrench.planning.models import load_hand
from taskwrench.simulators.decomposition import convex_pieces
from taskwrench.simulators.hand_adapter import hand_description
from taskwrench.simulators.mujoco_exec import closing_diagnosis
from taskwrench.simulators.mujoco_scene import SCENE_DEFAULTS, build_scene
from taskwrench.validation import validate

require("coacd")


@pytest.fixture(scope="module")
def mjcf_setup(tmp_path_factory):
    """A generated MJCF capsule hand with its drafted sidecar, a handle and a push task."""
    folder = tmp_path_factory.mktemp("mjcf_exec")
    xml = write_capsule_hand_mjcf(folder)
    sidecar = folder / "capsule.hand.json"
    assert main(["hand", "init", str(xml), "--thumb", "f3_tip", "--out", str(sidecar)]) == 0
    hand = load_hand(xml, sidecar=sidecar)
    mesh, task = handle_object(folder)
    with pytest.warns(UserWarning, match="no painted thumb region|every vertex"):
        obj = load_object(mesh)
    return hand, obj, task


def test_an_mjcf_hand_is_built_from_its_model_not_a_urdf(mjcf_setup):
    hand, obj, _ = mjcf_setup
    assert not str(hand.urdf_path).endswith(".urdf")
    desc = hand_description(hand)
    # The tree is the model's: every moving MJCF joint, the mimic couplings of the tendons.
    moving = sorted(j.name for j in desc.joints if j.type != "fixed")
    assert moving == sorted(f"f{k}_j{i}" for k in (1, 2, 3) for i in (1, 2))
    assert {desc.joints[j.mimic].name for j in desc.joints if j.mimic >= 0} == {
        "f1_j1",
        "f2_j1",
        "f3_j1",
    }
    # Backdrivable: every moving joint is a MuJoCo joint; its links go where the model puts them.
    q = np.asarray(hand.joint_positions(0.5 * np.asarray(hand.upper_limits)))
    wrist = np.eye(4)
    wrist[:3, 3] = [0.0, 0.0, 0.2]
    limits = np.asarray(_core._joint_torque_limits(hand, 20.0))
    scene = build_scene(
        hand,
        desc,
        obj,
        wrist,
        q,
        q,
        limits,
        friction=1.0,
        closing_speed=1.0,
        locked=[False] * q.size,
        mass=0.1,
        settings=SCENE_DEFAULTS,
    )
    data = mujoco.MjData(scene.model)
    data.qpos[scene.qpos_adr] = q[scene.joints]
    mujoco.mj_kinematics(scene.model, data)
    expected = np.asarray(hand.link_poses_from_joints(q, wrist))
    for i, name in enumerate(hand.link_names):
        b = mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_BODY, name)
        np.testing.assert_allclose(data.xpos[b], expected[i, :3, 3], atol=1e-9, err_msg=name)


def test_an_mjcf_hand_runs_in_mujoco_validation(mjcf_setup):
    hand, obj, task = mjcf_setup
    result = plan(
        hand,
        obj,
        str(task),
        PlanRequest(
            site_spacing=0.02, pitches=(0.0,), max_candidates=150, seed=2, top=3, progress=False
        ),
    )
    best = result.best
    assert best.epsilon > 0
    v = validate(
        hand, obj, [best], np.zeros((5, 6)), trials=2, seed=0, progress=False, simulator="mujoco"
    )
    assert v.simulator == "mujoco" and len(v.grasps[0].trials) == 2
    # The fingers close on the handle: at least two links press on it, among the planned ones.
    req = {
        "slip_distance": 0.01,
        "slip_angle": np.radians(10),
        "friction": 1.0,
        "sample_rate": 100.0,
        "disturbances_include_gravity": False,
    }
    d = closing_diagnosis(hand, obj, best.wrist, best.joints, req)
    assert len(d["links"]) >= 2, d
    assert set(d["links"]) & set(best.contact_link_names)
    # A seeded MuJoCo run repeats exactly, the MJCF hand too.
    again = validate(
        hand, obj, [best], np.zeros((5, 6)), trials=2, seed=0, progress=False, simulator="mujoco"
    )
    assert json.dumps(v.to_dict()) == json.dumps(again.to_dict())


def test_a_urdf_hand_whose_root_is_world_runs_in_mujoco(tmp_path):
    """A ROS-style URDF: the hand hangs from a link named ``world`` (MuJoCo's own body 0) and one
    link is called ``object`` (the scene's own body): both are renamed in the scene only."""
    from taskwrench.example_hands import write_barrett_urdf

    urdf = write_barrett_urdf(tmp_path, shapes="box", mimic=True, name="bh_world")
    text = urdf.read_text().replace("bh_finger_3_tip_link", "object")
    mount = (
        '  <link name="world"/>\n  <joint name="world_joint" type="fixed">\n'
        '    <parent link="world"/>\n    <child link="bh_base_link"/>\n  </joint>\n'
    )
    urdf.write_text(text.replace("</robot>", mount + "</robot>"))
    sidecar = tmp_path / "bh.hand.json"
    assert main(["hand", "init", str(urdf), "--thumb", "object", "--out", str(sidecar),
                 "--no-picture"]) == 0  # fmt: skip
    hand = load_hand(urdf, sidecar=sidecar)
    assert hand.link_names[0] == "world"
    mesh, task = handle_object(tmp_path)
    with pytest.warns(UserWarning, match="no painted thumb region|every vertex"):
        obj = load_object(mesh)
    result = plan(
        hand,
        obj,
        str(task),
        PlanRequest(site_spacing=0.02, pitches=(0.0,), max_candidates=150, seed=0, top=1,
                    progress=False),
    )  # fmt: skip
    best = result.best
    desc = hand_description(hand)
    limits = np.asarray(_core._joint_torque_limits(hand, 20.0))
    scene = build_scene(
        hand, desc, obj, best.wrist, np.asarray(best.joints), np.asarray(best.joints), limits,
        friction=1.0, closing_speed=1.0, locked=[r == 0.0 for r in _core._closing_rates(hand)], mass=0.1,
        settings=SCENE_DEFAULTS,
    )  # fmt: skip
    names = {scene.model.body(b).name for b in range(scene.model.nbody)}
    assert len(names) == scene.model.nbody  # no name twice
    assert scene.model.body(scene.object_body).name == "object"
    assert set(scene.link_bodies) == set(hand.link_names)
    assert scene.model.body(scene.link_bodies["world"]).name == "world_1"
    assert scene.model.body(scene.link_bodies["object"]).name == "object_1"
    assert scene.link_bodies["world"] != 0  # not MuJoCo's world body
    v = validate(
        hand, obj, [best], np.zeros((5, 6)), trials=2, seed=0, progress=False, simulator="mujoco"
    )
    assert v.simulator == "mujoco" and len(v.grasps[0].trials) == 2


# ----------------------------------------------------------------------------- decomposition
def _u_shape() -> tuple[np.ndarray, np.ndarray]:
    """A closed U (a 60 x 20 x 20 mm base with two 20 x 20 x 40 mm prongs), outward triangles:
    the union of three boxes, triangulated from its faces on a 10 mm grid."""
    import itertools

    cells = set()
    for x, y, z in itertools.product(range(6), range(2), range(6)):
        if z < 2 or x < 2 or x >= 4:
            cells.add((x, y, z))
    verts: dict[tuple[int, int, int], int] = {}
    tris = []

    def vid(p):
        return verts.setdefault(p, len(verts))

    for c in cells:
        for axis in range(3):
            for s in (-1, 1):
                n = list(c)
                n[axis] += s
                if tuple(n) in cells:
                    continue
                # The face of cell c on side s of axis: 4 corners, wound outward.
                u, w = [a for a in range(3) if a != axis]
                base = list(c)
                base[axis] += 1 if s > 0 else 0
                quad = []
                for du, dw in ((0, 0), (1, 0), (1, 1), (0, 1)):
                    p = list(base)
                    p[u] += du
                    p[w] += dw
                    quad.append(vid(tuple(p)))
                a, b, cc, d = quad
                normal = np.zeros(3)
                normal[axis] = s
                e1 = np.zeros(3)
                e1[u] = 1
                e2 = np.zeros(3)
                e2[w] = 1
                if np.cross(e1, e2) @ normal > 0:
                    tris += [[a, b, cc], [a, cc, d]]
                else:
                    tris += [[a, cc, b], [a, d, cc]]
    v = np.array(sorted(verts, key=verts.get), dtype=float) * 0.01
    return v, np.array(tris, dtype=np.int64)


def test_the_decomposition_lies_inside_the_hull_and_leaves_the_concavity_empty():
    v, f = _u_shape()
    pieces = convex_pieces(v, f, threshold=0.05, seed=0)
    assert len(pieces) >= 2
    hull = Delaunay(v[ConvexHull(v).vertices])
    gap = np.array([0.03, 0.01, 0.045])  # between the prongs: inside the hull, not the solid
    assert hull.find_simplex(gap) >= 0
    for p in pieces:
        # Every piece lies inside the object's hull (CoACD may grow a piece by a hair).
        inside = hull.find_simplex(p) >= 0
        grown = p[~inside]
        if grown.size:
            eq = ConvexHull(v).equations
            assert np.max(grown @ eq[:, :3].T + eq[:, 3]) < 1e-3
        assert Delaunay(p).find_simplex(gap) < 0, "a piece fills the gap between the prongs"
    # Seeded: the same mesh and settings give the same pieces (and the cache returns copies).
    again = convex_pieces(v, f, threshold=0.05, seed=0)
    assert all(np.array_equal(a, b) for a, b in zip(pieces, again))
    again[0][:] = 0.0
    assert not np.array_equal(convex_pieces(v, f, threshold=0.05, seed=0)[0], again[0])


def test_the_execution_scene_collides_with_the_pieces_not_the_hull():
    v, f = _u_shape()
    mesh = _core.TriangleMesh(v, f.astype(np.int32))
    obj = _core.PlanningObject(mesh, _core.load_thumb_regions(mesh), 500.0)
    hand = load_hand("barrett")
    desc = hand_description(hand)
    wrist = np.eye(4)
    wrist[:3, 3] = [1.0, 0.0, 0.0]  # far away: only the object's geoms matter here
    q = np.zeros(len(hand.joint_names))
    limits = np.asarray(_core._joint_torque_limits(hand, 20.0))
    gap = np.array([0.03, 0.01, 0.045])
    pieces = convex_pieces(v, f)
    for given, filled in ((None, True), (pieces, False)):
        scene = build_scene(
            hand,
            desc,
            obj,
            wrist,
            q,
            q,
            limits,
            friction=1.0,
            closing_speed=1.0,
            locked=[r == 0.0 for r in _core._closing_rates(hand)],
            mass=0.1,
            settings=SCENE_DEFAULTS,
            object_pieces=given,
        )
        model = scene.model
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        assert len(scene.object_geoms) == (1 if given is None else len(pieces))
        inside = []
        for g in scene.object_geoms:
            m = model.geom_dataid[g]
            a, n = model.mesh_vertadr[m], model.mesh_vertnum[m]
            world = (
                data.geom_xpos[g] + model.mesh_vert[a : a + n] @ data.geom_xmat[g].reshape(3, 3).T
            )
            inside.append(Delaunay(world).find_simplex(gap) >= 0)
        assert any(inside) == filled
