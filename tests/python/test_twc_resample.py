"""KDE resampling: seeded repeats, moments, the density against scipy, CV, faithfulness."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats
from scipy.special import logsumexp

import taskwrench as tw
from taskwrench.examples import pencil_pinch, pencil_writing_disturbances
from taskwrench.twc import (
    TaskWrenchCluster,
    WrenchKDE,
    density_weights,
    faithfulness,
    resample,
    subsample,
)


def _gaussian(n, seed):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(6, 6)) * [1, 1, 1, 0.01, 0.01, 0.01]  # newtons and newton-metres
    return rng.normal(size=(n, 6)) @ A.T + [1, -2, 3, 0.1, 0.0, -0.05]


@pytest.fixture(scope="module")
def pencil():
    return TaskWrenchCluster(pencil_writing_disturbances(1500, seed=0), task="writing")


def test_seeded_resample_repeats_exactly_and_records_the_seed(pencil):
    a = resample(pencil, 300, seed=42)
    b = resample(pencil, 300, seed=42)
    c = resample(pencil, 300, seed=43)
    assert np.array_equal(a.wrenches, b.wrenches)
    assert not np.allclose(a.wrenches, c.wrenches)
    assert a.metadata.seed == 42
    step = a.metadata.history[-1]
    assert step["step"] == "kde_resample" and step["seed"] == 42 and step["size"] == 300


def test_large_resample_matches_mean_and_covariance():
    w = _gaussian(400, seed=1)
    p = np.random.default_rng(2).uniform(0.2, 1.0, 400)
    kde = WrenchKDE(w, weights=p)
    L = 40_000
    draw, _ = kde.sample(L, seed=3)
    pn = p / p.sum()
    # Independent reference: the centres carry the weighted (biased) covariance and every
    # kernel adds h^2 times the weighted unbiased one.
    expected = np.cov(w.T, aweights=pn, bias=True) + kde.factor**2 * np.cov(w.T, aweights=pn)
    np.testing.assert_allclose(kde.covariance(), expected, rtol=1e-10, atol=1e-15)
    mean = pn @ w
    sd = np.sqrt(np.diag(expected))
    # Five standard errors: mean sd/sqrt(L); covariance sqrt((s_ii s_jj + s_ij^2) / L) for a
    # near-Gaussian mixture.
    assert np.all(np.abs(draw.mean(axis=0) - mean) < 5 * sd / np.sqrt(L))
    se = np.sqrt((np.outer(sd**2, sd**2) + expected**2) / L)
    assert np.all(np.abs(np.cov(draw.T) - expected) < 5 * se)


def test_density_matches_scipy_gaussian_kde():
    w = _gaussian(300, seed=4)
    p = np.random.default_rng(5).uniform(0.1, 1.0, 300)
    points = _gaussian(20, seed=6)
    for method in ("scott", "silverman"):
        mine = WrenchKDE(w, weights=p, bandwidth=method)
        ref = stats.gaussian_kde(w.T, bw_method=method, weights=p)
        assert mine.factor == pytest.approx(ref.factor, rel=1e-12)
        np.testing.assert_allclose(mine.pdf(points), ref.pdf(points.T), rtol=1e-8)


def test_cross_validated_bandwidth_maximises_the_leave_one_out_likelihood():
    rng = np.random.default_rng(7)
    w = np.concatenate([rng.normal(size=(60, 6)) * 0.3, rng.gamma(2.0, size=(60, 6)) + 1])
    kde = WrenchKDE(w, bandwidth="cv")
    cov = np.cov(w.T)

    def loo(h):
        # Brute force: every sample scored by the kernels of all the others, kernel
        # covariance h^2 times the sample covariance (as scipy's gaussian_kde shapes it).
        total = 0.0
        for i in range(len(w)):
            rest = np.delete(w, i, axis=0)
            logs = stats.multivariate_normal(w[i], h * h * cov).logpdf(rest)
            total += logsumexp(logs) - np.log(len(rest))
        return total

    h = kde.factor
    assert loo(h) > loo(0.9 * h) and loo(h) > loo(1.1 * h)


def test_degenerate_cluster_stays_in_its_subspace():
    # Forces at one point: torques are r x f exactly, and tz is 0 throughout (r along z).
    rng = np.random.default_rng(8)
    r = np.array([0.0, 0.0, -0.08])
    f = rng.gamma(3.0, size=(500, 3)) * [0.1, 0.3, 1.0]
    twc = TaskWrenchCluster.from_contact_forces(np.tile(r, (500, 1)), f)
    kde = WrenchKDE(twc)
    assert kde.dim == 3
    new = resample(twc, 2000, seed=9)
    np.testing.assert_allclose(new.torques, np.cross(r, new.forces), atol=1e-12)
    with pytest.raises(ValueError, match="spans only 3 of 6"):
        kde.pdf(twc.wrenches[:2])


def test_qk_gap_is_exact_sup_and_small_for_a_light_kde(pencil):
    grasps = [pencil_pinch(-0.07), tw.GraspWrenchSpace(pencil_pinch(-0.03))]
    L = 1000
    new = resample(pencil, L, seed=10, bandwidth=0.05)
    report = faithfulness(pencil, new, grasps, k=pencil.select_k(20.0))
    for row, grasp in zip(report["grasps"], grasps):
        gws = grasp if isinstance(grasp, tw.GraspWrenchSpace) else tw.GraspWrenchSpace(grasp)
        ga, gb = gws.gauge(pencil.disturbances), gws.gauge(new.disturbances)
        assert np.all(np.isfinite(ga)) and np.all(np.isfinite(gb))
        assert row["max_gap"] == pytest.approx(stats.ks_2samp(ga, gb).statistic, abs=1e-12)
        assert row["Q_full"] == pytest.approx(np.mean(ga <= report["k"]))
    # A lightly smoothed resample is close to a bootstrap of the cluster, whose Q-k curves stay
    # within the one-sample KS bound for L draws.
    assert report["max_gap"] < stats.kstwo.ppf(0.999, L)
    assert report["reference_gap_95"] == pytest.approx(
        stats.kstwobign.ppf(0.95) * np.sqrt((len(pencil) + L) / (len(pencil) * L))
    )


def test_subsample_is_a_subset(pencil):
    weighted = TaskWrenchCluster(pencil.wrenches, weights=np.arange(1.0, len(pencil) + 1))
    sub = subsample(weighted, 200, seed=11)
    rows = {tuple(r) for r in pencil.wrenches}
    assert all(tuple(r) in rows for r in sub.wrenches)
    assert len({tuple(r) for r in sub.wrenches}) == 200
    assert sub.metadata.seed == 11
    idx = [np.flatnonzero((pencil.wrenches == r).all(axis=1))[0] for r in sub.wrenches[:5]]
    np.testing.assert_array_equal(sub.weights[:5], np.asarray(idx) + 1.0)
    with pytest.raises(ValueError, match="at most 1500"):
        subsample(pencil, 5000)


def test_density_weights_follow_the_true_density():
    w = np.random.default_rng(12).normal(size=(400, 6))
    weights = density_weights(w)
    assert weights.mean() == pytest.approx(1.0)
    truth = stats.multivariate_normal(np.zeros(6), np.eye(6)).pdf(w)
    assert stats.spearmanr(weights, truth).statistic > 0.8


def test_bad_resample_input(pencil):
    with pytest.raises(ValueError, match="bandwidth"):
        WrenchKDE(pencil, bandwidth="wide")
    with pytest.raises(ValueError, match="bandwidth"):
        WrenchKDE(pencil, bandwidth=-0.1)
    with pytest.raises(ValueError, match="size: expected an integer >= 1"):
        resample(pencil, 0)
    with pytest.raises(ValueError, match="weights"):
        WrenchKDE(pencil.wrenches, weights=np.ones(3))
    with pytest.raises(ValueError, match="identical"):
        WrenchKDE(np.ones((10, 6)))
    with pytest.raises(ValueError, match="reference point"):
        faithfulness(pencil, pencil.shifted((0, 0, 0.1)), [pencil_pinch(0.0)])
    with pytest.raises(ValueError, match="center"):
        faithfulness(pencil, pencil, [tw.GraspWrenchSpace(pencil_pinch(0.0), center=(0, 0, 1))])
