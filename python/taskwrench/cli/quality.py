"""``taskwrench quality``: the metrics of one grasp against one task."""

from __future__ import annotations

import argparse
import json

import numpy as np

from taskwrench._core import Disturbances, GraspWrenchSpace, PlanRequest, select_k
from taskwrench.cli._options import add_point_option
from taskwrench.coverage import format_report, grasp_report
from taskwrench.io import load_contacts, read_wrench_csv


def add_gws_options(parser: argparse.ArgumentParser) -> None:
    """Options of a grasp wrench space, shared by the subcommands that build one (defaults: the
    native planner's, ``_core.PlanRequest()``)."""
    edges = PlanRequest().cone_edges
    add_point_option(
        parser, "--center", "torque reference point, m (default 0 0 0)", (0.0, 0.0, 0.0)
    )
    parser.add_argument(
        "--torque-scale",
        type=float,
        default=None,
        help="rho, m (default: largest center-to-contact distance)",
    )
    parser.add_argument(
        "--cone-edges", type=int, default=edges, help=f"friction cone edges (default {edges})"
    )
    parser.add_argument("--norm", default="L1", choices=["L1", "Linf"], help="UGWS norm")


def register(sub: argparse._SubParsersAction) -> None:
    f_max = PlanRequest().f_max
    p = sub.add_parser(
        "quality",
        help="metrics of one grasp against a task's disturbances",
        description="Print epsilon, force closure, Q(k), k_m and the Q-k curve.",
    )
    p.add_argument(
        "--contacts",
        required=True,
        help="contact set: JSON (points, normals, friction) or CSV (px..nz[,mu])",
    )
    p.add_argument(
        "--disturbances",
        required=True,
        help="CSV with header fx,fy,fz,tx,ty,tz (N, N*m) and optional weight",
    )
    group = p.add_mutually_exclusive_group()
    group.add_argument("--k", type=float, help="contact-force scale k, N")
    group.add_argument(
        "--f-max",
        type=float,
        default=f_max,
        help=f"hand force limit for k0 = min(max|f|, f_max) (eq. 10; default {f_max:g} N)",
    )
    add_gws_options(p)
    p.add_argument("--curve-points", type=int, default=10, help="points on the Q-k curve")
    p.add_argument("--json", action="store_true", help="emit the metrics as JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    contacts = load_contacts(args.contacts)
    columns = read_wrench_csv(args.disturbances, what="disturbance file")
    wrenches = np.column_stack([columns[c] for c in ("fx", "fy", "fz", "tx", "ty", "tz")])
    disturbances = Disturbances(wrenches, columns.get("weight"))
    gws = GraspWrenchSpace(
        contacts,
        center=args.center,
        torque_scale=args.torque_scale,
        cone_edges=args.cone_edges,
        norm=args.norm,
    )
    k = args.k if args.k is not None else select_k(disturbances, args.f_max)
    report = grasp_report(gws, disturbances, k, curve_points=args.curve_points)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(format_report(report, title=f"grasp {args.contacts}"))
    return 0
