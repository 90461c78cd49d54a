"""Benchmark of sweeps on Dask: 2 worker processes against 1 on 16 units. Prints one table.

    .venv/bin/python benchmarks/bench_sweep.py [--candidates N] [--workers 1 2]

The units are the bundled spec's (assets/sweeps/bundled.toml) eight tasks x two hands, objective
coverage, on a seeded subset of N candidates of the 2 cm thumb-site grid (default 120, about
1-3 s a unit on one core). Each cluster (single-threaded worker processes) is started before the
clock runs, so the figure is the sweep's own wall time (results and report included): units per second
and the speed-up over one worker. The target (>= 1.8x with 2 workers on 2 cores) is printed beside it; the script never
fails on it. The results of every run are checked equal (the timing columns aside).
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import platform
import tempfile
import time
from pathlib import Path

import tomllib
from distributed import Client, LocalCluster

from taskwrench.sweep import TIMING_COLUMNS, run

TARGET_SPEEDUP_2 = 1.8
ROOT = Path(__file__).resolve().parents[1]


def spec(candidates: int) -> dict:
    doc = tomllib.loads((ROOT / "assets" / "sweeps" / "bundled.toml").read_text())
    for pair in doc["pairs"]:
        for key in ("object", "task"):
            pair[key] = str((ROOT / "assets" / "sweeps" / pair[key]).resolve())
    doc["objectives"] = ["coverage"]
    doc["plan"]["max_candidates"] = candidates
    return doc


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--candidates", type=int, default=120, help="candidates per unit (120)")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2], help="cluster sizes (1 2)")
    args = ap.parse_args()
    doc = spec(args.candidates)
    n_units = len(doc["pairs"]) * len(doc["hands"])
    print(
        f"{n_units} units (8 tasks x 2 hands, coverage, {args.candidates} candidates each) on "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, load average "
        f"{os.getloadavg()[0]:.1f}"
    )
    print(
        f"{'workers':>7} {'start s':>8} {'sweep s':>8} {'units/s':>8} {'speed-up':>9} "
        f"{'unit-s':>7} {'busy':>5} {'fixed s':>8}"
    )
    base = None
    frames = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.workers:
            t0 = time.perf_counter()
            cluster = LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                dashboard_address=":0",  # any free port: a fixed one may be taken (and warns)
                silence_logs=logging.CRITICAL,
            )
            client = Client(cluster, set_as_default=False)
            # Workers import the planner on their first task; do it before the clock runs.
            client.run(importlib.import_module, "taskwrench.sweep.unit")
            started = time.perf_counter() - t0
            try:
                t0 = time.perf_counter()
                frame = run(doc, Path(tmp) / f"w{n}", client=client, echo=None, progress=False)
                wall = time.perf_counter() - t0
                # The same call again finds every unit done: what is left is the fixed part
                # (hashing the inputs, rebuilding the table and the report).
                t0 = time.perf_counter()
                run(doc, Path(tmp) / f"w{n}", client=client, echo=None, progress=False)
                fixed = time.perf_counter() - t0
            finally:
                client.close()
                cluster.close()
            frames.append(frame.drop(columns=list(TIMING_COLUMNS)))
            base = base or wall
            unit_seconds = float(frame["wall_seconds"].sum())
            print(
                f"{n:>7} {started:8.1f} {wall:8.1f} {n_units / wall:8.2f} {base / wall:8.2f}x "
                f"{unit_seconds:7.1f} {unit_seconds / (n * wall):5.0%} {fixed:8.1f}"
                + (f"  (target >= {TARGET_SPEEDUP_2}x)" if n == 2 else "")
            )
    same = all(f.equals(frames[0]) for f in frames[1:])
    done = int((frames[0]["status"] == "done").sum())
    print(f"units done: {done} of {n_units}; results equal across cluster sizes: {same}")
    print(
        "unit-s: the units' own wall seconds added up (grows when the workers compete for "
        "cores); busy: unit-s / (workers x sweep s); fixed s: a rerun with every unit done"
    )
    print(f"load average after: {os.getloadavg()[0]:.1f} (other work on the machine slows both)")


if __name__ == "__main__":
    main()
