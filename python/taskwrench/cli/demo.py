"""``taskwrench demo``: the bundled example end to end (what ``make demo`` runs)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from taskwrench._core import Disturbances, GraspWrenchSpace, select_k
from taskwrench.assets import asset_path
from taskwrench.coverage import format_report, grasp_report
from taskwrench.examples import pencil_pinch
from taskwrench.io import read_wrench_csv

F_MAX_BARRETT = 20.0  # N, FACTS.md


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "demo",
        help="run the bundled example",
        description="Two grasps on a pencil against a writing task: epsilon, "
        "k_m and the Q-k curve of each, and a plot.",
    )
    p.add_argument("--out", default="build/demo", help="folder for the figure and JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    task_file = asset_path("tasks", "pencil_writing_model.csv")
    cols = read_wrench_csv(task_file, what="task file")
    task = Disturbances(np.column_stack([cols[c] for c in ("fx", "fy", "fz", "tx", "ty", "tz")]))
    k0 = select_k(task, F_MAX_BARRETT)
    print(f"task: {task_file.name}, {len(task)} disturbances, k0 = min(max|f|, 20 N) = {k0:.3g} N")

    grasps = {
        "near the tip (z = -60 mm)": pencil_pinch(-0.060),
        "mid-shaft (z = +20 mm)": pencil_pinch(0.020),
    }
    reports = {}
    for name, contacts in grasps.items():
        gws = GraspWrenchSpace(contacts)
        reports[name] = grasp_report(gws, task, k0)
        print()
        print(format_report(reports[name], title=f"grasp {name}"))
    (out / "demo.json").write_text(json.dumps(reports, indent=2) + "\n")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.5), dpi=120)
    for name, contacts in grasps.items():
        gws = GraspWrenchSpace(contacts)
        ks = np.linspace(0.05, 3 * k0, 200)
        ax.plot(ks, gws.coverage_curve(task, ks), label=name)
    ax.axvline(k0, color="grey", linestyle="--", label=f"k0 = {k0:.2f} N")
    ax.set_xlabel("k (N)")
    ax.set_ylabel("Q(k)")
    ax.set_title("Task coverage of two pencil grasps")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "q_k.png")
    plt.close(fig)
    print(f"\nwrote {out / 'demo.json'} and {out / 'q_k.png'}")
    return 0
