"""``parastiff map``: one deflection map of any robot, printed and optionally written.

Works with any robot: the built-in Tripteron (default) or ``--model PATH_OR_PRESET``. Every
number printed or written is computed by the core (no linear algebra here), and every output
records the robot (:func:`parastiff.model_source.load_robot`'s record).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

import numpy as np

from .._output import MARKER, OutputFolder
from ..grids import Grid
from ..map_result import VTK_HINT, DeflectionMap, vtk_available
from ..maps import (
    BYTES_PER_POINT,
    MATRIX_UNITS,
    deflection_map,
    map_eigenvalues,
    map_matrices,
    progress_chunk_size,
    worst_case_map,
)
from ..model_source import Robot
from ..report_text import mm_text, point_text
from ..strict_json import dumps
from .args import floats, out_path, positive_finite
from .options import add_grid_options, add_method_options, add_model_options, add_robot_options
from .progress import Progress
from .records import png_metadata, robot_title
from .robot_args import (
    grid_from_args,
    load_robot,
    map_region,
    method_kwargs,
    orientation,
    rpy_text,
)

__all__ = ["MAP_FILES", "add_map_parser", "cmd_map"]

#: Maps of at least this many points print a time estimate first.
LARGE_MAP = 1_000_000
#: Points timed for that estimate.
PROBE_POINTS = 2048

#: The files ``parastiff map --out DIR`` writes (``summary.json`` last, the completion marker).
MAP_FILES: tuple[str, ...] = ("map.csv", "map.npz", "map.png", "slices.png", "map.json")
#: Written with ``--vtk``.
VTK_FILE = "map.vtu"
#: Left out with ``--no-figures``: drawing them costs a fixed second or two (matplotlib's
#: import and rendering), against a few hundredths for the default 21³ map itself.
FIGURE_FILES: tuple[str, ...] = ("map.png", "slices.png")
#: ``--save-stiffness`` choices -> (``map_matrices`` quantity, which is also the npz key).
SAVED_MATRICES: dict[str, str] = {"K": "stiffness", "C": "compliance"}
#: Extra memory per point of ``--save-stiffness``: the (N, 6, 6) matrices (288
#: bytes a point) and the batched call's copies of them, rounded up.
MATRIX_BYTES_PER_POINT = 1000


def add_map_parser(sub: Any) -> None:
    """``parastiff map``."""
    p = sub.add_parser(
        "map",
        help="one deflection map of any robot with any load, method, region and orientation",
        description=(
            "Computes one deflection map and prints its min/max. With --out DIR also writes "
            "map.csv (columns x_m,y_m,z_m,dx_m,dy_m,dz_m,rx_rad,ry_rad,rz_rad,deflection_m,"
            "flag), map.npz, map.png (3-D scatter, mm), slices.png, map.json (the robot's "
            "record, grid, load, summary) and summary.json (map.json's fields plus the size "
            "and SHA-256 of every file, written last), and with --vtk map.vtu for ParaView. "
            "--out is checked for writability before computing. The load is --wrench, --force "
            "or (default) --worst 1000. Exits 2 if no point of the map could be computed."
        ),
    )
    add_model_options(p)
    load = p.add_mutually_exclusive_group()
    load.add_argument(
        "--wrench",
        type=floats(6, "--wrench"),
        metavar="FX,FY,FZ,MX,MY,MZ",
        help="wrench at the platform point: forces in N, moments in N*m, global frame",
    )
    load.add_argument(
        "--force",
        type=floats(3, "--force"),
        metavar="FX,FY,FZ",
        help="pure force at the platform point in N, global frame",
    )
    load.add_argument(
        "--worst",
        type=positive_finite("force in N"),
        metavar="F",
        help="worst case over all force directions of magnitude F > 0 in N (default 1000)",
    )
    add_method_options(p)
    add_grid_options(p)
    p.add_argument(
        "--out", type=out_path, metavar="DIR", help="output directory for map.csv/.npz/.png/.json"
    )
    p.add_argument(
        "--vtk",
        action="store_true",
        help="also write map.vtu (VTK unstructured grid for ParaView: points in m with "
        "deflection_m and rotation_rad vectors, deflection_norm_m, status code and "
        "stiffness_eigenvalues; needs --out and meshio: " + VTK_HINT + ")",
    )
    p.add_argument(
        "--save-stiffness",
        choices=SAVED_MATRICES,
        metavar="K|C",
        help="also save the 6x6 matrix of every point in map.npz: K (key 'stiffness', N/m, "
        "N/rad, N*m/m, N*m/rad) or C = K^-1 (key 'compliance'), shape (N, 6, 6), global frame "
        "at the platform point, rows/columns [x,y,z,rx,ry,rz], NaN at flagged points; needs --out",
    )
    p.add_argument(
        "--no-figures",
        action="store_true",
        help="skip map.png and slices.png (the data files only; the figures cost a fixed "
        "second or two)",
    )
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    add_robot_options(p)
    p.set_defaults(func=cmd_map)


def _compute_map(
    robot: Robot, args: argparse.Namespace, g: Grid, orient: np.ndarray | None, prog: Progress
) -> DeflectionMap:
    common: dict[str, Any] = {
        **method_kwargs(args),
        "orientation": orient,
        "chunk_size": progress_chunk_size(g.size),
        "progress": prog,
    }
    if args.wrench is not None or args.force is not None:
        w = np.array(args.wrench if args.wrench is not None else [*args.force, 0.0, 0.0, 0.0])
        return deflection_map(robot, g, w, **common)
    return worst_case_map(robot, g, 1000.0 if args.worst is None else args.worst, **common)


def _map_writes(args: argparse.Namespace) -> tuple[str, ...]:
    files = tuple(f for f in MAP_FILES if not (args.no_figures and f in FIGURE_FILES))
    return (*files, VTK_FILE) if args.vtk else files


def _map_folder(args: argparse.Namespace) -> OutputFolder:
    produces = (*MAP_FILES, VTK_FILE, MARKER)
    return OutputFolder(args.out, produces=produces, writes=_map_writes(args), command="map")


def _check_outputs(args: argparse.Namespace) -> None:
    """Before any computation: the output options are consistent, meshio is there for --vtk
    and ``--out`` can be written (else ``OSError``, exit 1)."""
    if args.out is None:
        for given, opt in ((args.vtk, "--vtk"), (args.save_stiffness, "--save-stiffness")):
            if given:
                raise ValueError(f"{opt} writes into the output folder: give --out DIR")
        return
    if args.vtk and not vtk_available():
        raise ValueError(f"--vtk writes map.vtu with the package meshio, not installed: {VTK_HINT}")
    _map_folder(args).check()


def _write_map(
    m: DeflectionMap, args: argparse.Namespace, record: dict[str, Any], robot: Robot, rpy: str = ""
) -> list[str]:
    """Writes the map's files into ``args.out``, each atomically, then ``summary.json`` (with
    sizes and SHA-256 of every file) last, so an interrupted run leaves no completion marker.
    ``rpy`` (the platform orientation, :func:`.robot_args.rpy_text`) ends both figures'
    titles."""
    folder = _map_folder(args)
    writes = _map_writes(args)
    saved = SAVED_MATRICES.get(args.save_stiffness or "")
    npz = {saved: map_matrices(robot, m, saved)} if saved else {}
    summary = {
        **m.describe(),
        "grid": m.grid.describe() if m.grid is not None else None,
        "model": record,
        "saved_matrix": (
            {
                "key": saved,
                "shape": list(npz[saved].shape),
                "frame": "global frame at the platform point",
                "units": MATRIX_UNITS[saved],
            }
            if saved
            else None
        ),
    }
    folder.begin()
    try:
        meta = png_metadata(record)
        folder.write("map.csv", m.to_csv)
        folder.write("map.npz", lambda p: m.to_npz(p, npz))
        if not args.no_figures:
            _write_figures(m, folder, title=f"{robot_title(record)}{rpy}", meta=meta)
        if args.vtk:
            ev = map_eigenvalues(robot, m)
            folder.write(VTK_FILE, lambda p: m.to_vtk(p, eigenvalues=ev))
        folder.write_text("map.json", dumps({**summary, "files": list(writes)}, indent=2) + "\n")
        folder.finish(json.loads(dumps(summary)))
    finally:
        folder.release()  # after finish (which released it), a no-op
    return [*writes, MARKER]


def _write_figures(m: DeflectionMap, folder: OutputFolder, title: str, meta: dict) -> None:
    """map.png and slices.png, titled with the load, the method and ``title``."""
    head = f"{m.load}, {m.method}"
    folder.write(
        "map.png", lambda p: m.plot(title=f"{head} — {title}").savefig(p, dpi=100, metadata=meta)
    )
    slices_title = f"{head}, slices — {title}; grey: singular/unreachable"
    folder.write(
        "slices.png",
        lambda p: m.plot_slices(title=slices_title).savefig(p, dpi=100, metadata=meta),
    )


def _check_method(robot: Robot, args: argparse.Namespace, orient: np.ndarray | None) -> None:
    """Lets the core reject the method, solver and orientation (a zero-row call) up front."""
    kw = method_kwargs(args)
    if orient is not None:
        kw["orientation"] = orient
    robot.stiffness(np.empty((0, 3)), **kw)


def _time_estimate(
    robot: Robot, args: argparse.Namespace, g: Grid, orient: np.ndarray | None
) -> str:
    """The expected compute time of the map, from timing a sample of its points."""
    rng = np.random.default_rng(0)
    lo = np.array([g.x.min(), g.y.min(), g.z.min()])
    hi = np.array([g.x.max(), g.y.max(), g.z.max()])
    sample = lo + rng.random((PROBE_POINTS, 3)) * (hi - lo)
    okw: dict[str, Any] = {} if orient is None else {"orientation": orient}
    kw = {**method_kwargs(args), **okw, "on_error": "code"}
    t0 = time.perf_counter()
    # The call the map makes, once per point (docs of `parastiff.maps`).
    if args.wrench is not None or args.force is not None:
        robot.deflection(sample, np.zeros(6), **kw)
    else:
        robot.worst_case(sample, 1000.0, twist=True, **kw)
    seconds = g.size * (time.perf_counter() - t0) / PROBE_POINTS
    return (
        f"{g.size:.4g} points: about {seconds:.2g} s to compute (timed on {PROBE_POINTS} "
        "points now; a busy machine takes longer), more to write figures"
    )


def cmd_map(args: argparse.Namespace) -> int:
    """Runs ``parastiff map``."""
    robot, record = load_robot(args)
    orient = orientation(args, record)
    _check_method(robot, args, orient)
    extra = MATRIX_BYTES_PER_POINT if args.save_stiffness else 0  # --vtk: (N, 6) eigenvalues
    g = grid_from_args(args, map_region(robot, record, args), BYTES_PER_POINT + extra)
    _check_outputs(args)
    if g.size >= LARGE_MAP and not args.quiet:
        print(f"parastiff: {_time_estimate(robot, args, g, orient)}", file=sys.stderr)
    prog = Progress(g.size, enabled=not args.quiet)
    m = _compute_map(robot, args, g, orient, prog)
    prog.close()
    m.extra["model"] = record
    if orient is not None:
        m.extra["rpy_rad"] = list(args.rpy)
    c = m.counts
    if not m.valid.any():
        detail = ", ".join(f"{k} {v}" for k, v in c.items() if k != "ok")
        raise ValueError(
            f"no point was computed: all {m.flags.size} points of the map are flagged "
            f"({detail}); nothing was written. Choose a region inside the workspace"
        )
    print(f"model: {robot_title(record)}")
    print(f"load: {m.load}; method: {m.method}" + (f" ({m.solver})" if m.solver else ""))
    print(
        f"points: {m.flags.size} (" + ", ".join(f"{k} {v}" for k, v in c.items()) + "); "
        f"time {m.time_s:.3f} s"
    )
    mn, mx = m.min(), m.max()
    print(
        f"deflection min {mm_text(mn['value_m'])} at {point_text(mn['at'])}, max "
        f"{mm_text(mx['value_m'])} at {point_text(mx['at'])}"
    )
    if args.out is not None:
        files = _write_map(m, args, record, robot, rpy_text(args, robot, record))
        print(f"wrote {', '.join(files)} to {args.out}")
    return 0
