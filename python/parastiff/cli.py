"""The ``parastiff`` command line (also ``python -m parastiff``).

Commands
--------
``parastiff paper --out DIR``
    Reproduces the paper (Figs. 4a–c, 5, 6 and the VJM/MSA comparison of §VII) and writes
    ``fig4a.png fig4b.png fig4c.png fig5.png fig6.png slices_*.png maps.npz map_fx.csv
    map_fy.csv map_fz.csv map_worst.csv summary.md summary.json`` into ``DIR``.
``parastiff map``
    One deflection map with any load, method, solver, grid and robot parameters.
``parastiff stiffness X Y Z``
    The 6×6 Cartesian stiffness matrix at one point, its eigenvalues and condition number.

Exit codes: 0 success, 2 bad input (one-line message on stderr, no traceback), 1 I/O error.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn, TextIO

import numpy as np

from ._paper_summary import _fmt_point, _jsonable, _mm
from .maps import (
    FLAGS,
    SOLVERS,
    DeflectionMap,
    Grid,
    deflection_map,
    leg_distances,
    worst_case_map,
)
from .paper import PAPER_FILES, run_paper, summary_markdown

__all__ = ["PAPER_FILES", "main", "run_paper"]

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


# --------------------------------------------------------------------------------------
# argparse plumbing
# --------------------------------------------------------------------------------------
class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line: ``parastiff ...: error: ...``, exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def _floats(n: int | None, what: str):
    def parse(text: str) -> list[float]:
        try:
            vals = [float(t) for t in text.replace(" ", "").split(",") if t != ""]
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{what}: expected comma-separated numbers, got {text!r}"
            ) from None
        if n is not None and len(vals) != n:
            raise argparse.ArgumentTypeError(
                f"{what}: expected {n} comma-separated numbers, got {text!r}"
            )
        if not all(math.isfinite(v) for v in vals):
            raise argparse.ArgumentTypeError(f"{what}: values must be finite, got {text!r}")
        return vals

    return parse


def _finite(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return v


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {v}")
    return v


def _elbow(text: str) -> int:
    if text.strip() in ("+1", "1", "+"):
        return 1
    if text.strip() in ("-1", "-"):
        return -1
    raise argparse.ArgumentTypeError(f"elbow must be +1 or -1, got {text!r}")


def _add_robot_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group(
        "robot parameters (SI units; defaults: the paper's robot, same names as the Python "
        "keywords)"
    )
    g.add_argument(
        "--link-lengths",
        type=_floats(2, "--link-lengths"),
        metavar="L1,L2",
        help="link lengths l1,l2 in m (default 0.75,0.75)",
    )
    g.add_argument(
        "--diameter", type=_finite, metavar="M", help="link diameter in m (default 0.15)"
    )
    g.add_argument(
        "--young-modulus", type=_finite, metavar="PA", help="Young's modulus E in Pa (default 7e10)"
    )
    g.add_argument(
        "--shear-modulus",
        type=_finite,
        metavar="PA",
        help="shear modulus G in Pa (default 2.55e10)",
    )
    g.add_argument(
        "--actuator-stiffness",
        type=_finite,
        metavar="N/M",
        help="prismatic actuator stiffness k_a in N/m (default 1e6)",
    )
    g.add_argument(
        "--elbow", type=_elbow, metavar="+1|-1", help="elbow branch: +1 (sin q2 > 0, default) or -1"
    )
    g.add_argument(
        "--elements-per-link",
        type=_positive_int,
        metavar="N",
        help="MSA beam elements per link (default 1; does not change the result)",
    )
    g.add_argument(
        "--singularity-tolerance",
        type=_finite,
        metavar="TOL",
        help="a leg is singular when |sin q2| <= TOL (default 1e-6)",
    )


def _add_method_options(p: argparse.ArgumentParser, *, method: bool = True) -> None:
    if method:
        p.add_argument(
            "--method",
            choices=("vjm", "msa"),
            default="vjm",
            help="stiffness model: virtual joints (vjm, default) or matrix structural analysis "
            "(msa)",
        )
    p.add_argument(
        "--solver",
        choices=SOLVERS,
        default=None,
        help="linear solver of MSA (default: the library's)",
    )


def _add_grid_options(p: argparse.ArgumentParser, *, default_n: int = 21) -> None:
    g = p.add_argument_group("grid (m; the boundary of the range is included)")
    g.add_argument(
        "--grid",
        type=_positive_int,
        default=default_n,
        metavar="N",
        help=f"points per axis over the 1 m cube [0,1]^3 (default {default_n}, i.e. "
        f"{default_n**3} points)",
    )
    g.add_argument(
        "--paper-grid",
        action="store_true",
        help="the authors' interior grid 0.1..0.9 m, 9 points per axis (overrides --grid)",
    )
    for ax in "xyz":
        g.add_argument(
            f"--{ax}",
            type=_floats(None, f"--{ax}"),
            metavar="LO,HI[,N]",
            help=f"range of {ax} in m, optionally with its number of points (default 0,1,N of "
            "--grid)",
        )


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="parastiff",
        description=(
            "Stiffness analysis of the Tripteron parallel manipulator (VJM and MSA). "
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
            "CSV columns: x,y,z,dx,dy,dz,deflection (m) and flag (ok|singular|unreachable); "
            "figures "
            "show deflection in mm. Singular/unreachable points are flagged and left out of "
            "colour scales."
        ),
    )
    p.add_argument(
        "--out",
        required=True,
        type=Path,
        metavar="DIR",
        help="output directory (created if missing)",
    )
    _add_grid_options(p)
    p.add_argument(
        "--solver",
        choices=SOLVERS,
        default=None,
        help="linear solver of MSA (default: chain, the structure-exploiting one, when the "
        "library has it; dense is the paper's 102x102 system)",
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

    p = sub.add_parser(
        "map",
        help="one deflection map with any load, method, grid and robot",
        description=(
            "Computes one deflection map and prints its min/max. With --out DIR also writes "
            "map.csv (x,y,z,dx,dy,dz,deflection in m, flag), map.npz, map.png (3-D scatter, "
            "mm) and "
            "slices.png. The load is --wrench, --force or (default) --worst 1000."
        ),
    )
    load = p.add_mutually_exclusive_group()
    load.add_argument(
        "--wrench",
        type=_floats(6, "--wrench"),
        metavar="FX,FY,FZ,MX,MY,MZ",
        help="wrench at the platform point: forces in N, moments in N*m, global frame",
    )
    load.add_argument(
        "--force",
        type=_floats(3, "--force"),
        metavar="FX,FY,FZ",
        help="pure force at the platform point in N, global frame",
    )
    load.add_argument(
        "--worst",
        type=_finite,
        metavar="F",
        help="worst case over all force directions of magnitude F in N (default 1000)",
    )
    _add_method_options(p)
    _add_grid_options(p)
    p.add_argument("--out", type=Path, metavar="DIR", help="output directory for map.csv/.npz/.png")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    _add_robot_options(p)
    p.set_defaults(func=_cmd_map)

    p = sub.add_parser(
        "stiffness",
        help="print the 6x6 Cartesian stiffness matrix at a point",
        description=(
            "Prints the Cartesian stiffness matrix K (w = K t; rows/columns [x,y,z,rx,ry,rz]; "
            "N/m, N/rad, N*m/m, N*m/rad), its eigenvalues, its condition number and the "
            "translational compliance."
        ),
    )
    for ax in "xyz":
        p.add_argument(ax, type=_finite, metavar=ax.upper(), help=f"platform {ax} coordinate in m")
    _add_method_options(p)
    p.add_argument(
        "--force",
        type=_finite,
        default=1000.0,
        metavar="N",
        help="force magnitude for the worst-case deflection line (default 1000)",
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    _add_robot_options(p)
    p.set_defaults(func=_cmd_stiffness)
    return parser


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------
def _robot(args: argparse.Namespace) -> Any:
    import parastiff as ps

    kw = {k: getattr(args, k) for k in ROBOT_PARAMETERS if getattr(args, k, None) is not None}
    if "link_lengths" in kw:
        kw["link_lengths"] = tuple(kw["link_lengths"])
    return ps.Tripteron(**kw)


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


def _grid(args: argparse.Namespace) -> Grid:
    if getattr(args, "paper_grid", False):
        return Grid.paper()
    n = args.grid
    axes = []
    for ax in "xyz":
        r = getattr(args, ax, None)
        if r is None:
            axes.append(np.linspace(0.0, 1.0, n) if n > 1 else np.array([0.0]))
            continue
        if len(r) not in (2, 3):
            raise ValueError(f"--{ax} needs LO,HI or LO,HI,N, got {','.join(f'{v:g}' for v in r)}")
        lo, hi = r[0], r[1]
        k = n if len(r) == 2 else r[2]
        if k != int(k) or k < 1:
            raise ValueError(f"--{ax}: the number of points must be an integer >= 1, got {k:g}")
        if hi < lo:
            raise ValueError(f"--{ax}: LO must be <= HI, got {lo:g},{hi:g}")
        k = int(k)
        axes.append(np.linspace(lo, hi, k) if k > 1 else np.array([lo]))
    return Grid(*axes)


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
            f"(MSA takes {s['msa_time_relative_to_vjm']:.2g}x the time of VJM), max VJM-MSA "
            "difference "
            f"{s['max_vjm_msa_difference_m']:.2e} m; "
            f"total {time.perf_counter() - t0:.1f} s. Wrote {len(s['files'])} files to {args.out}",
            file=sys.stderr,
        )
    return 0


# --------------------------------------------------------------------------------------
# parastiff map / stiffness
# --------------------------------------------------------------------------------------
def _cmd_map(args: argparse.Namespace) -> int:
    robot = _robot(args)
    g = _grid(args)
    out = _map_output_folder(args.out) if args.out is not None else None  # refuse before computing
    prog = Progress(g.size, enabled=not args.quiet)
    common: dict[str, Any] = {
        "method": args.method,
        "solver": args.solver,
        "chunk_size": _chunk(g.size),
        "progress": prog,
    }
    if args.wrench is not None or args.force is not None:
        w = np.array(args.wrench if args.wrench is not None else [*args.force, 0.0, 0.0, 0.0])
        m = deflection_map(robot, g, w, **common)
    else:
        m = worst_case_map(robot, g, 1000.0 if args.worst is None else args.worst, **common)
    prog.close()
    c = m.counts
    print(f"load: {m.load}; method: {m.method}" + (f" ({m.solver})" if m.solver else ""))
    print(
        f"points: {m.flags.size} (ok {c['ok']}, singular {c['singular']}, unreachable "
        f"{c['unreachable']}); "
        f"time {m.time_s:.3f} s"
    )
    mn, mx = m.min(), m.max()
    print(
        f"deflection min {_mm(mn['value_m'])} at {_fmt_point(mn['at'])}, max "
        f"{_mm(mx['value_m'])} at {_fmt_point(mx['at'])}"
    )
    if out is not None:
        _write_map_outputs(out, m, robot)
        print(f"wrote {', '.join(MAP_FILES)} to {args.out}")
    return 0


#: The files ``parastiff map --out DIR`` writes (``summary.json`` last, the completion marker).
MAP_FILES: tuple[str, ...] = ("map.csv", "map.npz", "map.png", "slices.png", "summary.json")


def _map_output_folder(out: Path) -> Any:
    """The atomic output folder of ``map --out`` (see parastiff._output), checked and begun."""
    from ._output import OutputFolder

    folder = OutputFolder(out, produces=MAP_FILES, writes=MAP_FILES[:-1], command="map")
    folder.begin()
    return folder


def _write_map_outputs(folder: Any, m: DeflectionMap, robot: Any) -> None:
    """Writes MAP_FILES, each atomically, summary.json (with sizes and SHA-256) last."""
    folder.write("map.csv", m.to_csv)
    folder.write("map.npz", m.to_npz)
    folder.write("map.png", m.plot)
    folder.write("slices.png", m.plot_slices)
    folder.finish(_jsonable({"map": m.describe(), "parameters": robot_parameters(robot)}))


def _cmd_stiffness(args: argparse.Namespace) -> int:
    robot = _robot(args)
    kw: dict[str, Any] = {"method": args.method}
    if args.solver is not None and args.method == "msa":
        kw["solver"] = args.solver
    p = np.array([args.x, args.y, args.z], dtype=float)
    k = np.asarray(robot.stiffness(p, **kw), dtype=float)
    eig = np.linalg.eigvalsh(0.5 * (k + k.T))
    cond = float(eig[-1] / eig[0]) if eig[0] > 0 else float("inf")
    c = np.linalg.inv(k)
    ctt = 0.5 * (c[:3, :3] + c[:3, :3].T)
    worst = float(args.force * np.linalg.eigvalsh(ctt)[-1])
    dist = leg_distances(p)[0]
    if args.json:
        print(
            json.dumps(
                _jsonable(
                    {
                        "point": p.tolist(),
                        "method": args.method,
                        "stiffness": k.tolist(),
                        "eigenvalues": eig.tolist(),
                        "condition_number": cond,
                        "translational_compliance": ctt.tolist(),
                        "worst_case_deflection_m": worst,
                        "force_N": args.force,
                        "leg_distances_m": dict(zip("XYZ", dist.tolist())),
                    }
                ),
                indent=2,
                allow_nan=False,
            )
        )
        return 0
    with np.printoptions(precision=6, linewidth=150, suppress=False):
        print(
            f"Cartesian stiffness K at ({p[0]:g}, {p[1]:g}, {p[2]:g}) m, method {args.method}"
            + (f" ({args.solver})" if "solver" in kw else "")
            + "; w = K t, order [x, y, z, rx, ry, rz] (N/m, N/rad; N*m/m, N*m/rad):"
        )
        print(k)
        print("eigenvalues:", eig)
        print(f"condition number: {cond:.6g}")
        print("translational compliance C_tt (m/N):")
        print(ctt)
    print(f"worst-case deflection under {args.force:g} N: {worst:.6e} m ({worst * 1e3:.6g} mm)")
    print(
        "distance from the actuator lines (m): "
        + ", ".join(f"{n} {d:.6g}" for n, d in zip("XYZ", dist))
    )
    return 0


# --------------------------------------------------------------------------------------
# entry point
# --------------------------------------------------------------------------------------
def main(argv: Sequence[str] | None = None) -> int:
    """Runs the CLI with ``argv`` (default ``sys.argv[1:]``); returns the exit code."""
    parser = _build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, usage errors (code 2)
        return int(e.code or 0) if not isinstance(e.code, str) else 2
    if getattr(args, "func", None) is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        import parastiff as ps

        errors: tuple[type[BaseException], ...] = (ps.ParastiffError, ValueError)
    except Exception:  # pragma: no cover - broken install
        errors = (ValueError,)
    try:
        return int(args.func(args))
    except errors as e:
        msg = " ".join(str(e).split())
        print(f"parastiff: error: {msg}", file=sys.stderr)
        return 2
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
