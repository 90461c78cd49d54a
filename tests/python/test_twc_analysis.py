"""Distribution analysis: known answers for Q-Q straightness, statistics against scipy."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from scipy import stats

from taskwrench.assets import asset_path
from taskwrench.twc import (
    anderson_darling,
    compare_clusters,
    compare_to_model,
    energy_distance,
    fit_model,
    load_twc,
    qq,
    qq_two_sample,
)

N = 2000
# For a sample from the model, n (1 - r) of the probability-plot correlation stays O(1)
# (Filliben 1975; de Wet & Venter): about 0.9 on average for the normal and 0.4 for the uniform,
# rarely above 3. 10 / n is therefore far in the tail for a true model, while a clearly wrong
# shape (skewness 1.4, or a normal read as a uniform) gives 1 - r of a few percent.
STRAIGHT = 10.0 / N


def _rng(seed):
    return np.random.default_rng(seed)


def test_uniform_sample_is_straight_against_uniform():
    x = _rng(0).uniform(-3, 5, N)
    q = qq(x, "uniform")
    assert 1 - q.r < STRAIGHT
    assert q.slope == pytest.approx(8.0, rel=0.02)  # the fitted scale
    assert q.intercept == pytest.approx(-3.0, abs=0.05)  # and location


def test_normal_sample_is_straight_against_normal():
    x = _rng(1).normal(2.0, 0.5, N)
    q = qq(x, "normal")
    assert 1 - q.r < STRAIGHT
    assert q.slope == pytest.approx(0.5, rel=0.05)
    assert q.intercept == pytest.approx(2.0, abs=0.05)


@pytest.mark.parametrize("against", ["normal", "uniform"])
def test_skewed_sample_is_not_straight(against):
    x = _rng(2).gamma(2.0, size=N)
    assert 1 - qq(x, against).r > STRAIGHT


def test_normal_sample_is_not_uniform():
    assert 1 - qq(_rng(3).normal(size=N), "uniform").r > STRAIGHT


def test_qq_correlation_agrees_with_an_independent_computation():
    x = _rng(4).normal(size=N)
    positions = stats.norm.ppf((np.arange(1, N + 1) - 0.5) / N)  # Hazen, not Filliben
    r_hazen = np.corrcoef(positions, np.sort(x))[0, 1]
    assert qq(x, "normal").r == pytest.approx(r_hazen, abs=1e-3)


def test_pencil_task_is_neither_uniform_nor_normal():
    # The paper's section 2.3.2 finding, on the bundled writing model.
    twc = load_twc(asset_path("tasks", "pencil_writing_model.csv"))
    n = len(twc)
    for model in ("uniform", "normal"):
        for row in compare_to_model(twc, model, as_frame=False):
            assert 1 - row["qq_r"] > 10.0 / n, (model, row["component"])


def test_ks_and_ad_against_scipy():
    x = _rng(5).normal(1.0, 3.0, 500)
    rows = compare_to_model(
        np.tile(x[:, None], (1, 6)), "normal", components=("fx",), as_frame=False
    )
    fitted = stats.norm(x.mean(), x.std(ddof=1))
    assert rows[0]["ks"] == pytest.approx(stats.kstest(x, fitted.cdf).statistic, rel=1e-12)
    reference = stats.anderson(x, "norm", method="interpolate").statistic
    assert rows[0]["ad"] == pytest.approx(reference, rel=1e-10)
    assert anderson_darling(x, fitted.cdf) == pytest.approx(reference, rel=1e-10)
    # A uniform fit keeps every sample strictly inside, so A^2 stays finite.
    u = _rng(6).uniform(size=300)
    model = fit_model(u, "uniform")
    assert model.cdf(u.min()) > 0 and model.cdf(u.max()) < 1
    assert np.isfinite(anderson_darling(u, model.cdf))


def test_two_sample_qq():
    a = _rng(7).normal(size=800)
    b = 3.0 + 2.0 * _rng(8).normal(size=800)
    q = qq_two_sample(a, b)
    assert np.array_equal(q.x, np.sort(a)) and np.array_equal(q.y, np.sort(b))
    assert 1 - q.r < 10.0 / 800
    assert q.slope == pytest.approx(2.0, rel=0.1)  # relative scale
    e = _rng(9).exponential(size=800)
    assert 1 - qq_two_sample(a, e).r > 10.0 / 800


def test_compare_clusters_against_scipy():
    a = _rng(10).normal(size=(600, 6))
    b = _rng(11).normal(size=(400, 6)) + [0.5, 0, 0, 0, 0, 0]
    rows = compare_clusters(a, b, as_frame=False)
    assert [r["component"] for r in rows] == ["fx", "fy", "fz", "tx", "ty", "tz", "6-D"]
    for j, row in enumerate(rows[:6]):
        assert row["ks"] == pytest.approx(stats.ks_2samp(a[:, j], b[:, j]).statistic)
        assert row["wasserstein"] == pytest.approx(stats.wasserstein_distance(a[:, j], b[:, j]))
    assert rows[0]["ks_pvalue"] < 1e-6 and rows[1]["ks_pvalue"] > 1e-3
    assert rows[0]["ad_pvalue"] <= 0.001 and "floored" in rows[0]["note"]
    assert rows[-1]["energy"] > 0


def test_energy_distance_matches_scipy_in_1d_and_vanishes_on_itself():
    x = _rng(12).normal(size=300)
    y = _rng(13).normal(0.3, 1.2, size=200)
    mine = energy_distance(x, y, standardise=False)["energy"]
    assert mine == pytest.approx(stats.energy_distance(x, y), rel=1e-10)
    z = _rng(14).normal(size=(100, 6))
    assert energy_distance(z, z)["energy"] == pytest.approx(0.0, abs=1e-7)


def test_energy_permutation_pvalue_separates():
    a = _rng(15).normal(size=(80, 6))
    same = energy_distance(a, _rng(16).normal(size=(80, 6)), permutations=99)
    shifted = energy_distance(a, _rng(17).normal(size=(80, 6)) + 1.0, permutations=99)
    assert shifted["pvalue"] == pytest.approx(0.01)  # no shuffle reaches the observed value
    assert same["pvalue"] > 0.01


def test_constant_component_and_bad_input():
    w = _rng(18).normal(size=(50, 6))
    w[:, 5] = 0.0
    rows = compare_to_model(w, "normal", as_frame=False)
    assert rows[5]["note"] == "constant" and np.isnan(rows[5]["qq_r"])
    with pytest.raises(ValueError, match="against"):
        qq(w[:, 0], "cauchy")
    with pytest.raises(ValueError, match="components"):
        compare_to_model(w, "normal", components=("fq",))
    with pytest.raises(ValueError, match="finite"):
        qq([1.0, np.nan, 2.0])


def test_as_frame_without_pandas(monkeypatch):
    # pandas is a test dependency (sweeps), so hide it to see the error a bare install gives.
    monkeypatch.setitem(sys.modules, "pandas", None)
    w = _rng(19).normal(size=(20, 6))
    assert isinstance(compare_to_model(w), list)
    with pytest.raises(ImportError):
        compare_to_model(w, as_frame=True)
