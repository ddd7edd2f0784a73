"""``parastiff stiffness``: the 6×6 Cartesian stiffness matrix at one point, as the core
computes it, with its eigenvalues, compliance, worst case and condition number."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ..model_source import Robot
from ..strict_json import dumps
from .args import finite, positive_finite
from .options import add_method_options, add_model_options, add_robot_options
from .records import robot_title
from .robot_args import load_robot, method_kwargs, orientation

__all__ = ["add_stiffness_parser", "cmd_stiffness"]


def add_stiffness_parser(sub: Any) -> None:
    """``parastiff stiffness``."""
    p = sub.add_parser(
        "stiffness",
        help="print the 6x6 Cartesian stiffness matrix at a point",
        description=(
            "Prints, as the core computes them, the Cartesian stiffness matrix K (w = K t; "
            "rows/columns [x,y,z,rx,ry,rz]; N/m, N/rad, N*m/m, N*m/rad), its eigenvalues, its "
            "condition number, the compliance C = K^-1 (t = C w; m/N, m/(N*m), rad/N, "
            "rad/(N*m)), its translational block C_tt (m/N) and the worst-case deflection "
            "and force direction under a force of --force N in any direction; --json prints "
            "the same."
        ),
    )
    for ax in "xyz":
        p.add_argument(ax, type=finite, metavar=ax.upper(), help=f"platform {ax} coordinate in m")
    add_model_options(p)
    add_method_options(p)
    p.add_argument(
        "--force",
        type=positive_finite("force in N"),
        default=1000.0,
        metavar="N",
        help="force magnitude > 0 for the worst-case deflection line (default 1000)",
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    add_robot_options(p)
    p.set_defaults(func=cmd_stiffness)


def _stiffness_report(
    robot: Robot, p: np.ndarray, kw: dict[str, Any], force: float
) -> dict[str, Any]:
    """K, its eigenvalues and condition number, C = K⁻¹, C_tt and the worst case under
    ``force`` N at the point ``p`` (3,), m; all from the core."""
    k = np.asarray(robot.stiffness(p, **kw), dtype=float).reshape(6, 6)
    eig = np.asarray(robot.eigenvalues(p, **kw), dtype=float).reshape(6)
    c = np.asarray(robot.compliance(p, **kw), dtype=float).reshape(6, 6)
    worst, direction = robot.worst_case(p, force, **kw)[:2]
    return {
        "stiffness": k,
        "eigenvalues": eig,
        "condition_number": float(np.asarray(robot.condition_number(p, **kw)).reshape(())),
        "compliance": c,
        "translational_compliance": c[:3, :3],
        "worst_case_deflection_m": float(np.asarray(worst).reshape(())),
        "worst_case_direction": np.asarray(direction, dtype=float).reshape(3),
    }


def cmd_stiffness(args: argparse.Namespace) -> int:
    """Runs ``parastiff stiffness``."""
    robot, record = load_robot(args)
    orient = orientation(args, record)
    kw = method_kwargs(args)
    if orient is not None:
        kw["orientation"] = orient
    p = np.array([args.x, args.y, args.z], dtype=float)
    r = _stiffness_report(robot, p, kw, args.force)
    head = {"point": p, "model": record, "method": args.method, "solver": args.solver}
    if orient is not None:
        head["rpy_rad"] = list(args.rpy)
    if args.json:
        print(dumps({**head, **r, "force_N": args.force}, indent=2))
        return 0
    with np.printoptions(precision=6, linewidth=150, suppress=False):
        print(f"model: {robot_title(record)}")
        print(
            f"Cartesian stiffness K at ({p[0]:g}, {p[1]:g}, {p[2]:g}) m, method {args.method}"
            + (f" ({args.solver})" if args.solver else "")
            + "; w = K t, order [x, y, z, rx, ry, rz] (N/m, N/rad; N*m/m, N*m/rad):"
        )
        print(r["stiffness"])
        print("eigenvalues:", r["eigenvalues"])
        print(f"condition number: {r['condition_number']:.6g}")
        print(
            "compliance C = K^-1; t = C w, order [x, y, z, rx, ry, rz] (m/N, m/(N*m); rad/N, "
            "rad/(N*m)):"
        )
        print(r["compliance"])
        print("translational compliance C_tt (m/N):")
        print(r["translational_compliance"])
    w = r["worst_case_deflection_m"]
    print(f"worst-case deflection under {args.force:g} N: {w:.6e} m ({w * 1e3:.6g} mm)")
    d = ", ".join(f"{v:.6g}" for v in r["worst_case_direction"])
    print(f"worst-case force direction: [{d}]")
    return 0
