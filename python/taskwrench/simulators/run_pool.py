"""Independent simulator runs spread over worker processes.

MuJoCo's runs here are driven step by step from Python (the C++ protocol calls back into
:class:`~taskwrench.simulators.mujoco_backend.MujocoBackend` every step), so they hold the GIL for
most of their time and threads do not make them faster (measured: 4 coverage grasps, 18.0 s on
one thread, 17.0 s on two). Forked worker processes do: each inherits the parent's hand, object
and scene description as they are (native objects that do not pickle) and sends back only the
result, which pickles (``ExecutionResult``, ``CoverageResult``).

Results do not depend on the worker count: every run is deterministic and is handed its own
inputs. Where ``fork`` is not offered (Windows, and macOS by policy), the runs go to threads.
"""

from __future__ import annotations

import multiprocessing
import sys
import warnings
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from typing import Any, TypeVar

__all__ = ["map_runs"]

T = TypeVar("T")
R = TypeVar("R")

#: The function of the current :func:`map_runs`, inherited by the forked workers (a closure over
#: native objects cannot be pickled to them; a fork copies it).
_RUN: Callable[[Any], Any] | None = None


def _call(item: Any) -> Any:
    assert _RUN is not None, "map_runs: a worker started without its function"
    return _RUN(item)


def _can_fork() -> bool:
    return sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods()


def map_runs(fn: Callable[[T], R], items: Sequence[T], workers: int) -> Iterator[R]:
    """``fn(item)`` for every item, in order, over up to ``workers`` forked processes.

    Parameters
    ----------
    fn : callable
        One run; it may close over anything (it is inherited, not pickled). What it returns must
        pickle.
    items : sequence
        The runs' inputs (they stay in the parent: the workers see them through ``fn``'s fork).
    workers : int >= 1
        1 (or a single item) runs in this process, so that Ctrl-C reaches the run at once.

    Yields
    ------
    The results in the order of ``items``, each as soon as it and all before it are done.
    """
    global _RUN
    if isinstance(workers, bool) or int(workers) < 1:
        raise ValueError(f"workers: expected an integer >= 1, got {workers!r}")
    n = min(int(workers), len(items))
    if n <= 1:
        yield from map(fn, items)
        return
    if not _can_fork():
        with ThreadPoolExecutor(max_workers=n) as pool:
            yield from pool.map(fn, items)
        return
    if _RUN is not None:  # a pool inside a pool's worker: run here
        yield from map(fn, items)
        return
    _RUN = fn
    try:
        ctx = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(max_workers=n, mp_context=ctx) as pool:
            with warnings.catch_warnings():
                # Python 3.12+ warns that forking a process with threads may deadlock the child
                # on a lock another thread held. The workers only run the simulator and the
                # native protocol, which take no lock shared with the parent's other threads.
                # The workers fork while the runs are submitted, all of them here.
                warnings.filterwarnings("ignore", message=".*fork.*", category=DeprecationWarning)
                futures = [pool.submit(_call, item) for item in items]
            for future in futures:
                yield future.result()
    finally:
        _RUN = None
