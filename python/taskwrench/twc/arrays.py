"""Checks of the arrays a task wrench cluster is made of: a leaf module.

Every module of :mod:`taskwrench.twc` that takes wrenches or times checks them here, so none
of them has to import the cluster class (and :mod:`~taskwrench.twc.cluster`, which builds on
:mod:`~taskwrench.twc.files` and :mod:`~taskwrench.twc.frames`, is imported by nothing below
it).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from taskwrench import _core

__all__ = ["as_wrench_array", "moved_rows", "optional_column", "readonly", "time_order"]


def as_wrench_array(data: Any, name: str = "wrenches") -> np.ndarray:
    """A finite (N >= 1, 6) float array from a TWC, a Disturbances or an array-like.

    Parameters
    ----------
    data : TaskWrenchCluster, _core.Disturbances or (N, 6) array-like
        A cluster is recognised by its ``wrenches`` array, so this module needs no cluster class.
    name : str
        The argument's name in error messages.

    Returns
    -------
    (N, 6) float
    """
    if isinstance(data, _core.Disturbances):
        data = data.wrenches
    elif not isinstance(data, (np.ndarray, list, tuple)) and isinstance(
        getattr(data, "wrenches", None), np.ndarray
    ):
        return data.wrenches
    try:
        arr = np.asarray(data, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"{name}: expected an (N, 6) array of numbers, got {type(data).__name__}"
        ) from None
    if arr.ndim != 2 or arr.shape[1] != 6 or arr.shape[0] < 1:
        raise ValueError(f"{name}: expected shape (N >= 1, 6), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        row = int(np.flatnonzero(~np.all(np.isfinite(arr), axis=1))[0])
        raise ValueError(f"{name}: expected finite values, got NaN or inf in row {row}")
    return arr


def time_order(
    times: np.ndarray, allow_unsorted: bool, step_back: Callable[[int], str]
) -> np.ndarray | None:
    """The permutation that puts recorded samples in time order, or None when they already are.

    Parameters
    ----------
    times : (N,) float, s
    allow_unsorted : bool
        Sort (stably: equal times keep their order) instead of refusing a step back in time.
    step_back : callable(int) -> str
        The error message for sample ``i``, the first one earlier than its predecessor.

    Raises
    ------
    ValueError
        ``step_back(i)``, when time steps back and ``allow_unsorted`` is false.
    """
    back = np.flatnonzero(np.diff(times) < 0)
    if not back.size:
        return None
    if not allow_unsorted:
        raise ValueError(step_back(int(back[0]) + 1))
    return np.argsort(times, kind="stable")


def moved_rows(order: np.ndarray | None) -> int:
    """How many samples a :func:`time_order` permutation puts somewhere else (0 for None)."""
    if order is None:
        return 0
    return int(np.count_nonzero(order != np.arange(order.size)))


def optional_column(values: Any, n: int, name: str) -> np.ndarray | None:
    """A finite, read-only (n,) float copy of ``values``, or None when it is None."""
    if values is None:
        return None
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected ({n},) numbers, got {type(values).__name__}") from None
    if arr.shape != (n,):
        raise ValueError(f"{name}: expected shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(
            f"{name}: expected finite values, got NaN or inf at index "
            f"{int(np.flatnonzero(~np.isfinite(arr))[0])}"
        )
    return readonly(arr.copy())


def readonly(arr: np.ndarray) -> np.ndarray:
    """``arr``, made read-only in place (a cluster never changes under its user)."""
    arr.setflags(write=False)
    return arr
