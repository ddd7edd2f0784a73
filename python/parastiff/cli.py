"""The ``parastiff`` command line (also ``python -m parastiff``).

Commands
--------
``parastiff paper --out DIR``
    Reproduces the paper (Figs. 4a–c, 5, 6 and the VJM/MSA comparison of §VII) and writes
    ``fig4a.png fig4b.png fig4c.png fig5.png fig6.png slices_*.png maps.npz map_fx.csv
    map_fy.csv map_fz.csv map_worst.csv summary.md summary.json`` into ``DIR``.
``parastiff map [--model M]``
    One deflection map of any robot with any load, method, solver, region and orientation.
``parastiff stiffness X Y Z [--model M]``
    The 6×6 Cartesian stiffness matrix at one point, as the core computes it, with its
    eigenvalues, compliance, worst case and condition number.
``parastiff show --model M --at X,Y,Z --out robot.png``
    Draws the posed mechanism (optionally its deflection under ``--wrench``).
``parastiff presets``
    Lists the shipped model presets.

Exit codes: 0 success, 2 bad input (one-line message on stderr, no traceback, followed for a
TOML syntax error by the offending line of the file and a caret; also when no point of a map
could be computed), 1 I/O error or out of memory.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import time
from collections.abc import Sequence
from typing import Any, NoReturn, TextIO

import numpy as np

from . import MAX_ELEMENTS_PER_LINK, METHODS, SOLVERS
from .cli_args import (
    check_memory,
    elbow,
    finite,
    floats,
    join_negative_values,
    out_path,
    positive_int,
)
from .maps import (
    BYTES_PER_POINT,
    FLAGS,
    Grid,
)
from .paper import PAPER_FILES, PAPER_SOLVER, run_paper, summary_markdown

__all__ = ["PAPER_FILES", "main", "run_paper"]

# The argument parsers of the paper command's options (kept under their old names).
_floats, _finite, _positive_int, _elbow = floats, finite, positive_int, elbow

#: Robot keyword arguments of ``parastiff.Tripteron`` exposed as options.
ROBOT_PARAMETERS: tuple[str, ...] = (
    "link_lengths",
    "diameter",
    "young_modulus",
    "shear_modulus",
    "actuator_stiffness",
    "elbow",
    "elements_per_link",
    "singularity_tolerance",
)

#: Options whose value may start with "-" (``--force -1000,0,0``): see ``join_negative_values``.
VALUE_OPTIONS: tuple[str, ...] = (
    "--force",
    "--wrench",
    "--worst",
    "--box",
    "--rpy",
    "--at",
    "--x",
    "--y",
    "--z",
    "--link-lengths",
    "--diameter",
    "--young-modulus",
    "--shear-modulus",
    "--actuator-stiffness",
    "--elbow",
    "--singularity-tolerance",
    "--scale",
    "--grid",
    "--elements-per-link",
)

#: A value that is a negative number or a list of numbers starting with one.
NEGATIVE_NUMBER = re.compile(r"^-(\d|\.\d|inf\b|nan\b)[\w.+\-,]*$", re.IGNORECASE)

#: The paper command computes eight maps and their differences: memory per grid point.
PAPER_BYTES_PER_POINT = 8 * BYTES_PER_POINT


# --------------------------------------------------------------------------------------
# argparse plumbing
# --------------------------------------------------------------------------------------
class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line: ``parastiff ...: error: ...``, exit code 2.

    Any negative number (``-1e-3``, ``-.5e-1``, ``-1,0,0``) is a value, never an option:
    argparse's own pattern (``-5``, ``-0.5``) misses exponents, so ``stiffness -1e-3 0.5 0.5``
    would fail. ``_negative_number_matcher`` is argparse's (private, unchanged since Python
    3.2) hook for it; option values are also rewritten by :func:`join_negative_values`.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def _add_robot_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group(
        "robot parameters of the built-in Tripteron (without --model; SI units; defaults: the "
        "paper's robot, same names as the Python keywords)"
    )
    g.add_argument(
        "--link-lengths",
        type=floats(2, "--link-lengths"),
        metavar="L1,L2",
        help="link lengths l1,l2 in m (default 0.75,0.75)",
    )
    g.add_argument("--diameter", type=finite, metavar="M", help="link diameter in m (default 0.15)")
    g.add_argument(
        "--young-modulus", type=finite, metavar="PA", help="Young's modulus E in Pa (default 7e10)"
    )
    g.add_argument(
        "--shear-modulus", type=finite, metavar="PA", help="shear modulus G in Pa (default 2.55e10)"
    )
    g.add_argument(
        "--actuator-stiffness",
        type=finite,
        metavar="N/M",
        help="prismatic actuator stiffness k_a in N/m (default 1e6)",
    )
    g.add_argument(
        "--elbow", type=elbow, metavar="+1|-1", help="elbow branch: +1 (sin q2 > 0, default) or -1"
    )
    g.add_argument(
        "--elements-per-link",
        type=positive_int,
        metavar="N",
        help=(
            f"MSA beam elements per link, 1 to {MAX_ELEMENTS_PER_LINK} (default 1; does not "
            "change the result)"
        ),
    )
    g.add_argument(
        "--singularity-tolerance",
        type=finite,
        metavar="TOL",
        help="a leg is singular when |sin q2| <= TOL (default 1e-6)",
    )


def _add_model_options(p: argparse.ArgumentParser, *, rpy: bool = True) -> None:
    p.add_argument(
        "--model",
        metavar="PATH_OR_PRESET",
        help="a model file (docs/model-format.md) or a preset name (see 'parastiff presets'); "
        "default: the paper's Tripteron with the robot options below",
    )
    if rpy:
        p.add_argument(
            "--rpy",
            type=floats(3, "--rpy"),
            metavar="R,P,Y",
            help="platform orientation, roll,pitch,yaw in rad (URDF convention, models only; "
            "default: the model's [workspace] rpy)",
        )


def _add_method_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--method",
        choices=METHODS,
        default="vjm",
        help="stiffness model: virtual joints (vjm, default) or matrix structural analysis (msa)",
    )
    p.add_argument(
        "--solver",
        choices=SOLVERS,
        default=None,
        help="linear solver of MSA (only with --method msa; default: the library's)",
    )


def _add_grid_options(p: argparse.ArgumentParser, *, default_n: int = 21) -> None:
    g = p.add_argument_group("grid (m; the boundary of the range is included)")
    g.add_argument(
        "--grid",
        type=positive_int,
        default=default_n,
        metavar="N",
        help=f"points per axis over the region (default {default_n}, i.e. {default_n**3} "
        "points); the region is --box, else the model's [workspace], else the 1 m cube of the "
        "built-in Tripteron",
    )
    g.add_argument(
        "--box",
        type=floats(6, "--box"),
        metavar="XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX",
        help="the region in m (overrides the model's [workspace])",
    )
    g.add_argument(
        "--paper-grid",
        action="store_true",
        help="the authors' interior grid 0.1..0.9 m, 9 points per axis (overrides --grid)",
    )
    for ax in "xyz":
        g.add_argument(
            f"--{ax}",
            type=floats(None, f"--{ax}"),
            metavar="LO,HI[,N]",
            help=f"range of {ax} in m, optionally with its number of points (overrides the "
            "region along this axis)",
        )


def _add_paper_parser(sub: Any) -> None:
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
    _add_grid_options(p)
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
        type=_finite,
        default=1000.0,
        metavar="N",
        help="load magnitude in N (default 1000)",
    )
    p.add_argument(
        "--no-figures", action="store_true", help="skip the PNG figures (data and summary only)"
    )
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar or messages")
    _add_robot_options(p)
    p.set_defaults(func=_cmd_paper)


def _build_parser() -> argparse.ArgumentParser:
    from . import cli_commands as cmd

    parser = _Parser(
        prog="parastiff",
        description=(
            "Stiffness analysis of parallel manipulators (VJM and MSA): the paper's Tripteron "
            "built in, any mechanism from a model file or preset (--model). "
            "Units are SI everywhere: m, N, N*m, rad, Pa. Twists [dx,dy,dz,rx,ry,rz] (m, rad) and "
            "wrenches [fx,fy,fz,mx,my,mz] (N, N*m) are in the global frame at the platform point; "
            "'deflection' is the norm of the translation |[dx,dy,dz]| in m."
        ),
        epilog="Start with: parastiff paper --out results",
    )
    try:
        from . import __version__ as version
    except ImportError:  # pragma: no cover - depends on the package build
        version = "unknown"
    parser.add_argument("--version", action="version", version=f"parastiff {version}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    _add_paper_parser(sub)
    cmd.add_map_parser(sub)
    cmd.add_stiffness_parser(sub)
    cmd.add_show_parser(sub)
    cmd.add_presets_parser(sub)
    return parser


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------
def tripteron_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """The built-in Tripteron's keyword arguments given on the command line."""
    kw = {k: getattr(args, k) for k in ROBOT_PARAMETERS if getattr(args, k, None) is not None}
    if "link_lengths" in kw:
        kw["link_lengths"] = tuple(kw["link_lengths"])
    return kw


def _robot(args: argparse.Namespace) -> Any:
    import parastiff as ps

    return ps.Tripteron(**tripteron_kwargs(args))


def robot_parameters(robot: Any) -> dict[str, Any]:
    """The robot's parameters as a JSON-friendly dict (attributes that exist)."""
    out: dict[str, Any] = {}
    for k in ROBOT_PARAMETERS:
        if hasattr(robot, k):
            v = getattr(robot, k)
            if isinstance(v, (tuple, list, np.ndarray)):
                v = [float(a) for a in v]
            elif isinstance(v, (float, np.floating)):
                v = float(v)
            elif isinstance(v, (int, np.integer)):
                v = int(v)
            else:
                v = str(v)
            out[k] = v
    return out


def grid_from_args(
    args: argparse.Namespace,
    region: tuple[Sequence[float], Sequence[float]] = ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)),
    bytes_per_point: int = BYTES_PER_POINT,
) -> Grid:
    """The grid of ``--grid/--box/--x/--y/--z/--paper-grid`` over ``region`` ``(lo, hi)``.

    Refuses (``ValueError``, exit 2) a grid whose estimated memory does not fit, before
    building it.
    """
    if getattr(args, "paper_grid", False):
        return Grid.paper()
    lo, hi = [float(v) for v in region[0]], [float(v) for v in region[1]]
    box = getattr(args, "box", None)
    if box is not None:
        lo, hi = list(box[0::2]), list(box[1::2])
    ns = [args.grid] * 3
    for k, ax in enumerate("xyz"):
        r = getattr(args, ax, None)
        if r is None:
            continue
        if len(r) not in (2, 3):
            raise ValueError(f"--{ax} needs LO,HI or LO,HI,N, got {','.join(f'{v:g}' for v in r)}")
        if len(r) == 3 and (r[2] != int(r[2]) or r[2] < 1):
            raise ValueError(f"--{ax}: the number of points must be an integer >= 1, got {r[2]:g}")
        if r[1] < r[0]:
            raise ValueError(f"--{ax}: LO must be <= HI, got {r[0]:g},{r[1]:g}")
        lo[k], hi[k] = r[0], r[1]
        if len(r) == 3:
            ns[k] = int(r[2])
    for k, ax in enumerate("xyz"):
        if hi[k] < lo[k]:
            raise ValueError(f"--box: {ax}min must be <= {ax}max, got {lo[k]:g},{hi[k]:g}")
        if hi[k] == lo[k]:
            ns[k] = 1  # a flat axis has one point, not N copies of it
    n = ns[0] * ns[1] * ns[2]
    check_memory(
        f"a grid of {ns[0]}x{ns[1]}x{ns[2]} = {n:.4g} points",
        float(n) * bytes_per_point,
        "use a smaller --grid (or --x/--y/--z with fewer points)",
    )
    return Grid.cube(ns, lo, hi)


def _grid(args: argparse.Namespace) -> Grid:
    # The paper's grid: the built-in robot's 1 m cube, eight maps' worth of memory per point.
    return grid_from_args(args, bytes_per_point=PAPER_BYTES_PER_POINT)


class Progress:
    """A minimal progress bar on stderr (only on a terminal, never with ``--quiet``)."""

    def __init__(
        self, total: int, *, enabled: bool = True, stream: TextIO | None = None, width: int = 30
    ):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.total = max(int(total), 1)
        self.done = 0
        self.width = width
        self.label = ""
        self.t0 = time.perf_counter()

    def stage(self, label: str) -> None:
        self.label = label
        self._draw()

    def __call__(self, n: int) -> None:
        self.done += int(n)
        self._draw()

    def _draw(self) -> None:
        if not self.enabled:
            return
        frac = min(self.done / self.total, 1.0)
        fill = round(frac * self.width)
        bar = "#" * fill + "-" * (self.width - fill)
        el = time.perf_counter() - self.t0
        self.stream.write(
            f"\r[{bar}] {frac * 100:5.1f}% {self.done}/{self.total} poses {el:6.1f} s  "
            f"{self.label:<24}"
        )
        self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()


def _chunk(n: int) -> int:
    return max(512, -(-n // 25))


def _say(args: argparse.Namespace, msg: str) -> None:
    if not getattr(args, "quiet", False):
        print(msg, file=sys.stderr)


def _g(v: float | None) -> str:
    return "n/a" if v is None else f"{v:.2e}"


def _cmd_paper(args: argparse.Namespace) -> int:
    robot = _robot(args)
    g = _grid(args)
    if not (args.force > 0):
        raise ValueError(f"--force must be > 0 N, got {args.force:g}")
    t0 = time.perf_counter()
    s = run_paper(
        robot,
        g,
        args.out,
        solver=args.solver,
        force=args.force,
        figures=not args.no_figures,
        quiet=args.quiet,
        paper_grid=args.paper_grid,
        compare_solvers=args.compare_solvers,
    )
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


# --------------------------------------------------------------------------------------
# entry point
# --------------------------------------------------------------------------------------
def main(argv: Sequence[str] | None = None) -> int:
    """Runs the CLI with ``argv`` (default ``sys.argv[1:]``); returns the exit code."""
    parser = _build_parser()
    argv = join_negative_values(sys.argv[1:] if argv is None else list(argv), VALUE_OPTIONS)
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, usage errors (code 2)
        return int(e.code or 0) if not isinstance(e.code, str) else 2
    if getattr(args, "func", None) is None:
        parser.print_help(sys.stderr)
        return 2
    import parastiff as ps

    try:
        return int(args.func(args))
    except (ps.ParastiffError, ValueError, OverflowError) as e:
        # OverflowError: an integer too large for the core (--elements-per-link 1e20); its
        # note names the parameter ("while processing 'elements_per_link'").
        text, snippet = str(e), getattr(e, "snippet", None)
        if snippet and text.endswith("\n" + snippet):
            text = text[: -len(snippet) - 1]  # a TOML syntax error: the line and its carets
        else:
            snippet = None
        msg = " ".join(" ".join([text, *getattr(e, "__notes__", ())]).split())
        print(f"parastiff: error: {msg}", file=sys.stderr)
        if snippet:
            print(snippet, file=sys.stderr)
        return 2
    except MemoryError:
        print("parastiff: error: out of memory (ask for fewer points)", file=sys.stderr)
        return 1
    except BrokenPipeError:  # e.g. `parastiff stiffness ... | head`
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - silence the flush at exit
        return 1
    except OSError as e:
        print(
            f"parastiff: error: {e.strerror or e}: {e.filename or ''}".rstrip(": "), file=sys.stderr
        )
        return 1
    except KeyboardInterrupt:
        print("parastiff: interrupted", file=sys.stderr)
        return 130


__all__ += ["FLAGS", "robot_parameters", "summary_markdown"]
