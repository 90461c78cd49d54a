"""Shared test helpers: tolerances (one place), seeded generators, the bundled data, the test
dependencies."""

from __future__ import annotations

import importlib
import shutil
import tempfile
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

from taskwrench.assets import asset_path

ROOT = Path(__file__).resolve().parents[2]
# Where `make docs` looks for a finished `taskwrench reproduce --quick` run (docs/_ext/_examples.py).
DOCS_REPRODUCE = ROOT / "build" / "docs" / "reproduce"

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


@pytest.fixture(scope="session")
def quick_reproduction(tmp_path_factory) -> tuple[Path, Path]:
    """One ``taskwrench reproduce --quick --seed 0`` run per test session (minutes on 2 cores):
    (its folder, its report). Every test that reads a reproduction shares this one; only tests
    marked ``slow`` may use it (checked at collection), so ``make test-fast`` never runs it.

    The finished run is also published to ``build/docs/reproduce`` when no run is there, where
    ``make docs`` reuses it (as it reuses its own): ``make test`` then ``make docs`` reproduce once.
    """
    from taskwrench.experiments import reproduce

    out = tmp_path_factory.mktemp("reproduce")
    report = reproduce(out, quick=True, seed=0, progress=False)
    _publish_for_docs(out)
    return out, report


def _publish_for_docs(run: Path) -> None:
    if DOCS_REPRODUCE.exists():
        return
    DOCS_REPRODUCE.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=DOCS_REPRODUCE.parent) as tmp:
        fresh = Path(tmp) / "reproduce"
        shutil.copytree(run, fresh)
        try:
            fresh.rename(DOCS_REPRODUCE)
        except OSError:
            pass  # another session published one meanwhile: keep that


def pytest_collection_modifyitems(config, items):
    # The reproduction takes minutes: a test that uses it without the slow marker would put it
    # in `make test-fast`.
    unmarked = [
        item.nodeid
        for item in items
        if "quick_reproduction" in getattr(item, "fixturenames", ())
        and item.get_closest_marker("slow") is None
    ]
    if unmarked:
        raise pytest.UsageError(
            "these tests use the quick_reproduction fixture but are not marked slow: "
            + ", ".join(unmarked)
        )
