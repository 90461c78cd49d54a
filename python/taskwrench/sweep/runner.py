"""Running a sweep on Dask: the embedded LocalCluster, a scheduler address or the caller's Client.

Each unit is one Dask task (``pure``, keyed by its unit id). Dask supplies the fault tolerance:
a worker that dies mid-unit (killed, out of memory) has its task rescheduled on another worker
(a LocalCluster's nanny also restarts the dead one), and a unit that raises anything but an
input error is retried ``retries`` times. The client writes each finished unit's files as it
arrives, so an interruption loses only the units still running.
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import logging
import os
import shutil
import socket
import sys
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from taskwrench import __version__
from taskwrench.io import atomic_write
from taskwrench.sweep.results import collect_records, results_table, write_parquet
from taskwrench.sweep.spec import SweepSpec, load_spec
from taskwrench.sweep.unit import execute_unit, failed_record, write_unit

__all__ = [
    "DEFAULT_CONNECT_TIMEOUT",
    "MANIFEST_FORMAT",
    "PROGRESS_EVERY",
    "PROGRESS_SECONDS",
    "run",
]

MANIFEST_FORMAT = "taskwrench.sweep/1"
#: How long a ``--scheduler`` address may take to answer, s.
DEFAULT_CONNECT_TIMEOUT = 10.0
#: Outside a terminal a progress line is printed every this many finished units...
PROGRESS_EVERY = 10
#: ... and at least every this many seconds.
PROGRESS_SECONDS = 30.0
# How often the progress watcher asks the scheduler about its workers, s.
_POLL_SECONDS = 0.2


def _manifest_path(out: Path) -> Path:
    return out / "sweep.json"


def _spec_digest(sweep: SweepSpec) -> str:
    text = json.dumps(sweep.document, sort_keys=True, default=str, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _inputs(sweep: SweepSpec) -> dict[str, str]:
    """SHA-256 of every input file of the sweep, by absolute path."""
    out = {}
    for unit in sweep.units:
        for role, path in unit.paths.items():
            out[path] = unit.files[role]
    return dict(sorted(out.items()))


def _what_changed(doc: Mapping[str, Any], sweep: SweepSpec) -> str:
    """What makes the sweep in ``out`` (its manifest ``doc``) another one than ``sweep``."""
    edited_spec = doc.get("spec_sha256") not in (None, _spec_digest(sweep))
    if doc.get("spec") != sweep.source or (sweep.source == "<dict>" and edited_spec):
        return f"another spec ({doc.get('spec')!r})"
    changes = []
    old, new = doc.get("inputs"), _inputs(sweep)
    if isinstance(old, dict):
        files = [p for p in sorted(set(old) | set(new)) if old.get(p) != new.get(p)]
        edited = [p for p in files if p in new]
        gone = [p for p in files if p not in new]
        if edited:
            more = f" and {len(edited) - 1} more" if len(edited) > 1 else ""
            verb = "changed" if edited[0] in old else "came in"
            changes.append(f"the input file {edited[0]} {verb}{more}")
        if gone:
            changes.append(f"{len(gone)} input file{'s' if len(gone) > 1 else ''} left the spec")
    if edited_spec:
        return "an earlier version of this spec (its contents changed" + (
            f"; {', '.join(changes)})" if changes else ")"
        )
    if not changes:
        return "this spec with other units (another taskwrench version)"
    return f"this spec before {' and '.join(changes)}"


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
                f"out: {out} holds the results of {_what_changed(doc, sweep)} (sweep {other}; "
                f"this one is {sweep.sweep_id}): use --force (force=True) to run this "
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


def _prune(units_dir: Path, sweep: SweepSpec) -> int:
    """Remove the unit folders the spec no longer names; returns how many."""
    keep = {u.uid for u in sweep.units}
    removed = 0
    for folder in sorted(units_dir.iterdir()):
        if folder.is_dir() and folder.name not in keep:
            shutil.rmtree(folder)
            removed += 1
    return removed


def _write_manifest(
    out: Path,
    sweep: SweepSpec,
    status: str,
    counts: Mapping[str, int],
    reason: str | None = None,
) -> None:
    doc = {
        "format": MANIFEST_FORMAT,
        "name": sweep.name,
        "spec": sweep.source,
        "spec_sha256": _spec_digest(sweep),
        "sweep_id": sweep.sweep_id,
        "status": status,
        **({"reason": reason} if reason is not None else {}),
        "units": len(sweep.units),
        **counts,
        "taskwrench": __version__,
        "command": sys.argv,
        "unit_ids": [u.uid for u in sweep.units],
        "inputs": _inputs(sweep),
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


def _scheduler_file_address(path: str) -> str:
    try:
        doc = json.loads(Path(path).read_text())
    except (OSError, ValueError) as error:
        raise ValueError(f"scheduler_file: cannot read {path}: {error}") from None
    address = doc.get("address") if isinstance(doc, dict) else None
    if not isinstance(address, str):
        raise ValueError(f"scheduler_file: {path}: expected a JSON object with an 'address'")
    return address


def _check_reachable(address: str, timeout: float) -> None:
    """Fail at once when nothing listens at a tcp:// address (Dask would retry until the
    timeout); other failures are left to Dask's own connect."""
    parts = urlsplit(address if "://" in address else f"tcp://{address}")
    if parts.scheme != "tcp" or not parts.hostname:
        return
    try:
        port = parts.port or 8786
    except ValueError:
        raise ValueError(f"scheduler {address}: expected tcp://HOST:PORT") from None
    try:
        with socket.create_connection((parts.hostname, port), timeout=min(timeout, 2.0)):
            pass
    except ConnectionRefusedError:
        raise ValueError(
            f"scheduler {address}: connection refused (nothing listens at "
            f"{parts.hostname}:{port}; is the scheduler running?)"
        ) from None
    except socket.gaierror as error:
        raise ValueError(
            f"scheduler {address}: unknown host {parts.hostname!r} ({error})"
        ) from None
    except OSError:
        return


@contextmanager
def _connect(
    client: Any,
    workers: int | None,
    scheduler: str | None,
    connect_timeout: float,
    scheduler_file: str | None = None,
) -> Iterator[Any]:
    """The Client to submit to; closes what it opened (and no worker outlives it)."""
    if client is not None:
        yield client
        return
    address = None
    if scheduler is not None or scheduler_file is not None:
        # Before importing Dask (seconds on a loaded machine): a refused connection fails now.
        address = scheduler if scheduler is not None else _scheduler_file_address(scheduler_file)
        _check_reachable(address, connect_timeout)
    from distributed import Client, LocalCluster

    if address is not None:
        try:
            remote = Client(
                scheduler,
                scheduler_file=scheduler_file,
                timeout=connect_timeout,
                set_as_default=False,
            )
        except (OSError, TimeoutError, ValueError) as error:
            raise ValueError(
                f"scheduler {address}: no answer within {connect_timeout:g} s ({error})"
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


def _dashboard_line(c: Any) -> str:
    if importlib.util.find_spec("bokeh") is None:
        return "dashboard: not available (it needs bokeh: pip install 'taskwrench[sweep]')"
    return f"dashboard: {c.dashboard_link}"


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
    scheduler_file: str | Path | None = None,
    connect_timeout: float = DEFAULT_CONNECT_TIMEOUT,
    force: bool = False,
    retries: int = 2,
    upload_inputs: bool = False,
    prune: bool = False,
    progress: bool | None = None,
    progress_every: int = PROGRESS_EVERY,
    progress_seconds: float = PROGRESS_SECONDS,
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
        Submit to this client (left open). Default: a scheduler at ``scheduler`` (or named by
        ``scheduler_file``), else an embedded LocalCluster of ``workers`` single-threaded worker
        processes, closed at the end.
    workers : int >= 1, optional
        Worker processes of the embedded cluster (default: one per core).
    scheduler : str, optional
        Address of a running Dask scheduler, e.g. ``"tcp://host:8786"``; its workers must be able
        to import taskwrench and read the spec's input files at the same paths (or use
        ``upload_inputs``). A refused connection fails at once.
    scheduler_file : path, optional
        Dask's scheduler file (``dask scheduler --scheduler-file F``), as on a shared file system
        under SLURM.
    connect_timeout : float, s, default 10
        How long the scheduler may take to answer.
    force : bool
        Run in an ``out`` that holds another spec's sweep (or other files).
    retries : int >= 0, default 2
        Dask retries of a unit that raised something other than an input error.
    upload_inputs : bool
        Ship the input files' contents to the workers (Dask ``scatter``, once per file); each
        unit writes them below the worker's temporary folder and re-hashes them there.
    prune : bool
        Remove the unit folders of ``out`` that the spec no longer names.
    progress : bool, optional
        Show a progress bar (default: when stderr is a terminal). Without one, ``echo`` gets a
        line every ``progress_every`` units and at least every ``progress_seconds``: units
        done of the total, failed, workers alive, time elapsed; and a line for each worker lost.
    progress_every : int >= 1, progress_seconds : float > 0
    echo : callable, optional
        Where the lines go (default ``print``; None: nowhere): "N of M units done, K to run",
        the dashboard link, progress and lost workers.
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
        results without ``force`` (the message says what changed), a scheduler that refuses the
        connection or does not answer within ``connect_timeout`` (``sweep.json`` then says
        "failed", with the reason).
    KeyboardInterrupt
        After writing the results of the units that finished (``sweep.json`` says
        "cancelled"); the next run resumes.
    """
    sweep = load_spec(spec)
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise ValueError(f"workers: expected an integer >= 1, got {workers!r}")
    if sum(x is not None for x in (client, workers, scheduler, scheduler_file)) > 1:
        raise ValueError("client, workers, scheduler, scheduler_file: expected at most one of them")
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise ValueError(f"retries: expected an integer >= 0, got {retries!r}")
    if not (isinstance(connect_timeout, (int, float)) and connect_timeout > 0):
        raise ValueError(
            f"connect_timeout: expected a number of seconds > 0, got {connect_timeout!r}"
        )
    if (
        isinstance(progress_every, bool)
        or not isinstance(progress_every, int)
        or progress_every < 1
    ):
        raise ValueError(f"progress_every: expected an integer >= 1, got {progress_every!r}")
    if not (isinstance(progress_seconds, (int, float)) and progress_seconds > 0):
        raise ValueError(f"progress_seconds: expected seconds > 0, got {progress_seconds!r}")
    out = Path(out)
    _prepare_out(out, sweep, force)
    units_dir = out / "units"
    say = echo or (lambda line: None)
    if prune:
        say(f"pruned {_prune(units_dir, sweep)} unit folders the spec no longer names")
    records = collect_records(units_dir, sweep.units)
    finished = {uid for uid, r in records.items() if r["status"] == "done"}
    to_run = [u for u in sweep.units if u.uid not in finished]
    say(f"{len(finished)} of {len(sweep.units)} units done, {len(to_run)} to run")
    connected = False
    try:
        if to_run:
            with _connect(
                client,
                workers,
                scheduler,
                connect_timeout,
                None if scheduler_file is None else str(scheduler_file),
            ) as c:
                connected = True
                say(_dashboard_line(c))
                _write_manifest(out, sweep, "running", _counts(records))
                watch = _Progress(
                    c,
                    len(sweep.units),
                    len(finished),
                    say,
                    progress,
                    progress_every,
                    progress_seconds,
                )
                _submit(c, to_run, units_dir, records, retries, watch, upload_inputs)
    except KeyboardInterrupt:
        _finish(out, sweep, records, "cancelled", report)
        raise
    except BaseException as error:
        if connected:
            _finish(out, sweep, records, "error", report)
        else:
            _write_manifest(out, sweep, "failed", _counts(records), reason=str(error))
        raise
    return _finish(out, sweep, records, "done", report)


class _Progress:
    """Progress of the running units: a bar on a terminal, else lines every N units or T s; and,
    either way, a line for each worker that leaves while units run on it."""

    def __init__(
        self,
        c: Any,
        total: int,
        done: int,
        say: Callable[[str], Any],
        progress: bool | None,
        every: int,
        seconds: float,
    ) -> None:
        from tqdm.auto import tqdm

        self.c, self.total, self.done, self.failed = c, total, done, 0
        self.say, self.every, self.seconds = say, every, seconds
        self.show = sys.stderr.isatty() if progress is None else bool(progress)
        self.bar = tqdm(total=total, initial=done, unit="unit", disable=not self.show, desc="sweep")
        self.start = self.last = time.monotonic()
        self.keys: set[str] = set()
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.workers: dict[str, list[str]] = {}
        self.thread: threading.Thread | None = None

    def line(self, text: str) -> None:
        with self.lock:
            if self.show:
                self.bar.write(text, file=sys.stderr)
            else:
                self.say(text)

    def _alive(self) -> int:
        return len(self.workers)

    def status(self) -> str:
        elapsed = time.monotonic() - self.start
        return (
            f"sweep: {self.done}/{self.total} units done, {self.failed} failed, "
            f"{self._alive()} workers alive, {elapsed:.0f} s elapsed"
        )

    def begin(self, keys: set[str]) -> None:
        self.keys = set(keys)
        self._poll()
        self.thread = threading.Thread(target=self._watch, name="taskwrench-sweep-progress")
        self.thread.daemon = True
        self.thread.start()

    def _poll(self) -> None:
        try:
            processing = self.c.processing()
        except Exception:  # the scheduler is going away; the main loop will say why
            return
        now = {str(w): [str(k) for k in keys] for w, keys in processing.items()}
        for worker, keys in self.workers.items():
            if worker not in now:
                mine = [k for k in keys if k in self.keys]
                units = f"{len(mine)} unit{'s' if len(mine) != 1 else ''}"
                self.line(f"sweep: worker {worker} lost; {units} resubmitted")
        self.workers = now

    def _watch(self) -> None:
        while not self.stop.wait(_POLL_SECONDS):
            self._poll()
            if not self.show and time.monotonic() - self.last >= self.seconds:
                self.last = time.monotonic()
                self.line(self.status())

    def finished(self, key: str, ok: bool) -> None:
        self.keys.discard(key)
        self.done += ok
        self.failed += not ok
        self.bar.update(1)
        self.bar.set_postfix(failed=self.failed, refresh=False)
        count = self.done + self.failed
        if not self.show and (count % self.every == 0 or count == self.total):
            self.last = time.monotonic()
            self.line(self.status())

    def close(self) -> None:
        self.stop.set()
        if self.thread is not None:
            self.thread.join()
            self._poll()  # a worker lost since the last poll is still reported
        self.bar.close()


def _submit(
    c: Any,
    to_run: list[Any],
    units_dir: Path,
    records: dict[str, Any],
    retries: int,
    watch: _Progress,
    upload_inputs: bool = False,
) -> None:
    """Submit the units, write each one's files as it finishes; cancel the rest on any exit."""
    from distributed import as_completed

    shipped: dict[str, Any] = {}
    if upload_inputs:
        for unit in to_run:
            for role, path in unit.paths.items():
                digest = unit.files[role]
                if digest not in shipped:
                    shipped[digest] = c.scatter(Path(path).read_bytes(), broadcast=True)
    futures = {}
    for u in to_run:
        inputs = {u.files[r]: shipped[u.files[r]] for r in u.paths} if upload_inputs else None
        future = c.submit(
            execute_unit, u, inputs, key=f"taskwrench-unit-{u.uid}", pure=True, retries=retries
        )
        futures[future] = u
    watch.begin({str(f.key) for f in futures})
    try:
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
            watch.finished(str(future.key), outcome["record"]["status"] == "done")
            future.release()
    except BaseException:
        c.cancel(list(futures))
        raise
    finally:
        watch.close()
        for data in shipped.values():
            data.release()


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
