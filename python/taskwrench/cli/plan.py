"""``taskwrench plan``: the best grasps of a hand on an object for a task (paper section 2.6)."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

# Imported from the modules, not the package, so the CLI also works from an editable install
# whose file map predates taskwrench/planning/__init__.py.
from taskwrench import _core
from taskwrench.io import check_output_dir
from taskwrench.planning.models import (
    BUNDLED_HANDS,
    DEFAULT_PRESHAPES,
    default_preshapes,
    load_hand,
    load_object,
)
from taskwrench.planning.plotting import grasp_html, plot_grasp, plot_q_k
from taskwrench.planning.request import OBJECTIVES, PlanRequest
from taskwrench.planning.result import PlanResult
from taskwrench.planning.search import plan
from taskwrench.planning.task_frame import frame_report, parse_rotation, rotate_task
from taskwrench.twc import load_twc


def register(sub: argparse._SubParsersAction) -> None:
    # The defaults are the native request's, read here for the help text only.
    default = _core.PlanRequest()
    p = sub.add_parser(
        "plan",
        help="plan the grasps that best cover a task",
        description="Exhaustive thumb-constrained grasp search (Lin & Sun 2015, sec. 2.6). "
        "Writes plan.json, a PNG per top grasp, q_k.png and grasp_1.html to --out, and prints "
        "the top grasps.",
    )
    p.add_argument("--object", required=True, help="object mesh (PLY, OBJ, STL, DAE, glTF)")
    p.add_argument("--regions", help="thumb-region sidecar (default: <mesh stem>.regions.json)")
    p.add_argument("--units", default="m", choices=["m", "cm", "mm"], help="mesh length unit")
    p.add_argument(
        "--density",
        type=float,
        default=_core.DEFAULT_DENSITY,
        help=f"kg/m^3 (default {_core.DEFAULT_DENSITY:g})",
    )
    p.add_argument(
        "--hand",
        required=True,
        help=f"a bundled hand ({', '.join(BUNDLED_HANDS)}), a URDF or an MJCF .xml file",
    )
    p.add_argument(
        "--hand-sidecar",
        metavar="SIDECAR",
        help="the hand's sidecar (default: <hand stem>.hand.json beside it; draft one with "
        "'taskwrench hand init')",
    )
    p.add_argument(
        "--preshapes",
        type=int,
        default=DEFAULT_PRESHAPES,
        metavar="N",
        help="largest preshape grid used whole; above it, a seeded low-discrepancy sample of N "
        f"preshapes (default {DEFAULT_PRESHAPES})",
    )
    p.add_argument("--task", required=True, help="task wrench cluster (.csv or .npz)")
    p.add_argument(
        "--shift-to-com",
        action="store_true",
        help="move the TWC's torques from its reference point to the object's COM",
    )
    p.add_argument(
        "--task-rotation",
        metavar="R",
        help="the task was recorded on another instance of the object: its axes in this "
        "object's frame, as a quaternion 'w,x,y,z' or a rotation vector 'x,y,z' (rad); the "
        "task turns about its reference point (before --shift-to-com)",
    )
    p.add_argument(
        "--objective",
        default=default.objective,
        choices=list(OBJECTIVES),
        help=f"what to rank by (default {default.objective}); robust_q, robust_q_p10, "
        "robust_fc and robust_epsilon need --robust N",
    )
    p.add_argument(
        "--robust",
        type=int,
        default=default.robust_samples,
        metavar="N",
        help="robust ranking: re-close each kept grasp on N seeded perturbations of the object "
        "pose and report its mean and 10th-percentile Q, its share in force closure and its mean "
        "epsilon (rank by them with --objective robust_q, robust_q_p10, robust_fc or "
        "robust_epsilon; default "
        f"{default.robust_samples}: off)",
    )
    p.add_argument(
        "--robust-position-mm",
        type=float,
        metavar="MM",
        help=f"largest object translation of a perturbation, mm (default "
        f"{1000 * default.robust_position:g})",
    )
    p.add_argument(
        "--robust-angle-deg",
        type=float,
        metavar="DEG",
        help=f"largest object rotation of a perturbation about its COM, degrees (default "
        f"{np.degrees(default.robust_angle):g})",
    )
    group = p.add_mutually_exclusive_group()
    group.add_argument("--k", type=float, help="contact-force scale k, N (default: k0, eq. 10)")
    group.add_argument(
        "--f-max",
        type=float,
        help=f"hand force limit for k0 = min(max|f|, f_max) (default {default.f_max:g} N)",
    )
    p.add_argument(
        "--grasp-type",
        help="a grasp type of the hand's sidecar (the bundled hands: power, precision)",
    )
    p.add_argument(
        "--spacing",
        type=float,
        help=f"thumb-site spacing, m (default {default.site_spacing:g})",
    )
    p.add_argument(
        "--pitches",
        type=float,
        nargs="+",
        metavar="DEG",
        help="hand pitches about the thumb contact, degrees (default -30 -15 0 15 30)",
    )
    p.add_argument(
        "--max-candidates",
        type=int,
        default=default.max_candidates,
        help="seeded random subset of this many candidates (0: all)",
    )
    p.add_argument("--seed", type=int, default=default.seed)
    p.add_argument("--threads", type=int, help="worker threads (default: all cores)")
    p.add_argument(
        "--top",
        type=int,
        default=default.top,
        help=f"grasps kept and drawn (default {default.top}; 0 keeps every valid grasp)",
    )
    p.add_argument("--out", required=True, help="output folder (new or empty, unless --force)")
    p.add_argument(
        "--force", action="store_true", help="write into a folder that already holds files"
    )
    p.add_argument("--no-html", action="store_true", help="skip the interactive HTML view")
    p.set_defaults(run=run)


def write_outputs(
    result: PlanResult, hand, obj, out: Path, html: bool = True, stem: str = ""
) -> list[Path]:
    """The JSON, a PNG per grasp, the Q-k PNG and (if plotly is there) the best grasp's HTML."""
    out.mkdir(parents=True, exist_ok=True)
    written = [result.save_json(out / f"{stem}plan.json")]
    for g in result.grasps:
        written.append(plot_grasp(g, hand, obj, out / f"{stem}grasp_{g.position}.png"))
    if result.grasps:
        written.append(plot_q_k(result, out / f"{stem}q_k.png"))
        if html:
            try:
                written.append(grasp_html(result.best, hand, obj, out / f"{stem}grasp_1.html"))
            except ImportError as error:
                print(f"(no HTML view: {error})")
    return written


def run(args: argparse.Namespace) -> int:
    # Refused before anything is loaded or searched: a wrong --out must not cost a search.
    inputs = [a for a in (args.object, args.regions, args.hand, args.hand_sidecar, args.task) if a]
    check_output_dir(args.out, force=args.force, inputs=inputs)
    obj = load_object(args.object, regions=args.regions, unit=args.units, density=args.density)
    hand = load_hand(args.hand, sidecar=args.hand_sidecar)
    if args.preshapes < 1:
        raise ValueError(f"--preshapes: expected an integer >= 1, got {args.preshapes}")
    task = load_twc(args.task)
    rotation = None
    if args.task_rotation is not None:
        rotation = parse_rotation(args.task_rotation, "--task-rotation")
        task = rotate_task(task, rotation)
        print(f"task re-expressed in the object's frame (--task-rotation {args.task_rotation})")
    for line in frame_report(task, obj):
        print(line)
    if args.shift_to_com:
        task = task.shifted(obj.center)
    if args.robust < 0:
        raise ValueError(f"--robust: expected an integer >= 0 (0: off), got {args.robust}")
    for flag, value in (
        ("--robust-position-mm", args.robust_position_mm),
        ("--robust-angle-deg", args.robust_angle_deg),
    ):
        if value is not None and not args.robust:
            raise ValueError(f"{flag}: expected with --robust N (N > 0), got --robust 0")
    given = {
        "robust_position": None
        if args.robust_position_mm is None
        else args.robust_position_mm / 1000.0,
        "robust_angle": None
        if args.robust_angle_deg is None
        else float(np.deg2rad(args.robust_angle_deg)),
        "f_max": args.f_max,
        "site_spacing": args.spacing,
        "pitches": None if not args.pitches else tuple(np.deg2rad(args.pitches)),
    }
    request = PlanRequest(
        objective=args.objective,
        robust_samples=args.robust,
        k=args.k,
        grasp_type=args.grasp_type,
        max_candidates=args.max_candidates,
        seed=args.seed,
        threads=args.threads,
        top=args.top,
        preshapes=default_preshapes(hand, n_preshapes=args.preshapes, seed=args.seed),
        **{name: value for name, value in given.items() if value is not None},
    )
    result = plan(hand, obj, task, request)
    if rotation is not None:  # the plan says how its task was re-expressed
        result = dataclasses.replace(result, task_rotation=rotation)
    print(
        f"{hand.name} on {Path(obj.mesh.source).name}, task {Path(args.task).name} "
        f"({result.n_disturbances} disturbances), objective {result.objective}, "
        f"k = {result.k:.3g} N, rho = {1000 * result.rho:.1f} mm, seed {result.seed}"
    )
    print(
        f"{result.candidates} candidates, {result.valid} valid, rejected {result.rejected}, "
        f"{result.wall_seconds:.1f} s on {result.threads} threads"
    )
    if request.robust_samples:
        print(
            f"robust ranking: {result.robust_grasps} grasps re-closed on "
            f"{request.robust_samples} perturbations (up to "
            f"{1000 * request.robust_position:g} mm, {np.degrees(request.robust_angle):g} deg), "
            f"{result.robust_seconds:.1f} s over threads"
        )
    if not result.grasps:
        print("no valid grasp: try a finer --spacing, more pitches or another --grasp-type")
        return 1
    print(result.table())
    written = write_outputs(result, hand, obj, Path(args.out), html=not args.no_html)
    print(f"wrote {len(written)} files to {args.out}")
    return 0
