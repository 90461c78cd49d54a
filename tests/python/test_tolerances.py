"""taskwrench.tolerances: the core's tolerances read from the native module, each under one
documented name, and the Python-only ones applied through one helper."""

from __future__ import annotations

import numpy as np
import pytest

from taskwrench import _core, tolerances
from taskwrench.twc import TaskWrenchCluster, concatenate


def test_every_bound_native_tolerance_has_its_python_name():
    names = {n.lower() for n in tolerances.__all__ if n.isupper()}
    assert set(_core.TOLERANCES) <= names
    for key, value in _core.TOLERANCES.items():
        assert getattr(tolerances, key.upper()) == value and value > 0


def test_same_point_is_exact_up_to_rounding_not_up_to_a_shift():
    c = np.array([0.01, -0.2, 0.3])
    assert tolerances.same_point(c, c + 0.1 * tolerances.SAME_POINT)
    assert not tolerances.same_point(c, c + [0.0, 0.0, 1e-9])


def test_clusters_about_points_a_rounding_apart_concatenate_and_a_micron_apart_do_not():
    w = np.ones((3, 6))
    a = TaskWrenchCluster(w, reference_point=(0.1, 0.0, 0.0))
    b = TaskWrenchCluster(w, reference_point=(0.1 + 1e-14, 0.0, 0.0))
    assert len(concatenate([a, b])) == 6
    far = TaskWrenchCluster(w, reference_point=(0.1 + 1e-6, 0.0, 0.0))
    with pytest.raises(ValueError, match="reference point"):
        concatenate([a, far])
