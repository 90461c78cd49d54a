"""Regenerates the bundled task wrench clusters in assets/tasks/ from the scripted demonstrations.

    .venv/bin/python scripts/record_tasks.py                 # every task, 5 demonstrations, seed 0
    .venv/bin/python scripts/record_tasks.py pencil_writing  # one task

Each task is recorded with ``taskwrench.demos.record(task, demos=5, seed=0)`` (Bullet dynamics,
100 Hz, disturbances w = w_c + w_n of eq. 7 in the object frame about the COM) and written to
``assets/tasks/<task>.csv`` with its JSON sidecar (``<task>.csv.json``: task, tool, seed, coupling
gains, recorder settings). The run is deterministic: the same command rewrites the same bytes.
It prints each cluster's size, max |f| and the paper's figure for comparison.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from taskwrench import demos

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "assets" / "tasks"
DEMOS, SEED = 5, 0


def main(argv: list[str]) -> int:
    names = argv or list(demos.TASKS)
    OUT.mkdir(parents=True, exist_ok=True)
    for name in names:
        task = demos.resolve_task(name)
        twc = demos.record(task, demos=DEMOS, seed=SEED)
        path = twc.save(OUT / f"{task.name}.csv")
        f = np.linalg.norm(twc.forces, axis=1)
        paper = f"{task.paper_force:g} N" if task.paper_force else "-"
        print(
            f"{task.name:>20}: {len(twc):5d} samples, max |f| {f.max():6.2f} N "
            f"(95th pct {np.percentile(f, 95):5.2f}), max |tau| "
            f"{np.linalg.norm(twc.torques, axis=1).max():.3f} N m, paper {paper}, "
            f"{path.stat().st_size / 1e6:.2f} MB"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
