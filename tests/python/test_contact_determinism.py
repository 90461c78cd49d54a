"""Kept contacts and metrics do not depend on how a mesh lists its triangles: the same bundled
object with its triangles shuffled and each triangle's corners rotated (the winding kept, so the
mesh stays closed and outward) gives the same grasps, contacts and Q(k0) to 1e-9.

Before the collision scene ordered its work by the contacts' own snapped values, the merge of
Bullet's points followed the triangles' order, and GJK's answers followed each triangle's corner
order in their last digits (~1e-8 m), enough to move a cluster's seed."""

from __future__ import annotations

import numpy as np
import pytest

from taskwrench import _core
from taskwrench.assets import asset_path
from taskwrench.demos import TASKS
from taskwrench.experiments.common import plan_task, settings_for, split_demonstrations
from taskwrench.planning import load_hand, load_object
from taskwrench.twc import load_twc

OBJECTS = sorted(p.name.removesuffix(".ply") for p in asset_path("objects").glob("*.ply"))


def _task_of(tool: str) -> str:
    """The first bundled task (in name order) done with ``tool``."""
    return sorted(name for name, task in TASKS.items() if task.tool == tool)[0]


def permuted(mesh: _core.TriangleMesh, seed: int) -> _core.TriangleMesh:
    """``mesh`` with its triangles in a seeded random order, each rotated by 0, 1 or 2 corners."""
    rng = np.random.default_rng(seed)
    triangles = np.array(mesh.triangles)[rng.permutation(len(mesh.triangles))]
    shifts = rng.integers(0, 3, len(triangles))
    columns = (np.arange(3)[None, :] + shifts[:, None]) % 3
    rotated = np.take_along_axis(triangles, columns, axis=1)
    return _core.TriangleMesh(np.array(mesh.vertices), rotated, np.array(mesh.colors))


def _grasps(name: str, mesh: _core.TriangleMesh) -> dict[int, object]:
    obj = load_object(mesh, regions=asset_path("objects", f"{name}.regions.json"))
    twc = load_twc(asset_path("tasks", f"{_task_of(name)}.csv")).shifted(obj.center)
    planning_twc, *_ = split_demonstrations(twc)
    result = plan_task(load_hand("barrett"), obj, planning_twc, settings_for(True), 0)
    return {g.candidate_index: g for g in result.grasps}


def test_every_bundled_object_has_a_task():
    assert len(OBJECTS) >= 7
    for name in OBJECTS:
        assert _task_of(name) in TASKS


def test_permutation_changes_the_mesh_listing_but_not_the_mesh():
    mesh = _core.load_mesh(str(asset_path("objects", "plug.ply")))
    moved = permuted(mesh, 1)
    before, after = np.array(mesh.triangles), np.array(moved.triangles)
    assert not np.array_equal(before, after)

    # The same oriented triangles: each row's cyclic rotation that starts at its smallest index.
    def canonical(t: np.ndarray) -> set[tuple[int, ...]]:
        return {tuple(np.roll(row, -int(np.argmin(row)))) for row in t}

    assert canonical(before) == canonical(after)


# Every object's contacts are compared row for row: the vertex normals the thumb is placed on are
# summed in an order of the mesh's own (planner_contacts.cpp), so the hand's pose is the same to
# the last bit. (Summed in the file's order they moved the pose by its last bits, and where a
# link lies nearly flush on a face, as the true-shape Barrett's capsules do on the bulb, the
# plug and the pencil, that moved kept contacts by up to 0.7 mm and Q(k0) by 2e-3.)
CONTACT_OBJECTS = OBJECTS


@pytest.fixture(scope="module")
def plans() -> dict[str, tuple[dict[int, object], dict[int, object]]]:
    """Per bundled object: the grasps of the mesh as bundled and of its permuted listing."""
    out = {}
    for name in OBJECTS:
        mesh = _core.load_mesh(str(asset_path("objects", f"{name}.ply")))
        out[name] = (_grasps(name, mesh), _grasps(name, permuted(mesh, 1)))
    return out


@pytest.mark.parametrize("name", OBJECTS)
def test_metrics_do_not_depend_on_the_triangle_order(plans, name):
    base, moved = plans[name]
    assert base, name
    assert sorted(base) == sorted(moved)
    for index, g in base.items():
        h = moved[index]
        assert h.q == pytest.approx(g.q, rel=0, abs=1e-9), index
        assert h.epsilon == pytest.approx(g.epsilon, rel=0, abs=1e-9), index
        assert h.k_m == pytest.approx(g.k_m, rel=1e-9), index


@pytest.mark.parametrize("name", CONTACT_OBJECTS)
def test_kept_contacts_do_not_depend_on_the_triangle_order(plans, name):
    base, moved = plans[name]
    for index, g in base.items():
        h = moved[index]
        assert h.n_contacts == g.n_contacts, index
        np.testing.assert_array_equal(h.contact_links, g.contact_links)
        np.testing.assert_allclose(h.contact_points, g.contact_points, rtol=0, atol=1e-9)
        np.testing.assert_allclose(h.contact_normals, g.contact_normals, rtol=0, atol=1e-9)
