"""A plan must not depend on the last bits of the mesh: the reduction of a contact patch to its
corners once moved a kept contact by millimetres (and Q(k0) of plug grasps by 0.03) when the plug
mesh moved by 1e-18 m, because a link lying flush along an edge gave a line contact whose sort
order was rounding noise. The reduction itself is tested in tests/cpp/test_patch_corners.cpp
(shuffled, noisy inputs against a brute-force hull); this is the end-to-end check."""

from __future__ import annotations

import numpy as np
import pytest

from taskwrench import _core
from taskwrench.assets import asset_path
from taskwrench.experiments.common import plan_task, settings_for, split_demonstrations
from taskwrench.planning import load_hand, load_object
from taskwrench.twc import load_twc


def _plug_grasps(vertices: np.ndarray, mesh: _core.TriangleMesh) -> dict[int, object]:
    moved = _core.TriangleMesh(vertices, mesh.triangles, mesh.colors)
    obj = load_object(moved, regions=asset_path("objects", "plug.regions.json"))
    twc = load_twc(asset_path("tasks", "plug_insertion.csv")).shifted(obj.center)
    planning_twc, *_ = split_demonstrations(twc)
    result = plan_task(load_hand("barrett"), obj, planning_twc, settings_for(True), 0)
    return {g.candidate_index: g for g in result.grasps}


@pytest.mark.xfail(
    strict=True,
    reason="the raw contacts still move: on a link flush along an edge Bullet's closest point "
    "per triangle is any point of the overlap, so a 1e-15 m change reports another point of the "
    "same edge (kept ends -3.3 mm vs -10.4 mm, Q(k0) of candidate 37 0.154 vs 0.171) before "
    "the patch reduction sees it",
)
def test_plug_plan_is_unchanged_by_a_femtometre_perturbation():
    mesh = _core.load_mesh(str(asset_path("objects", "plug.ply")))
    vertices = np.array(mesh.vertices)
    rng = np.random.default_rng(5)
    base = _plug_grasps(vertices, mesh)
    moved = _plug_grasps(vertices + rng.uniform(-1e-15, 1e-15, vertices.shape), mesh)
    assert sorted(base) == sorted(moved)
    for index, g in base.items():
        h = moved[index]
        assert h.n_contacts == g.n_contacts, index
        # Kept contacts are input points of the moved mesh: equal up to the perturbation.
        np.testing.assert_allclose(h.contact_points, g.contact_points, rtol=0, atol=1e-12)
        assert h.q == pytest.approx(g.q, rel=0, abs=1e-9), index
        assert h.epsilon == pytest.approx(g.epsilon, rel=0, abs=1e-9), index
