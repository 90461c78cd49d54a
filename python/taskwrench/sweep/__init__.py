"""Sweeps: many plans (pairs x hands x objectives x seeds x frictions x forces) run on Dask.

A TOML spec (:func:`load_spec`) expands into units; :func:`run` runs those not already finished
in the output folder, on an embedded ``LocalCluster`` of worker processes, a scheduler address or
the caller's ``dask.distributed.Client``, and returns the results as a pandas DataFrame (also in
``results.parquet``, with ``report.html`` beside it)::

    from taskwrench import sweep
    frame = sweep.run("assets/sweeps/bundled.toml", "build/sweep")
    frame.groupby(["hand", "objective"])["q"].mean()

A hand of the spec is a bundled name, a URDF or MJCF file, or a table ``{file, sidecar, body}``;
units are identified by the contents of every file they read (:mod:`taskwrench.sweep.hands`).
Outside a terminal the run prints a progress line every few units or 30 s, and a line for each
worker lost. Needs the ``sweep`` extra (``dask[distributed]``, ``pyarrow``, ``pandas``; ``bokeh``
for the dashboard).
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
