"""The paper's experiments: seeded quick runs repeat their numbers exactly, the report holds every
figure and table, and bad input gets a clear error."""

from __future__ import annotations

import html
import json
import re

import pytest

from taskwrench.cli import main
from taskwrench.experiments import EXPERIMENTS, reproduce, run_experiment, table1
from taskwrench.experiments.common import clean_json


def _without_timing(doc):
    """An experiment document without its wall times (the only part not reproducible)."""
    return {k: v for k, v in clean_json(doc).items() if k != "timing"}


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    report = reproduce(out, quick=True, seed=0, progress=False)
    return out, report


@pytest.mark.slow
def test_quick_table1_repeats_exactly(quick_report, tmp_path):
    out, _ = quick_report
    first = json.loads((out / "table1.json").read_text())
    again = table1.run(tmp_path, quick=True, seed=0)
    assert _without_timing(again) == _without_timing(first)
    # What the file says is what the function returned.
    assert _without_timing(json.loads((tmp_path / "table1.json").read_text())) == _without_timing(
        again
    )


@pytest.mark.slow
def test_table1_numbers_are_consistent(quick_report):
    out, _ = quick_report
    res = json.loads((out / "table1.json").read_text())["results"]
    trials = res["overall"]["trials_per_grasp"]
    assert trials == 3
    for task in table1.TASKS:
        r = res["tasks"][task]
        # Planning and execution used different demonstrations.
        assert r["held_out_demonstration"] not in r["planning_demonstrations"]
        assert r["held_out_samples"] == 150
        # The coverage-optimal grasp has the largest Q of the search, the epsilon-optimal the
        # largest epsilon, and both were executed.
        assert r["coverage"]["q"] == max(g["q"] for g in r["pool"])
        assert r["epsilon"]["epsilon"] == max(g["epsilon"] for g in r["pool"])
        assert r["coverage"]["success_rate"] == r["coverage"]["successes"] / trials
        assert len(r["trial_seeds"]) == trials
    o = res["overall"]
    assert o["coverage_rate"] == pytest.approx(
        sum(res["tasks"][t]["coverage"]["successes"] for t in table1.TASKS) / (3 * trials)
    )
    assert f"{100 * o['coverage_rate']:.1f} %" in res["interpretation"]
    assert f"{100 * o['epsilon_rate']:.1f} %" in res["interpretation"]
    assert res["thresholds"] == {"slip_mm": 10.0, "slip_deg": 10.0}


@pytest.mark.slow
def test_report_holds_every_figure_and_table(quick_report):
    out, report = quick_report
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
    with pytest.raises(ValueError, match="expected one of figs10_12, fig14, table1, got 'fig99'"):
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
