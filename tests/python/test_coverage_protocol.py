"""The coverage protocol (``validate --protocol coverage``, :func:`taskwrench.validation.
measure_coverage`) on analytic cases: a 40 mm cube pinched by a generated two-pad gripper (each
pad on a prismatic joint, so its force limit is the squeeze N = ``fingertip_force``), gravity off.

* Pushed in the pads' plane it slides when the push exceeds friction, 2 mu N.
* Pushed along the pinch axis the backdrivable pads float until the opening pad meets its stop
  (3 mm here); the stop then holds far beyond friction.
* A pure torque about the pinch line turns a point pinch (sphere pads) at once, while a flat pinch
  resists up to its corner contacts' friction (MuJoCo's box-box contact: the patch's corners).

Plus: the gauge is ``GraspWrenchSpace.gauge`` of the planned contacts, seeded runs repeat exactly,
the document round-trips, the CLI end to end, and bad input.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from conftest import require

from taskwrench import _core
from taskwrench.cli import main
from taskwrench.planning.models import load_hand
from taskwrench.twc import TaskWrenchCluster
from taskwrench.validation import CoverageValidation, GraspCoverage, measure_coverage

require("mujoco")

HALF = 0.02  # m: half the cube's side
MU = 0.5
SQUEEZE = 5.0  # N: the pads' force limit (prismatic: fingertip_force)
BACKLASH = 0.003  # m: how far a pad can open beyond the planned grasp
PAD_CORNER = 0.015  # m: half the flat pad's side
SPHERE = 0.005  # m: the point pads' radius
# Gravity off, so only the applied wrench loads the pinch; a slow close (m/s), so a small pad
# does not tunnel into the cube while it closes on it.
OPTIONS = {"gravity": [0.0, 0.0, 0.0], "closing_speed": 0.1}


def write_pads(folder: Path, tips: bool) -> tuple[Path, float]:
    """A palm and two opposed pads on prismatic joints along x, at the planned grasp touching the
    cube's faces x = +-HALF: flat 2 x 30 x 30 mm boxes, or spheres (``tips``). Returns the URDF
    and the planned joint value."""
    pad = f'<sphere radius="{SPHERE}"/>' if tips else '<box size="0.002 0.03 0.03"/>'
    grasp = 0.03 - HALF - (SPHERE if tips else 0.001)
    low = grasp - BACKLASH
    joints = ""
    for side, x, axis in (("left", -0.03, 1), ("right", 0.03, -1)):
        joints += (
            f'<joint name="{side}_slide" type="prismatic"><parent link="palm"/>'
            f'<child link="{side}_pad"/><origin xyz="{x} 0 0"/><axis xyz="{axis} 0 0"/>'
            f'<limit lower="{low}" upper="0.03" effort="5" velocity="1"/></joint>\n'
        )
    urdf = (
        '<robot name="pads">\n<link name="palm"><collision><origin xyz="0 0 -0.06"/><geometry>'
        '<box size="0.08 0.04 0.01"/></geometry></collision></link>\n'
        f'<link name="left_pad"><collision><geometry>{pad}</geometry></collision></link>\n'
        f'<link name="right_pad"><collision><geometry>{pad}</geometry></collision></link>\n'
        f"{joints}</robot>\n"
    )
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "pads.urdf").write_text(urdf)
    sidecar = {
        "format": "taskwrench.hand/1",
        "name": "pads",
        "urdf": "pads.urdf",
        "palm_link": "palm",
        "thumb": {
            "tip_link": "left_pad",
            "contact_point": [0.001, 0.0, 0.0],
            "contact_normal": [1.0, 0.0, 0.0],
            "pointing": [0.0, 0.0, 1.0],
        },
        "fingers": [
            {"name": "left", "tip_link": "left_pad", "closing": {"left_slide": 1.0}},
            {"name": "right", "tip_link": "right_pad", "closing": {"right_slide": 1.0}},
        ],
        "grasp_types": {"pinch": {"fingertips_only": True}},
    }
    (folder / "pads.hand.json").write_text(json.dumps(sidecar))
    return folder / "pads.urdf", grasp


def cube() -> _core.PlanningObject:
    v = np.array([[x, y, z] for z in (-HALF, HALF) for y in (-HALF, HALF) for x in (-HALF, HALF)])
    t = [[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4]]
    t += [[2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]]
    mesh = _core.TriangleMesh(v, np.array(t))
    return _core.PlanningObject(mesh, _core.load_thumb_regions(mesh), 1000.0)


def planned(q: float, tips: bool) -> SimpleNamespace:
    """The planned grasp with its contacts: one point per sphere pad, the four corners of each
    flat pad's patch; normals into the cube."""
    if tips:
        points = np.array([[-HALF, 0.0, 0.0], [HALF, 0.0, 0.0]])
        normals = np.array([[1.0, 0, 0], [-1.0, 0, 0]])
    else:
        corners = [(y, z) for y in (-PAD_CORNER, PAD_CORNER) for z in (-PAD_CORNER, PAD_CORNER)]
        points = np.array([[s * HALF, y, z] for s in (-1, 1) for y, z in corners])
        normals = np.array([[1.0, 0, 0]] * 4 + [[-1.0, 0, 0]] * 4)
    return SimpleNamespace(
        wrist=np.eye(4),
        joints=np.array([q, q]),
        contact_points=points,
        contact_normals=normals,
        center=np.zeros(3),
        rho=None,
    )


@pytest.fixture(scope="module")
def pads(tmp_path_factory):
    folder = tmp_path_factory.mktemp("pads")
    out = {}
    for tips in (False, True):
        path, q = write_pads(folder / ("tips" if tips else "flat"), tips)
        out[tips] = (load_hand(path), planned(q, tips), path)
    return out


# In the plane (y, z), along the pinch axis (x), a torque about the pinch line (x).
WRENCHES = np.array(
    [[0, 1.0, 0, 0, 0, 0], [0, 0, 1.0, 0, 0, 0], [1.0, 0, 0, 0, 0, 0], [0, 0, 0, 0.01, 0, 0]]
)


@pytest.fixture(scope="module")
def measured(pads):
    obj = cube()
    return {
        tips: measure_coverage(
            hand,
            obj,
            [grasp],
            WRENCHES,
            simulator="mujoco",
            friction=MU,
            fingertip_force=SQUEEZE,
            progress=False,
            **OPTIONS,
        )
        for tips, (hand, grasp, _) in pads.items()
    }


def test_a_push_in_the_pads_plane_slides_at_2_mu_n_within_the_resolution(measured):
    for tips, doc in measured.items():
        g = doc.grasps[0]
        assert g.executed_as_planned and g.close_slip_distance < 1e-4, tips
        assert set(g.pressing_links) == {"left_pad", "right_pad"}
        for i in (0, 1):  # unit forces: s* |w| = s*
            lo, hi = g.brackets[i]
            assert hi - lo <= 0.1  # the bracket [4, 8] halved 6 times: 1/16
            assert abs(g.breaking_scales[i] - 2 * MU * SQUEEZE) <= hi - lo, (tips, i, lo, hi)


def test_a_push_along_the_pinch_axis_holds_far_higher_once_the_pad_meets_its_stop(measured):
    flat = measured[False].grasps[0]
    assert flat.breaking_scales[2] > 10 * 2 * MU * SQUEEZE


def test_a_torque_about_the_pinch_line_breaks_a_point_pinch_at_once_and_a_flat_pinch_later(
    measured,
):
    point = measured[True].grasps[0].breaking_scales[3] * 0.01  # N m
    flat = measured[False].grasps[0].breaking_scales[3] * 0.01
    # Point contacts without torsional friction: only the cube's inertia resists (10 degrees
    # in the 0.4 s of a hold); the prediction agrees: the torque is outside the point GWS.
    assert point < 1e-4
    assert math.isinf(measured[True].grasps[0].gauges[3])
    # Flat pads: the patch's four corners per pad, each N / 4 with friction mu at r = 15 mm
    # x sqrt 2 from the line: 2 mu N r.
    assert flat == pytest.approx(2 * MU * SQUEEZE * PAD_CORNER * math.sqrt(2), rel=0.1)


def test_bullet_holds_a_flat_pinch_at_several_points_once_its_links_are_cut(pads):
    """Bullet gives one contact point per shape pair; cut into contact pieces
    (``link_contact_pieces``, cpp/src/contact_pieces.hpp) a flat pad holds at several. Against
    the analytic pinch: the in-plane push slides at 2 mu N within the resolution, where the
    whole pad slid early (4.06 of 5.0); the torque about the pinch line is still below the
    analytic patch's 2 mu N r sqrt 2 (Bullet keeps at most 4 points per link pair, and not
    the corners), but well above the one point's."""
    hand, grasp, _ = pads[False]
    got = {
        n: measure_coverage(
            hand, cube(), [grasp], WRENCHES, simulator="bullet", friction=MU,
            fingertip_force=SQUEEZE, progress=False, link_contact_pieces=n, **OPTIONS,
        ).grasps[0]
        for n in (1, 4)
    }  # fmt: skip
    cut, whole = got[4], got[1]
    lo, hi = cut.brackets[0]
    assert abs(cut.breaking_scales[0] - 2 * MU * SQUEEZE) <= hi - lo
    assert whole.breaking_scales[0] < 2 * MU * SQUEEZE - (hi - lo)  # the one point slid early
    patch = 2 * MU * SQUEEZE * PAD_CORNER * math.sqrt(2)  # N m
    assert 0.01 * whole.breaking_scales[3] < 0.25 * patch
    assert 0.01 * cut.breaking_scales[3] > 2 * 0.01 * whole.breaking_scales[3]
    assert 0.01 * cut.breaking_scales[3] < patch


def test_the_gauge_is_the_grasp_wrench_space_gauge_of_the_planned_contacts(measured, pads):
    for tips, doc in measured.items():
        grasp = pads[tips][1]
        gws = _core.GraspWrenchSpace(
            _core.Contacts(grasp.contact_points, grasp.contact_normals, MU),
            center=np.zeros(3),
            cone_edges=8,
        )
        np.testing.assert_array_equal(doc.grasps[0].gauges, gws.gauge(WRENCHES))
    # Independent: a unit push along the pinch axis needs a unit normal force (L1 budget 1);
    # in the plane friction mu per unit normal force: k = 1 / mu.
    g = measured[False].grasps[0].gauges
    assert g[2] == pytest.approx(1.0, rel=1e-9)
    assert g[0] == pytest.approx(1.0 / MU, rel=0.1)  # the 8-edge pyramid's inner radius


def test_the_curves_fit_and_correlation_follow_their_definitions(measured):
    g = measured[False].grasps[0]
    scales = np.array([0.5, 5.0, 6.0, 200.0])
    np.testing.assert_array_equal(
        g.measured_curve(scales), [(g.breaking_scales >= s).mean() for s in scales]
    )
    ks = np.array([0.5, 1.0, 2.0, 3.0])
    np.testing.assert_array_equal(g.predicted_curve(ks), [(g.gauges <= k).mean() for k in ks])
    from scipy.stats import spearmanr

    assert g.spearman == pytest.approx(spearmanr(g.breaking_scales, 1 / g.gauges)[0], abs=1e-12)
    fit = np.isfinite(g.brackets[:, 1]) & (g.breaking_scales > 0) & np.isfinite(g.gauges)
    c = np.exp(np.mean(np.log(g.breaking_scales[fit] * g.gauges[fit])))
    assert g.fitted_scale == pytest.approx(c, rel=1e-12)
    assert g.budget_reference == SQUEEZE * 2


def test_seeded_runs_repeat_exactly_and_the_document_round_trips(pads, tmp_path):
    hand, grasp, _ = pads[False]
    rng = np.random.default_rng(3)
    w = np.zeros((60, 6))
    w[:, :3] = rng.normal(size=(60, 3))
    twc = TaskWrenchCluster(w)
    kw = dict(wrenches=3, simulator="mujoco", friction=MU, fingertip_force=SQUEEZE,
              task_gravity="removed", progress=False, halvings=2, **OPTIONS)  # fmt: skip
    a = measure_coverage(hand, cube(), [grasp], twc, seed=5, **kw)
    b = measure_coverage(hand, cube(), [grasp], twc, seed=5, **kw)
    c = measure_coverage(hand, cube(), [grasp], twc, seed=6, **kw)
    np.testing.assert_array_equal(a.wrenches, b.wrenches)
    np.testing.assert_array_equal(a.grasps[0].brackets, b.grasps[0].brackets)
    assert not np.array_equal(a.wrenches, c.wrenches)
    assert a.parameters["seed"] == 5 and a.parameters["simulator"] == "mujoco"
    assert a.parameters["coverage"]["halvings"] == 2
    assert a.parameters["execution"]["backdrivable"] is True
    path = a.save_json(tmp_path / "coverage.json")
    back = CoverageValidation.from_dict(json.loads(path.read_text()))
    np.testing.assert_array_equal(back.wrenches, a.wrenches)
    np.testing.assert_array_equal(back.grasps[0].brackets, a.grasps[0].brackets)
    np.testing.assert_array_equal(back.grasps[0].gauges, a.grasps[0].gauges)
    assert back.grasps[0].spearman == a.grasps[0].spearman or math.isnan(a.grasps[0].spearman)
    assert back.parameters == a.parameters


@pytest.mark.parametrize("simulator", ["bullet", "mujoco"])
def test_both_engines_run_the_one_protocol_and_restores_repeat_bit_for_bit(pads, simulator):
    hand, grasp, _ = pads[True]
    # The point pinch (Bullet's one contact point per pair is exact there): in the plane at
    # 2 mu N; the same wrench twice from the one snapshot gives the same bracket.
    w = np.array([[0, 1.0, 0, 0, 0, 0], [0, 0, 1.0, 0, 0, 0], [0, 1.0, 0, 0, 0, 0]])
    kw = dict(simulator=simulator, friction=MU, fingertip_force=SQUEEZE, progress=False, **OPTIONS)
    doc = measure_coverage(hand, cube(), [grasp], w, **kw)
    g = doc.grasps[0]
    assert g.executed_as_planned
    for i in (0, 1):
        lo, hi = g.brackets[i]
        assert abs(g.breaking_scales[i] - 2 * MU * SQUEEZE) <= hi - lo, (i, lo, hi)
    np.testing.assert_array_equal(g.brackets[0], g.brackets[2])
    # Two grasps at once on two threads: the same results.
    again = measure_coverage(hand, cube(), [grasp, grasp], w, threads=2, **kw)
    for h in again.grasps:
        np.testing.assert_array_equal(h.brackets, g.brackets)


def test_bad_input_is_refused_by_name(pads, measured):
    hand, grasp, _ = pads[False]
    obj = cube()
    kw = dict(simulator="mujoco", progress=False)
    twc = TaskWrenchCluster(np.ones((5, 6)))
    with pytest.raises(ValueError, match="wrenches: expected an integer >= 1, got 0"):
        measure_coverage(hand, obj, [grasp], twc, wrenches=0, task_gravity="removed", **kw)
    with pytest.raises(ValueError, match="task"):
        measure_coverage(hand, obj, [grasp], np.zeros((0, 6)), **kw)
    with pytest.raises(ValueError, match="contacts"):
        measure_coverage(hand, obj, [(np.eye(4), grasp.joints)], WRENCHES, **kw)
    with pytest.raises(ValueError, match="coverage.halvings"):
        measure_coverage(hand, obj, [grasp], WRENCHES, halvings=0, **kw)
    with pytest.raises(ValueError, match="backdrivable"):
        measure_coverage(hand, obj, [grasp], WRENCHES, backdrivable=False, **kw)
    g = measured[False].grasps[0]
    with pytest.raises(ValueError, match="scales: expected a strictly increasing grid"):
        g.measured_curve([1.0, 3.0, 2.0])
    with pytest.raises(ValueError, match="ks: expected a strictly increasing grid"):
        g.predicted_curve([1.0, 1.0])
    with pytest.raises(ValueError, match="ks: expected finite"):
        g.predicted_curve([1.0, math.nan])
    assert isinstance(g, GraspCoverage)


@pytest.fixture(scope="module")
def pad_plan(pads, tmp_path_factory):
    """A plan file of the flat pinch, as ``taskwrench plan`` writes one, and the cube's mesh."""
    from taskwrench.planning.result import GraspResult, PlanResult

    folder = tmp_path_factory.mktemp("pad_plan")
    hand, grasp, urdf = pads[False]
    mesh = folder / "cube.stl"
    _core.save_mesh(cube().mesh, str(mesh))
    g = GraspResult(
        position=1, candidate_index=0, thumb_vertex=0, thumb_site=np.zeros(3),
        thumb_direction=np.array([1.0, 0, 0]), pitch=0.0, preshape=grasp.joints,
        wrist=grasp.wrist, dofs=grasp.joints, joints=grasp.joints,
        contact_points=grasp.contact_points, contact_normals=grasp.contact_normals,
        contact_links=np.array([1] * 4 + [2] * 4), contact_link_names=("left_pad", "right_pad"),
        contact_depths=np.zeros(8), friction=MU, q=1.0, epsilon=0.1, volume=0.1, k_m=1.0,
        force_closure=True, gws_rank=6, score=1.0, curve_ks=np.array([1.0]),
        curve_q=np.array([1.0]), rho=0.03, k=1.0, center=np.zeros(3), seed=0, hand="pads",
        object=str(mesh),
    )  # fmt: skip
    result = PlanResult(
        grasps=[g], candidates=1, evaluated=1, valid=1, rejected={}, contact_seconds=0.0,
        hull_seconds=0.0, coverage_seconds=0.0, wall_seconds=0.0, threads=1, cancelled=False,
        rho=0.03, k=1.0, ks=np.array([1.0]), seed=0, objective="coverage",
        method="exhaustive", hand="pads", object=str(mesh), center=np.zeros(3),
        n_disturbances=2,
    )  # fmt: skip
    plan = result.save_json(folder / "plan.json")
    task = TaskWrenchCluster(WRENCHES[:2]).save(folder / "task.csv")
    return plan, urdf, task


def _cli(capsys, argv):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_the_cli_measures_draws_and_writes_the_document(pad_plan, tmp_path, capsys):
    plan, urdf, task = pad_plan
    picture, doc = tmp_path / "coverage.png", tmp_path / "coverage.json"
    code, out, err = _cli(capsys, [
        "validate", "--protocol", "coverage", "--grasps", str(plan), "--hand", str(urdf),
        "--task", str(task), "--task-gravity", "removed", "--simulator",
        "mujoco", "--wrenches", "2", "--out", str(picture), "--json", str(doc), "--no-progress",
    ])  # fmt: skip
    assert code == 0, err
    assert picture.stat().st_size > 0
    result = CoverageValidation.from_dict(json.loads(doc.read_text()))
    assert result.parameters["simulator"] == "mujoco"
    assert len(result.grasps) == 1 and result.wrenches.shape == (2, 6)
    assert "spearman" in out.lower()


def test_the_cli_refuses_a_hand_without_torque_limits(pad_plan, tmp_path, capsys):
    plan, urdf, task = pad_plan
    side = json.loads(urdf.with_suffix(".hand.json").read_text())
    del side["fingers"]  # no finger closes a joint: nothing is torque-limited
    bare = tmp_path / "bare.hand.json"
    bare.write_text(json.dumps({**side, "urdf": str(urdf)}))
    code, _, err = _cli(capsys, [
        "validate", "--protocol", "coverage", "--grasps", str(plan), "--hand", str(urdf),
        "--hand-sidecar", str(bare), "--task", str(task), "--task-gravity",
        "removed", "--simulator", "mujoco", "--no-progress",
    ])  # fmt: skip
    assert code == 2
    assert err.startswith("taskwrench: error:") and "force-limited" in err
    assert len(err.strip().splitlines()) == 1
