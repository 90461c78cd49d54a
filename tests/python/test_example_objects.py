"""The generated third-party-style objects (``taskwrench.example_objects``): real STL files on
disk that load back as closed meshes of the stated sizes, and a push task that repeats with its
seed."""

from __future__ import annotations

import numpy as np
import pytest

from taskwrench import _core
from taskwrench.example_objects import OBJECTS, push_task, revolved_mesh, write_objects

# Bounding boxes (m) the module docstring states: the handle r 16 mm x 110 mm, the bottle 64 mm
# across and 130 mm tall, the block 50 x 35 x 90 mm.
SIZES = {
    "handle": (0.032, 0.032, 0.11),
    "bottle": (0.064, 0.064, 0.13),
    "block": (0.05, 0.035, 0.09),
}


def test_every_object_is_a_closed_stl_of_its_stated_size(tmp_path):
    paths = write_objects(tmp_path)
    assert set(paths) == set(OBJECTS)
    for name, path in paths.items():
        assert path.suffix == ".stl" and path.parent == tmp_path
        mesh = _core.load_mesh(str(path))
        assert _core.mass_properties(mesh).watertight, name
        extent = mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)
        assert extent == pytest.approx(SIZES[name], abs=1e-3), name
        # COM near the origin: the centre of the bounding box within 1 cm.
        centre = 0.5 * (mesh.vertices.max(axis=0) + mesh.vertices.min(axis=0))
        assert np.linalg.norm(centre) < 0.01, name


def test_the_push_task_repeats_with_its_seed_and_pushes_down_about_the_given_point():
    a, b, c = push_task(3, (0.1, 0.0, 0.0)), push_task(3, (0.1, 0.0, 0.0)), push_task(4, (0, 0, 0))
    assert np.array_equal(a.wrenches, b.wrenches)
    assert not np.array_equal(a.wrenches, c.wrenches)
    assert a.wrenches.shape == (200, 6)
    assert a.wrenches[:, 2].mean() == pytest.approx(-2.0, abs=0.2)  # 2 N down, ~1 N scatter
    assert np.abs(a.wrenches[:, 3:]).max() < 0.1  # torques of ~0.01 N m
    assert tuple(a.reference_point) == (0.1, 0.0, 0.0)


@pytest.mark.parametrize(
    ("radii", "segments", "match"),
    [
        ([(0.01, 0.0)], 40, "radii: expected at least two"),
        ([(0.01, 0.0), (-0.01, 0.1)], 40, "radii: expected finite radii > 0"),
        ([(0.01, 0.0), (float("nan"), 0.1)], 40, "radii: expected finite radii > 0"),
        ([(0.01, 0.1), (0.01, 0.0)], 40, "radii: expected z increasing"),
        ([(0.01, 0.0), (0.01, 0.1)], 2, "segments: expected an integer >= 3"),
        ([(0.01, 0.0), (0.01, 0.1)], 3.5, "segments: expected an integer >= 3"),
    ],
)
def test_a_surface_of_revolution_refuses_impossible_rings(radii, segments, match):
    with pytest.raises(ValueError, match=match):
        revolved_mesh(radii, segments)
