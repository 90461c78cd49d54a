"""``taskwrench twc``: task wrench clusters (summary, Q-Q analysis, resampling, F/T conversion)."""

from __future__ import annotations

import argparse
import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench.twc import (
    TaskWrenchCluster,
    distribution_table,
    faithfulness,
    ft_to_twc,
    load_twc,
    read_ft_log,
    resample,
    subsample,
)

CLUSTER_HELP = "task wrench cluster: .csv (fx,fy,fz,tx,ty,tz[,t,weight,label]; N, N*m) or .npz"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "twc",
        help="task wrench clusters: summary, Q-Q, resample, convert",
        description="Work with task wrench clusters (disturbances, eq. 7).",
    )
    p.set_defaults(run=lambda args: (p.print_help(), 0)[1])
    twc_sub = p.add_subparsers(dest="twc_command", metavar="ACTION")

    s = twc_sub.add_parser(
        "summary",
        help="counts, ranges and k0 of a cluster",
        description="Counts, ranges, moments and k0 = min(max|f|, f_max) (eq. 10).",
    )
    s.add_argument("file", help=CLUSTER_HELP)
    s.add_argument(
        "--f-max",
        type=float,
        default=20.0,
        help="hand force limit for k0 (default 20 N, the Barrett hand)",
    )
    s.add_argument("--json", action="store_true", help="emit JSON")
    s.set_defaults(run=run_summary)

    q = twc_sub.add_parser(
        "qq",
        help="Q-Q figures and distribution statistics",
        description="Q-Q panels and statistics of each component against a "
        "uniform or normal model, or against another cluster.",
    )
    q.add_argument("file", help=CLUSTER_HELP)
    q.add_argument(
        "--against",
        default="normal",
        help="uniform, normal, or a second cluster file (default normal)",
    )
    q.add_argument("--out", required=True, help="output folder for PNGs and the tables")
    q.add_argument("--seed", type=int, default=0, help="seed of the energy-distance subsample")
    q.set_defaults(run=run_qq)

    r = twc_sub.add_parser(
        "resample",
        help="KDE resample (or plain subsample) to L samples",
        description="Draw L disturbances from a Gaussian KDE of the cluster (paper 2.3.2), seeded.",
    )
    r.add_argument("file", help=CLUSTER_HELP)
    r.add_argument("-n", type=int, required=True, dest="size", help="L, samples wanted")
    r.add_argument("--seed", type=int, default=0, help="random seed (recorded; default 0)")
    r.add_argument("--out", required=True, help="output cluster (.csv with sidecar, or .npz)")
    r.add_argument(
        "--bandwidth",
        default="scott",
        help="scott, silverman, cv (likelihood cross-validation) or a factor > 0",
    )
    r.add_argument(
        "--method",
        choices=["kde", "subsample"],
        default="kde",
        help="kde (default) or a plain random subsample without replacement",
    )
    r.add_argument(
        "--check-contacts",
        nargs="+",
        metavar="CONTACTS",
        help="contact sets to report the Q-k gap of the resample on",
    )
    r.set_defaults(run=run_resample)

    c = twc_sub.add_parser(
        "convert",
        help="F/T sensor log to a cluster",
        description="Convert a 6-axis F/T log (CSV: t,fx..tz[,qx,qy,qz,qw]) "
        "to a task wrench cluster in the object frame.",
    )
    c.add_argument(
        "log",
        help="F/T log CSV, sensor frame and units; optional object "
        "orientation qx,qy,qz,qw (object to world)",
    )
    c.add_argument("--out", required=True, help="output cluster (.csv or .npz)")
    c.add_argument("--force-unit", default="N", help="N, mN or lbf (default N)")
    c.add_argument("--torque-unit", default="N*m", help="N*m, N*mm or lbf*in (default N*m)")
    c.add_argument(
        "--sensor-rotation",
        type=float,
        nargs=9,
        metavar="R",
        help="R_OS, the sensor axes in the object frame, 9 numbers row by row",
    )
    c.add_argument(
        "--sensor-quat",
        type=float,
        nargs=4,
        metavar=("X", "Y", "Z", "W"),
        help="R_OS as a quaternion (scalar last)",
    )
    c.add_argument(
        "--sensor-translation",
        type=float,
        nargs=3,
        default=(0.0, 0.0, 0.0),
        metavar=("X", "Y", "Z"),
        help="sensor origin in the object frame, m",
    )
    c.add_argument(
        "--sensor-sign",
        type=int,
        choices=[1, -1],
        default=1,
        help="+1: log holds the load on the sensor (default); -1: the opposite",
    )
    c.add_argument(
        "--reference-point",
        type=float,
        nargs=3,
        metavar=("X", "Y", "Z"),
        help="torque reference point, m (default the COM, else the origin)",
    )
    c.add_argument(
        "--bias-window",
        type=float,
        nargs=2,
        metavar=("T0", "T1"),
        help="unloaded interval for the tare, s",
    )
    c.add_argument("--mass", type=float, help="mass the sensor carries, kg")
    c.add_argument(
        "--com",
        type=float,
        nargs=3,
        metavar=("X", "Y", "Z"),
        help="its centre of mass in the object frame, m",
    )
    c.add_argument(
        "--gravity",
        choices=["kept", "removed"],
        default="kept",
        help="keep the weight in the disturbances (eq. 7) or compensate it",
    )
    c.add_argument("--task", default="", help="task name for the metadata")
    c.add_argument("--object", default="", help="object name for the metadata")
    c.set_defaults(run=run_convert)


def _check_output(out: str, *inputs: str) -> Path:
    p = Path(out)
    if p.suffix.lower() not in (".csv", ".npz"):
        raise ValueError(f"--out: expected a .csv or .npz file name, got {out!r}")
    for item in inputs:
        if Path(item).resolve() == p.resolve():
            raise ValueError(
                f"--out: {out} is the input file; choose another name (inputs are never modified)"
            )
    return p


def run_summary(args: argparse.Namespace) -> int:
    twc = load_twc(args.file)
    s = twc.summary(f_max=args.f_max)
    if args.json:
        print(json.dumps(s, indent=2))
        return 0
    print(f"task wrench cluster {args.file}")
    for key in ("task", "object", "frame", "gravity", "source"):
        value = s.get(key, twc.metadata.source if key == "source" else "")
        if value:
            print(f"  {key:<16}{value}")
    print(
        f"  {'samples':<16}{s['n']}"
        + (f" (effective {s['n_effective']:.1f})" if twc.weights is not None else "")
    )
    if s["duration"] is not None:
        print(f"  {'duration':<16}{s['duration']:.6g} s")
    print(f"  {'reference point':<16}{s['reference_point']} m")
    print(f"  {'component':<10}{'unit':>6}{'mean':>13}{'std':>13}{'min':>13}{'max':>13}")
    for row in s["components"]:
        print(
            f"  {row['component']:<10}{row['unit']:>6}{row['mean']:>13.5g}{row['std']:>13.5g}"
            f"{row['min']:>13.5g}{row['max']:>13.5g}"
        )
    print(f"  {'max |f|':<16}{s['max_force']:.6g} N")
    print(f"  {'max |tau|':<16}{s['max_torque']:.6g} N*m")
    for name, count in s.get("demonstrations", {}).items():
        print(f"  demonstration {name}: {count} samples")
    print(f"  {'k0 (eq. 10)':<16}{s['k0']:.6g} N  (f_max {args.f_max:g} N)")
    return 0


def _write_table(rows: list[dict[str, Any]], path: Path) -> None:
    keys: list[str] = []
    for row in rows:
        keys.extend(k for k in row if k not in keys)
    with path.with_suffix(".csv").open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=keys)
        writer.writeheader()
        writer.writerows(rows)

    def clean(v: Any) -> Any:
        return None if isinstance(v, float) and not math.isfinite(v) else v

    path.with_suffix(".json").write_text(
        json.dumps([{k: clean(v) for k, v in r.items()} for r in rows], indent=1) + "\n"
    )


def run_qq(args: argparse.Namespace) -> int:
    from taskwrench.twc.plotting import plot_projections, plot_qq

    twc = load_twc(args.file)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out: expected a folder, got the file {out}")
    if args.against in ("uniform", "normal"):
        against: Any = args.against
        tag = args.against
    else:
        against = load_twc(args.against)
        tag = "vs_" + Path(args.against).stem
    out.mkdir(parents=True, exist_ok=True)
    kwargs = {"seed": args.seed} if not isinstance(against, str) else {}
    rows = distribution_table(twc, against, as_frame=False, **kwargs)
    stem = Path(args.file).stem
    plot_qq(
        twc,
        against,
        path=out / f"{stem}_qq_{tag}.png",
        title=f"{stem}: Q-Q against {args.against if isinstance(against, str) else tag}",
    )
    plot_projections(twc, path=out / f"{stem}_projections.png", title=stem)
    _write_table(rows, out / f"{stem}_stats_{tag}")
    cols = ["component", "qq_r", "ks", "ad"] + (
        ["wasserstein"] if not isinstance(against, str) else []
    )
    print("  ".join(f"{c:>12}" for c in cols))
    for row in rows:
        if row["component"] == "6-D":
            print(f"{'6-D':>12}  energy distance {row['energy']:.5g} (standardised)")
            continue
        print("  ".join(f"{row[c]:>12}" if c == "component" else f"{row[c]:>12.5g}" for c in cols))
    print(f"wrote {out}/{stem}_qq_{tag}.png, {stem}_projections.png, {stem}_stats_{tag}.csv/.json")
    return 0


def _bandwidth(text: str) -> Any:
    if text in ("scott", "silverman", "cv"):
        return text
    try:
        return float(text)
    except ValueError:
        raise ValueError(
            f"--bandwidth: expected scott, silverman, cv or a number > 0, got {text!r}"
        ) from None


def run_resample(args: argparse.Namespace) -> int:
    out = _check_output(args.out, args.file)
    twc = load_twc(args.file)
    if args.method == "kde":
        new = resample(twc, args.size, seed=args.seed, bandwidth=_bandwidth(args.bandwidth))
    else:
        new = subsample(twc, args.size, seed=args.seed)
    new.save(out)
    step = new.metadata.history[-1]
    detail = f", h = {step['factor']:.4g} ({step['bandwidth']})" if "factor" in step else ""
    print(
        f"wrote {out}: {len(new)} samples by {args.method} from {len(twc)}, "
        f"seed {args.seed}{detail}"
    )
    if args.check_contacts:
        from taskwrench.io import load_contacts

        grasps = [load_contacts(path) for path in args.check_contacts]
        report = faithfulness(twc, new, grasps)
        for path, row in zip(args.check_contacts, report["grasps"]):
            print(f"  Q-k gap on {path}: {row['max_gap']:.4f} at k = {row['k_at_gap']:.4g} N")
        print(
            f"  (two independent samples of these sizes stay under "
            f"{report['reference_gap_95']:.4f} 95% of the time)"
        )
    return 0


def run_convert(args: argparse.Namespace) -> int:
    out = _check_output(args.out, args.log)
    if args.sensor_rotation is not None and args.sensor_quat is not None:
        raise ValueError("--sensor-rotation, --sensor-quat: give one of them, not both")
    rotation = None
    if args.sensor_rotation is not None:
        rotation = np.asarray(args.sensor_rotation).reshape(3, 3)
    elif args.sensor_quat is not None:
        from taskwrench.twc.frames import as_rotation_matrices

        rotation = as_rotation_matrices([args.sensor_quat], "--sensor-quat")[0]
    log = read_ft_log(args.log)
    if args.bias_window is not None and log["timestamps"] is None:
        raise ValueError(f"--bias-window: {args.log} has no 't' column to read times from")
    if args.mass is not None and log["orientations"] is None:
        raise ValueError(
            f"--mass: a gravity model needs the object orientation per sample; "
            f"{args.log} has no qx,qy,qz,qw columns"
        )
    twc: TaskWrenchCluster = ft_to_twc(
        log["wrenches"],
        timestamps=log["timestamps"],
        force_unit=args.force_unit,
        torque_unit=args.torque_unit,
        sensor_rotation=rotation,
        sensor_translation=args.sensor_translation,
        sensor_sign=args.sensor_sign,
        reference_point=args.reference_point,
        bias_window=None if args.bias_window is None else tuple(args.bias_window),
        mass=args.mass,
        com=args.com,
        orientations=log["orientations"] if args.mass is not None else None,
        gravity=args.gravity,
        task=args.task,
        object=args.object,
        source=str(args.log),
    )
    twc.save(out)
    print(
        f"wrote {out}: {len(twc)} disturbances, gravity {twc.metadata.gravity}, torques about "
        f"{list(twc.metadata.reference_point)} m"
    )
    return 0
