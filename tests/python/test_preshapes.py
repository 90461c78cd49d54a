"""The default preshapes are one native rule (preshapes.hpp): bit for bit the grid the Python
package computed before the rule moved to C++ (re-derived here with numpy), the planner's own
default for a request without preshapes, and a scrambled Halton sample whose properties hold."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.stats import qmc

from taskwrench import _core
from taskwrench.assets import asset_path
from taskwrench.examples import pencil_writing_disturbances
from taskwrench.planning import PlanRequest, default_preshapes, load_hand, load_object, plan
from taskwrench.twc import TaskWrenchCluster


def _numpy_rule(hand, n_free=3, n_thumb=3, n_synergy=3):
    """The grid branch of the rule as numpy computed it (linspace, clip, itertools.product,
    unique), from the hand's joints and sidecar facts only."""
    lo, hi = np.asarray(hand.lower_limits), np.asarray(hand.upper_limits)
    basis = np.asarray(hand.synergy_basis)
    if basis.shape[0] > 0:
        values = np.linspace(-1.0, 1.0, n_synergy)
        rows = [hand.synergy_posture(np.array(c)) for c in itertools.product(values, repeat=2)]
        return np.unique(np.array(rows), axis=0)
    joints = list(hand.joints)
    palm = list(hand.link_names).index(hand.palm_link)
    parent = {j["child_link"]: j for j in joints}
    below = set()
    for j in joints:
        link = j["child_link"]
        while link in parent and link != palm:
            link = parent[link]["parent_link"]
        if link == palm and j["child_link"] != palm and j["dof"] >= 0:
            below.add(j["dof"])
    thumb = set(hand.thumb_dofs)
    closed, rate = set(), np.zeros(hand.n_dofs)
    for finger in hand.fingers:
        r = np.asarray(finger["closing"], dtype=float)
        if not set(np.flatnonzero(r).tolist()) & thumb:
            closed |= set(np.flatnonzero(r).tolist())
            rate += r
    free = [i for i in range(hand.n_dofs) if i not in closed | thumb and i in below]
    axes = [(i, np.linspace(lo[i], hi[i], n_free)) for i in free]
    axes += [(i, lo[i] + (hi[i] - lo[i]) * np.linspace(0.2, 0.55, n_thumb)) for i in thumb]
    base = np.where(rate < 0, hi, lo)
    base = np.where([i in below for i in range(hand.n_dofs)], base, np.clip(0.0, lo, hi))
    rows = []
    for combo in itertools.product(*(v for _, v in axes)):
        q = base.copy()
        for (i, _), value in zip(axes, combo):
            q[i] = value
        rows.append(q)
    return np.array(rows)


@pytest.mark.parametrize("name", ["barrett", "shadow"])
@pytest.mark.parametrize("grid", [(3, 3), (2, 3), (4, 2)])
def test_the_native_grid_is_numpys_bit_for_bit(name, grid):
    hand = load_hand(name)
    ours = default_preshapes(hand, n_free=grid[0], n_thumb=grid[1], n_preshapes=100)
    theirs = _numpy_rule(hand, *grid)
    assert ours.shape == theirs.shape
    assert ours.tobytes() == theirs.tobytes()


def test_barrett_grid_has_the_documented_values():
    """FACTS.md: spread 0 to 180 degrees; thumb F3 at 0.49, 0.92, 1.34 rad."""
    hand = load_hand("barrett")
    pre = default_preshapes(hand)
    spread, thumb = hand.dof_index("f1_spread_joint"), hand.dof_index("f3_prox_joint")
    assert pre.shape == (9, hand.n_dofs)
    np.testing.assert_allclose(np.unique(pre[:, spread]), [0.0, np.pi / 2, np.pi], atol=1e-9)
    np.testing.assert_allclose(np.unique(pre[:, thumb]), [0.49, 0.92, 1.34], atol=5e-3)
    assert _core.free_dofs(hand) == [spread]


def test_option_errors_name_the_argument():
    hand = load_hand("barrett")
    with pytest.raises(ValueError, match=r"^n_free: expected an integer >= 1, got 0"):
        default_preshapes(hand, n_free=0)
    with pytest.raises(ValueError, match=r"^n_thumb: expected an integer, got 2.5"):
        default_preshapes(hand, n_thumb=2.5)
    with pytest.raises(ValueError, match=r"^synergy_range: expected finite \(lo, hi\)"):
        default_preshapes(load_hand("shadow"), synergy_range=(1.0, -1.0))
    with pytest.raises(ValueError, match=r"^seed: expected an integer >= 0"):
        default_preshapes(hand, seed=-1)


# ------------------------------------------------------------------------ the Halton sample
def test_scrambled_halton_is_in_the_box_seeded_and_stratified():
    x = _core.scrambled_halton(243, 5, 7)
    assert x.shape == (243, 5) and np.all((x >= 0) & (x < 1))
    np.testing.assert_array_equal(x, _core.scrambled_halton(243, 5, 7))
    assert not np.array_equal(x, _core.scrambled_halton(243, 5, 8))
    # Each base-b dimension puts the first b^m points one in each interval of length b^-m.
    for j, (b, m) in enumerate([(2, 7), (3, 5), (5, 3), (7, 2), (11, 2)]):
        n = b**m
        cells = np.floor(x[:n, j] * n).astype(int) if n <= 243 else None
        if cells is not None:
            assert sorted(cells.tolist()) == list(range(n)), f"base {b}"


def test_scrambled_halton_is_more_even_than_iid_uniform():
    """Centred L2 discrepancy (scipy.stats.qmc.discrepancy): over ten seeds the sample beats
    every iid uniform sample of the same size drawn with ten other seeds."""
    n, d = 64, 4
    ours = [qmc.discrepancy(_core.scrambled_halton(n, d, s)) for s in range(10)]
    iid = [qmc.discrepancy(np.random.default_rng(100 + s).random((n, d))) for s in range(10)]
    assert max(ours) < min(iid)


def test_a_large_grid_is_sampled_in_its_box():
    """A hand whose grid exceeds n_preshapes: the sample stays in the grid's box per DOF, is
    seeded, and the other DOFs keep the grid's base posture."""
    hand = load_hand("barrett")
    full = default_preshapes(hand, n_free=5, n_thumb=5, n_preshapes=25)
    assert full.shape == (25, hand.n_dofs)
    sample = default_preshapes(hand, n_free=5, n_thumb=5, n_preshapes=7, seed=4)
    assert sample.shape == (7, hand.n_dofs)
    assert np.all(sample.min(0) >= full.min(0)) and np.all(sample.max(0) <= full.max(0))
    np.testing.assert_array_equal(
        sample, default_preshapes(hand, n_free=5, n_thumb=5, n_preshapes=7, seed=4)
    )
    assert not np.array_equal(
        sample, default_preshapes(hand, n_free=5, n_thumb=5, n_preshapes=7, seed=5)
    )
    free = _core.free_dofs(hand) + list(hand.thumb_dofs)
    fixed = [i for i in range(hand.n_dofs) if i not in free]
    np.testing.assert_array_equal(sample[:, fixed], full[:1, fixed].repeat(7, 0))


# ------------------------------------------------------------ one default, C++ and Python
def test_plan_without_preshapes_is_the_native_default():
    """plan() with preshapes=None and the native planner given empty preshapes search the same
    postures and return the same grasps."""
    hand = load_hand("barrett")
    pencil = load_object(asset_path("objects", "pencil.ply"))
    twc = TaskWrenchCluster(pencil_writing_disturbances(n=200, seed=3), frame="object")
    task = twc.shifted(pencil.center)
    request = PlanRequest(site_spacing=0.03, pitches=(0.0,), max_candidates=40, seed=2, top=5)
    face = plan(hand, pencil, task, request.replace(progress=False))
    native_request = request.native()
    assert native_request.preshapes is None
    np.testing.assert_array_equal(
        _core.resolve_preshapes(hand, native_request), default_preshapes(hand, seed=2)
    )
    raw = _core._plan(hand, pencil, task.wrenches, native_request)
    np.testing.assert_array_equal(face.request["preshapes"], default_preshapes(hand, seed=2))
    assert raw.candidates == face.candidates
    assert [g.candidate_index for g in raw.grasps] == [g.candidate_index for g in face.grasps]
    assert [g.q for g in raw.grasps] == [g.q for g in face.grasps]
    assert len({g.candidate_index for g in raw.grasps}) == len(raw.grasps) > 0


@pytest.mark.parametrize("grid", [(3, 3), (2, 4)])
def test_the_preshape_box_is_the_grids(grid):
    """The box the optimiser searches and the sample fills: each axis from its smallest to its
    largest grid value, the other DOFs at the grid's starting posture."""
    hand = load_hand("barrett")
    options = _core.PreshapeOptions()
    options.n_free, options.n_thumb = grid
    box = _core.preshape_box(hand, options)
    rows = _core.default_preshapes(hand, options)
    dofs = list(box["dofs"])
    assert dofs == _core.free_dofs(hand) + list(hand.thumb_dofs)
    np.testing.assert_array_equal(box["lower"], rows[:, dofs].min(0))
    np.testing.assert_array_equal(box["upper"], rows[:, dofs].max(0))
    others = [i for i in range(hand.n_dofs) if i not in dofs]
    np.testing.assert_array_equal(rows[:, others], np.tile(box["base"][others], (len(rows), 1)))
