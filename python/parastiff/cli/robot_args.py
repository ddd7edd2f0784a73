"""From parsed options to what a command computes with: the robot, its record, the method,
the orientation and the grid.

Every command builds its robot with :func:`load_robot` (``--model`` or the built-in
Tripteron's options) and its grid with :func:`grid_from_args`; both refuse, before any work,
what would not fit in memory.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..grids import Grid
from ..maps import BYTES_PER_POINT
from ..methods import msa_solver
from ..model_source import Robot, model_workspace, rpy_matrix
from ..model_source import load_robot as load_model_source
from ..tripteron import SOLID_SECTION_KEYWORDS, TRIPTERON_REGION
from .args import check_memory

__all__ = [
    "check_elements",
    "grid_from_args",
    "load_robot",
    "map_region",
    "method_kwargs",
    "orientation",
    "rpy_text",
    "tripteron_kwargs",
]


def tripteron_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """The built-in Tripteron's keyword arguments given on the command line."""
    kw = {k: getattr(args, k) for k in SOLID_SECTION_KEYWORDS if getattr(args, k, None) is not None}
    if "link_lengths" in kw:
        kw["link_lengths"] = tuple(kw["link_lengths"])
    return kw


def check_elements(args: argparse.Namespace) -> None:
    """Refuses ``--elements-per-link`` whose dense MSA system does not fit in memory.

    A leg of ``N = 2n + 7`` nodes (``n`` elements per link) has an aggregated block ``A`` of
    ``(12N − 6)²`` (``crates/parastiff/src/stiffness/msa/assembly.rs``), one per worker
    thread; only the dense solver holds it as a dense matrix. The solver is read from the
    core's names (:func:`parastiff.methods.msa_solver`): ``msa-dense``, or ``msa`` with
    ``--solver dense``; ``msa`` without ``--solver`` is the core's default (``auto``), not the
    dense LU.
    """
    n = args.elements_per_link
    if n is None or msa_solver(args.method, args.solver) != "dense":
        return
    size = 12 * (2 * n + 7) - 6
    check_memory(
        f"--elements-per-link {n} with the dense MSA solver ({size:.3g}² system per leg and "
        "thread)",
        8.0 * size * size * (os.cpu_count() or 1),
        "use --solver sparse or chain, or fewer elements",
    )


def load_robot(args: argparse.Namespace) -> tuple[Robot, dict[str, Any]]:
    """The robot of ``--model`` (else the built-in Tripteron with the robot options) and its
    record (:func:`parastiff.model_source.load_robot`)."""
    check_elements(args)
    return load_model_source(args.model, tripteron_kwargs(args))


def orientation(args: argparse.Namespace, record: dict[str, Any]) -> np.ndarray | None:
    """The platform orientation of ``--rpy`` (3, 3), or ``None`` (the robot's default)."""
    rpy = args.rpy
    if rpy is None:
        return None  # the robot's default (a model's [workspace] rpy)
    if record["source"] == "builtin":
        raise ValueError("--rpy needs --model: the built-in Tripteron's platform only translates")
    return rpy_matrix(rpy)


def rpy_text(args: argparse.Namespace, robot: Robot, record: dict[str, Any]) -> str:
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


def method_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """``method=`` and, if given, ``solver=`` as on the command line."""
    # The solver is passed as given: the core rejects it with a method that takes none.
    kw: dict[str, Any] = {"method": args.method}
    if args.solver is not None:
        kw["solver"] = args.solver
    return kw


def map_region(
    robot: Robot, record: dict[str, Any], args: argparse.Namespace
) -> tuple[Sequence[float], Sequence[float]]:
    """The region ``(lo, hi)`` (m) of a map: the model's ``[workspace]``, the built-in
    Tripteron's cube, or (a model without one) ``--box``'s."""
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


def grid_from_args(
    args: argparse.Namespace,
    region: tuple[Sequence[float], Sequence[float]] = TRIPTERON_REGION,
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
