"""``taskwrench twc``: task wrench clusters (summary, Q-Q analysis, resampling, F/T conversion)."""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.cli._options import add_point_option
from taskwrench.io import atomic_write, check_output
from taskwrench.twc import (
    TaskWrenchCluster,
    distribution_table,
    faithfulness,
    ft_to_twc,
    load_twc,
    read_ft_log,
    read_wrench_bag,
    reference_grasps,
    resample,
    sidecar_path,
    subsample_noise,
)
from taskwrench.twc.calibration import read_calibration, scale_calibration
from taskwrench.twc.columns import ORIENTATION_SETS
from taskwrench.twc.frames import FORCE_UNITS, TORQUE_UNITS
from taskwrench.twc.ftlog import POSE_TOLERANCE_FACTOR, raw_count_warning
from taskwrench.twc.rosbag import is_bag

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
    f_max = _core.PlanRequest().f_max
    s.add_argument(
        "--f-max",
        type=float,
        default=f_max,
        help=f"hand force limit for k0 (default {f_max:g} N, the planner's)",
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
    q.add_argument("--force", action="store_true", help="replace existing figures and tables")
    q.set_defaults(run=run_qq)

    r = twc_sub.add_parser(
        "resample",
        help="resample to L samples (stratified by default) and report faithfulness",
        description="Draw L disturbances from the cluster (paper 2.3.2), seeded. The default, "
        "a stratified subsample (one sample from each of L equal cells), keeps the Q-k curves "
        "of any grasp; a Gaussian KDE is behind --method kde. Every run prints the Q-k gap "
        "on reference grasps (or --check-contacts) beside the gaps of plain random "
        "subsamples of the same size, and warns when the resample does worse.",
    )
    r.add_argument("file", help=CLUSTER_HELP)
    r.add_argument("-n", type=int, required=True, dest="size", help="L, samples wanted")
    r.add_argument("--seed", type=int, default=0, help="random seed (recorded; default 0)")
    r.add_argument("--out", required=True, help="output cluster (.csv with sidecar, or .npz)")
    r.add_argument("--force", action="store_true", help="replace an existing output")
    r.add_argument(
        "--method",
        choices=["stratified", "kde", "subsample"],
        default=None,
        help="stratified (default), kde (Gaussian kernel density) or subsample (plain random, "
        "without replacement)",
    )
    r.add_argument(
        "--bandwidth",
        default=None,
        help="KDE only (implies --method kde): scott, silverman, cv (likelihood "
        "cross-validation) or a factor > 0 (default scott)",
    )
    r.add_argument(
        "--check-contacts",
        nargs="+",
        metavar="CONTACTS",
        help="contact sets to measure the Q-k gap on (default: seeded reference grasps)",
    )
    r.add_argument(
        "--noise-repeats",
        type=int,
        default=8,
        help="plain subsamples drawn to measure the noise level (default 8)",
    )
    r.set_defaults(run=run_resample)

    c = twc_sub.add_parser(
        "convert",
        help="F/T log (CSV) or ROS bag to a cluster",
        description="Convert a 6-axis F/T recording to a task wrench cluster in the object "
        "frame: a CSV log (columns found by name, e.g. fx, Force X (N), wrench.force.x; "
        "units from the header; pose rows joined by time) or a ROS 1/ROS 2 bag of "
        "geometry_msgs/WrenchStamped or Wrench.",
    )
    c.add_argument(
        "log",
        help="F/T log CSV (sensor frame and units), a ROS 1 .bag, or a ROS 2 bag folder, "
        ".db3 or .mcap",
    )
    c.add_argument("--out", required=True, help="output cluster (.csv or .npz)")
    c.add_argument("--force", action="store_true", help="replace an existing output")
    c.add_argument(
        "--columns",
        metavar="ROLE=COL,...",
        help="map columns: fx,fy,fz,tx,ty,tz, t, qx,qy,qz,qw or roll,pitch,yaw, each to a "
        "header name or a 1-based column number",
    )
    c.add_argument(
        "--rate", type=float, metavar="HZ", help="sample rate of a log without a time column"
    )
    c.add_argument(
        "--pose",
        choices=["auto", "quaternion", "rpy", "none"],
        default="auto",
        help="orientation columns: quaternion (columns qx, qy, qz, qw, found by name) or rpy "
        "(R = Rz(yaw) Ry(pitch) Rx(roll)); auto takes the one set present",
    )
    c.add_argument(
        "--pose-tolerance",
        type=float,
        metavar="S",
        help="largest time between a wrench row and the pose row joined to it (default: "
        f"{POSE_TOLERANCE_FACTOR:g} x the pose rows' median interval)",
    )
    c.add_argument(
        "--allow-unsorted",
        action="store_true",
        help="sort rows by time instead of refusing (reports and records how many moved)",
    )
    c.add_argument("--topic", help="bag topic to read (default: the bag's one wrench topic)")
    c.add_argument(
        "--frames",
        metavar="OBJECT_FRAME",
        help="bag only: take the sensor pose in this frame from /tf_static",
    )
    c.add_argument(
        "--force-unit",
        default=None,
        help=f"{', '.join(FORCE_UNITS)}: the unit the values are in (overrides the header's; "
        "default: the header's, else N)",
    )
    c.add_argument(
        "--torque-unit",
        default=None,
        help=f"{', '.join(TORQUE_UNITS)} (overrides the header's; default: the header's, else N*m)",
    )
    c.add_argument(
        "--calibration",
        metavar="FILE",
        help="the sensor's calibration, for raw counts or gauge readings: a 6x6 matrix, or "
        "6x7 with an offset column (CSV or text), or ATI's calibration XML (.cal); w = C r + o",
    )
    c.add_argument(
        "--force-scale",
        type=float,
        metavar="S",
        help="raw counts per N (with --torque-scale): for sensors that report counts",
    )
    c.add_argument("--torque-scale", type=float, metavar="S", help="raw counts per N*m")
    c.add_argument(
        "--sensor-rotation",
        type=float,
        nargs=9,
        metavar="R",
        help="R_OS, the sensor axes in the object frame, 9 numbers row by row",
    )
    c.add_argument(
        "--sensor-quat-wxyz",
        type=float,
        nargs=4,
        metavar=("W", "X", "Y", "Z"),
        help="R_OS as a unit quaternion, scalar first (w, x, y, z)",
    )
    # The old scalar-last option is refused by name (run_convert says what to use), never
    # reinterpreted: registering it also stops argparse from taking it as an abbreviation of
    # --sensor-quat-wxyz, which would silently read x y z w as w x y z.
    c.add_argument("--sensor-quat", nargs="*", help=argparse.SUPPRESS)
    add_point_option(
        c, "--sensor-translation", "sensor origin in the object frame, m", (0.0, 0.0, 0.0)
    )
    c.add_argument(
        "--sensor-sign",
        type=int,
        choices=[1, -1],
        default=1,
        help="+1: log holds the load on the sensor (default); -1: the opposite",
    )
    add_point_option(
        c, "--reference-point", "torque reference point, m (default the COM, else the origin)"
    )
    c.add_argument(
        "--bias-window",
        type=float,
        nargs=2,
        metavar=("T0", "T1"),
        help="unloaded interval for the tare, s, on the log's clock",
    )
    c.add_argument(
        "--bias-first",
        type=float,
        metavar="S",
        help="tare on the first S seconds (the log starts at rest)",
    )
    c.add_argument("--mass", type=float, help="mass the sensor carries, kg")
    add_point_option(c, "--com", "its centre of mass in the object frame, m")
    c.add_argument(
        "--gravity",
        choices=["kept", "removed"],
        default="kept",
        help="keep the weight in the disturbances (eq. 7) or compensate it",
    )
    c.add_argument("--task", default="", help="task name for the metadata")
    c.add_argument("--object", default="", help="object name for the metadata")
    c.set_defaults(run=run_convert)


def _check_output(out: str, *inputs: str, force: bool = False) -> Path:
    p = Path(out)
    if p.suffix.lower() not in (".csv", ".npz"):
        raise ValueError(f"--out: expected a .csv or .npz file name, got {out!r}")
    companions = [sidecar_path(p)] if p.suffix.lower() == ".csv" else []
    sources = [Path(i) for i in inputs]
    sources += [sidecar_path(i) for i in sources if i.suffix.lower() == ".csv"]
    return check_output(p, sources, force=force, companions=companions, what="--out")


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
    buffer = io.StringIO(newline="")
    writer = csv.DictWriter(buffer, fieldnames=keys)
    writer.writeheader()
    writer.writerows(rows)
    atomic_write(path.with_suffix(".csv"), buffer.getvalue())

    def clean(v: Any) -> Any:
        return None if isinstance(v, float) and not math.isfinite(v) else v

    text = json.dumps([{k: clean(v) for k, v in r.items()} for r in rows], indent=1) + "\n"
    atomic_write(path.with_suffix(".json"), text)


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
    stem = Path(args.file).stem
    names = [f"{stem}_qq_{tag}.png", f"{stem}_projections.png"]
    names += [f"{stem}_stats_{tag}.csv", f"{stem}_stats_{tag}.json"]
    inputs = [Path(args.file), sidecar_path(args.file)]
    if not isinstance(against, str):
        inputs += [Path(args.against), sidecar_path(args.against)]
    if out.is_dir():
        # Checked before any work: every file this run writes, against the inputs and --force.
        check_output(
            out / names[0],
            inputs,
            force=args.force,
            companions=[out / n for n in names[1:]],
            what="--out",
        )
    out.mkdir(parents=True, exist_ok=True)
    kwargs = {"seed": args.seed} if not isinstance(against, str) else {}
    rows = distribution_table(twc, against, as_frame=False, **kwargs)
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
    out = _check_output(args.out, args.file, force=args.force)
    if args.noise_repeats < 1:
        raise ValueError(f"--noise-repeats: expected an integer >= 1, got {args.noise_repeats}")
    method = args.method or ("kde" if args.bandwidth is not None else "stratified")
    if args.bandwidth is not None and method != "kde":
        raise ValueError(f"--bandwidth: applies to --method kde, got --method {method}")
    twc = load_twc(args.file)
    if method == "kde":
        bandwidth = _bandwidth(args.bandwidth) if args.bandwidth is not None else "scott"
        new = resample(twc, args.size, seed=args.seed, bandwidth=bandwidth, method="kde")
    else:
        new = resample(twc, args.size, seed=args.seed, method=method)
    if args.check_contacts:
        from taskwrench.io import load_contacts

        grasps = [load_contacts(path) for path in args.check_contacts]
        names = list(args.check_contacts)
    else:
        grasps = reference_grasps(twc, seed=args.seed)
        names = [f"reference grasp {i}" for i in range(len(grasps))]
    report = faithfulness(twc, new, grasps)
    new.save(out)
    step = new.metadata.history[-1]
    detail = f", h = {step['factor']:.4g} ({step['bandwidth']})" if "factor" in step else ""
    print(f"wrote {out}: {len(new)} samples by {method} from {len(twc)}, seed {args.seed}{detail}")
    print("faithfulness (largest gap between the Q-k curves of the cluster and the resample):")
    for name, row in zip(names, report["grasps"]):
        where = "" if row["k_at_gap"] is None else f" at k = {row['k_at_gap']:.4g} N"
        print(f"  {name}: {row['max_gap']:.4f}{where}")
    gap = report["max_gap"]
    if args.size < len(twc):
        noise = subsample_noise(twc, args.size, grasps, repeats=args.noise_repeats, seed=args.seed)
        level = float(noise.max())
        print(
            f"  largest gap {gap:.4f}; {len(noise)} plain random subsamples of {args.size}: "
            f"median {float(np.median(noise)):.4f}, largest {level:.4f} (the noise level)"
        )
        what = "the noise level of plain random subsamples"
    else:
        level = report["reference_gap_95"]
        print(
            f"  largest gap {gap:.4f}; two independent samples of these sizes stay under "
            f"{level:.4f} 95% of the time"
        )
        what = "the 95% level of two independent samples"
    if gap > level:
        advice = (
            "the kernel smears the cluster; use the default --method stratified, a smaller "
            "--bandwidth, or a larger -n"
            if method == "kde"
            else "use a larger -n, or check the resample on your own grasps (--check-contacts)"
        )
        print(
            f"taskwrench: warning: the resample's Q-k gap {gap:.4f} exceeds {what} "
            f"({level:.4f}): it changes coverage more than sampling noise; {advice}",
            file=sys.stderr,
        )
    return 0


def _unused_pose_roles(log: dict[str, Any]) -> set[str]:
    """Orientation roles of the header that the conversion does not use (``--pose none``, or the
    other convention)."""
    used = set(ORIENTATION_SETS.get(log.get("orientation_convention") or "", ()))
    every = {r for roles in ORIENTATION_SETS.values() for r in roles}
    return every - used


def _summary_lines(log: dict[str, Any]) -> list[str]:
    lines = []
    cmap = log.get("columns")
    if cmap is not None:
        unused = _unused_pose_roles(log)
        lines.append("columns:")
        lines.extend("  " + text for text in cmap.describe() if text.split(" ", 1)[0] not in unused)
        if cmap.ignored:
            lines.append("  ignored: " + ", ".join(repr(c) for c in cmap.ignored))
        if log["skipped"]:
            lines.append(
                f"skipped {log['skipped']} rows without wrench cells "
                f"({log['pose_rows']} of them pose rows)"
            )
        if log["orientations"] is not None:
            lines.append(
                f"orientation: {log['orientation_convention']}, "
                f"{len(log['wrenches']) - len(log['unmatched_lines'])} of "
                f"{len(log['wrenches'])} wrench rows have one"
            )
            if log.get("pose_tolerance") is not None:
                lines.append(
                    f"pose tolerance: {log['pose_tolerance']:.4g} s "
                    f"({log['pose_tolerance_source']}); largest pose gap "
                    f"{log['pose_gap_max'] or 0:.4g} s"
                )
    else:
        lines.append(
            f"topic {log['topic']} ({log['msgtype']}, {log['messages']} messages, frame_id "
            f"{log['frame_id']!r}), time from {log['stamp_source']} stamps"
        )
        if "sensor_rotation" in log:
            lines.append(
                f"sensor pose from /tf_static: translation {log['sensor_translation'].tolist()} m"
            )
    lines.append(f"time: {log['time_source'] or 'none'}")
    if log.get("reordered"):
        rows = "rows" if cmap is not None else "messages"
        lines.append(f"--allow-unsorted: sorted by time, {log['reordered']} {rows} moved")
    return lines


def _calibration(args: argparse.Namespace) -> Any:
    """The calibration the options give, or None; refuses options that contradict it."""
    scales = (args.force_scale, args.torque_scale)
    if args.calibration is not None and any(v is not None for v in scales):
        raise ValueError(
            "--calibration, --force-scale: give the calibration file or the two scales, not both"
        )
    if any(v is not None for v in scales) and None in scales:
        missing = "--torque-scale" if args.torque_scale is None else "--force-scale"
        raise ValueError(
            f"{missing}: counts need both scales, --force-scale (counts per N) and "
            "--torque-scale (counts per N*m); got only one"
        )
    if args.calibration is None and args.force_scale is None:
        return None
    for option, value in (("--force-unit", args.force_unit), ("--torque-unit", args.torque_unit)):
        if value is not None:
            raise ValueError(
                f"{option}: raw counts get their units from the calibration (or the scales, per "
                f"N and per N*m); drop {option}"
            )
    if args.calibration is not None:
        try:
            return read_calibration(args.calibration)
        except ValueError as error:
            raise ValueError(f"--calibration: {error}") from None
    try:
        return scale_calibration(args.force_scale, args.torque_scale)
    except ValueError as error:
        name = str(error).split(":", 1)[0].replace("_", "-")
        raise ValueError(f"--{name}: {str(error).split(': ', 1)[1]}") from None


def _pose_refusal(args: argparse.Namespace, log: dict[str, Any]) -> ValueError:
    lines = log["unmatched_lines"]
    needed = log["pose_tolerance_needed"]
    works = ""
    if needed is not None:
        # Rounded up to two significant digits: a value a user types, that joins every row.
        digits = 1 - math.floor(math.log10(needed)) if needed > 0 else 3
        value = math.ceil(needed * 10**digits) / 10**digits
        works = f"; --pose-tolerance {value:g} joins every row"
    gap = log["pose_gap_max"]
    return ValueError(
        f"--pose-tolerance: {args.log} line {lines[0]}: no pose row within "
        f"{log['pose_tolerance']:.4g} s ({log['pose_tolerance_source']}) of this wrench row, "
        f"and {len(lines)} rows like it; the pose stream's largest gap is "
        f"{gap if gap is None else f'{gap:.4g} s'}{works} (a gravity model needs the "
        "orientation of every row)"
    )


def run_convert(args: argparse.Namespace) -> int:
    if args.sensor_quat is not None:
        raise ValueError(
            "--sensor-quat: removed (it took x y z w, scalar last); give the same rotation as "
            "--sensor-quat-wxyz W X Y Z, scalar first"
        )
    out = _check_output(args.out, args.log, force=args.force)
    if args.sensor_rotation is not None and args.sensor_quat_wxyz is not None:
        raise ValueError("--sensor-rotation, --sensor-quat-wxyz: give one of them, not both")
    if args.bias_window is not None and args.bias_first is not None:
        raise ValueError("--bias-window, --bias-first: give one of them, not both")
    calibration = _calibration(args)
    rotation = None
    if args.sensor_rotation is not None:
        rotation = np.asarray(args.sensor_rotation).reshape(3, 3)
    elif args.sensor_quat_wxyz is not None:
        from taskwrench._quaternion import to_rotation

        rotation = to_rotation(args.sensor_quat_wxyz, "--sensor-quat-wxyz").as_matrix()
    translation = args.sensor_translation
    meta: dict[str, Any] = {}
    notices: list[str] = []
    if is_bag(args.log):
        for option, value in (
            ("--columns", args.columns),
            ("--rate", args.rate),
            ("--pose-tolerance", args.pose_tolerance),
        ):
            if value is not None:
                raise ValueError(f"{option}: applies to CSV logs, not to the bag {args.log}")
        if args.mass is not None:
            raise ValueError(
                "--mass: a gravity model needs the object orientation per sample, which a "
                "wrench topic does not carry; convert with --gravity kept"
            )
        log = read_wrench_bag(
            args.log, args.topic, frames=args.frames, allow_unsorted=args.allow_unsorted
        )
        log["time_source"] = f"{log['stamp_source']} stamps"
        if args.frames is not None:
            if rotation is not None or any(args.sensor_translation):
                raise ValueError(
                    "--frames: the sensor pose comes from /tf_static; drop --sensor-rotation, "
                    "--sensor-quat-wxyz and --sensor-translation"
                )
            # The named TF frame is the object frame of the cluster; planning expects "object".
            rotation, translation = log["sensor_rotation"], log["sensor_translation"]
        force_unit = args.force_unit or "N"
        torque_unit = args.torque_unit or "N*m"
        no_field = "geometry_msgs has no unit field"
        origin = {
            kind: "option" if given else f"assumed: {unit} ({no_field})"
            for kind, given, unit in (
                ("force", args.force_unit, force_unit),
                ("torque", args.torque_unit, torque_unit),
            )
        }
        assumed = args.force_unit is None and args.torque_unit is None
        meta["extra"] = {
            "ros": {
                "topic": log["topic"],
                "msgtype": log["msgtype"],
                "frame_id": log["frame_id"],
                "messages": log["messages"],
                "stamps": log["stamp_source"],
                "reordered_messages": log["reordered"],
                **({"object_frame": args.frames} if args.frames else {}),
            }
        }
        orientations = None
    else:
        for option, value in (("--topic", args.topic), ("--frames", args.frames)):
            if value is not None:
                raise ValueError(f"{option}: applies to ROS bags, not to the CSV log {args.log}")
        log = read_ft_log(
            args.log,
            args.columns,
            rate=args.rate,
            pose=args.pose,
            pose_tolerance=args.pose_tolerance,
            allow_unsorted=args.allow_unsorted,
            force_unit=args.force_unit,
            torque_unit=args.torque_unit,
            raw=calibration is not None,
        )
        force_unit, torque_unit = log["force_unit"], log["torque_unit"]
        origin = {
            kind: "assumed, no unit in the header" if how == "default" else how
            for kind, how in log["unit_origin"].items()
        }
        assumed = set(log["unit_origin"].values()) == {"default"}
        notices.extend(log["unit_notes"])
        orientations = log["orientations"]
        cmap = log["columns"]
        unused = _unused_pose_roles(log)
        meta["extra"] = {
            "log": {
                "columns": {
                    role: cmap.header[j] for role, j in cmap.index.items() if role not in unused
                },
                "ignored": list(cmap.ignored),
                "skipped_rows": log["skipped"],
                "pose_rows": log["pose_rows"],
                "time": log["time_source"],
                "orientation": log["orientation_convention"],
                "reordered_rows": log["reordered"],
                "pose_tolerance": log["pose_tolerance"],
                "pose_tolerance_source": log["pose_tolerance_source"],
            }
        }
        if args.rate is not None:
            meta["sample_rate"] = args.rate
        if args.mass is not None:
            if orientations is None:
                raise ValueError(
                    f"--mass: a gravity model needs the object orientation per sample; "
                    f"{args.log} has no quaternion or roll-pitch-yaw columns"
                )
            if log["unmatched_lines"]:
                raise _pose_refusal(args, log)
    if calibration is not None:
        force_unit, torque_unit = "N", "N*m"
        origin = {"force": calibration.source, "torque": calibration.source}
    elif assumed:
        suspicion = raw_count_warning(log["wrenches"])
        if suspicion is not None:
            print(f"taskwrench: warning: {args.log}: {suspicion}", file=sys.stderr)
    if log["timestamps"] is None:
        for option, value in (
            ("--bias-window", args.bias_window),
            ("--bias-first", args.bias_first),
        ):
            if value is not None:
                raise ValueError(
                    f"{option}: {args.log} has no time column; give the sample rate with "
                    "--rate HZ, or map a time column with --columns t=COLUMN"
                )
    twc: TaskWrenchCluster = ft_to_twc(
        log["wrenches"],
        timestamps=log["timestamps"],
        force_unit=force_unit,
        torque_unit=torque_unit,
        calibration=calibration,
        sensor_rotation=rotation,
        sensor_translation=translation,
        sensor_sign=args.sensor_sign,
        reference_point=args.reference_point,
        bias_window=None if args.bias_window is None else tuple(args.bias_window),
        bias_first=args.bias_first,
        mass=args.mass,
        com=args.com,
        orientations=orientations if args.mass is not None else None,
        gravity=args.gravity,
        task=args.task,
        object=args.object,
        source=str(args.log),
        **meta,
    )
    twc.save(out)
    for line in _summary_lines(log):
        print(line)
    for notice in notices:
        print(f"taskwrench: notice: {notice}", file=sys.stderr)
    if calibration is not None:
        units = (
            f"raw counts, calibrated by {calibration.source} to {calibration.force_unit}, "
            f"{calibration.torque_unit}"
        )
    else:
        units = (
            f"{force_unit}, {torque_unit} (force: {origin['force']}, torque: {origin['torque']})"
        )
    print(f"units: {units}")
    print(
        f"wrote {out}: {len(twc)} disturbances, gravity {twc.metadata.gravity}, torques about "
        f"{list(twc.metadata.reference_point)} m"
    )
    return 0
