"""Robust ranking (issue 22, section 1): each kept grasp re-closed on seeded perturbations of the
object pose, scored by its mean and low-quantile Q(k0) and its share in force closure, and the
contact margin of every grasp. Real planner, real Bullet contacts, real Qhull hulls."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from taskwrench import _core
from taskwrench.assets import asset_path
from taskwrench.cli import main
from taskwrench.example_hands import write_capsule_hand_mjcf
from taskwrench.example_objects import revolved_mesh
from taskwrench.experiments.common import load_task
from taskwrench.planning import (
    BUNDLED_HANDS,
    PlanRequest,
    load_hand,
    load_object,
    load_plan_json,
    plan,
)
from taskwrench.planning.result import GraspResult, PlanResult
from taskwrench.planning.search import _native_request
from taskwrench.planning.task_frame import resolve_task
from taskwrench.twc import TaskWrenchCluster, load_twc

# The bundled objects and their recorded tasks (the pencil's recorded writing).
OBJECT_TASKS = {
    "pencil": "pencil_writing",
    "knife": "knife_cutting",
    "hammer": "hammer_striking",
    "screwdriver": "screwdriver_driving",
    "mouse": "mouse_sliding",
    "plug": "plug_insertion",
    "bulb": "bulb_screwing",
}
HANDS = tuple(BUNDLED_HANDS)  # the true-shape hands and their box models
SMALL = dict(site_spacing=0.02, max_candidates=120, seed=3, top=4, progress=False)
ROBUST = ("robust_q", "robust_q_p10", "robust_fc")


@pytest.fixture(scope="module")
def barrett():
    return load_hand("barrett")


@pytest.fixture(scope="module")
def plug():
    obj = load_object(asset_path("objects", "plug.ply"))
    task = load_twc(asset_path("tasks", "plug_insertion.csv")).shifted(obj.center)
    return obj, task


@pytest.fixture(scope="module")
def pencil():
    obj = load_object(asset_path("objects", "pencil.ply"))
    task = load_twc(asset_path("tasks", "pencil_writing_model.csv")).shifted(obj.center)
    return obj, task


def _native(hand, obj, task, request: PlanRequest):
    """The native search (its grasps carry the per-perturbation Q's, robust_qs)."""
    dist, _ = resolve_task(task, obj)
    return _core._plan(hand, obj, dist, _native_request(hand, request))


def _signature(g) -> tuple:
    """Everything nominal about a grasp, bit for bit."""
    return (
        g.candidate_index,
        g.q.hex(),
        g.epsilon.hex(),
        g.volume.hex(),
        repr(g.k_m),
        g.force_closure,
        np.asarray(g.contact_points).tobytes(),
        np.asarray(g.contact_normals).tobytes(),
        np.asarray(g.wrist).tobytes(),
        np.asarray(g.joints).tobytes(),
    )


def _robust_signature(g) -> tuple:
    return (g.robust_samples, g.robust_q, g.robust_q_p10, g.robust_fc)


# ---------------------------------------------------------------------------------------------
# Robust ranking off is the nominal search; on, it adds scores and changes nothing nominal.


def test_robust_off_and_on_leave_the_nominal_search_bit_for_bit(barrett, pencil):
    obj, task = pencil
    req = PlanRequest(**{**SMALL, "max_candidates": 300}, objectives=("epsilon",), threads=2)
    off = plan(barrett, obj, task, req)
    on = plan(barrett, obj, task, req.replace(robust_samples=4))
    assert off.grasps and off.robust_grasps == 0 and off.robust_seconds == 0.0
    for a, b in zip(
        [*off.grasps, *off.tops["epsilon"]], [*on.grasps, *on.tops["epsilon"]], strict=True
    ):
        assert _signature(a) == _signature(b)
        assert a.contact_margin == b.contact_margin
        assert a.robust_q is a.robust_q_p10 is a.robust_fc is None and a.robust_samples == 0
        assert b.robust_samples == 4 and 0.0 <= b.robust_fc <= 1.0
        assert 0.0 <= b.robust_q_p10 <= b.robust_q <= 1.0
    assert (off.valid, off.screened, off.rejected) == (on.valid, on.screened, on.rejected)
    # Every grasp of both lists re-closed once.
    unique = {g.candidate_index for g in [*on.grasps, *on.tops["epsilon"]]}
    assert on.robust_grasps == len(unique)


def test_the_contact_margin_is_the_least_engaged_links_clearance(barrett, pencil):
    """Reference: from the grasp's own per-contact depths and links."""
    obj, task = pencil
    result = plan(barrett, obj, task, PlanRequest(**SMALL, threads=2))
    for g in result.grasps:
        per_link = {}
        for link, depth in zip(g.contact_links, g.contact_depths, strict=True):
            per_link[link] = max(per_link.get(link, -math.inf), depth)
        want = max(-d for d in per_link.values())
        assert g.contact_margin == pytest.approx(want, abs=1e-15)
        # A touching link is within the contact distance.
        assert g.contact_margin <= result.request["contact_distance"] + 1e-12


# ---------------------------------------------------------------------------------------------
# Seeded: the same perturbations for every grasp and every thread count.


def test_robust_scores_repeat_and_do_not_depend_on_threads(barrett, plug):
    obj, task = plug
    req = PlanRequest(**SMALL, objective="robust_q", objectives=("robust_fc",), robust_samples=6)
    one = plan(barrett, obj, task, req.replace(threads=1))
    again = plan(barrett, obj, task, req.replace(threads=1))
    two = plan(barrett, obj, task, req.replace(threads=2))
    assert one.grasps
    for other in (again, two):
        for name in ("robust_q", "robust_fc"):
            a, b = one.top_by(name), other.top_by(name)
            assert [_signature(g) + _robust_signature(g) for g in a] == [
                _signature(g) + _robust_signature(g) for g in b
            ]
    # Another seed draws other perturbations.
    moved = plan(barrett, obj, task, req.replace(threads=2, seed=4, max_candidates=0))
    assert moved.seed == 4


def test_the_scores_aggregate_the_per_perturbation_q(barrett, plug):
    """Independent reference: numpy's mean and linear-interpolation quantile of robust_qs."""
    obj, task = plug
    req = PlanRequest(**SMALL, robust_samples=7, robust_quantile=0.3, threads=2)
    raw = _native(barrett, obj, task, req)
    assert raw.grasps
    for g in raw.grasps:
        qs = np.asarray(g.robust_qs)
        assert qs.shape == (7,) and np.all((qs >= 0) & (qs <= 1))
        assert g.robust_q == pytest.approx(qs.mean(), abs=1e-12)
        assert g.robust_q_p10 == pytest.approx(np.quantile(qs, 0.3), abs=1e-12)
        # A perturbation in force closure covers something only if... FC share is a share.
        assert g.robust_fc * 7 == pytest.approx(round(g.robust_fc * 7), abs=1e-12)
        # Mean epsilon: 0 without closure, so 0 exactly when no perturbation closes.
        assert g.robust_epsilon >= 0.0
        assert (g.robust_epsilon > 0.0) == (g.robust_fc > 0.0)
    outcomes = raw.robust_rejected
    assert sum(outcomes.values()) == 7 * raw.robust_grasps


def test_zero_perturbation_scores_equal_the_nominal_grasp(barrett, pencil):
    """Analytic reference: with both scales 0 every perturbation is the nominal pose, so the
    re-closed grasp is the planned one."""
    obj, task = pencil
    req = PlanRequest(
        **SMALL,
        threads=2,
        robust_samples=3,
        robust_position=0.0,
        robust_angle=0.0,
        objectives=("epsilon",),
    )
    result = plan(barrett, obj, task, req)
    grasps = [*result.grasps, *result.tops["epsilon"]]
    assert any(g.force_closure for g in grasps)
    for g in grasps:
        assert g.robust_q == pytest.approx(g.q, abs=1e-12)
        assert g.robust_q_p10 == pytest.approx(g.q, abs=1e-12)
        assert g.robust_fc == (1.0 if g.force_closure else 0.0)
        assert g.robust_epsilon == pytest.approx(g.epsilon, abs=1e-12)


def test_a_robust_objective_ranks_the_coverage_pool(barrett, plug):
    obj, task = plug
    req = PlanRequest(
        **{**SMALL, "max_candidates": 300},
        threads=2,
        objective="coverage",
        objectives=ROBUST,
        robust_samples=4,
        robust_pool=8,
    )
    result = plan(barrett, obj, task, req)
    wide = plan(barrett, obj, task, req.replace(objectives=None, robust_samples=0, top=8))
    pool = {g.candidate_index for g in wide.grasps}
    assert len(pool) == 8
    for name in ROBUST:
        ranked = result.top_by(name)
        assert {g.candidate_index for g in ranked} <= pool and len(ranked) == 4
        # Native key (robust_q, robust_q_p10: first whether any perturbation closes), then the
        # robust score, then the other robust score, then the index.
        keys = [
            tuple(
                -v
                for v in _core.rank_key(
                    name, g.q, g.k_m, g.epsilon, g.volume, g.robust_q, g.robust_q_p10, g.robust_fc
                )
            )
            + (g.candidate_index,)
            for g in ranked
        ]
        assert keys == sorted(keys)
        assert [g.score for g in ranked] == [getattr(g, name) for g in ranked]
    # The pool's best by robust_q is at least as good as the nominal best's robust_q, among the
    # grasps that close on some perturbation when there are any.
    best, nominal = result.top_by("robust_q")[0], result.grasps[0]
    if (best.robust_fc > 0) == (nominal.robust_fc > 0):
        assert best.robust_q >= nominal.robust_q
    else:
        assert best.robust_fc > 0 and nominal.robust_fc == 0


def test_robust_q_ranks_a_grasp_that_never_closes_after_one_that_does():
    """Q needs no closure, so without the gate a grasp whose perturbations never close (robust_fc
    0) would rank first on its higher mean Q; robust_q and robust_q_p10 rank it after every grasp
    that closes on some perturbation, and after the closing one among themselves by score."""
    never = dict(robust_q=0.9, robust_q_p10=0.8, robust_fc=0.0)
    once = dict(robust_q=0.2, robust_q_p10=0.1, robust_fc=0.125)
    nominal = (0.9, 1.0, 0.01, 1e-4)  # q, k_m, epsilon, volume: the same for both
    for name in ("robust_q", "robust_q_p10"):
        k_never = _core.rank_key(name, *nominal, **never)
        k_once = _core.rank_key(name, *nominal, **once)
        assert k_once > k_never, name
        # Among grasps on the same side of the gate the score decides.
        better = dict(once, robust_q=0.3, robust_q_p10=0.2)
        assert _core.rank_key(name, *nominal, **better) > k_once, name
        # The grasp's score stays its robust score, not the gate.
        assert _core.objective_score(name, *nominal, **never) == never[name]
        assert _core.objective_score(name, *nominal, **once) == once[name]
    # robust_fc and robust_epsilon are unchanged: the closure share and epsilon decide.
    assert _core.rank_key("robust_fc", *nominal, **once) > _core.rank_key(
        "robust_fc", *nominal, **never
    )


@pytest.mark.parametrize("function", ["rank_key", "objective_score"])
def test_ranking_functions_refuse_an_unknown_objective_by_name(function):
    with pytest.raises(ValueError, match=r"objective: expected one of coverage, .* got 'nope'"):
        getattr(_core, function)("nope", 0.5, 1.0, 0.1, 0.1)


def test_robust_epsilon_ranks_the_epsilon_pool(barrett, plug):
    """The robust epsilon arm re-ranks the best grasps by epsilon (not by coverage), by the
    native key: robust_epsilon, then robust_fc, then epsilon."""
    obj, task = plug
    req = PlanRequest(
        **{**SMALL, "max_candidates": 300},
        threads=2,
        objective="coverage",
        objectives=("robust_epsilon",),
        robust_samples=4,
        robust_pool=8,
    )
    result = plan(barrett, obj, task, req)
    by_eps = plan(barrett, obj, task, req.replace(objectives=None, robust_samples=0, top=8,
                                                  objective="epsilon"))  # fmt: skip
    by_q = plan(barrett, obj, task, req.replace(objectives=None, robust_samples=0, top=8))
    pool = {g.candidate_index for g in by_eps.grasps}
    ranked = result.top_by("robust_epsilon")
    assert {g.candidate_index for g in ranked} <= pool and len(ranked) == 4
    assert pool != {g.candidate_index for g in by_q.grasps}  # the two pools differ here
    keys = [(-g.robust_epsilon, -g.robust_fc, -g.epsilon, g.candidate_index) for g in ranked]
    assert keys == sorted(keys)
    assert [g.score for g in ranked] == [g.robust_epsilon for g in ranked]
    assert "robust_epsilon" in _core.OBJECTIVES


@pytest.mark.slow  # three 1,500-candidate searches with robust ranking: about 50 s on 2 cores
def test_a_grazing_grasp_is_more_fragile_than_a_firm_one():
    """The plug's best grasps counted a link touching within the contact distance (issue 22,
    measured on the box Barrett, kept as ``barrett_boxes``): a link that no closing finger
    stopped on, only grazing the object. Over the kept force-closure grasps of three Table 1
    objects, those whose least engaged link is beyond the closing tolerance (margin > 0.2 mm: a
    grazing link) stay in force closure on fewer perturbations than those whose every link
    touches or presses (margin <= 0.05 mm).

    Measured (box Barrett, seed 0, 1,500 candidates, top 40, 8 perturbations): grazing 0.375
    (3 grasps: mouse and plug), firm 0.75 (8 grasps: mouse and bulb). The margin is a weak
    predictor within one object; pooled, the difference is a factor of two. The true-shape
    Barrett's rounded links leave no such grazing grasp among these (largest margin 0.2 mm)."""
    barrett = load_hand("barrett_boxes")
    grazing, firm = [], []
    for task in ("mouse_sliding", "bulb_screwing", "plug_insertion"):
        obj, twc, _ = load_task(task)
        req = PlanRequest(
            site_spacing=0.01,
            max_candidates=1500,
            seed=0,
            top=40,
            threads=2,
            progress=False,
            robust_samples=8,
        )
        for g in plan(barrett, obj, twc, req).grasps:
            if g.force_closure and g.contact_margin > req.closing_tolerance:
                grazing.append(g.robust_fc)
            elif g.force_closure and g.contact_margin <= 0.05e-3:
                firm.append(g.robust_fc)
    assert grazing and firm, (len(grazing), len(firm))
    assert np.mean(grazing) < np.mean(firm), (grazing, firm)


# ---------------------------------------------------------------------------------------------
# The plan file and the table.


def test_the_plan_file_keeps_the_robust_scores_and_reads_old_plans(barrett, pencil, tmp_path):
    obj, task = pencil
    result = plan(barrett, obj, task, PlanRequest(**SMALL, threads=2, robust_samples=3))
    path = result.save_json(tmp_path / "plan.json")
    back = load_plan_json(path)
    assert back.robust_grasps == result.robust_grasps
    for a, b in zip(result.grasps, back.grasps, strict=True):
        assert _robust_signature(a) == _robust_signature(b)
        assert a.contact_margin == b.contact_margin
    table = back.table()
    assert "margin" in table and "rob. Q" in table
    assert f"{back.grasps[0].robust_q:7.4f}" in table
    # A plan written before the margin and the robust scores existed still loads.
    doc = json.loads(path.read_text())
    for g in doc["grasps"]:
        for name in ("contact_margin", "robust_q", "robust_q_p10", "robust_fc", "robust_samples"):
            g.pop(name)
    for name in ("robust_grasps", "robust_seconds"):
        doc.pop(name)
    old = PlanResult.from_dict(doc)
    assert old.grasps[0].contact_margin is None and old.grasps[0].robust_q is None
    assert "rob. Q" not in old.table()
    assert GraspResult.from_dict(old.grasps[0].to_dict()).robust_q is None


# ---------------------------------------------------------------------------------------------
# Bad values: one clear error.


@pytest.mark.parametrize(
    ("fields", "match"),
    [
        ({"robust_samples": -1}, "robust_samples: expected an integer >= 0"),
        ({"robust_samples": 2.5}, "robust_samples: expected an integer"),
        ({"robust_samples": 4, "robust_position": -1e-3}, "robust_position: expected a finite"),
        ({"robust_samples": 4, "robust_position": math.inf}, "robust_position: expected a finite"),
        (
            {"robust_samples": 4, "robust_angle": 4.0},
            r"robust_angle: expected an angle in \[0, pi\]",
        ),
        ({"robust_samples": 4, "robust_quantile": 1.5}, r"robust_quantile: expected a value in"),
        ({"robust_samples": 4, "robust_quantile": math.nan}, r"robust_quantile: expected a value"),
        ({"robust_samples": 4, "robust_pool": 0}, "robust_pool: expected an integer >= 1"),
        ({"objective": "robust_q"}, "objective: 'robust_q' .* expected robust_samples > 0"),
        ({"objectives": ("robust_fc",)}, "objectives: 'robust_fc' .* expected robust_samples > 0"),
        ({"objective": "robust"}, "objective: expected one of .*robust_q_p10"),
    ],
)
def test_bad_robust_fields_are_refused_by_name(fields, match):
    with pytest.raises(ValueError, match=match):
        PlanRequest(**fields)


def test_the_defaults_are_the_native_ones():
    native = _core.PlanRequest()
    req = PlanRequest()
    assert (req.robust_samples, req.robust_position, req.robust_angle) == (
        native.robust_samples,
        native.robust_position,
        native.robust_angle,
    )
    assert (req.robust_quantile, req.robust_pool) == (native.robust_quantile, native.robust_pool)
    assert req.robust_samples == 0 and set(ROBUST) <= set(_core.OBJECTIVES)


def test_optimize_refuses_robust_ranking(barrett, pencil):
    from taskwrench.planning import optimize

    obj, task = pencil
    with pytest.raises(ValueError, match="robust_samples"):
        optimize(barrett, obj, task, PlanRequest(robust_samples=2, progress=False), iterations=1)


# ---------------------------------------------------------------------------------------------
# The command line on every bundled hand and object, and on an MJCF hand.


def _plan_cli(tmp_path, hand: str, obj: str, task: str, *extra: str) -> list[str]:
    return [
        "plan",
        "--object",
        obj,
        "--hand",
        hand,
        "--task",
        task,
        "--shift-to-com",
        "--spacing",
        "0.02",
        "--max-candidates",
        "60",
        "--seed",
        "1",
        "--threads",
        "2",
        "--top",
        "1",
        "--no-html",
        "--out",
        str(tmp_path),
        *extra,
    ]


@pytest.mark.parametrize("hand", HANDS)
@pytest.mark.parametrize("name", sorted(OBJECT_TASKS))
def test_plan_robust_8_on_every_bundled_hand_and_object(hand, name, tmp_path, capsys):
    obj = str(asset_path("objects", f"{name}.ply"))
    task = str(asset_path("tasks", f"{OBJECT_TASKS[name]}.csv"))
    code = main(_plan_cli(tmp_path, hand, obj, task, "--robust", "8", "--objective", "robust_q"))
    out = capsys.readouterr().out
    assert code == 0, out
    assert "robust ranking:" in out and "rob. Q" in out
    result = load_plan_json(tmp_path / "plan.json")
    assert result.objective == "robust_q" and result.request["robust_samples"] == 8
    g = result.best
    assert g.robust_samples == 8 and 0.0 <= g.robust_q <= 1.0 and 0.0 <= g.robust_fc <= 1.0
    assert g.contact_margin is not None


def test_plan_robust_8_on_an_mjcf_hand(tmp_path, capsys):
    model = write_capsule_hand_mjcf(tmp_path / "hand")
    sidecar = tmp_path / "capsule.hand.json"
    assert main(["hand", "init", str(model), "--thumb", "f3_tip", "--out", str(sidecar)]) == 0
    capsys.readouterr()
    # A cylinder handle, r 16 mm, 110 mm long, COM at the origin, and a pushing task.
    v, tri = revolved_mesh([(0.016, zz) for zz in np.linspace(-0.055, 0.055, 10)], segments=32)
    mesh = tmp_path / "handle.stl"
    _core.save_mesh(_core.TriangleMesh(v, tri), str(mesh))
    rng = np.random.default_rng(7)
    w = np.zeros((200, 6))
    w[:, :3] = rng.normal(scale=1.0, size=(200, 3)) + [0, 0, -2.0]
    w[:, 3:] = rng.normal(scale=0.01, size=(200, 3))
    task = tmp_path / "push.csv"
    TaskWrenchCluster(w, reference_point=(0, 0, 0), task="push").save(task)
    args = _plan_cli(
        tmp_path / "plan",
        str(model),
        str(mesh),
        str(task),
        "--robust",
        "8",
        "--objective",
        "robust_fc",
        "--hand-sidecar",
        str(sidecar),
        "--robust-position-mm",
        "1",
        "--robust-angle-deg",
        "2",
    )
    args[args.index("--max-candidates") + 1] = "150"
    with pytest.warns(UserWarning, match="no painted thumb region|every vertex"):
        code = main(args)
    out = capsys.readouterr().out
    assert code == 0, out
    result = load_plan_json(tmp_path / "plan" / "plan.json")
    assert result.request["robust_position"] == pytest.approx(1e-3)
    assert result.request["robust_angle"] == pytest.approx(np.deg2rad(2.0))
    assert result.best.robust_samples == 8 and result.objective == "robust_fc"
    # Without --objective, --robust reports the robust scores beside the nominal ranking.
    args = _plan_cli(
        tmp_path / "nominal",
        "barrett",
        str(asset_path("objects", "mouse.ply")),
        str(asset_path("tasks", "mouse_sliding.csv")),
        "--robust",
        "3",
    )
    assert main(args) == 0
    result = load_plan_json(tmp_path / "nominal" / "plan.json")
    assert result.objective == "coverage" and result.best.robust_samples == 3


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--robust", "-2"], "--robust: expected an integer >= 0"),
        (["--robust-position-mm", "1"], "--robust-position-mm: expected with --robust N"),
        (["--robust", "4", "--robust-angle-deg", "400"], "robust_angle: expected an angle"),
        (["--objective", "robust_fc"], "expected robust_samples > 0"),
    ],
)
def test_plan_cli_refuses_bad_robust_values_in_one_line(extra, match, tmp_path, capsys):
    obj = str(asset_path("objects", "pencil.ply"))
    task = str(asset_path("tasks", "pencil_writing.csv"))
    code = main(_plan_cli(tmp_path / "out", "barrett", obj, task, *extra))
    err = capsys.readouterr().err
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("taskwrench: error:"), err
    assert __import__("re").search(match, lines[0]), lines[0]
