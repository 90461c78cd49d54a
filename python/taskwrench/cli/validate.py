"""``taskwrench validate``: planned grasps executed in Bullet or MuJoCo under a task's disturbances.

``--simulator both`` runs the same trials in both and reports the agreement (per grasp, per trial,
and every disagreement with its failure phases); ``--protocol directions`` replaces the task's
sequence by the benchmark's six directional forces (:mod:`taskwrench.simulators.protocols`);
``--protocol coverage`` measures each task wrench's breaking scale on a force-limited hand holding
the planned grasp, against the gauge of the planned contacts
(:func:`taskwrench.validation.measure_coverage`): ``--out`` draws predicted against measured Q-k
curves, ``--json`` writes the document.

Reads a plan file written by ``taskwrench plan`` (``PlanResult.save_json``), through the one
plan reader (:func:`taskwrench.planning.load_plan_json`). The plan records its hand's files and
their digests (``hand_files``): the same hand is loaded from them, and a file that changed since
is refused by name. ``--hand FILE --hand-sidecar FILE`` (URDF or MJCF alike) name the hand
instead; plans written before plans recorded their hand's files need them unless the hand is a
bundled one. A plan for another hand (another name or joint count) is refused.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from taskwrench import _core
from taskwrench.assets import asset_path
from taskwrench.io import atomic_write, check_output
from taskwrench.planning.models import BUNDLED_HANDS, bundled_hand, load_recorded_hand
from taskwrench.planning.result import PlanResult, load_plan_json
from taskwrench.twc import load_twc
from taskwrench.validation.coverage import DEFAULT_WRENCHES


def register(sub: argparse._SubParsersAction) -> None:
    # The defaults are the native requests', read here for the help text only.
    trial, execution = _core.TrialRequest(), _core.ExecutionRequest()
    slip_mm, slip_deg = 1000.0 * execution.slip_distance, math.degrees(execution.slip_angle)
    p = sub.add_parser(
        "validate",
        help="execute planned grasps in Bullet or MuJoCo under a task's disturbances (Table 1)",
        description="Seeded trials of every grasp in a plan file: the hand closes on the object, "
        "holds it against gravity, and the task's disturbance sequence is applied; a trial "
        "succeeds when the object slips less than the thresholds relative to the hand.",
    )
    p.add_argument("--grasps", required=True, help="plan JSON (PlanResult.save_json)")
    p.add_argument(
        "--task",
        default=None,
        help="disturbance sequence: a TWC file (CSV + sidecar, NPZ) or a bundled task "
        "name (assets/tasks/NAME.csv); required by --protocol task",
    )
    p.add_argument(
        "--simulator",
        default="bullet",
        help="bullet (default), mujoco, or both (the same trials in each, with their agreement)",
    )
    p.add_argument(
        "--protocol",
        default="task",
        help="task (default: the task's disturbance sequence), directions (a force of "
        "--directions-factor x the weight along +-x, +-y, +-z of the object frame in turn) or "
        "coverage (each of --wrenches task wrenches scaled to its breaking point on a "
        "force-limited hand, against the predicted gauge)",
    )
    p.add_argument(
        "--directions-factor",
        type=float,
        default=None,
        help="force of the directions protocol, in object weights (default 1)",
    )
    p.add_argument(
        "--trials",
        type=int,
        default=trial.trials,
        help=f"trials per grasp (default {trial.trials})",
    )
    p.add_argument(
        "--hand",
        default=None,
        help=f"a bundled hand ({', '.join(BUNDLED_HANDS)}), a URDF or an MJCF .xml file "
        "(default: the hand files the plan records, refused if one changed since)",
    )
    p.add_argument(
        "--hand-sidecar",
        metavar="SIDECAR",
        default=None,
        help="the hand's sidecar (default: the plan's, or <hand stem>.hand.json beside --hand)",
    )
    p.add_argument("--object", default=None, help="object mesh (default: the plan's object)")
    p.add_argument(
        "--density",
        type=float,
        default=_core.DEFAULT_DENSITY,
        help=f"object density, kg/m^3 (default {_core.DEFAULT_DENSITY:g})",
    )
    p.add_argument("--seed", type=int, default=trial.seed, help=f"base seed (default {trial.seed})")
    p.add_argument(
        "--slip-mm",
        type=float,
        default=slip_mm,
        help=f"position threshold, mm (default {slip_mm:g})",
    )
    p.add_argument(
        "--slip-deg",
        type=float,
        default=slip_deg,
        help=f"orientation threshold, degrees (default {slip_deg:g})",
    )
    p.add_argument(
        "--demonstration",
        type=int,
        default=None,
        help="use only this demonstration of the task (a held-out one)",
    )
    p.add_argument(
        "--task-gravity",
        choices=["included", "removed"],
        default=None,
        help="override the task's metadata: does it hold the object's weight?",
    )
    p.add_argument(
        "--shift-to-com",
        action="store_true",
        help="move the TWC's torques from its reference point to the object's COM (as plan)",
    )
    p.add_argument("--top", type=int, default=None, help="validate only the first N grasps")
    p.add_argument("--threads", type=int, default=None, help="worker threads (default: all)")
    p.add_argument(
        "--wrenches",
        type=int,
        default=DEFAULT_WRENCHES,
        help=f"--protocol coverage: task wrenches drawn (default {DEFAULT_WRENCHES})",
    )
    p.add_argument(
        "--out",
        default=None,
        help="write the result JSON here (--protocol coverage: the predicted and measured Q-k "
        "curves as a picture, e.g. plot.png)",
    )
    p.add_argument(
        "--json", default=None, help="--protocol coverage: write the coverage document here"
    )
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def load_hand_for(plan: PlanResult, args: argparse.Namespace) -> _core.HandModel:
    """The hand to validate ``plan`` with: ``--hand`` / ``--hand-sidecar`` when given, else the
    files the plan records (each refused if it is missing or changed since)."""
    return load_recorded_hand(
        plan.hand_files,
        plan.hand,
        model=args.hand,
        sidecar=args.hand_sidecar,
        what=f"plan file {args.grasps}",
    )


def resolve_task(task: str):
    if Path(task).is_file():
        return load_twc(task)
    try:
        return load_twc(asset_path("tasks", f"{task}.csv"))
    except FileNotFoundError:
        raise ValueError(
            f"task: {task!r} is neither a file nor a bundled task (assets/tasks/NAME.csv)"
        ) from None


def check_hand(hand: _core.HandModel, plan: PlanResult, path: str) -> None:
    """Refuse a plan made for another hand: by name, and always by the joint count of its
    grasps."""
    planned, name = plan.hand, hand.name
    if planned and (bundled_hand(planned) or planned) != (bundled_hand(name) or name):
        raise ValueError(f"grasps: {path} was planned for hand {planned!r}, not {name!r}")
    n = len(hand.joint_names)
    for i, g in enumerate(plan.grasps):
        got = len(g.joints)
        if got != n:
            raise ValueError(
                f"grasps: {path}: grasp {i} has {got} joint values, hand "
                f"{hand.name!r} has {n} joints (a plan for another hand?)"
            )


def load_inputs(args: argparse.Namespace):
    """The plan, hand, object and grasps of a validate command (each refused by name)."""
    plan = load_plan_json(args.grasps)
    if not plan.grasps:
        raise ValueError(f"grasps: {args.grasps} holds no grasp")
    hand = load_hand_for(plan, args)
    check_hand(hand, plan, args.grasps)
    mesh_path = args.object or plan.object
    if not mesh_path:
        raise ValueError("object: the plan file names no object mesh; pass --object")
    if not Path(mesh_path).is_file():
        try:
            mesh_path = str(asset_path("objects", Path(mesh_path).name))
        except FileNotFoundError:
            raise ValueError(f"object: no such mesh: {mesh_path}") from None
    mesh = _core.load_mesh(str(mesh_path), "m")
    obj = _core.PlanningObject(mesh, _core.load_thumb_regions(mesh), args.density)
    grasps = plan.grasps[: args.top] if args.top else plan.grasps
    return plan, hand, obj, grasps


def run_coverage(args: argparse.Namespace) -> int:
    """``--protocol coverage``: :func:`taskwrench.validation.measure_coverage` on the plan."""
    from taskwrench.simulators import check_simulator
    from taskwrench.validation import measure_coverage

    simulator = check_simulator(args.simulator)
    if args.task is None:
        raise ValueError(
            "task: --protocol coverage needs --task (a TWC file or a bundled task name)"
        )
    if args.demonstration is not None or args.directions_factor is not None:
        raise ValueError(
            "--demonstration, --directions-factor: --protocol coverage draws --wrenches from "
            "the whole task and takes neither"
        )
    inputs = [a for a in (args.grasps, args.task) if a]
    for path, what in ((args.out, "--out"), (args.json, "--json")):
        if path:
            Path(path).parent.mkdir(parents=True, exist_ok=True)
            check_output(path, force=args.force, inputs=inputs, what=what)
    _, hand, obj, grasps = load_inputs(args)
    result = measure_coverage(
        hand,
        obj,
        grasps,
        resolve_task(args.task),
        wrenches=args.wrenches,
        seed=args.seed,
        simulator=simulator,
        task_gravity=args.task_gravity,
        shift_to_com=args.shift_to_com,
        progress=not args.no_progress,
        slip_distance=args.slip_mm / 1000.0,
        slip_angle=math.radians(args.slip_deg),
    )
    print(f"simulator: {simulator}, protocol: coverage, {result.parameters['wrenches']} wrenches")
    print(result.table())
    if args.out:
        print(f"wrote {result.plot(args.out)}")
    if args.json:
        print(f"wrote {result.save_json(args.json)}")
    return 0


def run(args: argparse.Namespace) -> int:
    from taskwrench.simulators import check_protocol, check_simulator
    from taskwrench.validation import validate

    if args.protocol == "coverage":
        return run_coverage(args)
    if args.json is not None:
        raise ValueError("--json: only --protocol coverage writes a coverage document")
    simulator = check_simulator(args.simulator, allow_both=True)
    protocol = check_protocol(args.protocol)
    if args.out:
        # Refused before any trial runs: never an input, and an existing file only with --force.
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        inputs = [a for a in (args.grasps, args.task) if a]
        check_output(args.out, force=args.force, inputs=inputs, what="--out")
    if protocol == "task" and args.task is None:
        raise ValueError("task: --protocol task needs --task (a TWC file or a bundled task name)")
    plan, hand, obj, grasps = load_inputs(args)
    task = resolve_task(args.task) if args.task is not None else None
    extra = {}
    if args.directions_factor is not None:
        extra["directions_factor"] = args.directions_factor
    runs = {}
    for sim in ("bullet", "mujoco") if simulator == "both" else (simulator,):
        runs[sim] = validate(
            hand,
            obj,
            grasps,
            task,
            trials=args.trials,
            seed=args.seed,
            slip_mm=args.slip_mm,
            slip_deg=args.slip_deg,
            threads=args.threads,
            progress=not args.no_progress,
            task_gravity=args.task_gravity,
            demonstration=args.demonstration,
            shift_to_com=args.shift_to_com,
            simulator=sim,
            protocol=protocol,
            **extra,
        )
    if simulator == "both":
        from taskwrench.simulators.agreement import compare, table

        doc = compare(runs)
        print(table(doc))
        if args.out:
            out = atomic_write(args.out, json.dumps(doc, indent=1, allow_nan=False) + "\n")
            print(f"wrote {out}")
        return 0
    result = runs[simulator]
    print(f"simulator: {simulator}, protocol: {protocol}")
    print(result.table())
    if args.out:
        print(f"wrote {result.save_json(args.out)}")
    return 0
