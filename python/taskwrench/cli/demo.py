"""``taskwrench demo``: the bundled example end to end (what ``make demo`` runs).

The Barrett BH8-280 on the bundled pencil with the bundled writing task (a model built from the
paper's description until recorded demonstrations land: tip forces biased to +Fy and +Fz, at most
2.6 N). One exhaustive search ranks every grasp by task coverage at k0 (eq. 10, f_max = 20 N) and,
for comparison, by epsilon; the paper found the coverage-optimal grasp nearer the tip (sec. 3.1).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from taskwrench.assets import asset_path
from taskwrench.cli.plan import write_outputs
from taskwrench.io import check_output_dir
from taskwrench.planning.models import load_hand, load_object
from taskwrench.planning.plotting import plot_q_k
from taskwrench.planning.request import PlanRequest
from taskwrench.planning.search import plan
from taskwrench.twc import load_twc

F_MAX_BARRETT = 20.0  # N, FACTS.md
PENCIL_TIP_Z = -0.0875  # m, in the pencil mesh's frame
# The full default grid is 10,800 candidates; a seeded subset keeps the demo near 30 s on 2 cores.
MAX_CANDIDATES = 3000


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "demo",
        help="run the bundled example",
        description="Plan Barrett grasps on the bundled pencil for the bundled writing task: "
        "coverage-optimal versus epsilon-optimal grasps, with JSON and pictures.",
    )
    p.add_argument("--out", default="build/demo", help="folder for the figures and JSON")
    p.add_argument("--threads", type=int, help="worker threads (default: all cores)")
    p.add_argument("--top", type=int, default=3, help="grasps drawn per objective (default 3)")
    p.add_argument(
        "--max-candidates",
        type=int,
        default=MAX_CANDIDATES,
        help=f"seeded subset of the default grid (default {MAX_CANDIDATES}; 0: all)",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--robust",
        type=int,
        default=0,
        metavar="N",
        help="robust ranking of the coverage search: re-close its best grasps on N seeded "
        "perturbations of the pencil's pose and rank them by mean Q (default 0: off)",
    )
    p.add_argument("--force", action="store_true", help="write into a non-empty --out folder")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    # Refused before a minute of search, not after it.
    out = check_output_dir(args.out, force=args.force)
    hand = load_hand("barrett")
    obj = load_object(asset_path("objects", "pencil.ply"))
    task_file = asset_path("tasks", "pencil_writing_model.csv")
    # The model's torques are about the mesh origin (z = 0); the planner takes them about the COM.
    task = load_twc(task_file).shifted(obj.center)
    top = max(1, args.top)
    request = PlanRequest(
        objective="coverage",
        f_max=F_MAX_BARRETT,
        top=top,
        threads=args.threads,
        max_candidates=args.max_candidates,
        seed=args.seed,
    )
    print(
        f"{hand.name} on {Path(obj.mesh.source).name}; task {task_file.name}: {len(task)} "
        f"disturbances, max |f| = {np.linalg.norm(task.forces, axis=1).max():.2f} N"
    )
    if args.robust < 0:
        raise ValueError(f"--robust: expected an integer >= 0 (0: off), got {args.robust}")
    # One search per objective: with top > 0 each hulls only the grasps whose certified bounds
    # can reach its top, which is faster than hulling every grasp once and re-ranking.
    q_request = request
    if args.robust:
        q_request = request.replace(objective="robust_q", robust_samples=args.robust)
    by_q = plan(hand, obj, task, q_request)
    by_eps = plan(hand, obj, task, request.replace(objective="epsilon"))
    for name, r in (("coverage Q(k0)", by_q), ("epsilon", by_eps)):
        print(
            f"\nbest by {name}: k0 = min(max|f|, {F_MAX_BARRETT:g} N) = {r.k:.3g} N (eq. 10); "
            f"rho = {1000 * r.rho:.1f} mm; {r.candidates} candidates, {r.valid} valid, "
            f"{r.valid - r.screened} hulled, {r.wall_seconds:.1f} s on {r.threads} threads "
            f"(seed {r.seed})"
        )
        print(r.table())
    print(
        f"\nplanning: {by_q.wall_seconds + by_eps.wall_seconds:.1f} s on {by_q.threads} threads "
        + (
            f"(robust ranking, {args.robust} perturbations: {by_q.robust_grasps} grasps re-closed)"
            if args.robust
            else "(robust ranking off)"
        )
    )
    gq, ge = by_q.best, by_eps.best
    for name, g in (("coverage-optimal", gq), ("epsilon-optimal", ge)):
        z = g.contact_points[:, 2].mean()
        k_m = "inf" if g.k_m is None or not np.isfinite(g.k_m) else f"{g.k_m:.3g} N"
        print(
            f"{name}: mean contact {1000 * (z - PENCIL_TIP_Z):.0f} mm from the tip, "
            f"Q(k0) = {g.q:.3f}, epsilon = {g.epsilon:.4f}, k_m = {k_m}"
        )
        # The Q-k curve (eq. 9 at every k from one gauge pass), at a few scales.
        picks = np.linspace(0, len(g.curve_ks) - 1, 8).round().astype(int)
        print("  k (N): " + " ".join(f"{g.curve_ks[i]:6.2f}" for i in picks))
        print("  Q(k):  " + " ".join(f"{g.curve_q[i]:6.3f}" for i in picks))
    written = write_outputs(by_q, hand, obj, out, stem="coverage_")
    written += write_outputs(by_eps, hand, obj, out, stem="epsilon_", html=False)
    written.append(
        plot_q_k(
            [gq, ge],
            out / "q_k_compare.png",
            labels=[f"coverage-optimal: Q = {gq.q:.3f}", f"epsilon-optimal: Q = {ge.q:.3f}"],
            title="Pencil writing: coverage- vs epsilon-optimal grasp",
        )
    )
    print(f"\nwrote {len(written)} files to {out}")
    return 0
