"""``taskwrench reproduce``: the paper's experiments (Figs. 10-12, Fig. 14, Table 1 in simulation,
in Bullet and MuJoCo)
and one self-contained HTML report with every figure, table, command, seed and version."""

from __future__ import annotations

import argparse
import time

from taskwrench.experiments import EXPERIMENTS
from taskwrench.io import check_output_dir


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "reproduce",
        help="run the paper's experiments and write one HTML report",
        description="Plan and execute grasps on the bundled recorded tasks as the paper's "
        "sec. 3 does (Figs. 10-12, Fig. 14, Table 1 in simulation) and write report.html and "
        "results.json. Seeded: the same seed repeats the numbers.",
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="small grids, 3 trials, short held-out sequences (a few minutes)",
    )
    p.add_argument("--out", default="build/reproduce", help="output folder (build/reproduce)")
    p.add_argument("--seed", type=int, default=0, help="seed of every experiment (default 0)")
    p.add_argument(
        "--only",
        action="append",
        choices=list(EXPERIMENTS),
        metavar="NAME",
        help=f"run only this experiment ({', '.join(EXPERIMENTS)}); repeatable",
    )
    p.add_argument(
        "--simulator",
        default="both",
        help="simulators of Table 1: both (default; with their agreement), bullet or mujoco",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--force", action="store_true", help="write into a non-empty --out folder")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from taskwrench.experiments.report import reproduce

    check_output_dir(args.out, force=args.force)
    start = time.perf_counter()
    report = reproduce(
        args.out,
        quick=args.quick,
        seed=args.seed,
        experiments=args.only,
        progress=not args.no_progress,
        simulator=args.simulator,
    )
    print(
        f"wrote {report} and {report.with_name('results.json')} "
        f"in {time.perf_counter() - start:.1f} s"
    )
    return 0
