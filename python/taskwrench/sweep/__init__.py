"""Sweeps: many plans (pairs x hands x objectives x seeds x frictions x forces) run on Dask.

A TOML spec (:func:`load_spec`) expands into units; :func:`run` runs those not already finished
in the output folder, on an embedded ``LocalCluster`` of worker processes, a scheduler address or
the caller's ``dask.distributed.Client``, and returns the results as a pandas DataFrame (also in
``results.parquet``, with ``report.html`` beside it)::

    from taskwrench import sweep
    frame = sweep.run("assets/sweeps/bundled.toml", "build/sweep")
    frame.groupby(["hand", "objective"])["q"].mean()

Needs the ``sweep`` extra (``dask[distributed]``, ``pyarrow``, ``pandas``).
"""

from taskwrench.sweep.results import COLUMNS, TIMING_COLUMNS
from taskwrench.sweep.runner import DEFAULT_CONNECT_TIMEOUT, run
from taskwrench.sweep.spec import SweepSpec, Unit, load_spec, plan_request_fields
from taskwrench.sweep.unit import execute_unit

__all__ = [
    "COLUMNS",
    "DEFAULT_CONNECT_TIMEOUT",
    "TIMING_COLUMNS",
    "SweepSpec",
    "Unit",
    "execute_unit",
    "load_spec",
    "plan_request_fields",
    "run",
]
