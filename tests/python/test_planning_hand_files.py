"""A plan records its hand completely (files, digests, MJCF body), and ``validate`` finds the hand
from it, refusing by name a hand file that changed since; ``--hand FILE --hand-sidecar FILE``
name the hand for URDF and MJCF alike. Every hand and object here is generated."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest

from taskwrench import _core
from taskwrench.cli import main
from taskwrench.example_hands import write_barrett_urdf, write_capsule_hand_mjcf
from taskwrench.example_objects import revolved_mesh
from taskwrench.planning import PlanRequest, load_hand, load_object, load_plan_json, plan
from taskwrench.twc import TaskWrenchCluster


def _sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _handle(folder: Path) -> tuple[Path, Path]:
    """A cylinder handle (r 16 mm, 110 mm long, COM at the origin) and a seeded task that pushes
    it about the COM."""
    v, tri = revolved_mesh([(0.016, zz) for zz in np.linspace(-0.055, 0.055, 12)])
    mesh = folder / "handle.stl"
    _core.save_mesh(_core.TriangleMesh(v, tri), str(mesh))
    rng = np.random.default_rng(7)
    w = np.zeros((20, 6))
    w[:, :3] = rng.normal(scale=0.3, size=(20, 3))
    task = folder / "push.csv"
    TaskWrenchCluster(w, reference_point=(0, 0, 0), gravity="removed", sample_rate=100.0).save(task)
    return mesh, task


def _planned(folder: Path, model: Path, thumb: str, seed: int) -> tuple[Path, Path, Path]:
    """Draft the hand's sidecar (``hand init``), plan, save: (plan file, sidecar, task)."""
    sidecar = folder / f"{model.stem}.hand.json"
    assert main(["hand", "init", str(model), "--thumb", thumb, "--out", str(sidecar)]) == 0
    hand = load_hand(model, sidecar=sidecar)
    mesh, task = _handle(folder)
    with pytest.warns(UserWarning, match="no painted thumb region|every vertex"):
        obj = load_object(mesh)
    request = PlanRequest(
        site_spacing=0.02, pitches=(0.0,), max_candidates=150, seed=seed, top=1, progress=False
    )
    result = plan(hand, obj, str(task), request)
    assert result.grasps, result.rejected
    return result.save_json(folder / "plan.json"), sidecar, task


@pytest.fixture(scope="module")
def mjcf_plan(tmp_path_factory):
    folder = tmp_path_factory.mktemp("mjcf_plan")
    model = write_capsule_hand_mjcf(folder)
    path, sidecar, task = _planned(folder, model, "f3_tip", seed=2)
    return model, sidecar, path, task


@pytest.fixture(scope="module")
def urdf_plan(tmp_path_factory):
    folder = tmp_path_factory.mktemp("urdf_plan")
    model = write_barrett_urdf(folder, shapes="box", mimic=True)
    path, sidecar, task = _planned(folder, model, "bh_finger_3_tip_link", seed=0)
    return model, sidecar, path, task


def _validate(path: Path, task: Path, *extra: str) -> list[str]:
    return [
        "validate", "--grasps", str(path), "--task", str(task), "--trials", "1", "--top", "1",
        "--no-progress", *extra,
    ]  # fmt: skip


@pytest.mark.parametrize("which", ["mjcf_plan", "urdf_plan"])
def test_the_plan_records_the_hand_files_and_validate_loads_them(which, request, capsys):
    model, sidecar, path, task = request.getfixturevalue(which)
    doc = json.loads(path.read_text())
    assert doc["format"] == "taskwrench.plan/3"
    files = doc["hand_files"]
    assert files["model"] == str(model.resolve()) and files["sidecar"] == str(sidecar.resolve())
    assert files["model_sha256"] == _sha256(model)
    assert files["sidecar_sha256"] == _sha256(sidecar)
    # The MJCF body the hand hangs from (the palm, as the drafted sidecar says too).
    want_body = json.loads(sidecar.read_text()).get("mjcf_body")
    assert files["mjcf_body"] == want_body and (want_body is None) == (which == "urdf_plan")
    assert load_plan_json(path).hand_files == files
    out = path.with_name("validation.json")
    capsys.readouterr()
    assert main([*_validate(path, task), "--out", str(out), "--force"]) == 0
    result = json.loads(out.read_text())
    assert result["format"] == "taskwrench.validation/1" and len(result["grasps"]) == 1


@pytest.mark.parametrize("which", ["mjcf_plan", "urdf_plan"])
@pytest.mark.parametrize("part", ["model", "sidecar"])
def test_a_hand_file_that_changed_since_planning_is_refused_by_name(
    which, part, request, tmp_path, capsys
):
    model, sidecar, path, task = request.getfixturevalue(which)
    changed = {"model": model, "sidecar": sidecar}[part]
    original = changed.read_bytes()
    try:
        changed.write_bytes(original + b"\n")  # the same hand, another file: refused all the same
        assert main(_validate(path, task)) == 2
        err = capsys.readouterr().err
        assert err.startswith("taskwrench: error: hand:") and err.count("\n") == 1
        assert f"the {part} file {changed.resolve()} changed since" in err
        assert str(path) in err and "--hand FILE" in err
        # Named explicitly, the hand as it is now is used (it still fits the plan).
        assert (
            main([*_validate(path, task), "--hand", str(model), "--hand-sidecar", str(sidecar)])
            == 0
        )
    finally:
        changed.write_bytes(original)
    assert main(_validate(path, task)) == 0


def test_a_missing_hand_file_is_refused_by_name(mjcf_plan, tmp_path, capsys):
    _, _, path, task = mjcf_plan
    doc = json.loads(path.read_text())
    doc["hand_files"]["model"] = str(tmp_path / "gone.xml")
    moved = tmp_path / "plan.json"
    moved.write_text(json.dumps(doc))
    assert main(_validate(moved, task)) == 2
    err = capsys.readouterr().err
    assert f"hand model file {tmp_path / 'gone.xml'}, which is missing" in err


def test_a_plan_naming_its_hand_only_needs_hand_and_sidecar(mjcf_plan, tmp_path, capsys):
    """A plan of the earlier format (no hand files, a hand name like 'bh280') is refused naming
    the hand and the options; ``--hand`` with an MJCF file reads it as MJCF."""
    model, sidecar, path, task = mjcf_plan
    doc = json.loads(path.read_text())
    doc["format"] = "taskwrench.plan/2"
    del doc["hand_files"]
    old = tmp_path / "old.json"
    old.write_text(json.dumps({**doc, "hand": "bh280"}))
    assert main(_validate(old, task)) == 2
    err = capsys.readouterr().err
    assert "names its hand 'bh280' only" in err and "--hand FILE" in err
    old.write_text(json.dumps(doc))
    assert main([*_validate(old, task), "--hand", str(model), "--hand-sidecar", str(sidecar)]) == 0
    # A plan/2 document that carries the field of plan/3 is not one the reader knows.
    old.write_text(json.dumps({**doc, "hand_files": None}))
    assert main(_validate(old, task)) == 2
    assert "hand_files" in capsys.readouterr().err


def test_another_document_is_refused_by_its_format(tmp_path, capsys):
    path = tmp_path / "grasps.json"
    path.write_text(json.dumps({"grasps": [{"wrist": np.eye(4).tolist(), "joints": [0.0]}]}))
    assert main(["validate", "--grasps", str(path), "--protocol", "directions"]) == 2
    err = capsys.readouterr().err
    assert f"plan file {path}: expected a 'taskwrench.plan/3' document, got None" in err


# ----------------------------------------------------------------- the native hand description
def test_the_description_round_trips_and_rebuilds_the_same_hand(mjcf_plan):
    model, sidecar, _, _ = mjcf_plan
    hand = load_hand(model, sidecar=sidecar)
    desc = hand.description()
    assert [j.name for j in desc.joints] == list(hand.joint_names)
    assert [link.name for link in desc.links] == list(hand.link_names)
    back = _core.HandDescription.from_dict(desc.to_dict())
    assert back.to_dict().keys() == desc.to_dict().keys()
    rebuilt = _core.build_hand(back, str(sidecar))
    q = np.linspace(0.1, 0.4, hand.n_dofs)
    np.testing.assert_array_equal(rebuilt.link_poses(q), hand.link_poses(q))
    # The joint records are the ones the simulators read (the MJCF couplings as mimics), and
    # HandModel.joints gives the same records (item access as the dicts they replace).
    assert any(j.mimic >= 0 for j in desc.joints)
    for j, k in zip(desc.joints, hand.joints):
        assert (j.name, j.mimic, j.mimic_leader, j.dof) == (k.name, k.mimic, k["mimic"], k["dof"])
        if j.mimic >= 0:
            assert j.mimic_leader == desc.joints[j.mimic].name and j.dof == -1
    shapes = [s for link in desc.links for s in link.shapes]
    assert [(s.link, s.link_index, s.type) for s in shapes] == [
        (s["link"], s["link_index"], s["type"]) for s in hand.collision_shapes
    ]
    assert {f["tip_link"] for f in hand.fingers} == {f.tip_link for f in hand.fingers}
    with pytest.raises(KeyError):
        hand.fingers[0]["tip"]


def test_the_description_dict_has_one_schema(mjcf_plan):
    model, _, _, _ = mjcf_plan
    doc = load_hand(model, sidecar=mjcf_plan[1]).description().to_dict()
    joint = doc["joints"][0]
    assert {"parent_link", "child_link"} <= set(joint) and "parent" not in joint
    joint["parent"] = joint.pop("parent_link")
    with pytest.raises(ValueError, match=r'joint "[^"]+": expected a "parent_link" entry'):
        _core.HandDescription.from_dict(doc)
