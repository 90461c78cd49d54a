"""Set-up of the embedded cluster's worker processes (a Dask worker preload)."""

from __future__ import annotations

import signal
from typing import Any


def dask_setup(worker: Any) -> None:
    """Leave Ctrl-C to the sweep's own process.

    A terminal's Ctrl-C reaches every process of the foreground group, workers included; a
    worker would die at once (printing its traceback) while the sweep's process is stopping the
    cluster in order. The sweep's process closes the workers itself.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
