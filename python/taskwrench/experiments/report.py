"""``taskwrench reproduce``: every experiment, one self-contained HTML report.

The report embeds every figure (base64 PNG) and table, and records the commands and seeds that
made them, the software versions, and the wall time of each step. ``results.json`` beside it
holds every experiment's numbers.
"""

from __future__ import annotations

import base64
import html
import json
import platform
import sys
import time
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

from taskwrench import __version__
from taskwrench.experiments.common import check_args, clean_json
from taskwrench.experiments.registry import EXPERIMENTS, check_names
from taskwrench.io import atomic_write

__all__ = ["reproduce", "software_versions"]

FORMAT = "taskwrench.reproduce/1"


def software_versions() -> dict[str, str]:
    """Versions of Python, the platform and the packages the numbers depend on."""
    out = {
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "taskwrench": __version__,
    }
    for pkg in ("numpy", "scipy", "matplotlib", "tqdm", "mujoco"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def _command(
    quick: bool, seed: int, out_dir: Path, names: list[str], simulator: str = "both"
) -> str:
    cmd = f"taskwrench reproduce{' --quick' if quick else ''} --seed {seed} --out {out_dir}"
    if simulator != "both":
        cmd += f" --simulator {simulator}"
    if names != list(EXPERIMENTS):
        cmd += "".join(f" --only {n}" for n in names)
    return cmd


def _table_html(t: dict[str, Any]) -> str:
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in t["columns"])
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>"
        for row in t["rows"]
    )
    return (
        f"<table><caption>{html.escape(t['title'])}</caption><thead><tr>{head}</tr></thead>"
        f"<tbody>{body}</tbody></table>"
    )


def _figure_html(out: Path, f: dict[str, Any]) -> str:
    data = base64.b64encode((out / f["file"]).read_bytes()).decode("ascii")
    return (
        f'<figure><img alt="{html.escape(f["file"])}" src="data:image/png;base64,{data}">'
        f"<figcaption>{html.escape(f['caption'])} <code>{html.escape(f['file'])}</code>"
        "</figcaption></figure>"
    )


_STYLE = """
body { font-family: sans-serif; max-width: 1200px; margin: 2em auto; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.85em; }
caption { text-align: left; font-weight: bold; padding: 0.3em 0; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: right; }
th { background: #eee; }
td:first-child, th:first-child { text-align: left; }
figure { display: inline-block; width: 48%; vertical-align: top; margin: 0.5em 0.5%; }
figure img { width: 100%; }
figcaption { font-size: 0.8em; }
code, pre { background: #f4f4f4; }
.note { background: #fff6d6; padding: 0.5em; border-left: 4px solid #e0b000; }
"""


def _html(doc: dict[str, Any], out: Path) -> str:
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        "<title>taskwrench: the paper's experiments reproduced</title>",
        f"<style>{_STYLE}</style></head><body>",
        "<h1>Grasp planning to maximize task coverage: the experiments reproduced</h1>",
        "<p>Lin &amp; Sun, IJRR 2015, sec. 3: Figs. 10-12, Fig. 14 and Table 1, on the bundled "
        "recorded tasks (Bullet demonstrations, 5 per task, seed 0) with the Barrett BH8-280 "
        "(and the Shadow hand on the hammer). Table 1 is measured in simulation (Bullet and "
        "MuJoCo, the same grasps and perturbations), not on a robot; the paper's real-robot "
        "rates stand beside it.</p>",
    ]
    if doc["quick"]:
        parts.append(
            "<p class='note'>Quick mode: small search grids, 3 trials and a short "
            "held-out sequence. These numbers check the pipeline; they are not a "
            "measurement. Run without <code>--quick</code> for the full protocol.</p>"
        )
    parts.append("<h2>How this report was made</h2>")
    parts.append(f"<pre>{html.escape(doc['command'])}</pre>")
    parts.append(
        f"<p>Seed {doc['seed']} (candidate subsets and execution perturbations); "
        f"total wall time {doc['wall_s']:.1f} s. The recorded tasks regenerate with "
        "<code>taskwrench record TASK --demos 5 --seed 0 --out "
        "assets/tasks/TASK.csv</code>.</p>"
    )
    parts.append(
        _table_html(
            {
                "title": "Software",
                "columns": ["component", "version"],
                "rows": [[k, v] for k, v in doc["versions"].items()],
            }
        )
    )
    for name, exp in doc["experiments"].items():
        module = EXPERIMENTS[name]
        summary = (module.__doc__ or "").strip().split("\n\n")
        parts.append(f"<h2>{html.escape(name)}</h2>")
        parts.append("".join(f"<p>{html.escape(p)}</p>" for p in summary[:2]))
        parts.append(
            f"<p>Seed {exp['seed']}; settings: <code>"
            f"{html.escape(json.dumps(exp['settings']))}</code></p>"
        )
        parts.append(f"<pre>{html.escape(exp['command'].replace('OUT_DIR', repr(str(out))))}</pre>")
        interp = exp["results"].get("interpretation")
        if interp:
            parts.append(f"<p class='note'><b>Measured:</b> {html.escape(interp)}</p>")
        parts.extend(_table_html(t) for t in exp["tables"])
        parts.extend(_figure_html(out, f) for f in exp["figures"])
    parts.append(
        _table_html(
            {
                "title": "Wall time of each step",
                "columns": ["step", "s"],
                "rows": [[s["step"], f"{s['seconds']:.2f}"] for s in doc["steps"]],
            }
        )
    )
    parts.append("</body></html>")
    return "\n".join(parts)


def reproduce(
    out_dir: str | Path,
    quick: bool = False,
    seed: int = 0,
    *,
    experiments: Sequence[str] | None = None,
    progress: bool = True,
    simulator: str = "both",
) -> Path:
    """Run the experiments and write ``report.html`` and ``results.json``.

    Parameters
    ----------
    out_dir : path
        Created if missing; figures, per-experiment JSON, the report and the results go here.
    quick : bool
        Small grids, 3 trials, short held-out sequences (a few minutes on 2 cores).
    seed : int >= 0
        Seed of every experiment.
    experiments : sequence of str, optional
        Names from :data:`taskwrench.experiments.EXPERIMENTS` (default: all, in that order).
    progress : bool
        One tqdm bar over every step of every experiment.
    simulator : {"both", "bullet", "mujoco"}
        The simulators Table 1 executes in (default both, with their agreement).

    Returns
    -------
    Path
        The report.

    Raises
    ------
    ValueError
        An unknown experiment name or a seed that is not an integer >= 0.
    """
    from taskwrench.simulators import check_simulator

    names = check_names(experiments)
    check_simulator(simulator, allow_both=True)
    out = check_args(out_dir, quick, seed)
    from tqdm.auto import tqdm

    total = sum(EXPERIMENTS[n].steps(quick) for n in names)
    steps: list[dict[str, Any]] = []
    start = last = time.perf_counter()
    bar = tqdm(total=total, desc="reproduce", unit="step", disable=not progress)

    def advance(label: str) -> None:
        nonlocal last
        now = time.perf_counter()
        steps.append({"step": label, "seconds": now - last})
        last = now
        bar.set_postfix_str(label, refresh=False)
        bar.update(1)

    docs: dict[str, Any] = {}
    # fig14, table1 and coverage search the same tasks: once each, shared
    plans: dict[Any, Any] = {}
    try:
        for n in names:
            shared = {"plans": plans} if n in ("fig14", "table1", "coverage") else {}
            if n == "table1":
                shared["simulator"] = simulator
            docs[n] = EXPERIMENTS[n].run(out, quick=quick, seed=seed, advance=advance, **shared)
    finally:
        bar.close()
    doc = {
        "format": FORMAT,
        "quick": bool(quick),
        "seed": int(seed),
        "command": _command(bool(quick), int(seed), out, names, simulator),
        "simulator": simulator,
        "versions": software_versions(),
        "wall_s": time.perf_counter() - start,
        "steps": steps,
        "experiments": docs,
    }
    atomic_write(
        out / "results.json", json.dumps(clean_json(doc), indent=1, allow_nan=False) + "\n"
    )
    report = out / "report.html"
    atomic_write(report, _html(doc, out))
    return report
