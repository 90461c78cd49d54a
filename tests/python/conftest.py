"""Shared test helpers: tolerances (one place), seeded generators, the bundled data, the test
dependencies."""

from __future__ import annotations

import importlib
from types import ModuleType

import numpy as np
import pytest

from taskwrench.assets import asset_path

# Tolerances used across the Python tests.
RTOL_ORACLE = 1e-6  # our gauge against an LP (the bar)
RTOL_HULL = 1e-8  # our Qhull results against scipy's Qhull on the same points


def require(module: str) -> ModuleType:
    """Import ``module``, a dependency of the ``test`` extras, or fail the importing test file.

    Not :func:`pytest.importorskip`: every test dependency is installed by ``make setup`` (the
    ``test`` extras), so one that does not import is a broken setup, and skipping the whole file
    would hide it behind a passing run.
    """
    try:
        return importlib.import_module(module)
    except ImportError as e:
        pytest.fail(
            f"{module}: a dependency of the test extras does not import ({e}); install them with "
            "`make setup` or `pip install -e '.[test]'`",
            pytrace=False,
        )


def random_contacts_arrays(rng: np.random.Generator, n: int, radius: float = 0.05):
    """n contacts on a sphere, normals pointing inward."""
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return radius * d, -d


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="session")
def pencil_task() -> np.ndarray:
    """The bundled, modelled pencil-writing disturbances, (L, 6)."""
    path = asset_path("tasks", "pencil_writing_model.csv")
    return np.loadtxt(path, delimiter=",", skiprows=2)
