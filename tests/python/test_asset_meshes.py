"""The asset generators' mesh helpers (scripts/asset_meshes.py) agree with the core's mass
properties on every bundled object, and their lofts are closed and outward-wound."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from taskwrench import _core
from taskwrench.assets import asset_path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import asset_meshes  # noqa: E402

OBJECTS = ["pencil", "knife", "hammer", "screwdriver", "mouse", "plug", "bulb"]


@pytest.mark.parametrize("name", OBJECTS)
def test_centre_of_mass_and_volume_match_the_core(name):
    mesh = _core.load_mesh(str(asset_path("objects", f"{name}.ply")))
    v, t = np.asarray(mesh.vertices), np.asarray(mesh.triangles)
    core = _core.mass_properties(mesh)
    assert core.watertight and not core.warning
    np.testing.assert_allclose(asset_meshes.centre_of_mass(v, t), core.center_of_mass, atol=1e-12)
    assert asset_meshes.signed_volume(v, t) == pytest.approx(core.volume, rel=1e-12)


def test_a_loft_is_closed_and_outward_wound():
    square = asset_meshes.rectangle(0.01, 0.02)
    angles = asset_meshes.section_angles([square], per_side=2)
    v, t, _ = asset_meshes.loft([(0.0, square), (0.05, square)], angles, axis=2)
    asset_meshes.check_closed(v, t)
    # A 2 x 4 x 5 cm box.
    assert asset_meshes.signed_volume(v, t) == pytest.approx(0.02 * 0.04 * 0.05, rel=1e-12)
    core = _core.mass_properties(_core.TriangleMesh(v, t))
    assert core.volume == pytest.approx(0.02 * 0.04 * 0.05, rel=1e-12) and not core.warning
