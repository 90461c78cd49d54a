"""Running a sweep on Dask: the embedded LocalCluster, a scheduler address or the caller's Client.

Each unit is one Dask task (``pure``, keyed by its unit id). Dask supplies the fault tolerance:
a worker that dies mid-unit (killed, out of memory) has its task rescheduled on another worker
(a LocalCluster's nanny also restarts the dead one), and a unit that raises anything but an
input error is retried ``retries`` times. The client writes each finished unit's files as it
arrives, so an interruption loses only the units still running.
"""

from __future__ import annotations

import json
import logging
import os
import sys
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from taskwrench import __version__
from taskwrench.io import atomic_write
from taskwrench.sweep.results import collect_records, results_table, write_parquet
from taskwrench.sweep.spec import SweepSpec, load_spec
from taskwrench.sweep.unit import execute_unit, failed_record, write_unit

__all__ = ["MANIFEST_FORMAT", "run"]

MANIFEST_FORMAT = "taskwrench.sweep/1"
#: How long a ``--scheduler`` address may take to answer, s.
DEFAULT_CONNECT_TIMEOUT = 10.0


def _manifest_path(out: Path) -> Path:
    return out / "sweep.json"


def _prepare_out(out: Path, sweep: SweepSpec, force: bool) -> None:
    """Refuse an ``out`` that holds something else; create it otherwise."""
    if out.exists() and not out.is_dir():
        raise ValueError(f"out: {out} exists and is not a folder")
    manifest = _manifest_path(out)
    other = None
    if manifest.is_file():
        try:
            doc = json.loads(manifest.read_text())
        except ValueError as error:
            raise ValueError(f"out: {manifest} is not valid JSON: {error}") from None
        doc = doc if isinstance(doc, dict) else {}
        other = doc.get("sweep_id")
        if other != sweep.sweep_id and not force:
            raise ValueError(
                f"out: {out} holds the results of another spec ({doc.get('spec')!r}, sweep "
                f"{other}; this one is {sweep.sweep_id}): use --force (force=True) to run this "
                "spec there (finished units it shares are kept; the results are rebuilt for it)"
            )
    elif out.is_dir() and any(out.iterdir()) and not force:
        raise ValueError(
            f"out: {out} is not empty and holds no sweep (no sweep.json): use --force "
            "(force=True) to write a sweep there anyway"
        )
    (out / "units").mkdir(parents=True, exist_ok=True)
    # At once: a run stopped before any unit finished leaves a folder that is known as this
    # spec's (and resumes), not one "holding no sweep".
    if not manifest.is_file() or other != sweep.sweep_id:
        _write_manifest(out, sweep, "started", {"done": 0, "failed": 0})


def _write_manifest(out: Path, sweep: SweepSpec, status: str, counts: Mapping[str, int]) -> None:
    doc = {
        "format": MANIFEST_FORMAT,
        "name": sweep.name,
        "spec": sweep.source,
        "sweep_id": sweep.sweep_id,
        "status": status,
        "units": len(sweep.units),
        **counts,
        "taskwrench": __version__,
        "command": sys.argv,
        "unit_ids": [u.uid for u in sweep.units],
    }
    atomic_write(_manifest_path(out), json.dumps(doc, indent=1) + "\n")


def _worker_pids(cluster: Any) -> set[int]:
    """The pids of a LocalCluster's worker processes, as its nannies know them now."""
    pids = set()
    for nanny in list(getattr(cluster, "workers", {}).values()):
        process = getattr(getattr(nanny, "process", None), "process", None)
        pid = getattr(process, "pid", None)
        if pid:
            pids.add(pid)
    return pids


def _reap(pids: set[int]) -> None:
    """End the worker processes in ``pids`` that outlived their cluster's close."""
    import psutil

    left = []
    for pid in pids:
        try:
            proc = psutil.Process(pid)
            if proc.status() != psutil.STATUS_ZOMBIE:
                proc.terminate()
                left.append(proc)
        except psutil.Error:
            continue
    _, alive = psutil.wait_procs(left, timeout=5)
    for proc in alive:
        try:
            proc.kill()
        except psutil.Error:
            continue
    psutil.wait_procs(alive, timeout=5)


@contextmanager
def _connect(
    client: Any, workers: int | None, scheduler: str | None, connect_timeout: float
) -> Iterator[Any]:
    """The Client to submit to; closes what it opened (and no worker outlives it)."""
    from distributed import Client, LocalCluster

    if client is not None:
        yield client
        return
    if scheduler is not None:
        try:
            remote = Client(scheduler, timeout=connect_timeout, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as error:
            raise ValueError(
                f"scheduler {scheduler}: no answer within {connect_timeout:g} s ({error})"
            ) from None
        try:
            yield remote
        finally:
            remote.close()
        return
    cluster = LocalCluster(
        n_workers=workers or os.cpu_count() or 1,
        threads_per_worker=1,
        processes=True,
        dashboard_address=":0",  # any free port: a fixed one may be taken (and warns)
        silence_logs=logging.CRITICAL,
        preload=["taskwrench.sweep._worker"],
    )
    try:
        local = Client(cluster, set_as_default=False)
        try:
            yield local
        finally:
            local.close()
    finally:
        pids = _worker_pids(cluster)
        cluster.close()
        _reap(pids)


def _counts(records: Mapping[str, Mapping[str, Any]]) -> dict[str, int]:
    done = sum(r["status"] == "done" for r in records.values())
    return {"done": done, "failed": len(records) - done}


def run(
    spec: str | Path | Mapping[str, Any] | SweepSpec,
    out: str | Path,
    client: Any = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    connect_timeout: float = DEFAULT_CONNECT_TIMEOUT,
    force: bool = False,
    retries: int = 2,
    progress: bool | None = None,
    echo: Callable[[str], Any] | None = print,
    report: bool = True,
) -> Any:
    """Run a sweep (or the rest of one) and return its results.

    Parameters
    ----------
    spec : path, dict or SweepSpec
        The sweep spec (:func:`taskwrench.sweep.load_spec`).
    out : path
        Output folder: ``units/UNIT_ID/{unit,plan,validation}.json``, ``results.parquet``,
        ``report.html`` and ``sweep.json``. Units already finished there are skipped.
    client : dask.distributed.Client, optional
        Submit to this client (left open). Default: a scheduler at ``scheduler``, else an
        embedded LocalCluster of ``workers`` single-threaded worker processes, closed at the end.
    workers : int >= 1, optional
        Worker processes of the embedded cluster (default: one per core).
    scheduler : str, optional
        Address of a running Dask scheduler, e.g. ``"tcp://host:8786"``; its workers must be able
        to import taskwrench and read the spec's input files at the same paths.
    connect_timeout : float, s, default 10
        How long the scheduler may take to answer.
    force : bool
        Run in an ``out`` that holds another spec's sweep (or other files).
    retries : int >= 0, default 2
        Dask retries of a unit that raised something other than an input error.
    progress : bool, optional
        Show a progress bar (default: when stderr is a terminal).
    echo : callable, optional
        Where the "N of M units done, K to run" line goes (default ``print``; None: nowhere).
    report : bool, default True
        Write ``report.html`` (drawing its figures takes a second or two; the table and the
        unit files are always written).

    Returns
    -------
    pandas.DataFrame
        One row per finished unit (``results.parquet``): parameters, ``status`` ("done" or
        "failed"), ``error``, the best grasp's metrics, counts, times, success rate.

    Raises
    ------
    ValueError
        A bad spec (see :func:`load_spec`), bad arguments, an ``out`` holding another spec's
        results without ``force``, a scheduler that does not answer within ``connect_timeout``.
    KeyboardInterrupt
        After writing the results of the units that finished (``sweep.json`` says
        "cancelled"); the next run resumes.
    """
    sweep = load_spec(spec)
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise ValueError(f"workers: expected an integer >= 1, got {workers!r}")
    if sum(x is not None for x in (client, workers, scheduler)) > 1:
        raise ValueError("client, workers, scheduler: expected at most one of them")
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise ValueError(f"retries: expected an integer >= 0, got {retries!r}")
    if not (isinstance(connect_timeout, (int, float)) and connect_timeout > 0):
        raise ValueError(
            f"connect_timeout: expected a number of seconds > 0, got {connect_timeout!r}"
        )
    out = Path(out)
    _prepare_out(out, sweep, force)
    units_dir = out / "units"
    records = collect_records(units_dir, sweep.units)
    finished = {uid for uid, r in records.items() if r["status"] == "done"}
    to_run = [u for u in sweep.units if u.uid not in finished]
    if echo is not None:
        echo(f"{len(finished)} of {len(sweep.units)} units done, {len(to_run)} to run")
    connected = False
    try:
        if to_run:
            with _connect(client, workers, scheduler, connect_timeout) as c:
                connected = True
                _write_manifest(out, sweep, "running", _counts(records))
                _submit(c, to_run, units_dir, records, retries, progress)
    except KeyboardInterrupt:
        _finish(out, sweep, records, "cancelled", report)
        raise
    except BaseException:
        if connected:
            _finish(out, sweep, records, "error", report)
        raise
    return _finish(out, sweep, records, "done", report)


def _submit(
    c: Any,
    to_run: list[Any],
    units_dir: Path,
    records: dict[str, Any],
    retries: int,
    progress: bool | None,
) -> None:
    """Submit the units, write each one's files as it finishes; cancel the rest on any exit."""
    from distributed import as_completed
    from tqdm.auto import tqdm

    show = sys.stderr.isatty() if progress is None else bool(progress)
    futures = {
        c.submit(execute_unit, u, key=f"taskwrench-unit-{u.uid}", pure=True, retries=retries): u
        for u in to_run
    }
    bar = tqdm(total=len(futures), unit="unit", disable=not show, desc="sweep")
    try:
        slots = max(1, sum(c.nthreads().values()))
        for future in as_completed(futures, loop=c.loop):
            unit = futures[future]
            if future.status == "finished":
                outcome = future.result()
            elif future.status == "error":
                outcome = {"record": failed_record(unit, future.exception())}
            else:
                outcome = {"record": failed_record(unit, f"task {future.status}")}
            write_unit(units_dir, outcome)
            records[unit.uid] = outcome["record"]
            bar.update(1)
            bar.set_postfix(running=min(len(futures) - bar.n, slots), refresh=False)
            future.release()
    except BaseException:
        c.cancel(list(futures))
        raise
    finally:
        bar.close()


def _top_grasps(units_dir: Path, records: list[dict[str, Any]]) -> dict[str, list]:
    """(Q(k0), epsilon) of every grasp each finished unit kept, from its plan.json."""
    top = {}
    for record in records:
        uid = record["parameters"]["unit_id"]
        if record["status"] != "done":
            continue
        try:
            doc = json.loads((units_dir / uid / "plan.json").read_text())
            top[uid] = [(float(g["q"]), float(g["epsilon"])) for g in doc["grasps"]]
        except (OSError, ValueError, KeyError, TypeError):
            continue
    return top


def _finish(
    out: Path, sweep: SweepSpec, records: dict[str, Any], status: str, report: bool = True
) -> Any:
    """Rebuild results.parquet and report.html from the unit files; update sweep.json."""
    from taskwrench.sweep.report import write_report

    ordered = [records[u.uid] for u in sweep.units if u.uid in records]
    table = results_table(
        ordered,
        {"sweep_id": sweep.sweep_id, "spec": sweep.source, "status": status, "name": sweep.name},
    )
    write_parquet(table, out / "results.parquet")
    frame = table.to_pandas()
    counts = _counts(records)
    if status == "done" and counts["failed"]:
        status = "failed"
    note = (
        f"{counts['done']} of {len(sweep.units)} units done, {counts['failed']} failed"
        + (", cancelled before the end" if status == "cancelled" else "")
        + f" ({time.strftime('%Y-%m-%d %H:%M:%S')}, taskwrench {__version__})"
    )
    if report:
        top = _top_grasps(out / "units", ordered)
        write_report(frame, out / "report.html", sweep.name, note, top)
    _write_manifest(out, sweep, status, counts)
    frame.attrs.update(status=status, units=len(sweep.units), **counts)
    return frame
