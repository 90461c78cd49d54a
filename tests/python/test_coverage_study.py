"""The coverage study (issue 23, sec. 2): grasp selection, statistics, interpretation, and one
tiny end-to-end run."""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest
from scipy import stats as sps

from taskwrench.experiments import EXPERIMENTS, coverage_study
from taskwrench.experiments.coverage_study import (
    Sizes,
    across,
    best_predictor,
    fit_budget,
    goal_met,
    grasp_numbers_at,
    interpretation,
    stratified,
    verdict,
    within,
)


def _synthetic_metrics(m: int = 400, seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = rng.beta(2, 5, m)
    eps = 0.02 * q + 0.01 * rng.random(m) ** 2  # correlated with Q, as in a real search
    return q, eps


# --------------------------------------------------------------------------- selection
def test_stratified_covers_both_ranges_and_is_deterministic():
    q, eps = _synthetic_metrics()
    a = stratified(q, eps, 30)
    assert a == stratified(q, eps, 30)
    assert len(a) == 30 == len(set(a)) and a == sorted(a)
    for v in (q, eps):
        assert int(np.argmin(v)) in a and int(np.argmax(v)) in a
        # every quintile of the metric's range over the candidates is represented
        ranks = sps.rankdata(v)[a] / v.size
        assert all(np.any((ranks > lo) & (ranks <= lo + 0.2)) for lo in np.arange(0, 1, 0.2))
    top = list(np.argsort(-q)[:30])
    assert sorted(top) != a  # not just the top of Q


def test_stratified_covers_the_joint_range_better_than_a_spread_in_q():
    q, eps = _synthetic_metrics()
    a = stratified(q, eps, 12)
    assert np.ptp(eps[a]) == pytest.approx(np.ptp(eps)) and np.ptp(q[a]) == pytest.approx(np.ptp(q))
    pts = np.column_stack([sps.rankdata(q), sps.rankdata(eps)]) / q.size

    def radius(idx):
        """The farthest any candidate is from its nearest chosen grasp (rank space)."""
        d = np.linalg.norm(pts[:, None, :] - pts[list(idx)][None, :, :], axis=2)
        return d.min(axis=1).max()

    by_q = np.argsort(q)[np.linspace(0, q.size - 1, 12).round().astype(int)]
    assert radius(a) < radius(by_q)


def test_stratified_small_and_bad_input():
    assert stratified([0.1, 0.2], [0.0, 0.1], 5) == [0, 1]
    with pytest.raises(ValueError, match="q, eps"):
        stratified([0.1, 0.2], [0.1], 1)
    with pytest.raises(ValueError, match="finite"):
        stratified([0.1, math.nan], [0.1, 0.2], 1)
    with pytest.raises(ValueError, match="n: expected"):
        stratified([0.1, 0.2], [0.1, 0.2], 0)
    with pytest.raises(ValueError, match="bins"):
        stratified([0.1, 0.2, 0.3], [0.1, 0.2, 0.3], 2, bins=0)


# --------------------------------------------------------------------------- statistics
def _grasps(n_grasps: int, n_w: int, seed: int, proportional: bool, c: float = 37.0):
    """Synthetic grasps: gauges, and breaking scales c / g (proportional) or independent."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n_grasps):
        g = rng.lognormal(rng.normal(0.5, 0.6), 0.5, n_w)
        s = c / g if proportional else rng.lognormal(1.0, 0.7, n_w)
        out.append((g, s, rng.random() * 0.01))
    return out


def test_proportional_breaking_scales_give_rho_one_and_the_exact_budget():
    c, k0 = 37.0, 2.5
    grasps = _grasps(25, 16, 1, True, c)
    for g, s, _ in grasps:
        assert sps.spearmanr(s, 1 / g).statistic == pytest.approx(1.0)
    s_all = np.concatenate([s for _, s, _ in grasps])
    g_all = np.concatenate([g for g, _, _ in grasps])
    assert fit_budget(s_all, g_all) == pytest.approx(c, rel=1e-12)
    rows = []
    for g, s, e in grasps:
        r = grasp_numbers_at(s, g, g * 20.0 / c, k0=k0, budget=c, fingertip_force=20.0)
        # measured Q_sim at s0 = c / k0 is predicted Q(k0) exactly, wrench by wrench
        assert r["q_sim"] == r["q"] == pytest.approx(np.mean(g <= k0))
        assert r["q_hand"] == r["q"]  # g_hand = 20 g / c: the hand holds s w iff s <= c / g
        assert r["hand_ratio"] == pytest.approx(1.0)
        assert r["min_scale"] == pytest.approx(c / np.max(g))
        rows.append({**r, "epsilon": e})
    w = within([1.0] * 25, 500, 0)
    assert w["mean"] == 1.0 and w["ci"] == [1.0, 1.0]
    a = across(rows, 500, 0)
    assert a["q_sim"]["q"]["rho"] == pytest.approx(1.0)
    assert a["k_m"]["q"]["rho"] == pytest.approx(1.0)
    assert a["k_m"]["q"]["ci"][0] == pytest.approx(1.0)


def test_independent_noise_gives_intervals_containing_zero():
    grasps = _grasps(40, 24, 2, False)
    rhos = [sps.spearmanr(s, 1 / g).statistic for g, s, _ in grasps]
    w = within(rhos, 1000, 0)
    assert w["ci"][0] < 0 < w["ci"][1]
    rows = []
    c = fit_budget(
        np.concatenate([s for _, s, _ in grasps]), np.concatenate([g for g, _, _ in grasps])
    )
    for g, s, e in grasps:
        rows.append(
            {**grasp_numbers_at(s, g, g, k0=2.0, budget=c, fingertip_force=20.0), "epsilon": e}
        )
    a = across(rows, 1000, 0)
    for key in ("q", "epsilon"):
        ci = a["q_sim"][key]["ci"]
        assert ci[0] < 0 < ci[1], key
    assert a == across(rows, 1000, 0)  # seeded


def test_fit_budget_leaves_out_censored_and_zero():
    assert fit_budget([2.0, 0.0, 4.0], [5.0, 1.0, 1.0], [3.0, 1.0, math.inf]) == pytest.approx(10.0)
    assert math.isnan(fit_budget([0.0], [1.0]))


# --------------------------------------------------------------------------- interpretation
def _corr(rho, lo, hi):
    return {"rho": rho, "ci": [lo, hi], "n": 30, "note": ""}


def _stats(q, qh, e, wmean):
    return {
        "grasps": 30,
        "executed": 28,
        "not_executed": 2,
        "not_executed_drifted": 2,
        "median_not_executed_drift_mm": 40.0,
        "wrenches": 28 * 32,
        "wrenches_censored_high": 3,
        "wrenches_broke_at_min": 0,
        "fitted_budget_n": 40.0,
        "s0": 10.0,
        "median_budget_reference_n": 60.0,
        "median_hand_ratio": 1.3,
        "within": {
            "n": 28,
            "mean": wmean,
            "ci": [wmean - 0.03, wmean + 0.02],
            "sd": 0.1,
            "median": wmean,
            "min": 0.2,
            "max": 1.0,
            "share_at_least_0_85": 0.5,
        },  # fmt: skip
        "within_hand": {"n": 28, "mean": 0.8, "ci": [0.7, 0.85], "sd": 0.1},
        "across": {
            "q_sim": {"q": q, "q_hand": qh, "epsilon": e},
            "partial_q_given_epsilon": _corr(0.5, 0.2, 0.7),
            "partial_q_hand_given_epsilon": _corr(0.4, 0.1, 0.6),
            "k_m": {
                "q": _corr(0.3, 0.0, 0.5),
                "q_hand": _corr(0.2, -0.1, 0.4),
                "epsilon": _corr(0.1, -0.2, 0.3),
            },  # fmt: skip
        },
    }


def _res(per_task):
    return {
        "simulators": ["mujoco"],
        "statistics": {"mujoco": {"tasks": per_task, "pooled": next(iter(per_task.values()))}},
        "table1": {"tasks": []},
        "changed_after_results": [],
    }


def test_interpretation_says_where_q_predicts():
    good = _stats(_corr(0.85, 0.75, 0.92), _corr(0.6, 0.4, 0.7), _corr(0.1, -0.2, 0.4), 0.9)
    text = interpretation(_res({"mouse_sliding": good}))
    assert "Q predicts the measured coverage across grasps here" in text
    assert "met by Q." in text and "Best: Q, its interval above the others'" in text
    assert "at or above the 0.85 goal" in text
    assert "the across-grasp goal is met on 1 of 1 tasks (mouse sliding), enough" in text
    assert "2 not, left out" in text and "3 of 896 wrenches held at the largest scale" in text
    assert "Of those, 2 drifted beyond the closing thresholds" in text and "40 mm" in text
    assert "changed after seeing results: none" in text


def test_interpretation_says_where_q_does_not_predict():
    bad = _stats(_corr(0.05, -0.3, 0.4), _corr(0.2, -0.1, 0.5), _corr(0.5, 0.2, 0.7), 0.6)
    text = interpretation(_res({"plug_insertion": bad}))
    assert "Q does not predict the measured coverage across grasps here" in text
    assert "not met." in text and "Best: epsilon, though its interval overlaps" in text
    assert "below the 0.85 goal" in text
    assert "the across-grasp goal is met on 0 of 1 tasks, short of" in text
    backwards = copy.deepcopy(bad)
    backwards["across"]["q_sim"]["q"] = _corr(-0.6, -0.8, -0.3)
    assert "BACKWARDS" in interpretation(_res({"plug_insertion": backwards}))


def test_verdict_goal_and_best_predictor_rules():
    assert verdict(_corr(0.3, 0.1, 0.5)) == "predicts"
    assert verdict(_corr(0.3, -0.1, 0.5)) == "unclear"
    assert verdict({"rho": None, "ci": None}) == "undefined"
    # 0.75 but its interval overlaps epsilon's: not met
    assert goal_met({"q": _corr(0.75, 0.5, 0.9), "q_hand": _corr(0.1, 0, 0.2),
                     "epsilon": _corr(0.6, 0.4, 0.7)}) == (False, None)  # fmt: skip
    assert goal_met({"q": _corr(0.5, 0.3, 0.6), "q_hand": _corr(0.8, 0.72, 0.9),
                     "epsilon": _corr(0.6, 0.4, 0.7)}) == (True, "q_hand")  # fmt: skip
    assert best_predictor({"q": {"rho": None}, "q_hand": {"rho": None},
                           "epsilon": {"rho": None}}) == (None, False)  # fmt: skip


# --------------------------------------------------------------------------- end to end
def test_registered():
    assert EXPERIMENTS["coverage"] is coverage_study
    with pytest.raises(ValueError, match="sizes"):
        coverage_study.run("unused", quick=True, sizes={"grasps": 1})


@pytest.mark.slow
def test_tiny_end_to_end_run(tmp_path):
    sizes = Sizes(("mouse_sliding",), 3, 1, 3, 1, 1, 2, 50)
    doc = coverage_study.run(tmp_path, quick=True, seed=0, sizes=sizes)
    res = doc["results"]
    on_disk = json.loads((tmp_path / "coverage.json").read_text())
    assert on_disk["results"]["interpretation"] == res["interpretation"]
    st = res["statistics"]["mujoco"]["tasks"]["mouse_sliding"]
    assert (
        st["grasps"] == 3 and res["statistics"]["bullet"]["tasks"]["mouse_sliding"]["grasps"] == 1
    )
    assert st["executed"] + st["not_executed"] == 3
    recs = res["tasks"]["mouse_sliding"]["grasps"]["mujoco"]
    for r in recs:
        assert r["force_closure"]
        assert len(r["gauges"]) == len(r["hand_gauges"]) == len(r["breaking_scales"]) == 3
        if r["executed_as_planned"]:
            lo, hi = np.asarray(r["brackets"], float).T
            assert np.all(lo <= np.asarray(r["breaking_scales"])) and np.all(lo < hi)
    t1 = res["table1"]["hands"]
    assert set(t1) == {"ratchet", "force_limited"} and t1["force_limited"]["options"] == {
        "backdrivable": True
    }
    assert res["convergence"]["grasps"] == 1
    files = {f["file"] for f in doc["figures"]}
    assert {"coverage_curves_mouse_sliding.png", "coverage_scatter.png"} <= files
    assert all((tmp_path / f).stat().st_size > 0 for f in files)
    assert any(t["title"].startswith("The correlation table") for t in doc["tables"])
