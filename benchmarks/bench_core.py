"""Benchmark of the core (issue: core engine, section 5). Prints one table; no thresholds.

    .venv/bin/python benchmarks/bench_core.py [--quick]

1. Gauge throughput (facet-disturbance evaluations per second), ours on one thread against the
   numpy reference ``(W @ A.T / b).max(1)`` on the same facets, L = 10,000.
2. Building a GWS for 3, 4, 5 contacts x 8 edges, ours against scipy.spatial.ConvexHull.
3. evaluate_grasps on 1,000 random 3-contact grasps x 5,000 disturbances, 1 thread vs all.
"""

from __future__ import annotations

import os

# The numpy reference runs on one thread in this process (set before numpy loads its BLAS);
# a child process measures it again with numpy's default BLAS threads.
_CHILD = os.environ.get("TASKWRENCH_BENCH_CHILD") == "1"
if not _CHILD:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from scipy.spatial import ConvexHull  # noqa: E402

import taskwrench as tw  # noqa: E402


def best_time(fn, repeat: int, min_time: float = 0.2) -> float:
    """Best per-call wall time over `repeat` batches of calls lasting at least min_time each."""
    fn()
    calls = 1
    while True:
        t = time.perf_counter()
        for _ in range(calls):
            fn()
        if time.perf_counter() - t >= min_time:
            break
        calls *= 2
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - t) / calls)
    return best


def contacts(rng, n, radius=0.05, mu=0.8):
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return tw.Contacts(radius * d, -d, mu)


def gws_with_facets(target: int, rng) -> tw.GraspWrenchSpace:
    """A force-closure GWS whose facet count is close to `target`."""
    best = None
    for n in range(3, 9):
        for edges in (6, 8, 12, 16):
            for _ in range(4):
                g = tw.GraspWrenchSpace(contacts(rng, n), cone_edges=edges)
                if not g.force_closure:
                    continue
                if best is None or abs(len(g.facet_offsets) - target) < abs(
                    len(best.facet_offsets) - target
                ):
                    best = g
    return best


def numpy_default_threads(scaled: np.ndarray, a: np.ndarray, b: np.ndarray, repeat: int) -> float:
    """Time of the numpy reference in a child process with numpy's default BLAS threading."""
    env = {
        k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")
    }
    env["TASKWRENCH_BENCH_CHILD"] = "1"
    with tempfile.TemporaryDirectory() as tmp:
        np.savez(f"{tmp}/d.npz", scaled=scaled, a=a, b=b)
        here = os.path.dirname(os.path.abspath(__file__))
        code = (
            f"import numpy as np, sys, json; sys.path.insert(0, {here!r});"
            "from bench_core import best_time;"
            f"d = np.load({tmp + '/d.npz'!r}); s, a, b = d['scaled'], d['a'], d['b'];"
            f"print(json.dumps(best_time(lambda: (s @ a.T / b).max(1), {repeat})))"
        )
        out = subprocess.run(
            [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
        )
    return json.loads(out.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args()
    repeat = 3 if args.quick else 7
    rng = np.random.default_rng(2015)
    print(
        f"taskwrench {tw.__version__}, kernel {tw.gauge_kernel_variant()}, "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, numpy "
        f"{np.__version__}"
    )

    # 1. gauge throughput --------------------------------------------------------------------
    L = 10_000
    w = rng.normal(size=(L, 6)) * [1, 1, 1, 0.05, 0.05, 0.05]
    task = tw.Disturbances(w)
    print("\n1. gauge throughput, L = 10,000, one thread (evaluations = facets x disturbances)")
    print(
        f"{'facets':>8} {'ours (G eval/s)':>16} {'numpy 1 thread':>15} {'ratio':>6}"
        f" {'numpy default':>14} {'ratio':>6}"
    )
    for target in (300, 1000, 3000):
        g = gws_with_facets(target, rng)
        a, b = g.facet_normals, g.facet_offsets
        rho = g.torque_scale
        scaled = -w / [1, 1, 1, rho, rho, rho]
        ours = best_time(lambda g=g: g.gauge(task), repeat)
        ref = best_time(lambda s=scaled, a=a, b=b: (s @ a.T / b).max(1), repeat)
        # Same numbers (the reference clamps nothing: every facet offset is > 0 here).
        np.testing.assert_allclose(
            np.maximum((scaled @ a.T / b).max(1), 0), g.gauge(task), rtol=1e-9
        )
        ref_mt = numpy_default_threads(scaled, a, b, repeat)
        k = len(b)
        print(
            f"{k:>8} {k * L / ours / 1e9:>16.2f} {k * L / ref / 1e9:>15.3f} {ref / ours:>5.0f}x"
            f" {k * L / ref_mt / 1e9:>14.3f} {ref_mt / ours:>5.0f}x"
        )

    # 2. building a GWS ------------------------------------------------------------------------
    print("\n2. building a GWS (8 cone edges): time per hull")
    print(f"{'contacts':>8} {'facets':>7} {'ours (ms)':>10} {'scipy (ms)':>11} {'ratio':>7}")
    for n in (3, 4, 5):
        sets = [contacts(rng, n) for _ in range(20)]
        points = [np.vstack([np.zeros(6), tw.GraspWrenchSpace(c).primitive_wrenches]) for c in sets]
        facets = np.mean([len(tw.GraspWrenchSpace(c).facet_offsets) for c in sets])
        ours = best_time(lambda sets=sets: [tw.GraspWrenchSpace(c) for c in sets], repeat) / 20
        ref = best_time(lambda points=points: [ConvexHull(p) for p in points], repeat) / 20
        print(f"{n:>8} {facets:>7.0f} {ours * 1e3:>10.2f} {ref * 1e3:>11.2f} {ref / ours:>6.2f}x")

    # 3. batch evaluation -----------------------------------------------------------------------
    print("\n3. evaluate_grasps: 1,000 random 3-contact grasps x 5,000 disturbances")
    grasps = [contacts(rng, 3) for _ in range(1000)]
    task5 = tw.Disturbances(w[:5000])
    times = {}
    for threads in (1, os.cpu_count() or 1):
        times[threads] = best_time(
            lambda t=threads: tw.evaluate_grasps(grasps, task5, 2.0, threads=t),
            max(2, repeat // 2),
            min_time=0.0,
        )
    print(f"{'threads':>8} {'seconds':>8} {'grasps/s':>9} {'speed-up':>9}")
    for threads, t in times.items():
        print(f"{threads:>8} {t:>8.3f} {1000 / t:>9.0f} {times[1] / t:>8.2f}x")


if __name__ == "__main__":
    main()
