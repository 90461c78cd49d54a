"""The asset generators (scripts/make_assets.py, make_task_assets.py) reproduce every bundled
hand and object file byte for byte, and their lofts are closed and outward-wound."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from taskwrench import _core

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import asset_meshes  # noqa: E402
import make_assets  # noqa: E402
import make_task_assets  # noqa: E402


def test_the_generators_reproduce_the_bundled_assets(tmp_path, capsys):
    make_assets.main(["--out", str(tmp_path)])
    make_task_assets.main(["--out", str(tmp_path)])
    capsys.readouterr()
    for folder in ("hands", "objects"):
        made = sorted(p.name for p in (tmp_path / folder).iterdir())
        bundled = sorted(p.name for p in (ROOT / "assets" / folder).iterdir())
        assert made == bundled, folder
        for name in made:
            new, old = (tmp_path / folder / name).read_bytes(), (ROOT / "assets" / folder / name)
            assert new == old.read_bytes(), f"{folder}/{name} differs: run `make assets`"


def test_a_loft_is_closed_outward_wound_and_centred_by_the_core():
    square = asset_meshes.rectangle(0.01, 0.02)
    angles = asset_meshes.section_angles([square], per_side=2)
    v, t, _ = asset_meshes.loft([(0.0, square), (0.05, square)], angles, axis=2)
    asset_meshes.check_closed(v, t)
    # A 2 x 4 x 5 cm box, its centre of mass at z = 2.5 cm.
    assert asset_meshes.signed_volume(v, t) == pytest.approx(0.02 * 0.04 * 0.05, rel=1e-12)
    core = _core.mass_properties(_core.TriangleMesh(v, t))
    assert core.volume == pytest.approx(0.02 * 0.04 * 0.05, rel=1e-12) and not core.warning
    centred = asset_meshes.centred(v, t)
    np.testing.assert_allclose(centred - v, np.tile([0.0, 0.0, -0.025], (len(v), 1)), atol=1e-15)
