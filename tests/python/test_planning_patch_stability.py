"""A plan must not depend on the last bits of the mesh. A link lying flush along an edge touches a
segment, and Bullet's closest point per triangle may be any point of it: a 1e-15 m change of the
plug mesh once moved a kept contact of one grasp from -3.3 mm to -10.4 mm along the edge (Q(k0)
0.154 against 0.171). The collision scene now reports the overlap's ends
(tests/cpp/test_collision.cpp, CollisionFlush) and the patch reduction keeps every corner
(tests/cpp/test_patch_corners.cpp); this is the end-to-end check."""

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
        # Kept contacts are points of the moved mesh, in one order: a flush contact's ends are
        # equal up to the perturbation; a round link's point contact (the capsule pads of the
        # bundled Barrett near the plug's corners) is GJK's closest point, which converges to
        # ~1e-10 m (measured: 9.5e-11 m apart here), far below the millimetres this test is about.
        np.testing.assert_array_equal(h.contact_links, g.contact_links)
        np.testing.assert_allclose(h.contact_points, g.contact_points, rtol=0, atol=1e-9)
        assert h.q == pytest.approx(g.q, rel=0, abs=1e-9), index
        assert h.epsilon == pytest.approx(g.epsilon, rel=0, abs=1e-9), index
