"""The ``map``, ``stiffness``, ``show`` and ``presets`` commands of the ``parastiff`` CLI.

Each works with any robot: the built-in Tripteron (default) or ``--model PATH_OR_PRESET``.
Every number printed or written is computed by the core (no linear algebra here), and every
output records the robot (:func:`parastiff.model_source.load_robot`'s record).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from typing import Any

import numpy as np

from ._paper_summary import _fmt_point, _mm
from .cli import (
    Progress,
    _add_grid_options,
    _add_method_options,
    _add_model_options,
    _add_robot_options,
    _chunk,
    grid_from_args,
    tripteron_kwargs,
)
from .cli_args import check_memory, finite, floats, out_path, positive_finite
from .maps import (
    BYTES_PER_POINT,
    MATRIX_UNITS,
    VTK_HINT,
    DeflectionMap,
    deflection_map,
    map_eigenvalues,
    map_matrices,
    pose_flags,
    vtk_available,
    worst_case_map,
)
from .model_source import load_robot, model_workspace, preset, presets, rpy_matrix
from .show import VIEWS, view_angles

__all__ = [
    "add_map_parser",
    "add_presets_parser",
    "add_show_parser",
    "add_stiffness_parser",
    "cmd_map",
    "cmd_presets",
    "cmd_show",
    "cmd_stiffness",
]

#: Maps of at least this many points print a time estimate first.
LARGE_MAP = 1_000_000
#: Points timed for that estimate.
PROBE_POINTS = 2048
#: The built-in Tripteron's region: the 1 m cube (SPEC §2).
TRIPTERON_REGION = ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))


# --------------------------------------------------------------------------------------
# parsers
# --------------------------------------------------------------------------------------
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
    _add_model_options(p)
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
    _add_method_options(p)
    _add_grid_options(p)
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
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    _add_robot_options(p)
    p.set_defaults(func=cmd_map)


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
    _add_model_options(p)
    _add_method_options(p)
    p.add_argument(
        "--force",
        type=positive_finite("force in N"),
        default=1000.0,
        metavar="N",
        help="force magnitude > 0 for the worst-case deflection line (default 1000)",
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    _add_robot_options(p)
    p.set_defaults(func=cmd_stiffness)


def add_show_parser(sub: Any) -> None:
    """``parastiff show``."""
    p = sub.add_parser(
        "show",
        help="draw the posed mechanism (PNG)",
        description=(
            "Draws the mechanism posed at --at (legs, beams as thick lines, each joint as a "
            "marker by type: revolute, prismatic, universal, spherical, elastic ones filled; "
            "prismatic travel dashed; the platform polygon through the attachment points; axes "
            "in m; the orientation in the title). With --wrench, also the platform deflection "
            "and the deflected platform (dashed), exaggerated by --scale (the scale is in the "
            "legend)."
        ),
    )
    _add_model_options(p)
    p.add_argument(
        "--at", type=floats(3, "--at"), required=True, metavar="X,Y,Z", help="platform point, m"
    )
    p.add_argument(
        "--wrench",
        type=floats(6, "--wrench"),
        metavar="FX,FY,FZ,MX,MY,MZ",
        help="draw the deflection under this wrench (N, N*m)",
    )
    p.add_argument(
        "--scale",
        type=positive_finite("scale"),
        metavar="S",
        help="exaggeration of the deflection (default: 20%% of the mechanism's size)",
    )
    p.add_argument(
        "--view",
        type=_view,
        metavar="NAME|AZ,EL",
        help=f"view: {', '.join(VIEWS)}, or azimuth,elevation in degrees (elevation in "
        "[-90, 90]; default: matplotlib's -60,30)",
    )
    _add_method_options(p)
    p.add_argument("--out", type=out_path, required=True, metavar="PNG", help="output image")
    _add_robot_options(p)
    p.set_defaults(func=cmd_show)


def _view(text: str) -> str | tuple[float, float]:
    """``--view``: a name of ``show.VIEWS`` (kept, for its projection) or ``AZ,EL`` degrees."""
    from ._errors import InvalidParameterError

    try:
        angles = view_angles(text)
    except InvalidParameterError as e:
        raise argparse.ArgumentTypeError(f"--view: {e.reason}, got {text!r}") from None
    return text.strip().lower() if text.strip().lower() in VIEWS else angles


def add_presets_parser(sub: Any) -> None:
    """``parastiff presets``."""
    p = sub.add_parser(
        "presets",
        help="list the shipped model presets",
        description="Lists the model presets usable as --model NAME, one line each.",
    )
    p.set_defaults(func=cmd_presets)


# --------------------------------------------------------------------------------------
# shared pieces
# --------------------------------------------------------------------------------------
def _check_elements(args: argparse.Namespace) -> None:
    """Refuses ``--elements-per-link`` whose dense MSA system does not fit in memory.

    A leg of ``N = 2n + 7`` nodes (``n`` elements per link) has a ``12N × 12N`` dense system
    (``crates/parastiff/src/stiffness/msa/assembly.rs``), one per worker thread. The dense solver is
    the one used by ``msa-dense`` and by ``msa`` without ``--solver``.
    """
    n, method, solver = args.elements_per_link, args.method, args.solver
    dense = method == "msa-dense" or (method == "msa" and solver in (None, "dense"))
    if n is None or not dense:
        return
    size = 12 * (2 * n + 7)
    check_memory(
        f"--elements-per-link {n} with the dense MSA solver ({size:.3g}² system per leg and "
        "thread)",
        8.0 * size * size * (os.cpu_count() or 1),
        "use --solver sparse or chain, or fewer elements",
    )


def _load(args: argparse.Namespace) -> tuple[Any, dict[str, Any]]:
    _check_elements(args)
    return load_robot(args.model, tripteron_kwargs(args))


def _orientation(args: argparse.Namespace, record: dict[str, Any]) -> np.ndarray | None:
    rpy = args.rpy
    if rpy is None:
        return None  # the robot's default (a model's [workspace] rpy)
    if record["source"] == "builtin":
        raise ValueError("--rpy needs --model: the built-in Tripteron's platform only translates")
    return rpy_matrix(rpy)


def _rpy_text(args: argparse.Namespace, robot: Any, record: dict[str, Any]) -> str:
    """``", rpy = (r, p, y) rad"``: the platform orientation of a model's figures (``--rpy``,
    or the model's ``[workspace]`` default); empty for the built-in Tripteron."""
    if record["source"] == "builtin":
        return ""
    if args.rpy is not None:
        rpy, what = args.rpy, ""
    else:
        ws = model_workspace(robot)
        rpy, what = (ws["rpy"] if ws is not None else (0.0, 0.0, 0.0)), " (model default)"
    return f", rpy = ({', '.join(f'{v:g}' for v in rpy)}) rad{what}"


def _method_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    # The solver is passed as given: the core rejects it with a method that takes none.
    kw: dict[str, Any] = {"method": args.method}
    if args.solver is not None:
        kw["solver"] = args.solver
    return kw


def _region(robot: Any, record: dict[str, Any], args: argparse.Namespace) -> Any:
    if record["source"] == "builtin":
        return TRIPTERON_REGION
    ws = model_workspace(robot)
    if ws is not None:
        return (ws["min"], ws["max"])
    if args.box is None and not args.paper_grid:
        raise ValueError(
            f"the model {record.get('name')!r} has no [workspace]: give the region with --box "
            "XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX (m)"
        )
    return TRIPTERON_REGION  # replaced by --box


def _json_value(v: Any) -> Any:
    """Strict JSON: arrays to lists, numpy scalars to numbers, NaN/inf to None."""
    if isinstance(v, dict):
        return {k: _json_value(x) for k, x in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_json_value(x) for x in v]
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if np.isfinite(v) else None
    return v


def _dumps(v: Any, **kw: Any) -> str:
    return json.dumps(_json_value(v), allow_nan=False, **kw)


def _title(record: dict[str, Any]) -> str:
    where = record.get("preset") or record.get("path") or record["source"]
    return f"{record.get('name')} [{where}]"


def _png_metadata(record: dict[str, Any]) -> dict[str, str]:
    return {"Description": _dumps({"model": record}, sort_keys=True)}


# --------------------------------------------------------------------------------------
# parastiff map
# --------------------------------------------------------------------------------------
def _compute_map(
    robot: Any, args: argparse.Namespace, g: Any, orientation: Any, prog: Progress
) -> DeflectionMap:
    common: dict[str, Any] = {
        **_method_kwargs(args),
        "orientation": orientation,
        "chunk_size": _chunk(g.size),
        "progress": prog,
    }
    if args.wrench is not None or args.force is not None:
        w = np.array(args.wrench if args.wrench is not None else [*args.force, 0.0, 0.0, 0.0])
        return deflection_map(robot, g, w, **common)
    return worst_case_map(robot, g, 1000.0 if args.worst is None else args.worst, **common)


#: The files ``parastiff map --out DIR`` writes (``summary.json`` last, the completion marker).
MAP_FILES: tuple[str, ...] = ("map.csv", "map.npz", "map.png", "slices.png", "map.json")
#: Written with ``--vtk``.
VTK_FILE = "map.vtu"
#: ``--save-stiffness`` choices -> (``map_matrices`` quantity, which is also the npz key).
SAVED_MATRICES: dict[str, str] = {"K": "stiffness", "C": "compliance"}
#: Extra memory per point of ``--save-stiffness``: the (N, 6, 6) matrices (288
#: bytes a point) and the batched call's copies of them, rounded up.
MATRIX_BYTES_PER_POINT = 1000


def _map_writes(args: argparse.Namespace) -> tuple[str, ...]:
    return (*MAP_FILES, VTK_FILE) if args.vtk else MAP_FILES


def _map_folder(args: argparse.Namespace) -> Any:
    from ._output import MARKER, OutputFolder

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
    m: DeflectionMap, args: argparse.Namespace, record: dict[str, Any], robot: Any, rpy: str = ""
) -> list[str]:
    """Writes the map's files into ``args.out``, each atomically, then ``summary.json`` (with
    sizes and SHA-256 of every file) last, so an interrupted run leaves no completion marker.
    ``rpy`` (the platform orientation, :func:`_rpy_text`) ends both figures' titles."""
    from ._output import MARKER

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
    meta = _png_metadata(record)
    folder.write("map.csv", m.to_csv)
    folder.write("map.npz", lambda p: m.to_npz(p, npz))
    title = f"{m.load}, {m.method} — {_title(record)}{rpy}"
    folder.write("map.png", lambda p: m.plot(title=title).savefig(p, dpi=100, metadata=meta))
    title = f"{m.load}, {m.method}, slices — {_title(record)}{rpy}; grey: singular/unreachable"
    folder.write(
        "slices.png", lambda p: m.plot_slices(title=title).savefig(p, dpi=100, metadata=meta)
    )
    if args.vtk:
        ev = map_eigenvalues(robot, m)
        folder.write(VTK_FILE, lambda p: m.to_vtk(p, eigenvalues=ev))
    folder.write_text("map.json", _dumps({**summary, "files": list(writes)}, indent=2) + "\n")
    folder.finish(json.loads(_dumps(summary)))
    return [*writes, MARKER]


def _check_method(robot: Any, args: argparse.Namespace, orientation: Any) -> None:
    """Lets the core reject the method, solver and orientation (a zero-row call) up front."""
    kw = _method_kwargs(args)
    if orientation is not None:
        kw["orientation"] = orientation
    robot.stiffness(np.empty((0, 3)), **kw)


def _time_estimate(robot: Any, args: argparse.Namespace, g: Any, orientation: Any) -> str:
    """The expected compute time of the map, from timing a sample of its points."""
    rng = np.random.default_rng(0)
    lo = np.array([g.x.min(), g.y.min(), g.z.min()])
    hi = np.array([g.x.max(), g.y.max(), g.z.max()])
    sample = lo + rng.random((PROBE_POINTS, 3)) * (hi - lo)
    okw = {} if orientation is None else {"orientation": orientation}
    t0 = time.perf_counter()
    pose_flags(robot, sample, orientation)
    t1 = time.perf_counter()
    robot.deflection(sample, np.zeros(6), **_method_kwargs(args), on_error="nan", **okw)
    t2 = time.perf_counter()
    # The status pass, then per point a deflection (a worst case and a deflection for --worst).
    factor = 1 if args.wrench is not None or args.force is not None else 2
    seconds = g.size * ((t1 - t0) + factor * (t2 - t1)) / PROBE_POINTS
    return (
        f"{g.size:.4g} points: about {seconds:.2g} s to compute (timed on {PROBE_POINTS} "
        "points now; a busy machine takes longer), more to write figures"
    )


def cmd_map(args: argparse.Namespace) -> int:
    """Runs ``parastiff map``."""
    robot, record = _load(args)
    orientation = _orientation(args, record)
    _check_method(robot, args, orientation)
    extra = MATRIX_BYTES_PER_POINT if args.save_stiffness else 0  # --vtk: (N, 6) eigenvalues
    g = grid_from_args(args, _region(robot, record, args), BYTES_PER_POINT + extra)
    _check_outputs(args)
    if g.size >= LARGE_MAP and not args.quiet:
        print(f"parastiff: {_time_estimate(robot, args, g, orientation)}", file=sys.stderr)
    prog = Progress(g.size, enabled=not args.quiet)
    m = _compute_map(robot, args, g, orientation, prog)
    prog.close()
    m.extra["model"] = record
    if orientation is not None:
        m.extra["rpy_rad"] = list(args.rpy)
    c = m.counts
    if not m.valid.any():
        detail = ", ".join(f"{k} {v}" for k, v in c.items() if k != "ok")
        raise ValueError(
            f"no point was computed: all {m.flags.size} points of the map are flagged "
            f"({detail}); nothing was written. Choose a region inside the workspace"
        )
    print(f"model: {_title(record)}")
    print(f"load: {m.load}; method: {m.method}" + (f" ({m.solver})" if m.solver else ""))
    print(
        f"points: {m.flags.size} (" + ", ".join(f"{k} {v}" for k, v in c.items()) + "); "
        f"time {m.time_s:.3f} s"
    )
    mn, mx = m.min(), m.max()
    print(
        f"deflection min {_mm(mn['value_m'])} at {_fmt_point(mn['at'])}, max "
        f"{_mm(mx['value_m'])} at {_fmt_point(mx['at'])}"
    )
    if args.out is not None:
        files = _write_map(m, args, record, robot, _rpy_text(args, robot, record))
        print(f"wrote {', '.join(files)} to {args.out}")
    return 0


# --------------------------------------------------------------------------------------
# parastiff stiffness
# --------------------------------------------------------------------------------------
def _stiffness_report(robot: Any, p: np.ndarray, kw: dict[str, Any], force: float) -> dict:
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
    robot, record = _load(args)
    orientation = _orientation(args, record)
    kw = _method_kwargs(args)
    if orientation is not None:
        kw["orientation"] = orientation
    p = np.array([args.x, args.y, args.z], dtype=float)
    r = _stiffness_report(robot, p, kw, args.force)
    head = {"point": p, "model": record, "method": args.method, "solver": args.solver}
    if orientation is not None:
        head["rpy_rad"] = list(args.rpy)
    if args.json:
        print(_dumps({**head, **r, "force_N": args.force}, indent=2))
        return 0
    with np.printoptions(precision=6, linewidth=150, suppress=False):
        print(f"model: {_title(record)}")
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


# --------------------------------------------------------------------------------------
# parastiff show / presets
# --------------------------------------------------------------------------------------
def cmd_show(args: argparse.Namespace) -> int:
    """Runs ``parastiff show``."""
    from .show import plot_mechanism

    robot, record = _load(args)
    orientation = _orientation(args, record)
    ax = plot_mechanism(
        robot,
        args.at,
        orientation=orientation,
        wrench=args.wrench,
        scale=args.scale,
        view=args.view,
        **_method_kwargs(args),
    )
    ax.set_title(f"{_title(record)} at {_fmt_point(args.at)} m{_rpy_text(args, robot, record)}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    ax.figure.savefig(args.out, dpi=110, bbox_inches="tight", metadata=_png_metadata(record))
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


def cmd_presets(args: argparse.Namespace) -> int:
    """Runs ``parastiff presets``: one line per preset, ``NAME<TAB>N legs<TAB>title``."""
    for name in presets():
        m = preset(name)
        print(f"{name}\t{len(m.legs)} legs\t{m.name or ''}".rstrip())
    return 0
