"""The planning front end: the known-answer pencil case, determinism, metrics against
independent references, JSON round trips, re-ranking, the optimiser, Ctrl-C."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from taskwrench import GraspWrenchSpace, select_k
from taskwrench.assets import asset_path
from taskwrench.examples import pencil_writing_disturbances
from taskwrench.planning import (
    PlanRequest,
    default_preshapes,
    load_hand,
    load_object,
    load_plan_json,
    optimize,
    plan,
    rerank,
)
from taskwrench.planning import search as search_module
from taskwrench.twc import TaskWrenchCluster

TIP_Z = -0.0875  # m, the pencil tip in the mesh frame


@pytest.fixture(scope="module")
def hand():
    return load_hand("barrett")


@pytest.fixture(scope="module")
def pencil():
    return load_object(asset_path("objects", "pencil.ply"))


@pytest.fixture(scope="module")
def tip_task(pencil):
    """A TWC concentrated at the pencil tip: the writing model (torques about the origin),
    moved to the COM the planner uses."""
    w = pencil_writing_disturbances(n=400, seed=3)
    return TaskWrenchCluster(w, task="writing at the tip", frame="object").shifted(pencil.center)


@pytest.fixture(scope="module")
def coarse(hand):
    """A coarse grid: 2 cm sites, one pitch, spread 0 or pi, three thumb flexions."""
    return PlanRequest(
        site_spacing=0.02,
        pitches=(0.0,),
        preshapes=default_preshapes(hand, n_free=2, n_thumb=3),
        progress=False,
    )


@pytest.fixture(scope="module")
def coverage_plan(hand, pencil, tip_task, coarse):
    return plan(hand, pencil, tip_task, coarse.replace(top=0))


@pytest.fixture(scope="module")
def default_grid_plan(hand, pencil, tip_task):
    """Every valid grasp of 1,500 seeded candidates of the default grid (1 cm sites, five
    pitches, nine preshapes). The 2 cm grid is too coarse for this case: there the
    epsilon-optimal grasp is one of the few near the tip as well."""
    return plan(hand, pencil, tip_task, PlanRequest(max_candidates=1500, progress=False, top=0))


def test_known_answer_coverage_grasp_is_nearer_the_tip(hand, pencil, tip_task, default_grid_plan):
    """Paper sec. 3.1: for writing, the coverage-optimal grasp sits near the tip; the
    epsilon-optimal one does not care where the task pushes."""
    request = PlanRequest(max_candidates=1500, progress=False, objective="epsilon", top=1)
    by_eps = plan(hand, pencil, tip_task, request).best
    coverage_plan = default_grid_plan
    by_q = coverage_plan.best
    assert by_q.thumb_site[2] - TIP_Z < by_eps.thumb_site[2] - TIP_Z - 0.02
    assert by_q.contact_points[:, 2].mean() < by_eps.contact_points[:, 2].mean() - 0.02
    assert by_q.q > by_eps.q
    assert by_eps.epsilon >= by_q.epsilon
    # Ranking the exhaustive search by epsilon afterwards finds the same grasp.
    assert rerank(coverage_plan, "epsilon").best.candidate_index == by_eps.candidate_index


def test_metrics_match_independent_references(coverage_plan, tip_task, pencil):
    r = coverage_plan
    assert r.k == pytest.approx(select_k(tip_task.wrenches, 20.0))  # eq. 10
    assert r.rho == pytest.approx(pencil.torque_scale)
    assert r.candidates == r.evaluated == r.valid + sum(r.rejected.values())
    for g in r.grasps[:5]:
        gws = GraspWrenchSpace(g.contacts(), center=pencil.center, torque_scale=pencil.torque_scale)
        assert g.q == pytest.approx(gws.coverage(tip_task.wrenches, r.k), abs=1e-12)
        np.testing.assert_allclose(
            g.curve_q, gws.coverage_curve(tip_task.wrenches, g.curve_ks), atol=1e-12
        )
        # The planner builds its hulls on joggled input (Qhull 'QJ'): facets move by ~1e-9.
        assert g.epsilon == pytest.approx(gws.epsilon, rel=1e-7)
        assert g.force_closure == gws.force_closure
        assert np.all(np.diff(g.curve_q) >= 0)  # an empirical CDF
    qs = [g.q for g in r.grasps]
    assert qs == sorted(qs, reverse=True)
    assert [g.position for g in r.grasps] == list(range(1, len(r.grasps) + 1))


def test_contacts_sit_on_the_hand_links_they_name(coverage_plan, hand):
    g = coverage_plan.best
    poses = hand.link_poses_from_joints(g.joints, g.wrist)
    for point, link in zip(g.contact_points, g.contact_links, strict=True):
        # Every link's shapes are within ~10 cm of its frame; a contact far from its link frame
        # would mean the wrong pose or the wrong link index.
        assert np.linalg.norm(point - poses[link][:3, 3]) < 0.1
    assert "f3" in " ".join(g.contact_link_names)  # the thumb touches


def test_same_seed_same_result_with_1_and_2_threads(hand, pencil, tip_task):
    req = PlanRequest(
        site_spacing=0.01,
        max_candidates=150,
        seed=7,
        progress=False,
        top=20,
        preshapes=default_preshapes(hand, n_free=2, n_thumb=2),
    )
    one = plan(hand, pencil, tip_task, req.replace(threads=1))
    two = plan(hand, pencil, tip_task, req.replace(threads=2))
    assert one.threads == 1 and two.threads == 2 and one.seed == two.seed == 7
    assert len(one.grasps) == len(two.grasps) > 0
    for a, b in zip(one.grasps, two.grasps, strict=True):
        assert a.candidate_index == b.candidate_index
        assert (a.q, a.epsilon, a.k_m, a.volume) == (b.q, b.epsilon, b.k_m, b.volume)
        np.testing.assert_array_equal(a.wrist, b.wrist)
        np.testing.assert_array_equal(a.contact_points, b.contact_points)
    other = plan(hand, pencil, tip_task, req.replace(seed=8, threads=2))
    assert [g.candidate_index for g in other.grasps] != [g.candidate_index for g in two.grasps]


@pytest.mark.parametrize("objective", ["coverage", "epsilon", "km"])
def test_screening_keeps_the_top_of_the_full_search(hand, pencil, tip_task, objective):
    """Branch and bound (the default with top > 0) against every grasp hulled (screen off)."""
    req = PlanRequest(
        site_spacing=0.01,
        max_candidates=200,
        seed=11,
        progress=False,
        top=6,
        objective=objective,
        preshapes=default_preshapes(hand, n_free=2, n_thumb=2),
    )
    full = plan(hand, pencil, tip_task, req.replace(screen=False))
    fast = plan(hand, pencil, tip_task, req)
    assert full.screened == 0 and fast.valid == full.valid > 20
    assert [g.candidate_index for g in fast.grasps] == [g.candidate_index for g in full.grasps]
    assert [(g.q, g.epsilon, g.k_m) for g in fast.grasps] == [
        (g.q, g.epsilon, g.k_m) for g in full.grasps
    ]
    if objective == "coverage":
        assert fast.screened > 0 and fast.hull_seconds < full.hull_seconds


@pytest.fixture(scope="module")
def multi_base(hand):
    """A small seeded search shared by the several-objectives tests."""
    return PlanRequest(
        site_spacing=0.01,
        max_candidates=200,
        seed=11,
        progress=False,
        top=6,
        preshapes=default_preshapes(hand, n_free=2, n_thumb=2),
    )


@pytest.fixture(scope="module")
def full_searches(hand, pencil, tip_task, multi_base):
    """The independent reference: one full search (every valid grasp hulled) per objective."""
    return {
        o: plan(hand, pencil, tip_task, multi_base.replace(objective=o, screen=False))
        for o in ("coverage", "epsilon", "km")
    }


def _listing(grasps):
    return [(g.position, g.candidate_index, g.q, g.epsilon, g.k_m, g.score) for g in grasps]


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("objectives", [("coverage", "epsilon"), ("coverage", "epsilon", "km")])
def test_one_screened_search_keeps_every_objectives_top(
    hand, pencil, tip_task, multi_base, full_searches, objectives, threads
):
    """One screened search with several objectives returns, per objective, exactly the top list
    of that objective's own full search, whatever the thread count."""
    req = multi_base.replace(objective=objectives[0], objectives=objectives, threads=threads)
    multi = plan(hand, pencil, tip_task, req)
    assert multi.valid == full_searches["coverage"].valid > 20
    assert multi.screened > 0  # the bound did rule grasps out
    assert set(multi.tops) == set(objectives[1:])
    for o in objectives:
        assert len(multi.top_by(o)) == multi_base.top
        assert _listing(multi.top_by(o)) == _listing(full_searches[o].grasps), o
    assert multi.top_by(objectives[0]) is multi.grasps
    # The primary list is the single-objective search's, screened or not.
    single = plan(hand, pencil, tip_task, multi_base.replace(objective=objectives[0]))
    assert _listing(single.grasps) == _listing(multi.grasps)
    assert single.tops == {}


def test_objectives_order_and_a_listed_primary(hand, pencil, tip_task, multi_base, full_searches):
    """The primary objective may also be listed; another primary reorders nothing else."""
    multi = plan(
        hand,
        pencil,
        tip_task,
        multi_base.replace(objective="epsilon", objectives=("km", "coverage")),
    )
    assert multi.objective == "epsilon" and list(multi.tops) == ["km", "coverage"]
    for o in ("epsilon", "km", "coverage"):
        assert _listing(multi.top_by(o)) == _listing(full_searches[o].grasps), o
    assert multi.top_by("k_m") is multi.tops["km"]


def test_several_objectives_with_volume_score_in_full(hand, pencil, tip_task, multi_base):
    """Volume has no screening bound: the search hulls everything and still ranks each list."""
    req = multi_base.replace(objectives=("volume",))
    multi = plan(hand, pencil, tip_task, req)
    assert multi.screened == 0
    full = plan(hand, pencil, tip_task, multi_base.replace(objective="volume", screen=False))
    assert _listing(multi.top_by("volume")) == _listing(full.grasps)


def test_several_objectives_round_trip_and_rerank(hand, pencil, tip_task, multi_base, tmp_path):
    multi = plan(hand, pencil, tip_task, multi_base.replace(objectives=("epsilon",)))
    back = load_plan_json(multi.save_json(tmp_path / "plan.json"))
    assert back.request["objectives"] == ["epsilon"]
    assert _listing(back.top_by("epsilon")) == _listing(multi.top_by("epsilon"))
    assert _listing(back.top_by("coverage")) == _listing(multi.grasps)
    swapped = rerank(multi, "epsilon")
    assert swapped.objective == "epsilon"
    assert _listing(swapped.top_by("coverage")) == _listing(multi.grasps)
    with pytest.raises(ValueError, match="objective: expected one of the searched objectives"):
        multi.top_by("volume")


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (("coverage", "coverage"), "objectives: expected distinct objectives, got 'coverage'"),
        ("epsilon", "objectives: expected a sequence of strings, got 'epsilon'"),
        (("epsilon", 3), "objectives: expected a sequence of strings"),
        (
            ("speed",),
            "objectives: expected names among coverage, epsilon, volume, km, robust_q, "
            "robust_q_p10, robust_fc, robust_epsilon, got 'speed'",
        ),
    ],
)
def test_bad_objectives_are_refused(value, message):
    with pytest.raises(ValueError, match=message):
        PlanRequest(objectives=value)


def test_json_round_trip(coverage_plan, tmp_path):
    r = replace(coverage_plan, grasps=coverage_plan.grasps[:3])
    # An uncovered task gives k_m = inf, which JSON stores as null.
    inf_grasp = replace(r.grasps[2], k_m=math.inf)
    r = replace(r, grasps=[*r.grasps[:2], inf_grasp])
    path = r.save_json(tmp_path / "plan.json")
    assert '"k_m": null' in path.read_text()
    back = load_plan_json(path)
    assert back.grasps[2].k_m == math.inf
    for name in (
        "candidates",
        "evaluated",
        "valid",
        "rejected",
        "threads",
        "seed",
        "k",
        "rho",
        "objective",
        "method",
        "hand",
        "object",
        "request",
        "n_disturbances",
    ):
        assert getattr(back, name) == getattr(r, name), name
    for a, b in zip(r.grasps, back.grasps, strict=True):
        for name in a.__dataclass_fields__:
            x, y = getattr(a, name), getattr(b, name)
            if isinstance(x, np.ndarray):
                np.testing.assert_array_equal(x, y, err_msg=name)
                assert x.shape == y.shape, name
            else:
                assert x == y, name
    assert back.table() == r.table()


def test_plan_json_rejects_other_documents(tmp_path):
    bad = tmp_path / "x.json"
    bad.write_text('{"format": "something/1"}')
    with pytest.raises(ValueError, match="x.json"):
        load_plan_json(bad)
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="not valid JSON"):
        load_plan_json(bad)


def test_optimizer_against_the_coarse_grid(hand, pencil, tip_task, coarse, coverage_plan):
    """Differential evolution over the continuous space, seeded, against the coarse grid's
    best: it must find a grasp at least as good with fewer evaluations."""
    opt = optimize(
        hand, pencil, tip_task, coarse.replace(top=5), iterations=6, population=24, seed=1
    )
    again = optimize(
        hand, pencil, tip_task, coarse.replace(top=5), iterations=6, population=24, seed=1
    )
    assert opt.method == "differential_evolution" and opt.seed == 1
    assert [g.q for g in opt.grasps] == [g.q for g in again.grasps]  # seeded
    assert opt.evaluated < coverage_plan.evaluated
    assert opt.best.q >= coverage_plan.best.q
    assert opt.best.thumb_site[2] < 0  # the tip half, as the exhaustive search found


def test_ctrl_c_returns_the_partial_result_with_a_warning(hand, pencil, tip_task, monkeypatch):
    """An interrupt raised in the progress callback (as Ctrl-C is) stops the workers; plan()
    warns and returns the best grasps so far."""
    calls = {"n": 0}

    def interrupt(self, done, total):
        calls["n"] += 1
        raise KeyboardInterrupt

    monkeypatch.setattr(search_module._Bar, "__call__", interrupt)
    req = PlanRequest(site_spacing=0.005, progress=True, threads=1)
    with pytest.warns(UserWarning, match="interrupted"):
        r = plan(hand, pencil, tip_task, req)
    assert calls["n"] >= 1
    assert r.cancelled and r.evaluated < r.candidates


def test_progress_reports_the_total_once_known(hand, pencil, tip_task, monkeypatch):
    """The native search passes (done, total) to the bar; the total is the candidate count, so
    plan() does not enumerate the candidates itself."""
    seen = []
    monkeypatch.setattr(search_module._Bar, "__call__", lambda self, d, t: seen.append((d, t)))
    req = PlanRequest(site_spacing=0.02, pitches=(0.0,), max_candidates=40, progress=True)
    r = plan(hand, pencil, tip_task, req)
    assert seen and seen[-1] == (r.evaluated, r.candidates) == (40, 40)
    assert all(t in (0, r.candidates) and d <= r.candidates for d, t in seen)


def test_rerank_is_the_native_ranking(hand, pencil, tip_task, coarse, coverage_plan):
    """Re-ranking a full search by another objective gives the order the native planner gives
    when it ranks by that objective itself (one ranking, C++ rank_key)."""
    for objective in ("epsilon", "km", "volume"):
        native = plan(hand, pencil, tip_task, coarse.replace(objective=objective, top=0))
        again = rerank(coverage_plan, objective)
        assert [g.candidate_index for g in again.grasps] == [
            g.candidate_index for g in native.grasps
        ], objective
        assert [g.score for g in again.grasps] == [g.score for g in native.grasps], objective
        assert [g.position for g in again.grasps] == list(range(1, len(native.grasps) + 1))
