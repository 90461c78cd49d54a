"""Benchmark of the grasp planner (issue 4, section 6). Prints one table.

    .venv/bin/python benchmarks/bench_plan.py [--candidates N] [--quick] [--repeat R]
    .venv/bin/python benchmarks/bench_plan.py --mesh-hand [--candidates N]
    .venv/bin/python benchmarks/bench_plan.py --multi [--candidates N] [--repeat R]
    .venv/bin/python benchmarks/bench_plan.py --robust N [--repeat R]

The Barrett BH8-280 on the bundled pencil against a 5,000-wrench TWC (the bundled writing model,
2,000 samples, tiled and jittered to 5,000, torques moved to the COM), on a seeded subset of the
default candidate grid, with 1 thread and with every thread: grasps evaluated per second, the
split of worker time between contact sampling (placing and closing the hand, reading contacts),
screening bounds, hull (Qhull) and coverage (gauge and Q), and the speed-up; once with the
default branch and bound (grasps whose certified bounds cannot reach the top 10 are not hulled)
and once with every valid grasp hulled (screen=False), the reference. Targets are printed
beside the figures (>= 200 grasps/s per core, >= 1.8x on 2 cores); the script never fails on
them.

--multi: the top 10 by coverage and by epsilon from one screened search (PlanRequest.objectives)
on 1 thread, against the full scoring that re-ranking one result needs (screen=False), with
whether both lists equal those of the two separate full searches (target >= 350 grasps/s per
core).

--robust N: robust ranking (PlanRequest.robust_samples, issue 22) on the search of `make demo`
(the Barrett on the pencil with the bundled writing model, 3,000 candidates, seed 0, 2 threads):
the demo's planning time (its coverage and epsilon searches) with robust ranking off and with the
coverage search ranked by robust_q over N perturbations; and the cost of one re-closed grasp (N
re-closings: closing, contacts, hull, Q) against the nominal cost of the same grasps, measured by
scoring exactly those candidates in full once (target <= N x that cost); and, as a control, the
same re-closing on N zero perturbations (the code path's own cost: what is above it is the cost
of hulling the perturbed grasps' contacts).
"""

from __future__ import annotations

import argparse
import math
import os
import platform

import numpy as np

from taskwrench import gauge_kernel_variant
from taskwrench.assets import asset_path
from taskwrench.planning import PlanRequest, load_hand, load_object, plan
from taskwrench.twc import TaskWrenchCluster, load_twc

TARGET_PER_CORE = 200.0  # grasps / s / core
TARGET_SPEEDUP_2 = 1.8
TARGET_MULTI_PER_CORE = 350.0  # grasps / s / core, two objectives from one screened search
TARGET_MESH_RATIO = 3.0  # mesh hand / box hand, seconds per candidate


def task_5000(center: np.ndarray, seed: int = 0) -> TaskWrenchCluster:
    """The bundled writing model tiled to 5,000 disturbances with a small seeded jitter (so the
    samples are distinct), about the pencil's COM."""
    base = load_twc(asset_path("tasks", "pencil_writing_model.csv")).shifted(center)
    rng = np.random.default_rng(seed)
    w = np.tile(base.wrenches, (3, 1))[:5000]
    w = w * (1 + 0.01 * rng.standard_normal(w.shape))
    return TaskWrenchCluster(w, reference_point=tuple(center), task="pencil writing x5000")


def mesh_hand(n: int, repeat: int) -> None:
    """Box hand against mesh hand, per candidate (see the module docstring)."""
    import json
    import tempfile
    from pathlib import Path

    from taskwrench.example_hands import write_barrett_urdf
    from taskwrench.planning.draft import draft_sidecar
    from taskwrench.planning.models import load_hand_kinematics

    obj = load_object(asset_path("objects", "pencil.ply"))
    task = task_5000(obj.center)
    with tempfile.TemporaryDirectory() as tmp:
        box = write_barrett_urdf(Path(tmp) / "box", shapes="box", mimic=True, name="bh_box")
        mesh = write_barrett_urdf(Path(tmp) / "mesh", mimic=True, points=400, name="bh_mesh")
        kin, _, _ = load_hand_kinematics(box)
        sidecar = Path(tmp) / "bh.hand.json"
        sidecar.write_text(json.dumps(draft_sidecar(kin, thumb="bh_finger_3_tip_link")))
        hands = {
            "box": load_hand(box, sidecar=sidecar),
            "mesh": load_hand(mesh, sidecar=sidecar),
            "mesh, no hull budget": load_hand(mesh, sidecar=sidecar, max_hull_vertices=100_000),
        }
        req = PlanRequest(max_candidates=n, seed=0, progress=False, top=10, threads=1)
        plan(hands["box"], obj, task, req.replace(max_candidates=30))  # warm-up
        per, contact, counts = {}, {}, {}
        for _ in range(max(1, repeat)):
            for name, hand in hands.items():
                m = min(n, 40) if name == "mesh, no hull budget" else n
                r = plan(hand, obj, task, req.replace(max_candidates=m))
                per[name] = min(per.get(name, np.inf), r.wall_seconds / r.candidates)
                contact[name] = min(contact.get(name, np.inf), r.contact_seconds / r.candidates)
                counts[name] = (r.candidates, r.valid, len(r.grasps))
        vertices = {
            name: max(len(s["points"]) for s in h.collision_shapes) if name != "box" else 0
            for name, h in hands.items()
        }
        deviation = max(s["hull_deviation"] for s in hands["mesh"].collision_shapes)
    print(
        f"bench_plan --mesh-hand: Barrett (generated) on pencil.ply, {len(task)} disturbances, "
        f"1 thread, fastest of {max(1, repeat)}"
    )
    print(
        f"{'hand':>22} {'candidates':>10} {'valid':>6} {'ms/candidate':>13} "
        f"{'contact ms':>11} {'hull vertices':>14}"
    )
    for name in hands:
        c, v, _ = counts[name]
        print(
            f"{name:>22} {c:>10} {v:>6} {1000 * per[name]:13.2f} {1000 * contact[name]:11.2f} "
            f"{vertices[name] or '-':>14}"
        )
    print(
        "contact sampling alone (placing, closing, reading contacts): "
        f"{contact['mesh'] / contact['box']:.2f}x"
    )
    ratio = per["mesh"] / per["box"]
    print(
        f"target: mesh hand <= {TARGET_MESH_RATIO:.0f}x the box hand per candidate -> "
        f"{ratio:.2f}x ({'met' if ratio <= TARGET_MESH_RATIO else 'NOT met'}); hulls within "
        f"{1000 * deviation:.2f} mm of the meshes; without the hull budget "
        f"{per['mesh, no hull budget'] / per['box']:.1f}x"
    )


def multi(n: int, repeat: int) -> None:
    """One screened search for the top 10 by coverage and by epsilon, against the full
    searches (every valid grasp hulled) of each objective, all on 1 thread."""
    hand = load_hand("barrett")
    obj = load_object(asset_path("objects", "pencil.ply"))
    task = task_5000(obj.center)
    req = PlanRequest(max_candidates=n, seed=0, progress=False, top=10, threads=1)
    plan(hand, obj, task, req.replace(max_candidates=50))  # warm-up
    both = req.replace(objective="coverage", objectives=("epsilon",))
    fast = None
    for _ in range(max(1, repeat)):
        r = plan(hand, obj, task, both)
        if fast is None or r.wall_seconds < fast.wall_seconds:
            fast = r
    full = {
        o: plan(hand, obj, task, req.replace(objective=o, screen=False))
        for o in ("coverage", "epsilon")
    }
    print(
        f"bench_plan --multi: {hand.name} on pencil.ply, {len(task)} disturbances, {n} candidates "
        f"(seed 0), top {req.top} by coverage and by epsilon, 1 thread, fastest of "
        f"{max(1, repeat)} screened runs"
    )
    print(f"{'search':>28} {'wall s':>7} {'grasps/s/core':>13} {'valid':>6} {'hulled':>6}")
    rows = [("one screened, both objectives", fast)]
    rows += [(f"full, {o}", r) for o, r in full.items()]
    for name, r in rows:
        print(
            f"{name:>28} {r.wall_seconds:7.2f} {r.evaluated / r.wall_seconds:13.1f} "
            f"{r.valid:>6} {r.valid - r.screened:>6}"
        )
    rate = fast.evaluated / fast.wall_seconds
    reference = full["coverage"].evaluated / full["coverage"].wall_seconds
    two = sum(r.wall_seconds for r in full.values())
    print(
        f"target: >= {TARGET_MULTI_PER_CORE:.0f} grasps/s per core -> {rate:.1f} "
        f"({'met' if rate >= TARGET_MULTI_PER_CORE else 'NOT met'}); {rate / reference:.2f}x the "
        f"full scoring ({reference:.1f} grasps/s per core, what rerank needs); "
        f"{two / fast.wall_seconds:.2f}x faster than the two full searches"
    )
    for o, r in full.items():
        mine = [(g.candidate_index, g.q, g.epsilon, g.k_m) for g in fast.top_by(o)]
        ref = [(g.candidate_index, g.q, g.epsilon, g.k_m) for g in r.grasps]
        print(f"top {req.top} by {o} equal to its full search's: {mine == ref}")


def robust(n_samples: int, repeat: int) -> None:
    """Robust ranking on the demo's search (see the module docstring)."""
    from taskwrench import _core
    from taskwrench.cli.demo import F_MAX_BARRETT, MAX_CANDIDATES
    from taskwrench.planning.search import _native_request
    from taskwrench.planning.task_frame import resolve_task

    hand = load_hand("barrett")
    obj = load_object(asset_path("objects", "pencil.ply"))
    task = load_twc(asset_path("tasks", "pencil_writing_model.csv")).shifted(obj.center)
    demo = PlanRequest(
        objective="coverage",
        f_max=F_MAX_BARRETT,
        top=3,
        threads=2,
        max_candidates=MAX_CANDIDATES,
        seed=0,
        progress=False,
    )
    robust_req = demo.replace(objective="robust_q", robust_samples=n_samples)
    plan(hand, obj, task, demo.replace(max_candidates=50))  # warm-up
    best: dict[str, float] = {}
    runs = {}
    for _ in range(max(1, repeat)):
        eps = plan(hand, obj, task, demo.replace(objective="epsilon"))
        for name, req in (("off", demo), (f"--robust {n_samples}", robust_req)):
            r = plan(hand, obj, task, req)
            wall = r.wall_seconds + eps.wall_seconds
            if name not in best or wall < best[name]:
                best[name], runs[name] = wall, r
    print(
        f"bench_plan --robust: make demo's planning ({hand.name} on pencil.ply, "
        f"{MAX_CANDIDATES} candidates, seed 0, coverage + epsilon searches, 2 threads), "
        f"fastest of {max(1, repeat)}"
    )
    for name, wall in best.items():
        r = runs[name]
        print(
            f"  robust ranking {name:>12}: {wall:6.2f} s planning (coverage search "
            f"{r.wall_seconds:.2f} s: {r.valid - r.screened} hulled, {r.robust_grasps} re-closed)"
        )
    print(
        "  target: make demo under 20 s of planning on 2 threads with robust ranking off -> "
        f"{best['off']:.2f} s ({'met' if best['off'] < 20 else 'NOT met'})"
    )
    r = runs[f"--robust {n_samples}"]
    # The nominal cost of the grasps re-closed (robust_q ranks the best max(top, robust_pool)
    # by coverage): exactly those candidates scored in full once, on one thread, interleaved
    # with a one-thread robust search so that both see the same machine.
    wide = plan(hand, obj, task, demo.replace(top=max(demo.top, robust_req.robust_pool)))
    pool = sorted({g.candidate_index for g in wide.grasps})
    native = _native_request(hand, robust_req)
    candidates = _core._enumerate_candidates(obj, native)
    pool_req = _core.PlanRequest(native)
    pool_req.objective, pool_req.objectives = "coverage", []
    pool_req.robust_samples, pool_req.top, pool_req.screen, pool_req.threads = 0, 0, False, 1
    dist, _ = resolve_task(task, obj)
    # The control: the same re-closing on zero perturbations (every motion the identity), so the
    # code path's own cost is told apart from what the perturbed geometry costs.
    zero_req = robust_req.replace(threads=1, robust_position=0.0, robust_angle=0.0)
    nominal = robust_cost = zero_cost = math.inf
    for _ in range(max(1, repeat)):
        raw = _core._plan(hand, obj, dist, pool_req, candidates=[candidates[i] for i in pool])
        nominal = min(nominal, raw.contact_seconds + raw.hull_seconds + raw.coverage_seconds)
        one = plan(hand, obj, task, robust_req.replace(threads=1))
        assert one.robust_grasps == len(pool), (one.robust_grasps, len(pool))
        robust_cost = min(robust_cost, one.robust_seconds)
        zero_cost = min(zero_cost, plan(hand, obj, task, zero_req).robust_seconds)
    per_nominal = nominal / len(pool)
    per_robust = robust_cost / len(pool)
    print(
        f"  cost per re-closed grasp ({n_samples} perturbations, 1 thread; outcomes "
        f"{r.robust_rejected}): {1000 * per_robust:.1f} ms against {1000 * per_nominal:.1f} ms "
        f"nominal for the same {len(pool)} grasps = {per_robust / per_nominal:.2f}x "
        f"(target <= {n_samples}x: {'met' if per_robust <= n_samples * per_nominal else 'NOT met'})"
    )
    print(
        f"  control, {n_samples} zero perturbations: {1000 * zero_cost / len(pool):.1f} ms per "
        f"grasp = {zero_cost / len(pool) / per_nominal:.2f}x nominal (the re-closing's own cost; "
        "the rest is what the perturbed contacts cost to hull)"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--candidates",
        type=int,
        default=1500,
        help="seeded subset of the default grid (default 1500)",
    )
    ap.add_argument("--quick", action="store_true", help="300 candidates")
    ap.add_argument(
        "--repeat",
        type=int,
        default=3,
        help="runs per configuration; the fastest is reported (noise only adds time; default 3)",
    )
    ap.add_argument(
        "--mesh-hand",
        action="store_true",
        help="time a mesh-link hand against the same hand with boxes instead",
    )
    ap.add_argument(
        "--multi",
        action="store_true",
        help="top 10 by coverage and by epsilon from one screened search, against full searches",
    )
    ap.add_argument(
        "--robust",
        type=int,
        metavar="N",
        help="robust ranking on the demo's search with N perturbations: timing and cost",
    )
    args = ap.parse_args()
    n = 300 if args.quick else args.candidates
    if args.robust:
        robust(args.robust, args.repeat)
        return
    if args.multi:
        multi(n, args.repeat)
        return
    if args.mesh_hand:
        mesh_hand(n, args.repeat)
        return
    hand = load_hand("barrett")
    obj = load_object(asset_path("objects", "pencil.ply"))
    task = task_5000(obj.center)
    cores = os.cpu_count() or 1
    req = PlanRequest(max_candidates=n, seed=0, progress=False, top=10)
    plan(hand, obj, task, req.replace(max_candidates=50, threads=1))  # warm-up
    runs = {}
    # Interleaved repeats (so a slow spell of the machine hits every configuration alike), the
    # fastest wall time of each configuration kept.
    for _ in range(max(1, args.repeat)):
        for screen in (True, False):
            for threads in sorted({1, cores}):
                r = plan(hand, obj, task, req.replace(threads=threads, screen=screen))
                best = runs.get((screen, threads))
                if best is None or r.wall_seconds < best.wall_seconds:
                    runs[screen, threads] = r
    print(
        f"bench_plan: {hand.name} on pencil.ply, {len(task)} disturbances, {n} candidates "
        f"(seed 0), top {req.top} by coverage, {platform.processor() or platform.machine()}, "
        f"{cores} cores, gauge kernel {gauge_kernel_variant()}, fastest of {max(1, args.repeat)}"
    )
    print(
        f"{'search':>9} {'threads':>7} {'wall s':>7} {'grasps/s':>9} {'/s/core':>8} "
        f"{'valid':>6} {'hulled':>6} {'contact':>8} {'screen':>7} {'hull':>6} {'coverage':>8}"
        f"   ms: contact/candidate, screen/valid, hull+coverage/hulled"
    )
    for (screen, threads), r in runs.items():
        busy = r.contact_seconds + r.screen_seconds + r.hull_seconds + r.coverage_seconds
        rate = r.evaluated / r.wall_seconds
        hulled = r.valid - r.screened
        parts = (r.contact_seconds, r.screen_seconds, r.hull_seconds, r.coverage_seconds)
        split = [100 * s / busy for s in parts]
        per = [
            1000 * r.contact_seconds / r.evaluated,
            1000 * r.screen_seconds / max(r.valid, 1),
            1000 * (r.hull_seconds + r.coverage_seconds) / max(hulled, 1),
        ]
        print(
            f"{'screened' if screen else 'full':>9} {threads:>7} {r.wall_seconds:7.2f} "
            f"{rate:9.1f} {rate / threads:8.1f} {r.valid:>6} {hulled:>6} {split[0]:7.1f}% "
            f"{split[1]:6.1f}% {split[2]:5.1f}% {split[3]:7.1f}%   "
            f"{per[0]:.2f} / {per[1]:.2f} / {per[2]:.2f}"
        )
    one = runs[True, 1]
    rate1 = one.evaluated / one.wall_seconds
    full1 = runs[False, 1]
    print(
        f"target: >= {TARGET_PER_CORE:.0f} grasps/s per core -> {rate1:.1f} on 1 thread "
        f"({'met' if rate1 >= TARGET_PER_CORE else 'NOT met'}); every grasp hulled: "
        f"{full1.evaluated / full1.wall_seconds:.1f} ({full1.wall_seconds / one.wall_seconds:.2f}x "
        f"slower)"
    )
    tops = {key: [g.candidate_index for g in r.grasps] for key, r in runs.items()}
    same = all(t == tops[True, 1] for t in tops.values())
    if cores > 1:
        for screen in (True, False):
            speedup = runs[screen, 1].wall_seconds / runs[screen, cores].wall_seconds
            print(
                f"target: >= {TARGET_SPEEDUP_2:.1f}x on 2 cores -> {speedup:.2f}x on {cores} "
                f"threads, {'screened' if screen else 'full'} "
                f"({'met' if speedup >= TARGET_SPEEDUP_2 else 'NOT met'})"
            )
    print(f"same top {req.top} in every run (screened or not, any thread count): {same}")
    print(
        "grasps/s counts candidates (each placed, closed and either scored in full or proven "
        "out of the top by its bounds); worker seconds are summed over threads."
    )


if __name__ == "__main__":
    main()
