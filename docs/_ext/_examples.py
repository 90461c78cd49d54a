"""The example files of the formats pages and the figures of the reproduction page, written by
the current code at build time so that no page shows a format the code no longer writes.

Every command runs in a fresh temporary folder (outputs are refused when they exist) and only
its results are copied into ``docs/_generated``.
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from sphinx.util import logging

log = logging.getLogger(__name__)


def _copy_if_changed(src: Path, dst: Path) -> None:
    dst.parent.mkdir(parents=True, exist_ok=True)
    if not dst.exists() or dst.read_bytes() != src.read_bytes():
        shutil.copyfile(src, dst)


def _write_if_changed(dst: Path, text: str) -> None:
    dst.parent.mkdir(parents=True, exist_ok=True)
    if not dst.exists() or dst.read_text() != text:
        dst.write_text(text)


def _taskwrench(args: list[str], cwd: Path) -> str:
    """Run the CLI as a user would; a failure stops the build with the command's stderr."""
    cmd = [sys.executable, "-m", "taskwrench", *args]
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(
            f"docs example: `taskwrench {' '.join(args)}` exited {done.returncode}:\n"
            f"{done.stderr}"
        )
    return done.stdout


def _shorten_lists(doc, keep: int = 3):
    """A JSON document for reading: numeric lists longer than ``2 keep`` cut to ``keep`` items
    plus a marker, floats to 6 significant digits."""
    if isinstance(doc, dict):
        return {k: _shorten_lists(v, keep) for k, v in doc.items()}
    if isinstance(doc, list):
        if len(doc) > 2 * keep and all(isinstance(v, (int, float)) for v in doc):
            return [*_shorten_lists(doc[:keep]), f"... {len(doc) - keep} more numbers"]
        return [_shorten_lists(v, keep) for v in doc]
    if isinstance(doc, float):
        return float(f"{doc:.6g}")
    return doc


_FLAT_LIST = re.compile(r"\[\s*((?:[-+0-9.eE]+|\"\.\.\. \d+ more numbers\"|,|\s)*?)\s*\]")


def _readable_json(doc) -> str:
    """Indented JSON with every list of numbers on one line."""
    text = json.dumps(_shorten_lists(doc), indent=1)
    return _FLAT_LIST.sub(lambda m: "[" + " ".join(m.group(1).split()) + "]", text) + "\n"


def twc_examples(root: Path, out: Path) -> None:
    """A small cluster (times, weights, labels) saved as CSV + sidecar and as NPZ."""
    from taskwrench.twc import TaskWrenchCluster

    rng = np.random.default_rng(0)
    n = 6
    wrenches = np.round(rng.normal(0.0, [1.0, 1.0, 2.0, 0.01, 0.01, 0.005], (n, 6)), 4)
    cluster = TaskWrenchCluster(
        wrenches,
        timestamps=np.arange(n) / 100.0,
        weights=np.ones(n),
        labels=np.array([0, 0, 0, 1, 1, 1]),
        task="pencil writing",
        object="pencil",
        reference_point=(0.0, 0.0, 0.09),
        sample_rate=100.0,
        source="docs example",
        gravity="included",
        demonstrations=["demo0", "demo1"],
    )
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cluster.save(tmp / "writing.csv")
        cluster.save(tmp / "writing.npz")
        _copy_if_changed(tmp / "writing.csv", out / "writing.csv")
        _copy_if_changed(tmp / "writing.csv.json", out / "writing.csv.json")
        with np.load(tmp / "writing.npz", allow_pickle=False) as npz:
            rows = [
                f"{name:<12} {str(npz[name].dtype):<8} {npz[name].shape}" for name in npz.files
            ]
    _write_if_changed(out / "writing.npz.txt", "\n".join(["array        dtype    shape", *rows]) + "\n")


def hand_examples(root: Path, out: Path) -> None:
    """The Shadow hand's sidecar with its long synergy rows shortened for reading."""
    doc = json.loads((root / "assets" / "hands" / "shadow_hand.hand.json").read_text())
    _write_if_changed(out / "shadow_hand.hand.json", _readable_json(doc))


def plan_and_validate(root: Path, out: Path) -> None:
    """``taskwrench plan`` on the bundled pencil (a small seeded subset of the candidates), then
    ``taskwrench validate`` of its best grasp (one trial, a short held-out sequence)."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        pencil = root / "assets" / "objects" / "pencil.ply"
        task = root / "assets" / "tasks" / "pencil_writing.csv"
        plan_cmd = [
            "plan",
            "--object", str(pencil),
            "--hand", "barrett",
            "--task", str(task),
            "--shift-to-com",
            "--max-candidates", "60",
            "--top", "2",
            "--threads", "1",
            "--no-html",
            "--out", str(tmp / "plan"),
        ]  # fmt: skip
        _taskwrench(plan_cmd, tmp)
        plan_json = next((tmp / "plan").glob("*.json"))
        doc = json.loads(plan_json.read_text())
        _write_if_changed(out / "plan.json", _readable_json(doc))
        validate_cmd = [
            "validate",
            "--grasps", str(plan_json),
            "--task", "pencil_writing",
            "--trials", "1",
            "--top", "1",
            "--threads", "1",
            "--no-progress",
            "--out", str(tmp / "validation.json"),
        ]  # fmt: skip
        _taskwrench(validate_cmd, tmp)
        doc = json.loads((tmp / "validation.json").read_text())
        _write_if_changed(out / "validation.json", _readable_json(doc))
        shown = [c if not c.startswith("/") else Path(c).name for c in plan_cmd]
        _write_if_changed(out / "plan_command.txt", "taskwrench " + " ".join(shown) + "\n")


def reproduce_quick(root: Path, out: Path) -> None:
    """``taskwrench reproduce --quick``, once: its figures and results feed the reproduction
    page. A finished run in ``build/docs/reproduce`` is reused (delete it to run again)."""
    run = root / "build" / "docs" / "reproduce"
    if not (run / "results.json").is_file():
        with tempfile.TemporaryDirectory(dir=root / "build" / "docs") as tmp:
            fresh = Path(tmp) / "reproduce"
            log.info("[taskwrench] running `taskwrench reproduce --quick` for the docs")
            _taskwrench(["reproduce", "--quick", "--no-progress", "--out", str(fresh)], root)
            if run.exists():
                shutil.rmtree(run)
            fresh.rename(run)
    for png in run.glob("*.png"):
        _copy_if_changed(png, out / "reproduce" / png.name)
    _copy_if_changed(run / "results.json", out / "reproduce" / "results.json")
    _write_if_changed(out / "reproduce" / "figures.md", reproduce_page(run / "results.json"))


def _cell(value) -> str:
    return str(value).replace("|", "\\|").replace("\n", " ")


def reproduce_page(results: Path) -> str:
    """MyST text of every experiment of a ``taskwrench.reproduce/1`` results file: the command
    that made it, its tables and its figures with their captions."""
    doc = json.loads(results.read_text())
    lines = [
        f"The run below is `{doc['command'].split(' --out')[0]}`, made by this build in "
        f"{doc['wall_s']:.0f} s; with `--quick` the grids are small and the trials few, so these "
        "numbers check the pipeline rather than measure it.",
        "",
    ]
    for name, exp in doc["experiments"].items():
        lines += [f"### `{name}`", ""]
        interp = exp.get("results", {}).get("interpretation")
        if interp:
            lines += [f"**Measured:** {interp}", ""]
        for table in exp.get("tables", []):
            lines += [f"**{table['title']}**", ""]
            lines.append("| " + " | ".join(_cell(c) for c in table["columns"]) + " |")
            lines.append("|" + "---|" * len(table["columns"]))
            lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in table["rows"]]
            lines.append("")
        for fig in exp.get("figures", []):
            lines += [
                f"```{{figure}} /_generated/examples/reproduce/{fig['file']}",
                f":alt: {fig['file']}",
                "",
                f"{fig['caption']} (`{fig['file']}`)",
                "```",
                "",
            ]
    return "\n".join(lines)


def _module_text(name: str) -> list[str]:
    """A module's own docstring as a page fragment (no index entry: the API pages own those)."""
    return ["```{eval-rst}", f".. automodule:: {name}", "   :no-members:", "   :no-index:", "```", ""]


def sweep_page(root: Path, out: Path) -> None:
    """The sweep formats page from what the code has: the spec module's description, the bundled
    specs in ``assets/sweeps``, the results module's description and its column list; a note
    while there is no sweep API."""
    try:
        sweep = importlib.import_module("taskwrench.sweep")
    except ImportError as error:
        _write_if_changed(
            out / "sweep.md",
            "This build has no `taskwrench.sweep` module "
            f"(`{error}`), so there is no sweep format to describe yet.\n",
        )
        return
    lines = [
        "A sweep runs many plans, the cross product of a spec's axes, as units on Dask "
        "(`taskwrench sweep`, {py:func}`taskwrench.sweep.run`). The spec is TOML, read by "
        "{py:func}`taskwrench.sweep.load_spec`; the results are a table, one row per unit.",
        "",
        "## Spec",
        "",
    ]
    if importlib.util.find_spec("taskwrench.sweep.spec"):
        lines += _module_text("taskwrench.sweep.spec")
    for spec in sorted((root / "assets" / "sweeps").glob("*.toml")):
        rel = spec.relative_to(root)
        lines += [
            f"The bundled `{rel}`, complete:",
            "",
            f"```{{literalinclude}} ../../{rel}",
            ":language: toml",
            "```",
            "",
        ]
    lines += ["## Results", ""]
    if importlib.util.find_spec("taskwrench.sweep.results"):
        lines += _module_text("taskwrench.sweep.results")
    columns = getattr(sweep, "COLUMNS", None)
    if isinstance(columns, dict):
        columns = list(columns.items())
    if columns:
        pairs = [c if isinstance(c, (tuple, list)) else (c, "") for c in columns]
        lines += ["Columns of the results table, in order:", ""]
        lines += ["| column | type |", "| --- | --- |"]
        lines += [f"| `{c[0]}` | {_cell(c[1])} |" for c in pairs]
        lines.append("")
    timing = getattr(sweep, "TIMING_COLUMNS", None)
    if timing:
        lines.append(
            "Of these, " + ", ".join(f"`{c}`" for c in timing) + " are timings: they change from "
            "run to run while every other column repeats."
        )
    lines.append("")
    _write_if_changed(out / "sweep.md", "\n".join(lines))


def write_all(root: Path, out: Path, reproduce: bool) -> None:
    """Every example; the reproduction run only when ``reproduce`` (the full build)."""
    (root / "build" / "docs").mkdir(parents=True, exist_ok=True)
    twc_examples(root, out)
    hand_examples(root, out)
    sweep_page(root, out)
    plan_and_validate(root, out)
    if reproduce:
        reproduce_quick(root, out)
    else:
        _write_if_changed(
            out / "reproduce" / "figures.md",
            "```{note}\nThis build ran without execution (`TASKWRENCH_DOCS_EXECUTE=0`): the "
            "figures of a `taskwrench reproduce --quick` run appear here in the full build "
            "(`make docs`).\n```\n",
        )
