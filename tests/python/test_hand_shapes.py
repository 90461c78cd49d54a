"""The bundled hands' collision shapes: the true-shape models (capsule phalanges; the Barrett's
round palm plate, round knuckles and rounded pads) and the box models kept for comparison
(``barrett_boxes``, ``shadow_boxes``). Each is read by the core and compared with an independent
reading of its URDF (ElementTree, and the palm's PLY read as text)."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from taskwrench.assets import asset_path
from taskwrench.cli import main
from taskwrench.planning import BUNDLED_HANDS, load_hand, load_plan_json
from taskwrench.planning.models import bundled_hand
from taskwrench.sweep.spec import load_spec

TRUE_AND_BOXES = {"barrett": "barrett_boxes", "shadow": "shadow_boxes"}
# Phalanges: the links that close on an object (FACTS.md chains).
PHALANGES = {
    "barrett": [f"f{i}_{p}_link" for i in (1, 2, 3) for p in ("prox", "dist")],
    "shadow": [
        f"{f}{p}" for f in ("ff", "mf", "rf", "lf") for p in ("proximal", "middle", "distal")
    ]
    + ["thproximal", "thmiddle", "thdistal"],
}
EXACT = 1e-12  # sizes and offsets printed with 10 significant digits


def _floats(text: str | None, default: str) -> np.ndarray:
    return np.array([float(v) for v in (text or default).split()])


def _ply_vertices(path: Path) -> np.ndarray:
    """The vertices of an ASCII PLY, read as text (not through assimp)."""
    lines = path.read_text().splitlines()
    count = next(int(line.split()[2]) for line in lines if line.startswith("element vertex"))
    start = lines.index("end_header") + 1
    return np.array([[float(v) for v in line.split()[:3]] for line in lines[start : start + count]])


def _urdf_shapes(path: Path) -> dict[str, list[tuple[str, np.ndarray, np.ndarray, np.ndarray]]]:
    """Per link, in document order: (type, half sizes (3,), origin xyz (3,), rpy (3,)); a mesh's
    half sizes are the half extents of its PLY vertices, which the core's hull must keep."""
    out = {}
    for link in ET.parse(path).getroot().findall("link"):
        shapes = []
        for col in link.findall("collision"):
            origin = col.find("origin")
            xyz = _floats(None if origin is None else origin.get("xyz"), "0 0 0")
            rpy = _floats(None if origin is None else origin.get("rpy"), "0 0 0")
            g = col.find("geometry")[0]
            if g.tag == "box":
                kind, half = "box", _floats(g.get("size"), "") / 2
            elif g.tag in ("cylinder", "capsule"):
                kind = g.tag
                half = np.array([float(g.get("radius")), float(g.get("length")) / 2, 0.0])
            elif g.tag == "sphere":
                kind, half = "sphere", np.array([float(g.get("radius")), 0.0, 0.0])
            else:
                assert g.tag == "mesh", g.tag
                v = _ply_vertices(path.parent / g.get("filename"))
                kind, half = "convex_hull", (v.max(0) - v.min(0)) / 2
            shapes.append((kind, half, xyz, rpy))
        out[link.get("name")] = shapes
    return out


def _rpy_matrix(rpy: np.ndarray) -> np.ndarray:
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


@pytest.mark.parametrize("name", sorted(BUNDLED_HANDS))
def test_every_bundled_hand_reads_as_its_urdf_says(name):
    hand = load_hand(name)
    assert bundled_hand(name) == name and bundled_hand(Path(hand.urdf_path).stem) == name
    want = _urdf_shapes(Path(hand.urdf_path))
    got: dict[str, list] = {}
    for s in hand.collision_shapes:
        got.setdefault(s["link"], []).append(s)
    assert set(got) == {link for link, shapes in want.items() if shapes}
    for link, shapes in want.items():
        assert len(got.get(link, [])) == len(shapes), link
        for (kind, half, xyz, rpy), s in zip(shapes, got.get(link, [])):
            assert s["type"] == kind, link
            origin = np.asarray(s["origin"])
            np.testing.assert_allclose(origin[:3, 3], xyz, rtol=0, atol=EXACT, err_msg=link)
            np.testing.assert_allclose(origin[:3, :3], _rpy_matrix(rpy), rtol=0, atol=1e-9)
            if kind == "convex_hull":
                p = np.asarray(s["points"])
                half_got = (p.max(0) - p.min(0)) / 2
            else:
                half_got = np.asarray(s["half_sizes"])
            np.testing.assert_allclose(half_got, half, rtol=0, atol=EXACT, err_msg=link)


@pytest.mark.parametrize("name", sorted(TRUE_AND_BOXES))
def test_the_true_hands_have_round_phalanges_and_the_box_hands_boxes(name):
    def types(hand_name):
        out: dict[str, list[str]] = {}
        for s in load_hand(hand_name).collision_shapes:
            out.setdefault(s["link"], []).append(s["type"])
        return out

    true, boxes = types(name), types(TRUE_AND_BOXES[name])
    for link in PHALANGES[name]:
        assert true[link] == ["capsule"], link
        assert boxes[link] == ["box"], link
    if name == "barrett":
        # No box anywhere on the real-shape Barrett: the palm plate is a hull, knuckles round.
        assert all(t != "box" for shapes in true.values() for t in shapes)
        assert sorted(true["palm"]) == ["convex_hull", "cylinder"]
        assert boxes["palm"] == ["box"]


def _sidecar(hand) -> dict:
    return json.loads(Path(hand.sidecar_path).read_text())


@pytest.mark.parametrize("name", sorted(TRUE_AND_BOXES))
def test_a_box_model_has_the_kinematics_and_sidecar_of_its_true_hand(name):
    true, boxes = load_hand(name), load_hand(TRUE_AND_BOXES[name])
    assert boxes.name == TRUE_AND_BOXES[name] != true.name
    assert true.joint_names == boxes.joint_names and true.dof_names == boxes.dof_names
    assert true.link_names == boxes.link_names
    np.testing.assert_array_equal(true.lower_limits, boxes.lower_limits)
    np.testing.assert_array_equal(true.upper_limits, boxes.upper_limits)
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = rng.uniform(true.lower_limits, true.upper_limits)
        np.testing.assert_array_equal(true.link_poses(q), boxes.link_poses(q))
    a, b = _sidecar(true), _sidecar(boxes)
    assert a.pop("urdf") == Path(true.urdf_path).name
    assert b.pop("urdf") == Path(boxes.urdf_path).name == f"{TRUE_AND_BOXES[name]}.urdf"
    assert b.pop("name") == a.pop("name") + ", box links"
    assert a == b


def _joints(hand) -> dict[str, tuple[str, np.ndarray]]:
    """Child link -> (parent link, origin xyz) of every joint, read from the URDF."""
    out = {}
    for j in ET.parse(hand.urdf_path).getroot().findall("joint"):
        origin = j.find("origin")
        xyz = _floats(None if origin is None else origin.get("xyz"), "0 0 0")
        out[j.find("child").get("link")] = (j.find("parent").get("link"), xyz)
    return out


def _distance_to_capsule_axis(point: np.ndarray, half_length: float) -> float:
    z = min(max(point[2], -half_length), half_length)
    return float(np.linalg.norm(point - np.array([0.0, 0.0, z])))


@pytest.mark.parametrize("name", sorted(BUNDLED_HANDS))
def test_the_thumb_pad_point_is_on_the_thumb_surface(name):
    # The planner places the sidecar's pad point on the object: it must be on the link surface,
    # the capsule's (its radius from the axis) or the box's (on a face), or grasps float or sink.
    hand = load_hand(name)
    parent, offset = _joints(hand)[hand.thumb_tip_link]
    (shape,) = [s for s in hand.collision_shapes if s["link"] == parent]
    # The tip frame is the distal frame moved by `offset` (a fixed joint without rotation).
    local = (
        np.linalg.inv(np.asarray(shape["origin"]))
        @ np.append(offset + np.asarray(hand.thumb_contact_point), 1.0)
    )[:3]
    half = np.asarray(shape["half_sizes"])
    if shape["type"] == "capsule":
        assert _distance_to_capsule_axis(local, half[1]) == pytest.approx(half[0], abs=EXACT)
        # On the straight part, so the pad normal is the sidecar's (radial) one.
        assert abs(local[2]) < half[1]
    else:
        assert shape["type"] == "box"
        assert np.all(np.abs(local) <= half + EXACT)
        assert np.min(half - np.abs(local)) == pytest.approx(0.0, abs=EXACT)


@pytest.mark.parametrize("name", sorted(TRUE_AND_BOXES))
def test_a_capsule_phalanx_spans_its_link_from_joint_to_joint(name):
    # Each capsule runs along its link's z within [0, length], so the distal cap ends at the tip
    # frame: the rounded pad is where the box's flat end was.
    hand = load_hand(name)
    joints = _joints(hand)
    length = {}
    for parent, xyz in joints.values():
        if parent in PHALANGES[name]:
            assert xyz[:2] == pytest.approx([0.0, 0.0], abs=EXACT)
            length[parent] = xyz[2]
    for s in hand.collision_shapes:
        if s["link"] in PHALANGES[name]:
            r, h = s["half_sizes"][:2]
            origin = np.asarray(s["origin"])
            np.testing.assert_allclose(origin[:3, :3], np.eye(3), atol=EXACT)
            np.testing.assert_allclose(origin[:2, 3], 0.0, atol=EXACT)
            assert origin[2, 3] - h - r == pytest.approx(0.0, abs=EXACT), s["link"]
            assert origin[2, 3] + h + r == pytest.approx(length[s["link"]], abs=EXACT), s["link"]


@pytest.mark.parametrize("name", sorted(TRUE_AND_BOXES.values()))
def test_the_box_hands_plan_from_the_command_line_and_in_a_sweep(tmp_path, capsys, name):
    pencil = str(asset_path("objects", "pencil.ply"))
    task = str(asset_path("tasks", "pencil_writing_model.csv"))
    out = tmp_path / "plan"
    args = ["plan", "--object", pencil, "--hand", name, "--task", task, "--shift-to-com"]
    args += ["--max-candidates", "40", "--threads", "1", "--top", "1", "--no-html"]
    assert main([*args, "--out", str(out)]) == 0, capsys.readouterr().err
    capsys.readouterr()
    assert load_plan_json(out / "plan.json").hand == name
    spec = tmp_path / "s.toml"
    spec.write_text(
        f'hands = ["{name}"]\nobjectives = ["coverage"]\nseeds = [0]\n'
        f'[[pairs]]\nobject = "{pencil}"\ntask = "{task}"\n'
    )
    (unit,) = load_spec(spec).units
    assert unit.hand == name
