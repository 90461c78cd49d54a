"""The gauge, epsilon and volume against independent references: an LP (scipy.optimize.linprog)
and scipy's own Qhull (scipy.spatial.ConvexHull)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import RTOL_HULL, RTOL_ORACLE, random_contacts_arrays
from scipy.optimize import linprog
from scipy.spatial import ConvexHull

import taskwrench as tw


def lp_gauge(primitives: np.ndarray, target: np.ndarray) -> float:
    """min sum(lambda) s.t. primitives^T lambda = target, lambda >= 0; inf if infeasible."""
    res = linprog(
        np.ones(len(primitives)),
        A_eq=primitives.T,
        b_eq=target,
        bounds=(0, None),
        method="highs",
        options={"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10},
    )
    if res.status == 2:
        return np.inf
    assert res.status == 0, res.message
    return float(res.fun)


def make_set(seed: int):
    """A seeded random contact set with 2 to 6 contacts; about a third are degenerate."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 7))
    points, normals = random_contacts_arrays(rng, n)
    mu = rng.uniform(0.2, 1.2)
    kind = seed % 6
    if kind == 1:  # frictionless
        mu = 0.0
    elif kind == 2:  # coplanar contacts with in-plane normals
        points[:, 2] = 0.0
        normals[:, 2] = 0.0
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    elif kind == 3:  # a duplicated contact
        points[-1], normals[-1] = points[0], normals[0]
    elif kind == 4:  # collinear points
        points = np.outer(np.linspace(-0.03, 0.03, n), [1.0, 0.5, 0.2])
    return tw.Contacts(points, normals, mu), rng


def disturbances_for(gws: tw.GraspWrenchSpace, rng: np.random.Generator) -> np.ndarray:
    """Random wrenches, wrenches whose negation is inside the span's cone, and zero."""
    rho = gws.torque_scale
    unscale = np.array([1, 1, 1, rho, rho, rho])
    prim = gws.primitive_wrenches
    lam = rng.exponential(size=(12, len(prim))) * (rng.random((12, len(prim))) < 0.4)
    inside = -(lam @ prim) * unscale  # physical units, -w in the cone of the UGWS
    free = rng.normal(size=(12, 6)) * [1, 1, 1, 0.05, 0.05, 0.05]
    return np.vstack([inside, free, np.zeros((1, 6))])


@pytest.mark.parametrize("chunk", range(4))
def test_gauge_matches_lp_on_200_random_sets(chunk):
    finite = infinite = 0
    ranks = set()
    for seed in range(chunk * 50, (chunk + 1) * 50):
        contacts, rng = make_set(seed)
        gws = tw.GraspWrenchSpace(contacts, center=(0.002, -0.001, 0.003))
        ranks.add(gws.rank)
        w = disturbances_for(gws, rng)
        ours = gws.gauge(w)
        rho = gws.torque_scale
        scaled = -w / np.array([1, 1, 1, rho, rho, rho])
        for i, target in enumerate(scaled):
            ref = lp_gauge(gws.primitive_wrenches, target)
            if np.isinf(ref):
                infinite += 1
                assert np.isinf(ours[i]), f"seed {seed} row {i}: ours {ours[i]}, LP infeasible"
            else:
                finite += 1
                assert ours[i] == pytest.approx(ref, rel=RTOL_ORACLE, abs=1e-9), (
                    f"seed {seed} row {i} rank {gws.rank}"
                )
    # The sample really exercised both outcomes and degenerate spans.
    assert finite > 300 and infinite > 100
    assert min(ranks) < 6 and 6 in ranks


def test_coverage_and_km_follow_from_the_lp_gauge():
    contacts, rng = make_set(600)
    gws = tw.GraspWrenchSpace(contacts)
    w = disturbances_for(gws, rng)[:12]  # in-span rows only: finite gauges
    rho = gws.torque_scale
    ref = np.array([lp_gauge(gws.primitive_wrenches, -x / [1, 1, 1, rho, rho, rho]) for x in w])
    for k in np.quantile(ref, [0.2, 0.5, 0.9]):
        # Q counts gamma <= k; keep away from ties at the quantiles themselves.
        k = k * (1 + 1e-4)
        assert gws.coverage(w, k) == pytest.approx(np.mean(ref <= k))
    assert gws.k_m(w) == pytest.approx(ref.max(), rel=RTOL_ORACLE)


@pytest.mark.parametrize("n", [3, 4, 5])
def test_epsilon_and_volume_match_scipy_convex_hull(n):
    rng = np.random.default_rng(n)
    for _ in range(5):
        points, normals = random_contacts_arrays(rng, n)
        gws = tw.GraspWrenchSpace(tw.Contacts(points, normals, 0.8))
        assert gws.rank == 6
        hull = ConvexHull(np.vstack([np.zeros(6), gws.primitive_wrenches]))
        offsets = -hull.equations[:, -1]
        assert gws.volume == pytest.approx(hull.volume, rel=RTOL_HULL)
        if offsets.min() > 1e-12:
            assert gws.force_closure
            assert gws.epsilon == pytest.approx(offsets.min(), rel=RTOL_HULL)
        else:
            assert not gws.force_closure
            assert gws.epsilon == 0.0
        # Every scipy facet plane is one of ours (ours are merged, so fewer or equal).
        ours = np.column_stack([gws.facet_normals, gws.facet_offsets])
        theirs = np.column_stack([hull.equations[:, :-1], offsets])
        distance = np.abs(theirs[:, None, :] - ours[None, :, :]).max(axis=2).min(axis=1)
        assert distance.max() < 1e-7


def test_linf_gauge_matches_its_lp():
    """L-infinity: each contact's normal force sum is at most k (one LP per disturbance)."""
    rng = np.random.default_rng(77)
    points, normals = random_contacts_arrays(rng, 3)
    gws = tw.GraspWrenchSpace(tw.Contacts(points, normals, 0.7), norm="Linf")
    prim = gws.primitive_wrenches
    m = gws.cone_edges
    w = disturbances_for(gws, rng)
    rho = gws.torque_scale
    for x, ours in zip(w, gws.gauge(w)):
        # variables: lambda (n*m), t; minimise t with sum_j lambda_ij <= t for each contact i
        n_var = len(prim) + 1
        c = np.zeros(n_var)
        c[-1] = 1
        a_ub = np.zeros((3, n_var))
        for i in range(3):
            a_ub[i, i * m : (i + 1) * m] = 1
            a_ub[i, -1] = -1
        a_eq = np.column_stack([prim.T, np.zeros(6)])
        res = linprog(
            c,
            A_ub=a_ub,
            b_ub=np.zeros(3),
            A_eq=a_eq,
            b_eq=-x / [1, 1, 1, rho, rho, rho],
            bounds=(0, None),
            method="highs",
        )
        if res.status == 2:
            assert np.isinf(ours)
        else:
            assert ours == pytest.approx(res.fun, rel=1e-6, abs=1e-9)
