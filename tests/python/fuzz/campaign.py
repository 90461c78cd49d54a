"""Seeded mutation fuzzing of every loader and the core API, each case in a subprocess with a
memory limit and a time limit, so that a native crash or a hang is a finding, not the end of the
run.

Cases run in batches (one interpreter start per batch); when a batch dies, its last started case
is re-run alone to confirm the finding, and the batch goes on after it. Usage (``make fuzz``)::

    python tests/python/fuzz/campaign.py --seed 7 --cases 500 [--targets ply_ascii,urdf]
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

WORKER = Path(__file__).with_name("worker.py")
TARGET_NAMES = [
    "ply_ascii",
    "ply_binary",
    "stl",
    "obj",
    "urdf",
    "hand_sidecar",
    "regions_sidecar",
    "twc_csv",
    "twc_sidecar",
    "twc_npz",
    "mjcf_hand",
    "ft_log",
    "contacts_file",
    "ros1_bag",
    "ros2_mcap",
    "sweep_spec",
    "ft_columns",
    "calibration_table",
    "calibration_xml",
    "sweep_hand_files",
    "core_api",
]
MEMORY = 4 << 30  # bytes of address space per worker
CASE_TIMEOUT = 30.0  # s; the mesh import limit inside is 10 s, so an importer hang is a refusal


@dataclass
class Stats:
    target: str
    cases: int = 0
    accepted: int = 0
    refusals: int = 0
    other: int = 0
    crashes: int = 0
    hangs: int = 0
    findings: list[str] = field(default_factory=list)

    @property
    def failed(self) -> int:
        return self.other + self.crashes + self.hangs


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env.update(
        OPENBLAS_NUM_THREADS="1",
        OMP_NUM_THREADS="1",
        MKL_NUM_THREADS="1",
        MPLBACKEND="Agg",
        TASKWRENCH_MESH_TIMEOUT="10",
        PYTHONFAULTHANDLER="1",
    )
    return env


def _run(
    target: str, seed: int, first: int, stop: int, timeout: float
) -> tuple[dict, set, int, str]:
    spec = {
        "target": target,
        "seed": seed,
        "first": first,
        "stop": stop,
        "timeout": timeout,
        "memory": MEMORY,
    }
    try:
        proc = subprocess.run(
            [sys.executable, str(WORKER), json.dumps(spec)],
            capture_output=True,
            text=True,
            env=_env(),
            errors="replace",
            timeout=timeout * (stop - first) + 120,
        )
        out, err, code = proc.stdout, proc.stderr, proc.returncode
    except subprocess.TimeoutExpired as expired:
        out = (
            expired.stdout.decode(errors="replace")
            if isinstance(expired.stdout, bytes)
            else (expired.stdout or "")
        )
        err, code = "Timeout (backstop)", -9
    done, started = {}, set()
    for line in out.splitlines():
        if line.startswith("S "):
            started.add(int(line[2:]))
        elif line.startswith("D "):
            case, _, doc = line[2:].partition(" ")
            done[int(case)] = json.loads(doc)
    return done, started, code, err


def _death(code: int, err: str) -> tuple[str, str]:
    tail = " | ".join(err.strip().splitlines()[-6:])[-600:]
    if "Timeout (" in err:
        return "hang", tail
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        return "crash", f"{name}: {tail}"
    return "crash", f"exit {code}: {tail}"


def run_target(
    target: str, seed: int, cases: int, batch: int = 100, timeout: float = CASE_TIMEOUT
) -> Stats:
    stats = Stats(target)
    first = 0
    while first < cases:
        stop = min(cases, first + batch)
        done, started, code, err = _run(target, seed, first, stop, timeout)
        for case in sorted(done):
            r = done[case]
            stats.cases += 1
            if r["outcome"] == "ok":
                stats.accepted += 1
            elif r["outcome"] == "refused":
                stats.refusals += 1
            else:
                stats.other += 1
                stats.findings.append(f"{target} case {case} (seed {seed}): {r['detail']}")
        if len(done) == stop - first:
            first = stop
            continue
        pending = sorted(started - set(done))
        if not pending:
            # The worker died before its first case: that is a broken set-up, not a finding.
            raise RuntimeError(f"fuzz worker for {target} failed to start: {err[-2000:]}")
        culprit = pending[0]
        # Confirm alone: the finding is this case's, not the batch's.
        alone, _, code2, err2 = _run(target, seed, culprit, culprit + 1, timeout)
        kind, detail = _death(code2, err2) if culprit not in alone else _death(code, err)
        if culprit in alone:
            detail += " (did not repeat alone)"
        stats.cases += 1
        if kind == "hang":
            stats.hangs += 1
        else:
            stats.crashes += 1
        stats.findings.append(f"{target} case {culprit} (seed {seed}): {kind}: {detail}")
        first = culprit + 1
    return stats


def table(rows: list[Stats]) -> str:
    head = f"{'target':<16} {'cases':>6} {'accepted':>8} {'refusals':>8} {'other exc':>9} {'crashes':>7} {'hangs':>5}"
    lines = [head, "-" * len(head)]
    for s in rows + [_total(rows)]:
        lines.append(
            f"{s.target:<16} {s.cases:>6} {s.accepted:>8} {s.refusals:>8} {s.other:>9} "
            f"{s.crashes:>7} {s.hangs:>5}"
        )
    return "\n".join(lines)


def _total(rows: list[Stats]) -> Stats:
    t = Stats("total")
    for s in rows:
        for f in ("cases", "accepted", "refusals", "other", "crashes", "hangs"):
            setattr(t, f, getattr(t, f) + getattr(s, f))
    return t


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--cases", type=int, default=500, help="cases per target")
    parser.add_argument("--targets", default=",".join(TARGET_NAMES))
    parser.add_argument("--batch", type=int, default=100)
    args = parser.parse_args(argv)
    rows = []
    for name in args.targets.split(","):
        s = run_target(name, args.seed, args.cases, batch=args.batch)
        print(f"{name}: {s.cases} cases, {s.failed} findings", flush=True)
        rows.append(s)
    print()
    print(f"seed {args.seed}, {args.cases} cases per target")
    print(table(rows))
    findings = [f for s in rows for f in s.findings]
    for f in findings:
        print(f)
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
