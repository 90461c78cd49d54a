"""Does the default resample keep coverage? One table over the bundled tasks; no thresholds.

    .venv/bin/python benchmarks/bench_resample_coverage.py [-n 500] [--seeds 5]

For every task in assets/tasks, the Q-k gap (the largest difference between the Q-k curves of
the full cluster and of the resample, eq. 9, over the seeded reference grasps of
``twc.reference_grasps``) of:

* the default resample (``twc.resample``: a stratified subsample),
* a plain random subsample of the same size (``twc.subsample``),
* a Gaussian KDE resample with Scott's rule, for comparison,

each averaged over ``--seeds`` seeds, and the ratio default / plain. The target is a ratio of
at most 1.5 on every task; the table prints it and the worst single-seed ratio too.

Then, on the pencil model, the case that showed the problem: Q(k0) (eq. 9, k0 by eq. 10 with
f_max = 20 N) of a three-finger pinch 7 cm below the COM (``examples.pencil_pinch``) on the full
cluster and on resamples of L, with the Q-k gap.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from taskwrench import twc

TASKS = Path(__file__).resolve().parent.parent / "assets" / "tasks"


def gaps(cluster: twc.TaskWrenchCluster, size: int, seeds: int) -> dict[str, np.ndarray]:
    grasps = twc.reference_grasps(cluster, seed=0)
    out: dict[str, list[float]] = {"default": [], "subsample": [], "kde_scott": []}
    for seed in range(seeds):
        draws = {
            "default": twc.resample(cluster, size, seed=seed),
            "subsample": twc.subsample(cluster, size, seed=seed),
            "kde_scott": twc.resample(cluster, size, seed=seed, bandwidth="scott"),
        }
        for name, sample in draws.items():
            out[name].append(twc.faithfulness(cluster, sample, grasps)["max_gap"])
    return {k: np.asarray(v) for k, v in out.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-n", type=int, default=500, help="resample size (default 500)")
    parser.add_argument("--seeds", type=int, default=5, help="seeds per method (default 5)")
    args = parser.parse_args()
    print(f"Q-k gap on 6 reference grasps, L = {args.n}, mean over {args.seeds} seeds")
    header = (
        f"{'task':<22}{'N':>6}{'default':>10}{'subsample':>11}{'ratio':>8}"
        f"{'worst':>8}{'KDE scott':>11}"
    )
    print(header)
    print("-" * len(header))
    ratios = []
    for path in sorted(TASKS.glob("*.csv")):
        cluster = twc.load_twc(path)
        g = gaps(cluster, args.n, args.seeds)
        ratio = g["default"].mean() / g["subsample"].mean()
        worst = float(np.max(g["default"] / g["subsample"]))
        ratios.append(ratio)
        print(
            f"{path.stem:<22}{len(cluster):>6}{g['default'].mean():>10.4f}"
            f"{g['subsample'].mean():>11.4f}{ratio:>8.2f}{worst:>8.2f}{g['kde_scott'].mean():>11.4f}"
        )
    print("-" * len(header))
    print(f"largest mean ratio {max(ratios):.2f} (target <= 1.5)")
    pencil_case(args.n, args.seeds)


def pencil_case(size: int, seeds: int) -> None:
    from taskwrench import GraspWrenchSpace
    from taskwrench.examples import pencil_pinch

    cluster = twc.load_twc(TASKS / "pencil_writing_model.csv")
    k0 = cluster.select_k(20.0)
    pinch = GraspWrenchSpace(pencil_pinch(-0.07), center=cluster.reference_point)
    full = pinch.coverage(cluster.disturbances, k0)
    print(f"\npencil model, pinch at z = -0.07 m, k0 = {k0:.4g} N: Q(k0) full {full:.3f}")
    print(f"{'method':<22}{'Q(k0) mean':>12}{'gap mean':>10}{'gap max':>9}")
    for name, draw in (
        ("default (stratified)", lambda s: twc.resample(cluster, size, seed=s)),
        ("plain subsample", lambda s: twc.subsample(cluster, size, seed=s)),
        ("KDE scott", lambda s: twc.resample(cluster, size, seed=s, bandwidth="scott")),
    ):
        q, g = [], []
        for seed in range(seeds):
            sample = draw(seed)
            q.append(pinch.coverage(sample.disturbances, k0))
            g.append(twc.faithfulness(cluster, sample, [pinch])["max_gap"])
        print(f"{name:<22}{np.mean(q):>12.3f}{np.mean(g):>10.4f}{np.max(g):>9.4f}")


if __name__ == "__main__":
    main()
