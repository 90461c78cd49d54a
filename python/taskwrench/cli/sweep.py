"""``taskwrench sweep``: run a spec of many plans on Dask, resumably (``taskwrench.sweep``)."""

from __future__ import annotations

import argparse
from pathlib import Path

from taskwrench._extras import require_extra


def _default_timeout() -> str:
    """The runner's connect timeout for the help text (the runner needs the sweep extra)."""
    try:
        from taskwrench.sweep.runner import DEFAULT_CONNECT_TIMEOUT
    except ImportError:  # the sweep extra is missing: running says so
        return "the runner's"
    return f"{DEFAULT_CONNECT_TIMEOUT:g}"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "sweep",
        help="run a sweep spec (pairs x hands x objectives x seeds ...) on Dask",
        description="Expand a TOML sweep spec into units and run those not finished in --out "
        "on an embedded Dask LocalCluster of worker processes (default), or on the scheduler "
        "at --scheduler. Writes units/UNIT_ID/*.json, results.parquet and report.html. Exit "
        "status 1 when some units failed, 130 when interrupted (finished units are kept; rerun "
        "to resume).",
    )
    p.add_argument("spec", help="sweep spec (TOML)")
    p.add_argument("--out", required=True, help="output folder (resumed when it holds this spec)")
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        "--workers", type=int, help="worker processes of the embedded cluster (default: cores)"
    )
    where.add_argument(
        "--scheduler", metavar="ADDRESS", help="Dask scheduler, e.g. tcp://host:8786"
    )
    where.add_argument(
        "--scheduler-file",
        metavar="FILE",
        help="Dask scheduler file (dask scheduler --scheduler-file FILE; e.g. under SLURM)",
    )
    p.add_argument(
        "--connect-timeout",
        type=float,
        default=None,
        metavar="S",
        help=f"seconds the scheduler may take to answer (default {_default_timeout()}; a "
        "refused connection fails at once)",
    )
    p.add_argument(
        "--upload-inputs",
        action="store_true",
        help="ship the spec's input files to the workers (Dask scatter) instead of reading "
        "them at the same paths there",
    )
    p.add_argument(
        "--prune", action="store_true", help="remove unit folders the spec no longer names"
    )
    p.add_argument(
        "--retries", type=int, default=2, help="Dask retries of a unit that raised (default 2)"
    )
    p.add_argument(
        "--force", action="store_true", help="run in an --out holding another spec's sweep"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    # Imported here: the sweep extra (dask, pyarrow) is only needed by this command.
    require_extra("sweep", "distributed", "pyarrow", "pandas", feature="running a sweep")
    from taskwrench.sweep import run as run_sweep

    try:
        frame = run_sweep(
            args.spec,
            args.out,
            workers=args.workers,
            scheduler=args.scheduler,
            scheduler_file=args.scheduler_file,
            **({} if args.connect_timeout is None else {"connect_timeout": args.connect_timeout}),
            upload_inputs=args.upload_inputs,
            prune=args.prune,
            force=args.force,
            retries=args.retries,
            progress=False if args.no_progress else None,
        )
    except KeyboardInterrupt:
        print(f"sweep interrupted: finished units kept in {args.out}; rerun to resume")
        return 130
    done, failed, total = frame.attrs["done"], frame.attrs["failed"], frame.attrs["units"]
    out = Path(args.out)
    print(f"wrote {out / 'results.parquet'} and {out / 'report.html'}")
    if failed:
        first = frame[frame["status"] == "failed"].iloc[0]
        print(
            f"sweep: {done} of {total} units done, {failed} failed "
            f"(first: {first['unit_id']} {first['pair_name']}, {first['hand']}: {first['error']})"
        )
        return 1
    print(f"sweep: {done} of {total} units done")
    return 0
