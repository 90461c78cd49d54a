"""``taskwrench record``: scripted demonstrations of a task in Bullet -> a task wrench cluster."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from taskwrench.io import check_output


def register(sub: argparse._SubParsersAction) -> None:
    from taskwrench.demos.tasks import TASKS

    p = sub.add_parser(
        "record",
        help="record seeded demonstrations of a task in Bullet (a TWC file)",
        description="Run scripted, seeded demonstrations of TASK in Bullet dynamics and write "
        "their disturbances (eq. 7, object frame, torques about the COM) as a task wrench "
        f"cluster. Tasks: {', '.join(TASKS)}.",
    )
    p.add_argument("task", metavar="TASK", help="task name, e.g. pencil_writing")
    p.add_argument("--demos", type=int, default=5, help="number of demonstrations (default 5)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--out", required=True, help="output .csv (with a .json sidecar) or .npz")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--force", action="store_true", help="replace an existing output")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from taskwrench import demos

    task = demos.resolve_task(args.task)  # ValueError lists the known tasks
    out = Path(args.out)
    # Refused before the demonstrations run: the file, and the sidecar a CSV gets.
    sidecar = [out.with_name(out.name + ".json")] if out.suffix.lower() == ".csv" else []
    check_output(out, force=args.force, companions=sidecar, what="--out")
    twc = demos.record(task, demos=args.demos, seed=args.seed, progress=not args.no_progress)
    path = twc.save(args.out)
    f = np.linalg.norm(twc.forces, axis=1)
    print(
        f"{task.name}: {len(twc)} samples from {args.demos} demonstrations (seed {args.seed}), "
        f"max |f| = {f.max():.3g} N -> {path}"
    )
    return 0
