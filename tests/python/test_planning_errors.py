"""Bad input to the planner: each a ValueError naming the file or argument, never a crash."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from taskwrench.assets import asset_path
from taskwrench.planning import PlanRequest, load_hand, load_object, plan
from taskwrench.twc import TaskWrenchCluster, load_twc


@pytest.fixture(scope="module")
def hand():
    return load_hand("barrett")


@pytest.fixture(scope="module")
def pencil():
    return load_object(asset_path("objects", "pencil.ply"))


@pytest.fixture
def barrett_copy(tmp_path):
    """The bundled Barrett URDF, its palm mesh and sidecar copied to tmp_path for breaking."""
    for name in ("barrett_bh8_280.urdf", "barrett_bh8_280_palm.ply", "barrett_bh8_280.hand.json"):
        shutil.copy(asset_path("hands", name), tmp_path / name)
    return tmp_path / "barrett_bh8_280.urdf"


# ------------------------------------------------------------------ meshes and regions
def test_missing_mesh(tmp_path):
    with pytest.raises(ValueError, match="no_such.ply"):
        load_object(tmp_path / "no_such.ply")


def test_mesh_that_does_not_parse(tmp_path):
    bad = tmp_path / "garbage.ply"
    bad.write_text("this is not a mesh\n")
    with pytest.raises(ValueError, match="garbage.ply"):
        load_object(bad)


def test_empty_mesh(tmp_path):
    empty = tmp_path / "empty.ply"
    empty.write_text(
        "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
        "property float y\nproperty float z\nelement face 0\n"
        "property list uchar int vertex_indices\nend_header\n"
    )
    with pytest.raises(ValueError, match="empty.ply"):
        load_object(empty)


def test_sidecar_colour_matching_no_vertex(tmp_path):
    doc = json.loads(asset_path("objects", "pencil.regions.json").read_text())
    doc["regions"][0]["color"] = "#123456"
    side = tmp_path / "wrong.regions.json"
    side.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match=r"wrong\.regions\.json|#123456"):
        load_object(asset_path("objects", "pencil.ply"), regions=side)


def test_unpainted_object_warns(tmp_path):
    mesh = tmp_path / "pencil.ply"
    shutil.copy(asset_path("objects", "pencil.ply"), mesh)  # no sidecar beside the copy
    with pytest.warns(UserWarning, match="pencil.ply"):
        obj = load_object(mesh)
    assert not obj.regions.painted


def test_bad_density():
    with pytest.raises(ValueError, match="density"):
        load_object(asset_path("objects", "pencil.ply"), density=-1.0)


# ------------------------------------------------------------------ hands
def test_unknown_hand_name():
    with pytest.raises(ValueError, match="hand: expected 'barrett' or 'shadow'"):
        load_hand("allegro")


def test_urdf_with_a_missing_link(barrett_copy):
    text = barrett_copy.read_text()
    barrett_copy.write_text(text.replace('<child link="f1_tip"/>', '<child link="f1_nowhere"/>'))
    with pytest.raises(ValueError, match="barrett_bh8_280"):
        load_hand(barrett_copy)


def test_urdf_with_a_broken_mimic(barrett_copy):
    text = barrett_copy.read_text()
    broken = text.replace('<mimic joint="f1_prox_joint"', '<mimic joint="no_such_joint"', 1)
    assert broken != text
    barrett_copy.write_text(broken)
    with pytest.raises(ValueError, match=r"barrett_bh8_280.*mimic|mimic.*barrett_bh8_280"):
        load_hand(barrett_copy)


def test_hand_sidecar_without_a_thumb_chain(barrett_copy):
    side = barrett_copy.with_name("barrett_bh8_280.hand.json")
    doc = json.loads(side.read_text())
    del doc["thumb"]
    side.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="thumb"):
        load_hand(barrett_copy)


# ------------------------------------------------------------------ tasks
def _small_task(pencil, **meta):
    w = np.tile([0.0, 0.5, 1.0, 0.0, 0.0, 0.0], (10, 1))
    return TaskWrenchCluster(w, reference_point=tuple(pencil.center), **meta)


QUICK = PlanRequest(site_spacing=0.05, pitches=(0.0,), max_candidates=5, progress=False)


def test_twc_in_the_wrong_frame(hand, pencil):
    with pytest.raises(ValueError, match="frame 'world'"):
        plan(hand, pencil, _small_task(pencil, frame="world"), QUICK)


def test_twc_about_another_point(hand, pencil):
    task = load_twc(asset_path("tasks", "pencil_writing_model.csv"))  # torques about z = 0
    with pytest.raises(ValueError, match=r"pencil_writing_model.csv.*6.6 mm"):
        plan(hand, pencil, task, QUICK)


def test_twc_in_unknown_units(tmp_path, hand, pencil):
    csv = tmp_path / "task.csv"
    _small_task(pencil).save(csv)
    side = tmp_path / "task.csv.json"
    doc = json.loads(side.read_text())
    doc["force_unit"] = "furlong"
    side.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="furlong"):
        plan(hand, pencil, csv, QUICK)


@pytest.mark.parametrize("bad", [np.zeros((5, 3)), np.zeros((0, 6)), np.full((2, 6), np.nan)])
def test_bad_disturbance_arrays(hand, pencil, bad):
    with pytest.raises(ValueError, match="task"):
        plan(hand, pencil, bad, QUICK)


# ------------------------------------------------------------------ requests
@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("k", 0.0),
        ("k", -1.0),
        ("objective", "speed"),
        ("site_spacing", 0.0),
        ("pitches", ()),
        ("friction", -0.5),
        ("cone_edges", 2),
        ("top", -1),
        ("max_candidates", 1.5),
        ("threads", 0),
        ("f_max", float("nan")),
        ("ks", (1.0, -2.0)),
        ("screen", "yes"),
        ("progress", 1),
    ],
)
def test_bad_request_fields(field, value):
    with pytest.raises(ValueError, match=f"^{field}: expected"):
        PlanRequest(**{field: value})


def test_preshapes_of_the_wrong_width(hand, pencil):
    task = _small_task(pencil)
    with pytest.raises(ValueError, match=r"preshapes\[0\]: expected 4 values \(the hand's DOFs\)"):
        plan(hand, pencil, task, QUICK.replace(preshapes=np.zeros((2, 3))))


def test_zero_task_force_needs_an_explicit_k(hand, pencil):
    task = np.zeros((4, 6))
    with pytest.raises(ValueError, match="^k: "):
        plan(hand, pencil, task, QUICK)


def test_grasp_types_come_from_the_hand_sidecar(hand, pencil):
    # Any name is a valid request; the hand decides, listing the types its sidecar defines.
    request = QUICK.replace(grasp_type="hook")
    assert request.grasp_type == "hook"
    with pytest.raises(ValueError, match=r"^grasp_type: .*\(power, precision\), got 'hook'"):
        plan(hand, pencil, _small_task(pencil), request)
    assert set(hand.grasp_types) == {"power", "precision"}
