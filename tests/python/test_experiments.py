"""The paper's experiments: seeded quick runs repeat their numbers exactly, the report holds every
figure and table, and bad input gets a clear error.

The slow tests share the session's one quick reproduction (conftest's ``quick_reproduction``)."""

from __future__ import annotations

import html
import json
import re

import numpy as np
import pytest

from taskwrench.cli import main
from taskwrench.experiments import EXPERIMENTS, reproduce, run_experiment, table1
from taskwrench.experiments.common import clean_json


def _without_timing(doc):
    """An experiment document without its wall times (the only part not reproducible)."""
    return {k: v for k, v in clean_json(doc).items() if k != "timing"}


def _only(sim, by_sim):
    """The entry of one simulator in a {simulator: ...} mapping."""
    return {sim: by_sim[sim]}


@pytest.mark.slow
def test_quick_table1_repeats_exactly(quick_reproduction, tmp_path):
    # The session's one reproduction ran Table 1 in both simulators on searches shared with
    # fig14. Run again alone, searching by itself, in MuJoCo only (Bullet's trials take most of
    # the run; its own repeatability is tests/python/test_execution.py's): the MuJoCo numbers
    # and everything shared by the simulators repeat exactly.
    out, _ = quick_reproduction
    first = _without_timing(json.loads((out / "table1.json").read_text()))
    again = _without_timing(table1.run(tmp_path, quick=True, seed=0, simulator="mujoco"))
    # What the file says is what the function returned.
    assert _without_timing(json.loads((tmp_path / "table1.json").read_text())) == again
    documented = {"results", "tables", "figures"}
    assert {k: v for k, v in again.items() if k not in documented} == {
        k: v for k, v in first.items() if k not in documented
    }
    a, f = again["results"], first["results"]
    assert a["simulators"] == ["mujoco"] and f["simulators"] == ["bullet", "mujoco"]
    assert "agreement" not in a
    for key in ("sizes", "thresholds", "perturbations", "validation_seed", "paper"):
        assert a[key] == f[key], key
    for key in ("overall", "consistency", "correlation"):
        assert a[key] == _only("mujoco", f[key]), key
    assert a["robust"]["samples"] == f["robust"]["samples"]
    assert a["robust"]["overall"] == _only("mujoco", f["robust"]["overall"])
    per_sim = {"cells", "consistency", "correlation_failures"}
    for task in table1.TASKS:
        ta, tf = a["tasks"][task], f["tasks"][task]
        assert set(ta) == set(tf)
        for key in set(ta) - per_sim - {"correlation_grasps", "robust"}:
            assert ta[key] == tf[key], (task, key)
        ra, rf = ta["robust"], tf["robust"]  # the robust arms: their cells per simulator
        assert {k: v for k, v in ra.items() if k != "cells"} == {
            k: v for k, v in rf.items() if k != "cells"
        }
        assert ra["cells"] == _only("mujoco", rf["cells"]), task
        for key in per_sim:
            assert ta[key] == _only("mujoco", tf[key]), (task, key)
        assert ta["correlation_grasps"] == [
            {**g, "success_rate": _only("mujoco", g["success_rate"])}
            for g in tf["correlation_grasps"]
        ]


@pytest.mark.slow
def test_table1_numbers_are_consistent(quick_reproduction):
    out, _ = quick_reproduction
    res = json.loads((out / "table1.json").read_text())["results"]
    assert res["simulators"] == ["bullet", "mujoco"]
    trials = res["sizes"]["trials"]
    assert trials == 3
    for task in table1.TASKS:
        r = res["tasks"][task]
        # Planning and execution used different demonstrations.
        assert r["held_out_demonstration"] not in r["planning_demonstrations"]
        assert r["held_out_samples"] == 150
        # The coverage arm has the largest Q of the search (the Q spread includes the top), and
        # the two arms are always different grasps.
        assert r["coverage"]["q"] == max(g["q"] for g in r["correlation_grasps"])
        assert r["coverage"]["candidate_index"] != r["epsilon"]["candidate_index"]
        if not r["same_grasp_by_both"]:
            assert r["epsilon"]["epsilon"] >= max(g["epsilon"] for g in r["correlation_grasps"])
        else:
            assert r["epsilon"]["q"] < r["coverage"]["q"]
        for sim in res["simulators"]:
            cell = r["cells"][sim]["coverage"]
            assert cell["success_rate"] == cell["successes"] / trials
            c = r["consistency"][sim]
            assert c["settle_survival"] == c["survived"] / c["trials"]
        assert len(r["trial_seeds"]) == trials
        # The robust arms: the best by robust_q and by robust_epsilon of the robust search, two
        # different grasps, each re-closed on the 8 perturbations.
        rob = r["robust"]
        assert rob["coverage"]["candidate_index"] != rob["epsilon"]["candidate_index"]
        assert rob["coverage"]["robust_samples"] == rob["epsilon"]["robust_samples"] == 8
        for sim in res["simulators"]:
            for arm in ("coverage", "epsilon"):
                cell = rob["cells"][sim][arm]
                assert cell["success_rate"] == cell["successes"] / trials
        # MuJoCo ran every correlation grasp, Bullet the evenly spread subset.
        assert all("mujoco" in g["success_rate"] for g in r["correlation_grasps"])
        assert sum("bullet" in g["success_rate"] for g in r["correlation_grasps"]) == min(
            res["sizes"]["bullet_correlation_grasps"], len(r["correlation_grasps"])
        )
    for sim in res["simulators"]:
        o = res["overall"][sim]
        assert o["coverage_rate"] == pytest.approx(
            sum(res["tasks"][t]["cells"][sim]["coverage"]["successes"] for t in table1.TASKS)
            / (3 * trials)
        )
        assert f"{100 * o['coverage_rate']:.1f} %" in res["interpretation"]
        assert f"{100 * o['epsilon_rate']:.1f} %" in res["interpretation"]
        ro = res["robust"]["overall"][sim]
        assert ro["coverage_successes"] == sum(
            res["tasks"][t]["robust"]["cells"][sim]["coverage"]["successes"] for t in table1.TASKS
        )
        assert f"{100 * ro['coverage_rate']:.1f} %" in res["interpretation"]
    a = res["agreement"]["table1"]
    assert a["trials"] == 3 * 2 * trials
    assert len(a["disagreements"]) == round((1 - a["agreement"]) * a["trials"])
    assert res["thresholds"] == {"slip_mm": 10.0, "slip_deg": 10.0}


def test_bootstrap_and_partial_rank_correlations_on_known_cases():
    rng = np.random.default_rng(4)
    q, e = rng.normal(size=200), rng.normal(size=200)
    s = table1.bootstrap_spearman(q, 2 * q + 1, 200, 0)
    assert s["rho"] == pytest.approx(1.0) and s["ci"] == pytest.approx([1.0, 1.0])
    s = table1.bootstrap_spearman(q, e, 500, 0)
    assert s["ci"][0] < s["rho"] < s["ci"][1] and s["ci"][0] < 0 < s["ci"][1]
    # Success that follows Q alone: Q's partial correlation given epsilon stays near 1; success
    # that follows epsilon alone: near 0, its interval covering 0.
    p = table1.partial_spearman(q, q, e, 300, 1)
    assert p["rho"] > 0.99
    p = table1.partial_spearman(e + 0.3 * rng.normal(size=200), q, e, 300, 1)
    assert abs(p["rho"]) < 0.15 and p["ci"][0] < 0 < p["ci"][1]
    # Success identical to epsilon leaves nothing for Q to explain: undefined, not 0.
    assert table1.partial_spearman(e, q, e, 10, 1)["rho"] is None
    assert table1.partial_spearman([1, 1, 1, 1], [1, 2, 3, 4], [4, 3, 2, 1], 10, 0)["rho"] is None


@pytest.mark.slow
def test_report_holds_every_figure_and_table(quick_reproduction):
    out, report = quick_reproduction
    text = report.read_text()
    results = json.loads((out / "results.json").read_text())
    assert list(results["experiments"]) == list(EXPERIMENTS)
    n_figures = 0
    for name, doc in results["experiments"].items():
        assert doc["figures"] and doc["tables"], name
        for f in doc["figures"]:
            assert (out / f["file"]).stat().st_size > 1000
            assert f'alt="{f["file"]}"' in text
        for t in doc["tables"]:
            assert html.escape(t["title"]) in text
        n_figures += len(doc["figures"])
    # Every figure is embedded, none linked.
    assert len(re.findall(r'<img alt="[^"]+" src="data:image/png;base64,', text)) == n_figures
    assert "taskwrench reproduce --quick --seed 0" in text
    assert "Wall time of each step" in text and "numpy" in text
    # One progress step per experiment step, each timed.
    assert len(results["steps"]) == sum(m.steps(True) for m in EXPERIMENTS.values())
    assert all(s["seconds"] >= 0 for s in results["steps"])


def test_spearman_undefined_for_constant_rates():
    s = table1.spearman([0.1, 0.5, 0.9], [0.0, 0.0, 0.0])
    assert s["rho"] is None and "success rate" in s["note"]
    assert table1.spearman([0.1, 0.5], [0.0, 1.0])["rho"] is None
    assert table1.spearman([0.1, 0.5, 0.9], [0.0, 0.5, 1.0])["rho"] == pytest.approx(1.0)


def test_unknown_experiment_is_refused(tmp_path):
    with pytest.raises(
        ValueError, match="expected one of figs10_12, fig14, table1, coverage, got 'fig99'"
    ):
        run_experiment("fig99", tmp_path, quick=True)
    with pytest.raises(ValueError, match="got 'fig99'"):
        reproduce(tmp_path, quick=True, experiments=["fig99"], progress=False)
    with pytest.raises(SystemExit):
        main(["reproduce", "--only", "fig99", "--out", str(tmp_path)])


@pytest.mark.parametrize("seed", [-1, 1.5, True])
def test_bad_seed_is_refused(tmp_path, seed):
    with pytest.raises(ValueError, match="seed: expected an integer >= 0"):
        run_experiment("fig14", tmp_path, quick=True, seed=seed)
    assert not list(tmp_path.iterdir())  # refused before anything was written


def test_cli_reports_a_bad_seed(tmp_path, capsys):
    assert main(["reproduce", "--quick", "--seed", "-1", "--out", str(tmp_path / "r")]) == 2
    assert "seed: expected an integer >= 0, got -1" in capsys.readouterr().err


def test_an_unknown_simulator_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["reproduce", "--quick", "--simulator", "physx", "--out", str(out)]) == 2
    assert "simulator: expected one of bullet, mujoco, both, got 'physx'" in capsys.readouterr().err
    with pytest.raises(ValueError, match="simulator"):
        run_experiment("table1", tmp_path, quick=True, simulator="ode")
