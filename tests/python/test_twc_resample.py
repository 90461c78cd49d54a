"""Resampling: the stratified default, KDE (seeded repeats, moments, the density against scipy,
CV) and faithfulness, with the coverage target on every bundled task."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats
from scipy.special import logsumexp

import taskwrench as tw
from taskwrench.assets import asset_path
from taskwrench.examples import pencil_pinch, pencil_writing_disturbances
from taskwrench.twc import (
    TaskWrenchCluster,
    WrenchKDE,
    density_weights,
    faithfulness,
    load_twc,
    reference_grasps,
    resample,
    stratified_subsample,
    subsample,
    subsample_noise,
)


def _gaussian(n, seed):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(6, 6)) * [1, 1, 1, 0.01, 0.01, 0.01]  # newtons and newton-metres
    return rng.normal(size=(n, 6)) @ A.T + [1, -2, 3, 0.1, 0.0, -0.05]


@pytest.fixture(scope="module")
def pencil():
    return TaskWrenchCluster(pencil_writing_disturbances(1500, seed=0), task="writing")


def test_seeded_kde_resample_repeats_exactly_and_records_the_seed(pencil):
    a = resample(pencil, 300, seed=42, method="kde")
    b = resample(pencil, 300, seed=42, bandwidth="scott")
    c = resample(pencil, 300, seed=43, method="kde")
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
    new = resample(twc, 2000, seed=9, method="kde")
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
    with pytest.raises(ValueError, match="size: expected an integer >= 1"):
        resample(pencil, 0, method="kde")
    with pytest.raises(ValueError, match="method: expected one of stratified, kde, subsample"):
        resample(pencil, 10, method="bootstrap")
    with pytest.raises(ValueError, match="applies to method 'kde'"):
        resample(pencil, 10, method="stratified", bandwidth="scott")
    with pytest.raises(ValueError, match="friction"):
        reference_grasps(pencil, friction=0)
    with pytest.raises(ValueError, match="radius"):
        reference_grasps(pencil, radius=-1.0)
    with pytest.raises(ValueError, match="would be the cluster itself"):
        subsample_noise(pencil, len(pencil), reference_grasps(pencil))
    with pytest.raises(ValueError, match="weights"):
        WrenchKDE(pencil.wrenches, weights=np.ones(3))
    with pytest.raises(ValueError, match="identical"):
        WrenchKDE(np.ones((10, 6)))
    with pytest.raises(ValueError, match="reference point"):
        faithfulness(pencil, pencil.shifted((0, 0, 0.1)), [pencil_pinch(0.0)])
    with pytest.raises(ValueError, match="center"):
        faithfulness(pencil, pencil, [tw.GraspWrenchSpace(pencil_pinch(0.0), center=(0, 0, 1))])


def test_default_resample_is_a_seeded_stratified_subsample(pencil):
    t = np.arange(len(pencil)) * 0.01
    labelled = TaskWrenchCluster(pencil.wrenches, timestamps=t, labels=np.arange(len(pencil)) % 3)
    a = resample(labelled, 400, seed=5)
    assert np.array_equal(a.wrenches, resample(labelled, 400, seed=5).wrenches)
    assert not np.array_equal(a.wrenches, resample(labelled, 400, seed=6).wrenches)
    assert a.metadata.history[-1] == {
        "step": "stratified_subsample",
        "size": 400,
        "seed": 5,
        "from_n": len(pencil),
    }
    assert a.metadata.seed == 5 and a.weights is None
    # Samples of the cluster itself, no repeats, with their times (in order) and labels.
    index = {tuple(r): i for i, r in enumerate(pencil.wrenches)}
    idx = np.array([index[tuple(r)] for r in a.wrenches])
    assert np.unique(idx).size == 400 and np.all(np.diff(idx) > 0)
    np.testing.assert_array_equal(a.timestamps, t[idx])
    np.testing.assert_array_equal(a.labels, idx % 3)


def test_strata_are_equal_cells_and_weights_stay_unbiased():
    from taskwrench.twc.resample import _strata, _whitened

    rng = np.random.default_rng(20)
    w = rng.gamma(2.0, size=(1003, 6)) * [1, 2, 3, 0.01, 0.02, 0.03]
    cells = _strata(_whitened(w, np.full(1003, 1 / 1003)), 97)
    sizes = np.array([c.size for c in cells])
    assert len(cells) == 97 and sizes.min() >= 1003 // 97 and sizes.max() <= 1003 // 97 + 1
    assert np.array_equal(np.sort(np.concatenate(cells)), np.arange(1003))
    weights = rng.uniform(0.1, 2.0, 1003)
    sub = stratified_subsample(TaskWrenchCluster(w, weights=weights), 97, seed=1)
    # Each draw carries its cell's total weight: the total is exact.
    assert sub.weights.sum() == pytest.approx(weights.sum(), rel=1e-12)
    big = stratified_subsample(TaskWrenchCluster(w), 2500, seed=2)
    assert len(big) == 2500
    counts = np.unique([tuple(r) for r in big.wrenches], axis=0, return_counts=True)[1]
    assert counts.min() == 2 and counts.max() == 3  # everything twice, 494 samples a third time


def test_stratification_beats_a_plain_subsample_on_the_pencil(pencil):
    grasps = reference_grasps(pencil, seed=3)
    strat = [
        faithfulness(pencil, resample(pencil, 300, seed=s), grasps)["max_gap"] for s in range(8)
    ]
    plain = [
        faithfulness(pencil, subsample(pencil, 300, seed=s), grasps)["max_gap"] for s in range(8)
    ]
    assert np.mean(strat) < 0.8 * np.mean(plain)
    noise = subsample_noise(pencil, 300, grasps, repeats=8, seed=0)
    assert noise.shape == (8,) and np.max(strat) <= noise.max()
    # Scott's KDE smears the cone past what sampling noise explains.
    kde = faithfulness(pencil, resample(pencil, 300, seed=0, bandwidth="scott"), grasps)
    assert kde["max_gap"] > noise.max()


def test_reference_grasps_are_seeded_closed_grasps_on_a_sphere(pencil):
    a = reference_grasps(pencil, seed=4)
    b = reference_grasps(pencil, seed=4)
    assert len(a) == 6 and all(len(np.asarray(g.contacts.points)) == 4 for g in a)
    assert all(g.force_closure for g in a)
    for ga, gb in zip(a, b):
        np.testing.assert_array_equal(
            np.asarray(ga.contacts.points), np.asarray(gb.contacts.points)
        )
    f2 = np.sum(pencil.forces**2)
    r = np.sqrt(np.sum(pencil.torques**2) / f2)
    for g in a:
        np.testing.assert_array_equal(np.asarray(g.center), pencil.reference_point)
        d = np.asarray(g.contacts.points) - pencil.reference_point
        np.testing.assert_allclose(np.linalg.norm(d, axis=1), r, rtol=1e-12)
        np.testing.assert_allclose(np.asarray(g.contacts.normals), -d / r, atol=1e-12)
        # Force closure: every disturbance is covered at some finite k.
        assert np.all(np.isfinite(g.gauge(pencil.disturbances)))
    # Two contacts never close (rank < 6): the grasps are returned all the same.
    two = reference_grasps(pencil, count=2, contacts=2, seed=1)
    assert len(two) == 2 and not any(g.force_closure for g in two)


BUNDLED = sorted(p.name for p in asset_path("tasks").glob("*.csv"))


@pytest.mark.parametrize("name", BUNDLED)
def test_default_resample_of_500_keeps_coverage_on_every_bundled_task(name):
    cluster = load_twc(asset_path("tasks", name))
    grasps = reference_grasps(cluster, seed=0)
    seeds = range(3)
    default = [
        faithfulness(cluster, resample(cluster, 500, seed=s), grasps)["max_gap"] for s in seeds
    ]
    plain = [
        faithfulness(cluster, subsample(cluster, 500, seed=s), grasps)["max_gap"] for s in seeds
    ]
    assert np.mean(default) <= 1.5 * np.mean(plain)
