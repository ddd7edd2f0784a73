"""The paper's reproduction: ``parastiff paper``'s computation and its summary.

:func:`run_paper` computes the four maps of Figs. 4a–c and 5 with VJM and with MSA, their
difference (Fig. 6), the timings of §VII and the claims of §VI, and writes
:data:`~parastiff.paper.reference.PAPER_FILES` into an output folder. It prints nothing: a
caller that shows progress passes a ``progress`` callable (the CLI passes its progress bar).
"""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from .._output import MARKER, OutputFolder
from .._parastiff import SOLVERS, Tripteron, __version__
from ..grids import Grid
from ..map_result import DeflectionMap
from ..maps import deflection_map, progress_chunk_size, worst_case_map
from ..methods import method_kwargs
from ..pose_status import pose_flags
from ..strict_json import jsonable
from ..tripteron import SOLID_SECTION_KEYWORDS
from .claims import paper_claims
from .comparison import (
    condition,
    difference_maps,
    reference_ranges,
    rotation_rows,
    stiffness_agreement,
)
from .reference import (
    AGREEMENT_NOTE,
    AGREEMENT_THRESHOLD,
    PAPER_FILES,
    PAPER_LOADS,
    PAPER_REFERENCE,
    PAPER_SOLVER,
    paper_files,
)
from .summary import summary_markdown

__all__ = ["TIMED_MAPS", "PaperProgress", "run_paper"]

#: The maps a run computes per grid point: the four loads (fx, fy, fz, worst) with VJM and
#: with MSA (what a progress bar counts, and what a grid's memory estimate multiplies).
TIMED_MAPS = 2 * (len(PAPER_LOADS) + 1)

#: ``progress(stage, poses)``: called with ``poses == 0`` when a stage starts (its label, e.g.
#: ``"msa fx"`` or ``"writing figures"``), then with the number of poses of the stage finished
#: after each batch; the timed stages add up to ``TIMED_MAPS * grid.size`` poses.
PaperProgress = Callable[[str, int], None]


def _no_progress(stage: str, poses: int) -> None:
    """The ``progress`` of a run nobody watches."""


def _compute_all(
    robot: Tripteron,
    g: Grid,
    method: str,
    solver: str,
    force: float,
    progress: PaperProgress,
) -> dict[str, DeflectionMap]:
    """The four maps of Figs. 4a–c and 5 with ``method``, under loads of ``force`` N."""
    chunk = progress_chunk_size(g.size)
    maps: dict[str, DeflectionMap] = {}
    for key, (_, w) in PAPER_LOADS.items():
        stage = f"{method} {key}"
        progress(stage, 0)
        maps[key] = deflection_map(
            robot,
            g,
            w * (force / 1000.0),
            method=method,
            solver=solver,
            chunk_size=chunk,
            progress=partial(progress, stage),
            name=key,
        )
    stage = f"{method} worst"
    progress(stage, 0)
    maps["worst"] = worst_case_map(
        robot,
        g,
        force,
        method=method,
        solver=solver,
        chunk_size=chunk,
        progress=partial(progress, stage),
        name="worst",
    )
    return maps


def _load_average() -> float | None:
    try:
        return float(os.getloadavg()[0])
    except (AttributeError, OSError):  # not available on this platform
        return None


def _arrays(
    results: dict[str, dict[str, DeflectionMap]],
    g: Grid,
    diff: DeflectionMap,
    rel: DeflectionMap,
    k_rel: np.ndarray,
    cond: np.ndarray,
    force: float,
) -> dict[str, Any]:
    """The arrays of ``maps.npz``: the grid, every map's twists and deflections, the
    differences, the condition numbers and the wrenches."""
    arrays: dict[str, Any] = {
        "points": g.points,
        "grid_x": g.x,
        "grid_y": g.y,
        "grid_z": g.z,
        "flags": results["vjm"]["worst"].flags.astype("U11"),
        "difference": diff.deflection,
        "relative_difference": rel.deflection,
        "stiffness_relative_difference": k_rel,
        "condition_number": cond,
    }
    for method, maps in results.items():
        for key, m in maps.items():
            arrays[f"{method}_{key}_twists"] = m.twists
            arrays[f"{method}_{key}_deflection"] = m.deflection
        arrays[f"{method}_worst_directions"] = maps["worst"].directions
    for key, (_, w) in PAPER_LOADS.items():
        arrays[f"wrench_{key}"] = w * (force / 1000.0)
    return arrays


def _parameters(robot: Tripteron) -> dict[str, Any]:
    """The robot's parameters of the paper's solid section, as JSON (the summary's record)."""
    return {k: jsonable(getattr(robot, k)) for k in SOLID_SECTION_KEYWORDS if hasattr(robot, k)}


def run_paper(
    robot: Tripteron,
    g: Grid,
    out: Path,
    *,
    solver: str = PAPER_SOLVER,
    force: float = 1000.0,
    figures: bool = True,
    paper_grid: bool = False,
    compare_solvers: bool = False,
    progress: PaperProgress | None = None,
) -> dict[str, Any]:
    """Runs the paper's reproduction into ``out``; returns the summary (as in summary.json).

    Parameters
    ----------
    robot : parastiff.Tripteron
        The robot (the paper's by default: ``Tripteron()``).
    g : Grid
        The points of every map, m.
    out : path
        The output folder (created if missing).
    solver : str
        The MSA solver (one of ``ps.SOLVERS``); default :data:`PAPER_SOLVER`, the paper's
        formulation (``parastiff paper --solver``'s default too).
    force : float
        The load magnitude, N (the paper's: 1000).
    figures : bool
        Whether to draw the PNGs (matplotlib is imported only then).
    paper_grid : bool
        Whether ``g`` is the authors' interior grid (recorded in the summary).
    compare_solvers : bool
        Also time the +X map with every MSA solver (``msa_solver_time_s``).
    progress : callable, optional
        ``progress(stage, poses)``, see :data:`PaperProgress`.

    Files are written through :class:`parastiff._output.OutputFolder`: each one atomically,
    ``summary.json`` last, stale outputs of an earlier run removed.
    """
    report = _no_progress if progress is None else progress
    regular = g.points[pose_flags(robot, g.points) == 0][:1]
    if not regular.size:
        raise ValueError(
            f"the grid has no regular point (all {g.size} points are singular or unreachable)"
        )
    folder = OutputFolder(out, produces=PAPER_FILES, writes=paper_files(figures), command="paper")
    folder.begin()
    try:
        load_before = _load_average()
        # warm-up (one pose each) so one-time costs are not charged to a method
        robot.stiffness(regular, method="vjm")
        robot.stiffness(regular, **method_kwargs("msa", solver))
        results: dict[str, dict[str, DeflectionMap]] = {}
        timing: dict[str, float] = {}
        for method in ("vjm", "msa"):
            t0 = time.perf_counter()
            results[method] = _compute_all(robot, g, method, solver, force, report)
            timing[method] = time.perf_counter() - t0
        solver_times: dict[str, float] = {}
        if compare_solvers:
            w = PAPER_LOADS["fx"][1] * (force / 1000.0)
            for sol in SOLVERS:
                report(f"msa {sol} fx", 0)
                m = deflection_map(
                    robot, g, w, method="msa", solver=sol, chunk_size=progress_chunk_size(g.size)
                )
                solver_times[sol] = m.time_s
            solver_times["vjm"] = deflection_map(robot, g, w, method="vjm").time_s
        vjm = results["vjm"]
        diffs, diff, rel = difference_maps(vjm, results["msa"], g, force)
        cond, cond_summary = condition(robot, g, vjm["worst"].valid)
        k_rel = np.full(g.size, np.nan)  # the measure the agreement threshold bounds (not timed)
        ok_points = vjm["worst"].valid & results["msa"]["worst"].valid
        if ok_points.any():
            k_rel[ok_points] = stiffness_agreement(
                robot, g.points[ok_points], solver, progress_chunk_size(g.size)
            )

        for key, m in vjm.items():
            folder.write(f"map_{key}.csv", m.to_csv)
        arrays = _arrays(results, g, diff, rel, k_rel, cond, force)
        folder.write("maps.npz", lambda p: np.savez_compressed(p, **arrays))
        t_fig = time.perf_counter()
        if figures:
            from .figures import write_figures  # matplotlib: only for the figures

            report("writing figures", 0)
            write_figures(folder, robot, g, vjm, diff, rel, force)
        t_fig = time.perf_counter() - t_fig

        counts = vjm["worst"].counts
        n_ok = counts["ok"]
        valid = diff.valid
        max_diff = float(np.max(diff.deflection[valid])) if valid.any() else None
        max_rel = float(np.max(rel.deflection[valid])) if valid.any() else None
        summary: dict[str, Any] = {
            "parastiff_version": __version__,
            "python": platform.python_version(),
            "machine": platform.machine(),
            "grid_points": g.size,
            "grid": {
                **g.describe(),
                "paper_grid": paper_grid,
                "includes_boundary": bool(np.isclose(g.x.min(), 0) and np.isclose(g.x.max(), 1)),
            },
            "point_flags": counts,
            "parameters": _parameters(robot),
            "force_N": force,
            "solver": solver,
            "time_s": {"vjm": timing["vjm"], "msa": timing["msa"]},
            "time_s_per_map": {m: {k: results[m][k].time_s for k in results[m]} for m in results},
            "time_s_note": (
                "wall time of each method for the four maps over the whole grid "
                "(3 force maps + worst case), through the batched API, after a one-pose warm-up; "
                "figures not included"
            ),
            "machine_load": {
                "cpus": os.cpu_count(),
                "load_average_1min_before": load_before,
                "load_average_1min_after": _load_average(),
                "note": "other processes competing for the CPUs inflate the timings",
            },
            "msa_time_relative_to_vjm": timing["msa"] / timing["vjm"]
            if timing["vjm"] > 0
            else None,
            "msa_solver_time_s": solver_times or None,
            "poses_per_s": {m: 4 * n_ok / timing[m] if timing[m] > 0 else None for m in timing},
            "max_vjm_msa_difference_m": max_diff,
            "max_vjm_msa_difference_per_map_m": {
                k: (float(np.max(d.deflection[d.valid])) if d.valid.any() else None)
                for k, d in diffs.items()
            },
            "max_vjm_msa_relative_difference": max_rel,
            "max_vjm_msa_stiffness_relative_difference": (
                float(np.nanmax(k_rel)) if np.isfinite(k_rel).any() else None
            ),
            "agreement_threshold": AGREEMENT_THRESHOLD,
            "agreement_note": AGREEMENT_NOTE,
            "condition_number": cond_summary,
            "maps": {
                k: {
                    key: val
                    for key, val in m.describe().items()
                    if key not in ("method", "solver", "name")
                }
                for k, m in vjm.items()
            },
            "rotation_max_rad": {
                k: float(np.nanmax(v)) if n_ok else None
                for k, (_, v) in rotation_rows(vjm, force).items()
            },
            "authors_grid_ranges_mm": reference_ranges(robot),
            "paper": PAPER_REFERENCE,
            "claims": paper_claims(robot, vjm, method="vjm") if n_ok else None,
            "figures_time_s": t_fig,
        }
        summary["files"] = [*folder.writes, MARKER]
        folder.write_text("summary.md", summary_markdown(summary))
        return folder.finish(jsonable(summary))
    finally:
        folder.release()  # after finish (which released it), a no-op
