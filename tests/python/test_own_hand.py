"""Your own hand: URDF and MJCF hands as they come (mesh links, no mimic tags, MJCF scenes),
a drafted sidecar (``hand init``), ``hand check``, couplings and their refusals, the preshape
sample, and ``plan --hand-sidecar`` end to end."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest
from conftest import require
from scipy.spatial import ConvexHull

from taskwrench import _core
from taskwrench.cli import main
from taskwrench.example_hands import (
    rounded_box_mesh,
    write_barrett_urdf,
    write_capsule_hand_mjcf,
)
from taskwrench.example_objects import revolved_mesh
from taskwrench.planning import PlanRequest, load_object, plan
from taskwrench.planning.draft import HandGeometry, draft_sidecar
from taskwrench.planning.mjcf import read_mjcf
from taskwrench.planning.models import (
    DEFAULT_PRESHAPES,
    default_preshapes,
    load_hand,
    load_hand_kinematics,
    preshape_grid_size,
)
from taskwrench.twc import TaskWrenchCluster, load_twc

require("mujoco")

ANGLE_TOL_DEG = 10.0  # drafted pad directions against the bundled sidecars'
POINT_TOL = 0.015  # m, drafted pad point against the bundled sidecars'


def angle_deg(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(
        np.degrees(np.arccos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1)))
    )


@pytest.fixture(scope="module")
def mesh_urdf(tmp_path_factory) -> Path:
    return write_barrett_urdf(tmp_path_factory.mktemp("bh_mesh"), points=300)


@pytest.fixture(scope="module")
def scene_mjcf(tmp_path_factory) -> Path:
    return write_capsule_hand_mjcf(tmp_path_factory.mktemp("mjcf"))


def handle_object(folder: Path) -> tuple[Path, Path]:
    """A public-STL-like object (a cylinder handle, r 16 mm, 110 mm long, COM at the origin) and
    a task that pushes it around (seeded), as a newcomer would bring them."""
    v, tri = revolved_mesh([(0.016, zz) for zz in np.linspace(-0.055, 0.055, 12)])
    mesh = folder / "handle.stl"
    _core.save_mesh(_core.TriangleMesh(v, tri), str(mesh))
    rng = np.random.default_rng(7)
    w = np.zeros((300, 6))
    w[:, :3] = rng.normal(scale=1.0, size=(300, 3)) + [0, 0, -2.0]
    w[:, 3:] = rng.normal(scale=0.01, size=(300, 3))
    task = folder / "push.csv"
    TaskWrenchCluster(w, reference_point=(0, 0, 0), task="push").save(task)
    return mesh, task


# ----------------------------------------------------------------------------- MJCF reader
def test_mjcf_reader_takes_the_hand_out_of_a_scene(scene_mjcf):
    read = read_mjcf(scene_mjcf)
    assert read.root_body == "palm"  # not the table, the post or the free object
    d = read.description
    names = [link["name"] for link in d["links"]]
    assert names[0] == "palm" and "object" not in names and "post" not in names
    moving = [j for j in d["joints"] if j["type"] != "fixed"]
    assert sorted(j["name"] for j in moving) == sorted(
        f"f{k}_j{i}" for k in (1, 2, 3) for i in (1, 2)
    )
    j1 = next(j for j in moving if j["name"] == "f1_j1")
    assert j1["lower"] == 0 and j1["upper"] == pytest.approx(np.radians(100))
    kinds = {s["type"] for link in d["links"] for s in link["shapes"]}
    assert kinds == {"box", "capsule"}  # the visual-only box and the post stay out
    cap = next(s for link in d["links"] if link["name"] == "f1_prox" for s in link["shapes"])
    # MJCF sizes are half sizes, kept as they are: radius and half the 0.06 m between the caps.
    np.testing.assert_allclose(cap["half_sizes"][:2], [0.009, 0.03])
    # The native hand reports exactly the sizes it was given (one convention on both sides).
    native = _core.build_hand(d, None)
    got = next(s for s in native.collision_shapes if s["link"] == "f1_prox")
    np.testing.assert_array_equal(got["half_sizes"], cap["half_sizes"])
    # Tendons become proposed couplings, distal following proximal, equal shares of the length.
    assert read.couplings["f2_j2"]["follows"] == "f2_j1"
    assert read.couplings["f2_j2"]["ratio"] == pytest.approx(0.5)  # coefs 1 and 2


def test_mjcf_fk_matches_mujoco(scene_mjcf):
    """The native model built from the MJCF description puts every body where MuJoCo does."""
    import mujoco

    model = mujoco.MjModel.from_xml_path(str(scene_mjcf))
    data = mujoco.MjData(model)
    hand, _, _ = load_hand_kinematics(scene_mjcf)  # tendon couplings applied: 3 DOFs
    rng = np.random.default_rng(3)
    q = rng.uniform(hand.lower_limits, hand.upper_limits)
    joints = hand.joint_positions(q)
    for name, value in zip(hand.joint_names, joints, strict=True):
        if "__" not in name:
            data.qpos[model.jnt_qposadr[model.joint(name).id]] = value
    mujoco.mj_kinematics(model, data)
    palm = model.body("palm").id
    to_palm = np.eye(4)
    to_palm[:3, :3] = data.xmat[palm].reshape(3, 3)
    to_palm[:3, 3] = data.xpos[palm]
    poses = hand.link_poses(q, np.asarray(to_palm))
    names = list(hand.link_names)
    for body in ("f1_dist", "f3_dist", "f3_tip"):
        b = model.body(body).id
        np.testing.assert_allclose(poses[names.index(body)][:3, 3], data.xpos[b], atol=1e-9)
        np.testing.assert_allclose(
            poses[names.index(body)][:3, :3], data.xmat[b].reshape(3, 3), atol=1e-9
        )


def test_mjcf_equality_constraint_is_a_mimic(tmp_path):
    xml = tmp_path / "eq.xml"
    xml.write_text(
        """<mujoco><worldbody><body name="base"><geom type="box" size=".02 .02 .02"/>
        <body name="a" pos="0 0 .03"><joint name="ja" axis="1 0 0" range="0 1.5"/>
          <geom type="capsule" fromto="0 0 0 0 0 .04" size=".008"/>
          <body name="b" pos="0 0 .04"><joint name="jb" axis="1 0 0" range="0 1"/>
            <geom type="ellipsoid" size=".01 .008 .02" pos="0 0 .02"/></body></body>
        <body name="c" pos="0 .03 .03"><joint name="jc" axis="1 0 0" range="0 1.5"/>
          <geom type="sphere" size=".01"/></body></body></worldbody>
        <equality><joint joint1="jb" joint2="ja" polycoef="0.1 0.5 0 0 0"/></equality></mujoco>"""
    )
    read = read_mjcf(xml, body="base")
    jb = next(j for j in read.description["joints"] if j["name"] == "jb")
    assert jb["mimic"] == {"joint": "ja", "multiplier": 0.5, "offset": pytest.approx(0.1)}
    hand = _core.build_hand(read.description, None)
    assert list(hand.dof_names) == ["ja", "jc"]
    np.testing.assert_allclose(hand.joint_positions([1.0, 0.2])[hand.joint_names.index("jb")], 0.6)
    ell = next(s for s in hand.collision_shapes if s["link"] == "b")
    assert ell["type"] == "convex_hull"
    np.testing.assert_allclose(np.abs(ell["points"]).max(axis=0), [0.01, 0.008, 0.02], rtol=0.05)


def test_mjcf_refusals(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><body name='x'><joint type='hinge' range='0'/></body>")
    with pytest.raises(ValueError, match="bad.xml"):
        read_mjcf(bad)
    ball = tmp_path / "ball.xml"
    ball.write_text(
        "<mujoco><worldbody><body name='p'><geom size='.01'/><body name='q'>"
        "<joint name='bj' type='ball'/><geom size='.01'/></body>"
        "<body name='r'><joint name='h'/><geom size='.01'/></body></body></worldbody></mujoco>"
    )
    with pytest.raises(ValueError, match=r"'bj'.*ball joint"):
        read_mjcf(ball, body="p")
    with pytest.raises(ValueError, match=r"body: expected one of .*got 'nope'"):
        read_mjcf(ball, body="nope")


# ----------------------------------------------------------------------------- mesh shapes
def test_mesh_links_are_simplified_within_tolerance(mesh_urdf):
    v, _ = rounded_box_mesh((0.02, 0.018, 0.07), points=300)
    assert len(ConvexHull(v).vertices) == 300  # every vertex on the hull, as in a CAD link
    hand = _core.load_hand(str(mesh_urdf), kinematics_only=True)
    shapes = [s for s in hand.collision_shapes if s["link"] == "bh_finger_12_link"]
    (prox,) = shapes
    pts = np.asarray(prox["points"])
    assert 8 <= len(pts) <= 48 and prox["hull_deviation"] <= 0.5e-3
    # Independent check: every original vertex lies within the stated deviation of the
    # simplified hull (scipy's Qhull, facet planes).
    eq = ConvexHull(pts).equations
    outside = (v @ eq[:, :3].T + eq[:, 3]).max(axis=1)
    assert outside.max() <= prox["hull_deviation"] + 1e-9
    # The simplified hull is inside the original: each kept point is an original vertex.
    assert all(np.min(np.linalg.norm(v - p, axis=1)) < 1e-6 for p in pts)
    # The budget is configurable.
    small = _core.load_hand(str(mesh_urdf), kinematics_only=True, max_hull_vertices=12)
    assert max(len(s["points"]) for s in small.collision_shapes) <= 12
    with pytest.raises(ValueError, match="max_vertices"):
        _core.load_hand(str(mesh_urdf), kinematics_only=True, max_hull_vertices=3)


# ----------------------------------------------------------------------------- drafting
@pytest.mark.parametrize("name", ["barrett", "shadow"])
def test_drafted_thumb_pad_faces_the_palm_and_matches_the_bundled_sidecar(name):
    bundled = load_hand(name)
    kin, _, _ = load_hand_kinematics(name)
    doc = draft_sidecar(kin, thumb=bundled.thumb_tip_link)
    assert doc["palm_link"] == bundled.palm_link
    assert doc["thumb"]["tip_link"] == bundled.thumb_tip_link
    pad = doc["thumb"]
    # Towards the palm side: at the reference posture the pad normal has a positive component
    # towards the palm's centre.
    geo = HandGeometry.of(kin)
    names = list(kin.link_names)
    q0 = geo.reference()
    poses = np.asarray(kin.link_poses(q0))
    tip = poses[names.index(pad["tip_link"])]
    point = tip[:3, :3] @ pad["contact_point"] + tip[:3, 3]
    normal = tip[:3, :3] @ pad["contact_normal"]
    palm = poses[names.index(doc["palm_link"])]
    centre = palm[:3, :3] @ geo.centre(names.index(doc["palm_link"])) + palm[:3, 3]
    assert normal @ (centre - point) > 0
    assert angle_deg(pad["contact_normal"], bundled.thumb_contact_normal) < ANGLE_TOL_DEG
    assert angle_deg(pad["pointing"], bundled.thumb_pointing) < ANGLE_TOL_DEG
    assert (
        np.linalg.norm(np.subtract(pad["contact_point"], bundled.thumb_contact_point)) < POINT_TOL
    )
    # Fingers and closing joints.
    want = {f["tip_link"] for f in bundled.fingers}
    assert {f["tip_link"] for f in doc["fingers"]} == want
    for f in bundled.fingers:
        mine = next(d for d in doc["fingers"] if d["tip_link"] == f["tip_link"])
        bundled_closing = {
            kin.dof_names[i] for i in np.flatnonzero(np.asarray(f["closing"])) if f["name"] != "th"
        }
        if f["name"] != "th":
            assert bundled_closing <= set(mine["closing"]), (f["name"], mine["closing"])
            assert all(mine["closing"][j] > 0 for j in bundled_closing)


def test_a_urdf_box_becomes_half_extents():
    # The bundled box Barrett's palm is a 0.089 x 0.1095 m box in its URDF (full sides).
    hand = load_hand("barrett_boxes")
    palm = next(s for s in hand.collision_shapes if s["link"] == hand.palm_link)
    assert palm["type"] == "box"
    np.testing.assert_allclose(palm["half_sizes"][:2], [0.089 / 2, 0.1095 / 2], rtol=0, atol=1e-15)


def test_drafted_barrett_clutch_matches_the_bundled_one():
    kin, _, _ = load_hand_kinematics("barrett")
    doc = draft_sidecar(kin, thumb="f3_tip")
    bundled = json.loads(Path(load_hand("barrett").sidecar_path).read_text())["clutch"]
    assert doc["clutch"]["pairs"] == bundled["pairs"]
    assert doc["clutch"]["ratio"] == pytest.approx(bundled["ratio"])
    assert doc["clutch"]["distal_limit"] == pytest.approx(bundled["distal_limit"])


def test_draft_refusals():
    kin, _, _ = load_hand_kinematics("barrett")
    with pytest.raises(ValueError, match="thumb: expected a link of hand .* got 'f9_tip'"):
        draft_sidecar(kin, thumb="f9_tip")
    with pytest.raises(ValueError, match="thumb: expected a link below the palm 'f1_knuckle'"):
        draft_sidecar(kin, thumb="f3_tip", palm="f1_knuckle")
    with pytest.raises(ValueError, match="one leaf below it.*f1_tip.*f2_tip"):
        draft_sidecar(kin, thumb="palm")


# ----------------------------------------------------------------------------- end to end
def test_mesh_urdf_hand_init_then_plan(mesh_urdf, tmp_path, capsys):
    sidecar = tmp_path / "bh.hand.json"
    code = main(
        ["hand", "init", str(mesh_urdf), "--thumb", "bh_finger_3_tip_link", "--out", str(sidecar)]
    )
    out = capsys.readouterr().out
    assert code == 0, out
    doc = json.loads(sidecar.read_text())
    assert doc["palm_link"] == "bh_base_link" and len(doc["fingers"]) == 3
    assert "clutch" not in doc  # no mimic tags: the model has no clutch to propose
    assert sidecar.with_suffix(".png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # No mimic tags: couplings are assumed (three distal, one spread), each printed with the line
    # to delete; the grid is then 3 x 3 (the spread, the thumb), used whole.
    assert set(doc["couplings"]) == {"bh_j13_joint", "bh_j23_joint", "bh_j33_joint", "bh_j21_joint"}
    assert out.count("if the real hand differs, delete line") == 4
    assert "postures" not in out
    assert main(["hand", "init", str(mesh_urdf), "--thumb", "x", "--out", str(sidecar)]) == 2
    assert "exists" in capsys.readouterr().err
    mesh, task = handle_object(tmp_path)
    # 120 candidates over 27 sampled postures find a force-closure grasp for some seeds only
    # (5 of seeds 0-7 with the core's Halton sample, 5 of 8 with scipy's): seed 0 is one.
    with pytest.warns(UserWarning, match="no painted thumb region|every vertex"):
        code = main(
            [
                "plan", "--hand", str(mesh_urdf), "--hand-sidecar", str(sidecar),
                "--object", str(mesh), "--task", str(task), "--spacing", "0.02",
                "--pitches", "0", "--max-candidates", "120", "--seed", "0", "--top", "3",
                "--threads", "2", "--no-html", "--out", str(tmp_path / "plan"),
            ]
        )  # fmt: skip
    text = capsys.readouterr().out
    assert code == 0, text
    result = json.loads((tmp_path / "plan" / "plan.json").read_text())
    assert result["grasps"] and result["grasps"][0]["epsilon"] > 0  # force closure
    assert len(result["request"]["preshapes"]) == 9


def test_mjcf_scene_hand_init_then_plan(scene_mjcf, tmp_path, capsys):
    sidecar = tmp_path / "capsule.hand.json"
    assert (
        main(["hand", "init", str(scene_mjcf), "--thumb", "f3_tip", "--out", str(sidecar)]) == 0
    ), capsys.readouterr().out
    capsys.readouterr()
    doc = json.loads(sidecar.read_text())
    assert doc["mjcf_body"] == "palm" and doc["palm_link"] == "palm"
    assert set(doc["couplings"]) == {"f1_j2", "f2_j2", "f3_j2"}
    # Tendon proposals are no clutch: the model has none, only the bundled Barrett's mimics.
    assert "clutch" not in doc
    assert doc["mjcf"].endswith(scene_mjcf.name) and "urdf" not in doc
    assert doc["name"] == "capsule_hand"  # the model's own name
    hand = load_hand(scene_mjcf, sidecar=sidecar)
    assert hand.n_dofs == 3  # the tendon couplings hold
    assert {s["type"] for s in hand.collision_shapes} == {"box", "capsule"}
    assert main(["hand", "check", str(scene_mjcf), "--hand-sidecar", str(sidecar)]) == 0
    assert "ok" in capsys.readouterr().out
    mesh, task = handle_object(tmp_path)
    with pytest.warns(UserWarning, match="no painted thumb region|every vertex"):
        obj = load_object(mesh)
    result = plan(
        hand,
        obj,
        str(task),
        PlanRequest(
            site_spacing=0.02, pitches=(0.0,), max_candidates=150, seed=2, top=3, progress=False
        ),
    )
    assert result.grasps and result.best.epsilon > 0
    # The coverage protocol runs the MJCF hand in MuJoCo: the prediction is the planned
    # contacts' own gauge, and each wrench is bracketed around its breaking scale.
    from taskwrench.validation import measure_coverage

    twc = load_twc(task)
    cov = measure_coverage(
        hand, obj, result.grasps[:1], twc, wrenches=2, seed=0, task_gravity="removed",
        progress=False,
    )  # fmt: skip
    g = cov.grasps[0]
    gws = result.grasps[0].wrench_space(cov.parameters["cone_edges"])
    np.testing.assert_array_equal(g.gauges, np.asarray(gws.gauge(cov.wrenches)))
    if g.executed_as_planned:
        assert np.all(g.brackets[:, 0] <= g.breaking_scales)
        assert np.all(g.breaking_scales <= g.brackets[:, 1])
    else:
        assert np.all(np.isnan(g.breaking_scales))


def test_hand_check_names_what_to_change(tmp_path, capsys):
    kin, _, _ = load_hand_kinematics("barrett")
    doc = draft_sidecar(kin, thumb="f3_tip")
    doc["fingers"][0]["closing"] = {"f1_prox_joint": -1.0}
    doc["thumb"]["contact_normal"] = [0.0, -1.0, 0.0]
    bad = tmp_path / "barrett_bh8_280.hand.json"
    bad.write_text(json.dumps(doc))
    from taskwrench.assets import asset_path

    code = main(
        ["hand", "check", str(asset_path("hands", "barrett_bh8_280.urdf")), "--hand-sidecar",
         str(bad)]
    )  # fmt: skip
    out = capsys.readouterr().out
    assert code == 1
    assert "problem: fingers[0] (f1_tip): closing f1_prox_joint moves the tip away" in out
    assert "change its rate to 1" in out
    assert "thumb.contact_normal" in out and "drafted value" in out
    assert main(["hand", "check", "barrett"]) == 0
    assert main(["hand", "check", "shadow"]) == 0


# ----------------------------------------------------------------------------- couplings
def _uncoupled_barrett(tmp_path: Path) -> Path:
    """The bundled Barrett with its mimic tags removed (as public models come), its palm mesh
    beside it."""
    import re
    import shutil

    from taskwrench.assets import asset_path

    text = asset_path("hands", "barrett_bh8_280.urdf").read_text()
    shutil.copy(asset_path("hands", "barrett_bh8_280_palm.ply"), tmp_path)
    path = tmp_path / "bh.urdf"
    path.write_text(re.sub(r"\s*<mimic [^>]*/>", "", text))
    return path


def _sidecar(tmp_path: Path, **extra) -> Path:
    from taskwrench.assets import asset_path

    doc = json.loads(asset_path("hands", "barrett_bh8_280.hand.json").read_text())
    doc.update(extra)
    path = tmp_path / "s.json"
    path.write_text(json.dumps(doc))
    return path


def test_couplings_act_like_mimic_tags(tmp_path):
    urdf = _uncoupled_barrett(tmp_path)
    couplings = {
        f"f{k}_dist_joint": {"follows": f"f{k}_prox_joint", "ratio": 1 / 3, "offset": 0}
        for k in (1, 2, 3)
    }
    couplings["f2_spread_joint"] = {"follows": "f1_spread_joint", "ratio": 1}
    coupled = load_hand(urdf, sidecar=_sidecar(tmp_path, couplings=couplings))
    bundled = load_hand("barrett")
    assert list(coupled.dof_names) == list(bundled.dof_names)
    q = np.array([0.4, 1.2, 0.9, 0.7])
    np.testing.assert_allclose(coupled.link_poses(q), bundled.link_poses(q), atol=1e-12)


def test_coupling_refusals_say_what_is_missing_and_both_fixes(tmp_path):
    urdf = _uncoupled_barrett(tmp_path)
    with pytest.raises(ValueError) as error:
        load_hand(urdf, sidecar=_sidecar(tmp_path))
    message = str(error.value)
    assert "clutch.pairs[0].distal" in message and "an independent joint" in message
    assert '<mimic joint="f1_prox_joint"' in message
    assert '"couplings": {"f1_dist_joint": {"follows": "f1_prox_joint"' in message
    cases = {
        "couplings.f1_dist_joint.follows: expected a joint of URDF": {
            "f1_dist_joint": {"follows": "ghost", "ratio": 0.3}
        },
        "couplings.f1_dist_joint.ratio: expected a number": {
            "f1_dist_joint": {"follows": "f1_prox_joint"}
        },
        "a moving joint to couple": {"f1_tip_joint": {"follows": "f1_prox_joint", "ratio": 1}},
        "cycle": {
            "f1_dist_joint": {"follows": "f1_prox_joint", "ratio": 1},
            "f1_prox_joint": {"follows": "f1_dist_joint", "ratio": 1},
        },
        "another joint": {"f1_dist_joint": {"follows": "f1_dist_joint", "ratio": 1}},
    }
    for expected, couplings in cases.items():
        with pytest.raises(ValueError, match=expected):
            load_hand(urdf, sidecar=_sidecar_without_clutch(tmp_path, couplings))
    # A coupling that contradicts a mimic tag of the model.
    with pytest.raises(ValueError, match='already mimics "f1_prox_joint" in the model'):
        load_hand(
            "barrett",
            sidecar=_sidecar(
                tmp_path, couplings={"f1_dist_joint": {"follows": "f2_prox_joint", "ratio": 1}}
            ),
        )


def _sidecar_without_clutch(tmp_path: Path, couplings) -> Path:
    from taskwrench.assets import asset_path

    doc = json.loads(asset_path("hands", "barrett_bh8_280.hand.json").read_text())
    doc.pop("clutch")
    doc["couplings"] = couplings
    path = tmp_path / "s2.json"
    path.write_text(json.dumps(doc))
    return path


# ----------------------------------------------------------------------------- preshapes
def test_preshape_sample_replaces_an_exploding_grid(tmp_path):
    urdf = _uncoupled_barrett(tmp_path)
    doc = json.loads(_sidecar_without_clutch(tmp_path, {}).read_text())
    doc.pop("couplings")
    side = tmp_path / "free.json"
    side.write_text(json.dumps(doc))
    hand = load_hand(urdf, sidecar=side)
    # Free: both spreads and the F1, F2 distal joints no finger closes; thumb: F3 proximal and
    # distal -> 3^6, the grid that exploded.
    assert preshape_grid_size(hand) == 729
    pre = default_preshapes(hand)
    assert pre.shape == (DEFAULT_PRESHAPES, hand.n_dofs)
    lo, hi = np.asarray(hand.lower_limits), np.asarray(hand.upper_limits)
    assert np.all(pre >= lo - 1e-12) and np.all(pre <= hi + 1e-12)
    np.testing.assert_array_equal(pre, default_preshapes(hand))  # seeded
    assert not np.array_equal(pre, default_preshapes(hand, seed=1))
    spread = hand.dof_index("f1_spread_joint")
    assert np.ptp(pre[:, spread]) > 0.8 * (hi[spread] - lo[spread])  # fills the range
    # Closing DOFs start open.
    assert np.all(pre[:, hand.dof_index("f1_prox_joint")] == lo[hand.dof_index("f1_prox_joint")])
    # A grid within the size is used whole (bundled Barrett: 3 x 3).
    assert default_preshapes(load_hand("barrett")).shape[0] == 9
    with pytest.warns(UserWarning, match=r"201 preshapes.*--preshapes N"):
        default_preshapes(hand, n_preshapes=201)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        default_preshapes(hand, n_preshapes=200)


# ----------------------------------------------------------------------------- pictures
def test_grasp_picture_of_a_mesh_hand_shows_the_contacts(mesh_urdf, tmp_path):
    from matplotlib.collections import PathCollection
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from taskwrench.planning.plotting import plot_grasp

    kin, _, _ = load_hand_kinematics(mesh_urdf)
    side = tmp_path / "s.json"
    side.write_text(json.dumps(draft_sidecar(kin, thumb="bh_finger_3_tip_link")))
    hand = load_hand(mesh_urdf, sidecar=side)
    mesh, task = handle_object(tmp_path)
    with pytest.warns(UserWarning, match="no painted thumb region|every vertex"):
        obj = load_object(mesh)
    result = plan(
        hand,
        obj,
        str(task),
        PlanRequest(site_spacing=0.02, pitches=(0.0,), max_candidates=60, seed=1, top=1,
                    progress=False),
    )  # fmt: skip
    g = result.best
    fig = plot_grasp(g, hand, obj)
    # Three views: front, side, along the approach (from the wrist towards the thumb site).
    assert [ax.get_title() for ax in fig.axes if ax.name == "3d"] == [
        "front",
        "side",
        "along the approach",
    ]
    from taskwrench.planning.plotting import grasp_views

    (_, _, _), (_, _, _), (_, elev, azim) = grasp_views(g)
    d = g.thumb_site - np.asarray(g.wrist)[:3, 3]
    d /= np.linalg.norm(d)
    camera = np.array(
        [np.cos(np.radians(elev)) * np.cos(np.radians(azim)),
         np.cos(np.radians(elev)) * np.sin(np.radians(azim)), np.sin(np.radians(elev))]
    )  # fmt: skip
    np.testing.assert_allclose(camera, -d, atol=1e-9)  # the camera behind the hand
    v = np.asarray(obj.mesh.vertices) * 1000
    p = np.vstack([g.contact_points, g.thumb_site[None, :]]) * 1000
    for ax in fig.axes:
        # Drawing order decides visibility, and the markers come after every surface.
        assert ax.computed_zorder is False
        surfaces = [c for c in ax.collections if isinstance(c, Poly3DCollection)]
        markers = [c for c in ax.collections if isinstance(c, PathCollection)]
        assert len(markers) == 2  # contacts and the thumb site
        assert min(m.get_zorder() for m in markers) > max(s.get_zorder() for s in surfaces)
        # Mesh hulls: translucent, no edges (no dense wireframe).
        hand_mesh = [s for s in surfaces if len(s.get_facecolor()) and s.get_alpha() == 0.25]
        assert hand_mesh and all(len(s.get_edgecolor()) == 0 or s.get_edgecolor()[:, 3].max() == 0
                                 for s in hand_mesh)  # fmt: skip
        # Framed on the whole object (110 mm long) and the contacts, one scale in every view.
        for axis, (lo, hi) in enumerate([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()]):
            assert np.all(v[:, axis] >= lo) and np.all(v[:, axis] <= hi)
            assert np.all(p[:, axis] >= lo) and np.all(p[:, axis] <= hi)
            assert hi - lo <= np.ptp(v, axis=0).max() + 2 * 30.0
    assert len({ax.get_xlim()[1] - ax.get_xlim()[0] for ax in fig.axes}) == 1


def test_hand_init_reads_an_arm_mounted_mjcf_hand_from_its_palm(tmp_path, capsys):
    xml = write_capsule_hand_mjcf(tmp_path, mount_joint=True)
    sidecar = tmp_path / "arm.hand.json"
    assert main(["hand", "init", str(xml), "--thumb", "f3_tip", "--out", str(sidecar)]) == 0
    out = capsys.readouterr().out
    assert "note: wrist_pitch only moves the palm: reading the hand from body 'palm'" in out
    doc = json.loads(sidecar.read_text())
    assert doc["mjcf_body"] == "palm"
    hand = load_hand(xml, sidecar=sidecar)  # the body comes from the sidecar
    assert hand.n_dofs == 3 and "wrist_pitch" not in hand.joint_names
    # Read from the default root (the post, whose own joint drops), the wrist joint is a DOF.
    kin, _, root = load_hand_kinematics(xml)
    assert root == "post" and "post_yaw" not in kin.joint_names
    assert "wrist_pitch" in kin.dof_names
    # Loaded that way with the palm's sidecar, the wrist DOF is no preshape axis: it only moves
    # the palm, and the wrist pose follows from the thumb.
    doc.pop("mjcf_body")
    side2 = tmp_path / "post.hand.json"
    side2.write_text(json.dumps(doc))
    from_post = load_hand(xml, sidecar=side2, body="post")
    assert "wrist_pitch" in from_post.dof_names
    assert preshape_grid_size(from_post) == preshape_grid_size(hand)
    wrist = from_post.dof_index("wrist_pitch")
    assert np.all(default_preshapes(from_post)[:, wrist] == 0.0)


# ----------------------------------------------------------------------------- drafted couplings
def test_drafted_couplings_of_an_uncoupled_three_finger_urdf(tmp_path, capsys):
    from taskwrench.example_hands import DIST_BOX

    urdf = write_barrett_urdf(tmp_path / "free", shapes="box", mimic=False)
    coupled = write_barrett_urdf(tmp_path / "coupled", shapes="box", mimic=True)
    sidecar = tmp_path / "bh.hand.json"
    code = main(["hand", "init", str(urdf), "--thumb", "bh_finger_3_tip_link", "--out",
                 str(sidecar), "--no-picture"])  # fmt: skip
    out = capsys.readouterr().out
    assert code == 0, out
    doc = json.loads(sidecar.read_text())
    c = doc["couplings"]
    # The values the generator used: its link lengths and ranges, and the couplings its
    # mimic=True model writes (distal 1/3 of proximal, F2 spread = F1 spread).
    gen = {j["name"]: j for j in _core.load_hand(str(coupled), kinematics_only=True).joints}
    free = {j["name"]: j for j in _core.load_hand(str(urdf), kinematics_only=True).joints}
    for f in (1, 2, 3):
        distal, proximal = free[f"bh_j{f}3_joint"], free[f"bh_j{f}2_joint"]
        prox_len = float(np.asarray(distal["origin"])[2, 3])  # 0.07 m, pivot to pivot
        dist_len = DIST_BOX[0][2]  # 0.05 m, pivot to the far end of the distal link
        ranges = (distal["upper"] - distal["lower"]) / (proximal["upper"] - proximal["lower"])
        expected = min(dist_len / (prox_len + dist_len), ranges)
        assert c[f"bh_j{f}3_joint"]["follows"] == f"bh_j{f}2_joint"
        assert c[f"bh_j{f}3_joint"]["ratio"] == pytest.approx(expected, abs=1e-4)
        assert c[f"bh_j{f}3_joint"]["note"].startswith("assumed")
        # Within 0.01 of the generator's own 1/3 (the cap: the ratio of the joint ranges).
        assert c[f"bh_j{f}3_joint"]["ratio"] == pytest.approx(
            gen[f"bh_j{f}3_joint"]["multiplier"], abs=0.01
        )
    assert c["bh_j21_joint"]["follows"] == "bh_j11_joint"
    assert c["bh_j21_joint"]["ratio"] == gen["bh_j21_joint"]["multiplier"] == 1.0
    assert "clutch" not in doc
    # Each proposal is printed with the line that holds it.
    lines = sidecar.read_text().splitlines()
    for joint in c:
        (said,) = [x for x in out.splitlines() if x.strip().startswith(f"coupling {joint} =")]
        number = int(said.split("delete line ")[1].split()[0])
        assert lines[number - 1].strip().startswith(f'"{joint}":')
    # hand check: only notices (the assumptions), exit 0.
    assert main(["hand", "check", str(urdf), "--hand-sidecar", str(sidecar)]) == 0
    out = capsys.readouterr().out
    assert out.count("notice: couplings.") == 4 and "problem:" not in out
    # The bar: force-closure grasps with every finger pressing.
    hand = load_hand(urdf, sidecar=sidecar)
    assert hand.n_dofs == 4  # spread, three proximal joints
    mesh, task = handle_object(tmp_path)
    with pytest.warns(UserWarning, match="no painted thumb region|every vertex"):
        obj = load_object(mesh)
    result = plan(
        hand,
        obj,
        str(task),
        PlanRequest(site_spacing=0.02, pitches=(0.0,), max_candidates=200, seed=0, top=5,
                    progress=False),
    )  # fmt: skip
    assert result.grasps
    for g in result.grasps:
        assert g.epsilon > 0
        touched = set(g.contact_link_names)
        fingers = {
            f for f in (1, 2, 3) if touched & {f"bh_finger_{f}2_link", f"bh_finger_{f}3_link"}
        }
        assert fingers == {1, 2, 3}, (g.position, sorted(touched))


def test_hand_check_exit_codes(tmp_path, capsys):
    urdf = _uncoupled_barrett(tmp_path)
    doc = json.loads(_sidecar_without_clutch(tmp_path, {}).read_text())
    doc.pop("couplings")
    side = tmp_path / "notices.json"
    side.write_text(json.dumps(doc))
    # A sampled preshape grid is a notice: exit 0, said as a notice.
    assert main(["hand", "check", str(urdf), "--hand-sidecar", str(side)]) == 0
    out = capsys.readouterr().out
    assert "notice: the preshape grid has 729 postures" in out and "problem" not in out
    assert "ok" in out and "1 notice(s)" in out
    # A problem: exit 1, said as a problem.
    doc["thumb"]["contact_normal"] = [0.0, -1.0, 0.0]
    side.write_text(json.dumps(doc))
    assert main(["hand", "check", str(urdf), "--hand-sidecar", str(side)]) == 1
    out = capsys.readouterr().out
    assert "problem: thumb.contact_normal" in out and "1 problem(s), 1 notice(s)" in out
    # The bundled hands: nothing at all.
    assert main(["hand", "check", "barrett"]) == 0
    assert "notice" not in capsys.readouterr().out


def test_mjcf_hand_named_from_its_folder(tmp_path):
    from taskwrench.planning.mjcf import hand_name

    folder = tmp_path / "my_gripper_hand"
    xml = write_capsule_hand_mjcf(folder, name="right_hand")
    text = xml.read_text().replace('<mujoco model="right_hand">', "<mujoco>")
    xml.write_text(text)
    import mujoco

    assert hand_name(mujoco.MjModel.from_xml_path(str(xml)), xml) == "my_gripper_hand"
    assert read_mjcf(xml).description["name"] == "my_gripper_hand"
    named = write_capsule_hand_mjcf(tmp_path / "x", name="right_hand")  # model="right_hand"
    assert read_mjcf(named).description["name"] == "right_hand"


def test_check_picture_uses_one_scale_and_light_solids(mesh_urdf, tmp_path):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from taskwrench.planning.plotting import CHECK_FACE, plot_hand_check

    kin, _, _ = load_hand_kinematics(mesh_urdf)
    side = tmp_path / "s.json"
    side.write_text(json.dumps(draft_sidecar(kin, thumb="bh_finger_3_tip_link")))
    hand = load_hand(mesh_urdf, sidecar=side)
    fig = plot_hand_check(hand)
    open_ax, closed_ax = fig.axes
    for get in ("get_xlim", "get_ylim", "get_zlim"):
        assert getattr(open_ax, get)() == getattr(closed_ax, get)()
    for ax in fig.axes:
        solids = [c for c in ax.collections if isinstance(c, Poly3DCollection)]
        assert solids and all(s.get_alpha() <= 0.25 for s in solids)
        import matplotlib.colors as mcolors

        light = np.array(mcolors.to_rgb(CHECK_FACE))
        assert all(np.allclose(s.get_facecolor()[0][:3], light, atol=0.02) for s in solids)
