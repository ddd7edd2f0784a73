"""``parastiff paper``: the paper's reproduction (:func:`parastiff.paper.run_paper`) into
``--out``, with a progress bar and a one-line report."""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

from .._parastiff import SOLVERS, Tripteron
from ..grids import Grid
from ..maps import BYTES_PER_POINT
from ..paper import PAPER_FILES, PAPER_SOLVER, TIMED_MAPS, run_paper
from ..tripteron import TRIPTERON_REGION
from .args import finite, out_path
from .options import add_grid_options, add_robot_options
from .progress import Progress
from .robot_args import grid_from_args, tripteron_kwargs

__all__ = ["add_paper_parser", "cmd_paper"]

#: The paper command computes eight maps and their differences: memory per grid point.
PAPER_BYTES_PER_POINT = TIMED_MAPS * BYTES_PER_POINT


def add_paper_parser(sub: Any) -> None:
    """``parastiff paper``."""
    p = sub.add_parser(
        "paper",
        help="reproduce the paper's deflection maps (Figs. 4-6), timings and claims",
        description=(
            "Reproduces the paper: deflection maps over the 1 m cube under 1000 N along +X, +Y, +Z "
            "(Figs. 4a-c) and the worst case over all force directions of 1000 N (Fig. 5), "
            "each with VJM "
            "and with MSA, and the VJM-MSA difference (Fig. 6). Writes "
            + ", ".join(PAPER_FILES)
            + ". "
            "CSV columns: x_m,y_m,z_m,dx_m,dy_m,dz_m,rx_rad,ry_rad,rz_rad,deflection_m,flag "
            "(flag ok|singular|unreachable); figures show deflection in mm, fig6.png the "
            "relative VJM-MSA difference (dimensionless). Singular/unreachable points are "
            "flagged and left out of colour scales."
        ),
    )
    p.add_argument(
        "--out",
        required=True,
        type=out_path,
        metavar="DIR",
        help="output directory (created if missing)",
    )
    add_grid_options(p)
    p.add_argument(
        "--solver",
        choices=SOLVERS,
        default=PAPER_SOLVER,
        help="linear solver of MSA (default: %(default)s, the sparse LU of each leg's "
        "aggregated system as the paper formulates it; dense is the same 102x102 system by "
        "dense LU; chain is the same algebra as VJM, so its difference from VJM says little)",
    )
    p.add_argument(
        "--compare-solvers",
        action="store_true",
        help="also time the 1000 N +X map with every MSA solver (summary: msa_solver_time_s)",
    )
    p.add_argument(
        "--force",
        type=finite,
        default=1000.0,
        metavar="N",
        help="load magnitude in N (default 1000)",
    )
    p.add_argument(
        "--no-figures", action="store_true", help="skip the PNG figures (data and summary only)"
    )
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar or messages")
    add_robot_options(p)
    p.set_defaults(func=cmd_paper)


def _g(v: float | None) -> str:
    return "n/a" if v is None else f"{v:.2e}"


def _grid(args: argparse.Namespace) -> Grid:
    # The paper's grid: the built-in robot's 1 m cube, eight maps' worth of memory per point.
    return grid_from_args(args, TRIPTERON_REGION, PAPER_BYTES_PER_POINT)


def cmd_paper(args: argparse.Namespace) -> int:
    """Runs ``parastiff paper``."""
    robot = Tripteron(**tripteron_kwargs(args))
    g = _grid(args)
    if not (args.force > 0):
        raise ValueError(f"--force must be > 0 N, got {args.force:g}")
    t0 = time.perf_counter()
    prog = Progress(TIMED_MAPS * g.size, enabled=not args.quiet)
    try:
        s = run_paper(
            robot,
            g,
            args.out,
            solver=args.solver,
            force=args.force,
            figures=not args.no_figures,
            paper_grid=args.paper_grid,
            compare_solvers=args.compare_solvers,
            progress=prog.report,
        )
    finally:
        prog.close()
    if not args.quiet:
        t = s["time_s"]
        print(
            f"{s['grid_points']} points ({s['point_flags']['ok']} regular): VJM {t['vjm']:.3f} "
            f"s, MSA {t['msa']:.3f} s "
            f"(MSA takes {s['msa_time_relative_to_vjm']:.2g}x the time of VJM); VJM-MSA: K "
            f"{_g(s['max_vjm_msa_stiffness_relative_difference'])} relative (threshold "
            f"{s['agreement_threshold']:g}), deflection {_g(s['max_vjm_msa_difference_m'])} m; "
            f"total {time.perf_counter() - t0:.1f} s. Wrote {len(s['files'])} files to {args.out}",
            file=sys.stderr,
        )
    return 0
