"""The paper's reproduction: ``parastiff paper``, its summary and the claims of §VI.

Everything specific to the reproduced paper (the Tripteron of its §II, the loads of its
Figs. 4–6, its qualitative claims and the numbers it printed) lives here; the generic maps,
grids and figures are in :mod:`parastiff.maps` and :mod:`parastiff.plotting`.

* :func:`run_paper` — computes the four maps of Figs. 4a–c and 5 with VJM and MSA, their
  difference (Fig. 6), the timings of §VII and the claims, and writes :data:`PAPER_FILES`.
* :func:`paper_claims` — measures the claims of §VI on computed maps.
* :func:`summary_markdown` — the human-readable ``summary.md``.
"""

from __future__ import annotations

import os
import platform
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from ._output import MARKER, OutputFolder
from ._paper_summary import _jsonable, summary_markdown
from .maps import (
    FLAGS,
    LEG_NAMES,
    DeflectionMap,
    Grid,
    _method_kwargs,
    deflection_map,
    pose_flags,
    worst_case_map,
)

__all__ = [
    "AGREEMENT_NOTE",
    "AGREEMENT_THRESHOLD",
    "PAPER_FILES",
    "PAPER_LOADS",
    "PAPER_REFERENCE",
    "PAPER_SOLVER",
    "leg_distances",
    "paper_claims",
    "paper_files",
    "reference_ranges",
    "rotation_rows",
    "run_paper",
    "stiffness_agreement",
    "summary_markdown",
]

#: The files ``parastiff paper`` writes (a stable interface).
PAPER_FILES: tuple[str, ...] = (
    "fig4a.png",
    "fig4b.png",
    "fig4c.png",
    "fig5.png",
    "fig6.png",
    "slices_fx.png",
    "slices_fy.png",
    "slices_fz.png",
    "slices_worst.png",
    "slices_diff.png",
    "rotation.png",
    "ellipsoids.png",
    "maps.npz",
    "map_fx.csv",
    "map_fy.csv",
    "map_fz.csv",
    "map_worst.csv",
    "summary.md",
    "summary.json",
)

#: The loads of Figs. 4a–c: map name -> (figure file stem, wrench at 1000 N).
PAPER_LOADS: dict[str, tuple[str, np.ndarray]] = {
    "fx": ("fig4a", np.array([1000.0, 0, 0, 0, 0, 0])),
    "fy": ("fig4b", np.array([0, 1000.0, 0, 0, 0, 0])),
    "fz": ("fig4c", np.array([0, 0, 1000.0, 0, 0, 0])),
}

#: The MSA solver of ``parastiff paper`` (``--solver``'s default): the sparse LU of each leg's
#: aggregated system, the paper's formulation. The serial-chain condensation ("chain") is the
#: same algebra as VJM and, with one element per link, the same arithmetic: comparing VJM
#: with it would show 0.
PAPER_SOLVER = "sparse"

#: The agreement of VJM and MSA: their stiffness matrices differ by less than this, relative,
#: at every regular pose — ``max|K_MSA − K_VJM| / max|K_VJM|`` over the 36 entries of one
#: pose (docs/paper.md, "How VJM and MSA are compared"; what the tests hold every method to).
#: It is a bound on K, not on the deflections: ``t = K⁻¹ w`` amplifies K's relative difference
#: by up to about K's condition number, so the relative deflection difference of Fig. 6 may
#: exceed it.
AGREEMENT_THRESHOLD = 1e-11

#: What the agreement figures of summary.json measure (the explanation is docs/paper.md's).
AGREEMENT_NOTE = (
    "max_vjm_msa_stiffness_relative_difference: per regular point max|K_MSA - K_VJM| / "
    "max|K_VJM| over the 36 entries of K, largest over the grid; the threshold "
    "agreement_threshold applies to it. max_vjm_msa_difference_m: |d_VJM - d_MSA| in m, d = "
    "[dx, dy, dz], the paper's Fig. 6 measure (largest over the grid and the four loads). "
    "max_vjm_msa_relative_difference: |d_VJM - d_MSA| / |d_VJM| per point (fig6.png), larger "
    "than K's by up to about cond(K); no threshold. See docs/paper.md, 'How VJM and MSA are "
    "compared'"
)

#: What the paper (§VII, Fig. 6) and the maps published with the authors' code report.
PAPER_REFERENCE: dict[str, Any] = {
    "time_s": {"vjm": 97.0, "msa": 4.5},
    "time_note": "the authors' Python code over the whole workspace, average of 100 runs; "
    "§VII: '1 minute and 37 seconds' for VJM, '4.5 seconds' for MSA",
    "msa_time_relative_to_vjm": 4.5 / 97.0,
    "max_vjm_msa_difference_m": 1e-15,
    "map_ranges_mm": {"axis_1000N": [1.10, 1.40], "fxyz_1000N": [2.0, 2.6]},
    "map_ranges_note": "colour bars of the maps published with the authors' code, 9³ grid "
    "0.1…0.9 m: 1000 N along one axis, and the force (1000, 1000, 1000) N",
}


def leg_distances(points: Any) -> np.ndarray:
    """Distance (m) of each point from each leg's actuator line, shape ``(N, 3)``, legs X, Y, Z.

    Actuator lines of the Tripteron (SPEC §2): X: ``y = 1, z = 0``; Y: ``x = 0, z = 1``;
    Z: ``x = 0, y = 0``.
    """
    p = np.atleast_2d(np.asarray(points, dtype=float))
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    return np.stack([np.hypot(y - 1.0, z), np.hypot(x, z - 1.0), np.hypot(x, y)], axis=1)


# --------------------------------------------------------------------------------------
# parastiff paper
# --------------------------------------------------------------------------------------
def _compute_all(
    robot: Any,
    g: Grid,
    method: str,
    solver: str | None,
    force: float,
    prog: Any,
    chunk: int,
) -> dict[str, DeflectionMap]:
    maps: dict[str, DeflectionMap] = {}
    for key, (_, w) in PAPER_LOADS.items():
        if prog is not None:
            prog.stage(f"{method} {key}")
        maps[key] = deflection_map(
            robot,
            g,
            w * (force / 1000.0),
            method=method,
            solver=solver,
            chunk_size=chunk,
            progress=prog,
            name=key,
        )
    if prog is not None:
        prog.stage(f"{method} worst")
    maps["worst"] = worst_case_map(
        robot, g, force, method=method, solver=solver, chunk_size=chunk, progress=prog, name="worst"
    )
    return maps


def _load_average() -> float | None:
    try:
        return float(os.getloadavg()[0])
    except (AttributeError, OSError):  # not available on this platform
        return None


def paper_files(figures: bool = True) -> tuple[str, ...]:
    """The files one ``parastiff paper`` run writes (without the PNGs if not ``figures``)."""
    return tuple(f for f in PAPER_FILES if figures or not f.endswith(".png"))


def _difference_maps(
    vjm: dict[str, DeflectionMap], msa: dict[str, DeflectionMap], g: Grid, force: float
) -> tuple[dict[str, DeflectionMap], DeflectionMap, DeflectionMap]:
    """Per-load VJM − MSA maps, and their maxima over the loads: absolute (m) and relative."""
    diffs = {k: vjm[k].difference(msa[k]) for k in vjm}
    ok = np.all([d.valid for d in diffs.values()], axis=0)
    absolute = np.full(g.size, np.nan)
    relative = np.full(g.size, np.nan)
    if ok.any():
        absolute[ok] = np.max([d.deflection[ok] for d in diffs.values()], axis=0)
        relative[ok] = np.max([diffs[k].deflection[ok] / vjm[k].deflection[ok] for k in vjm], 0)
    flags = np.where(ok, "ok", vjm["worst"].flags)

    def as_map(values: np.ndarray, load: str, name: str) -> DeflectionMap:
        nan = np.full((g.size, 6), np.nan)
        return DeflectionMap(g.points, nan, values, flags, "vjm-msa", None, load, grid=g, name=name)

    loads = f"max over the four {force:g} N loads"
    return (
        diffs,
        as_map(absolute, f"{loads} of |VJM − MSA|", "diff"),
        as_map(relative, f"{loads} of |VJM − MSA| / |VJM|", "reldiff"),
    )


def stiffness_agreement(
    robot: Any, points: Any, solver: str = PAPER_SOLVER, chunk: int = 100_000
) -> np.ndarray:
    """Per point, ``max|K_MSA − K_VJM| / max|K_VJM|`` over the 36 entries of K, shape ``(N,)``.

    The measure :data:`AGREEMENT_THRESHOLD` bounds; both K from the core (``robot.stiffness``
    with ``method="vjm"`` and with ``method="msa"``, ``solver``), at regular points only
    (``points`` must be regular). Computed ``chunk`` points at a time.
    """
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    out = np.empty(pts.shape[0])
    for i in range(0, pts.shape[0], chunk):
        p = pts[i : i + chunk]
        k_vjm = np.asarray(robot.stiffness(p, method="vjm"), dtype=float).reshape(-1, 6, 6)
        k_msa = np.asarray(robot.stiffness(p, method="msa", solver=solver), dtype=float)
        diff = np.abs(k_msa.reshape(-1, 6, 6) - k_vjm).max(axis=(1, 2))
        out[i : i + chunk] = diff / np.abs(k_vjm).max(axis=(1, 2))
    return out


def _condition(robot: Any, g: Grid, valid: np.ndarray) -> tuple[np.ndarray, dict | None]:
    """Condition number of K (VJM) per point and its range (not part of the timings)."""
    cond = np.full(g.size, np.nan)
    if hasattr(robot, "condition_number") and valid.any():
        cond[valid] = np.asarray(robot.condition_number(g.points[valid], method="vjm"), float)
    if not np.isfinite(cond).any():
        return cond, None
    i_hi, i_lo = int(np.nanargmax(cond)), int(np.nanargmin(cond))
    return cond, {
        "max": float(cond[i_hi]),
        "max_at": g.points[i_hi].tolist(),
        "min": float(cond[i_lo]),
        "min_at": g.points[i_lo].tolist(),
        "note": "2-norm condition number of K (VJM) over the regular points; K mixes N/m "
        "and N*m/rad, so the value depends on the unit of length",
    }


def reference_ranges(robot: Any) -> dict[str, Any]:
    """Deflection ranges on the authors' 9³ grid 0.1…0.9 m under their published loads (mm).

    The loads of the colour bars published with the authors' code: 1000 N along each axis
    and the force (1000, 1000, 1000) N; computed with VJM (MSA agrees, see Fig. 6).
    """
    g = Grid.paper()
    loads = {
        "fx": [1000.0, 0, 0, 0, 0, 0],
        "fy": [0, 1000.0, 0, 0, 0, 0],
        "fz": [0, 0, 1000.0, 0, 0, 0],
        "fxyz": [1000.0, 1000.0, 1000.0, 0, 0, 0],
    }
    out: dict[str, Any] = {}
    for key, w in loads.items():
        m = deflection_map(robot, g, w, name=key)
        v = m.deflection[m.valid]
        out[key] = {
            "load": m.load,
            "points_ok": int(v.size),
            "min_mm": float(v.min() * 1e3) if v.size else None,
            "max_mm": float(v.max() * 1e3) if v.size else None,
        }
    return out


def _arrays(results: dict, g: Grid, diff: DeflectionMap, rel: DeflectionMap, k_rel, cond, force):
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


def rotation_rows(vjm: dict[str, DeflectionMap], force: float) -> dict[str, tuple[str, Any]]:
    """Rotation norms (rad) under the loads of Figs. 4a–c, and the largest over all directions.

    The twist is linear in the load, so the rotations under ``force`` along X, Y and Z are
    the columns of ``force · C_rt`` (``C_rt`` the rotation-from-force block of ``K⁻¹``):
    the largest rotation over all force directions of that magnitude is the largest
    singular value of the 3×3 matrix of those three rotations — from the maps' twists,
    unlike the rotation under Fig. 5's worst-deflection direction, which is not unique
    where two compliances are equal.
    """
    rows = {k: (vjm[k].load, np.linalg.norm(vjm[k].twists[:, 3:], axis=1)) for k in PAPER_LOADS}
    cols = np.stack([vjm[k].twists[:, 3:] for k in PAPER_LOADS], axis=2)  # (N, 3 rot, 3 loads)
    ok = np.all(np.isfinite(cols), axis=(1, 2))
    worst = np.full(ok.size, np.nan)
    worst[ok] = np.linalg.norm(cols[ok], ord=2, axis=(1, 2))
    rows["any"] = (f"largest over all directions, |F| = {force:g} N", worst)
    return rows


def _write_figures(
    folder: OutputFolder,
    robot: Any,
    g: Grid,
    vjm: dict[str, DeflectionMap],
    diff: DeflectionMap,
    rel: DeflectionMap,
    force: float,
) -> None:
    from . import plotting

    for key, (fig, _) in PAPER_LOADS.items():
        title = f"Fig. {fig[3:]}: deflection under {vjm[key].load} (VJM = MSA)"
        folder.write(f"{fig}.png", lambda p, k=key, t=title: vjm[k].plot(p, title=t))
        folder.write(f"slices_{key}.png", lambda p, k=key: vjm[k].plot_slices(p))
    title = f"Fig. 5: maximum deflection, |F| = {force:g} N in any direction"
    folder.write("fig5.png", lambda p: vjm["worst"].plot(p, title=title))
    folder.write("slices_worst.png", lambda p: vjm["worst"].plot_slices(p))
    # Fig. 6 shows the deflection difference relative to the deflection (dimensionless), not
    # in m; the agreement threshold bounds K, not this (docs/paper.md), so it is not drawn.
    style: dict[str, Any] = {"unit": "1", "log": True, "cmap": "magma"}
    style["label"] = "|d_VJM − d_MSA| / |d_VJM| (dimensionless)"
    v, a = rel.deflection[rel.valid], diff.deflection[diff.valid]
    big = f"largest {v.max():.2g} (absolute {a.max():.2g} m)" if v.size else "no regular point"
    title = (
        "Fig. 6: VJM − MSA deflection difference relative to the deflection, d = [dx, dy, dz]"
        f"\nmax over the 4 loads per point; {big}"
    )
    folder.write("fig6.png", lambda p: plotting.scatter3d(rel, p, title=title, **style))
    title = f"|d_VJM − d_MSA| / |d_VJM| (dimensionless), z-slices; {big}"
    folder.write("slices_diff.png", lambda p: plotting.slices(rel, p, title=title, **style))
    rows = rotation_rows(vjm, force)
    title = (
        f"Platform rotation |[rx, ry, rz]| under the loads of Figs. 4a-c and any |F| = {force:g} N"
    )
    title += " (VJM); grey: singular"
    folder.write("rotation.png", lambda p: plotting.rotation_slices(rows, g, p, title=title))
    pts = np.array(
        [[0.5, 0.5, 0.5], [0.2, 0.2, 0.8], [0.8, 0.2, 0.2], [0.2, 0.8, 0.2], [0.8, 0.8, 0.8]]
    )
    folder.write("ellipsoids.png", lambda p: plotting.ellipsoids(robot, pts, p, force=force))


def run_paper(
    robot: Any,
    g: Grid,
    out: Path,
    *,
    solver: str | None = None,
    force: float = 1000.0,
    figures: bool = True,
    quiet: bool = True,
    paper_grid: bool = False,
    compare_solvers: bool = False,
) -> dict[str, Any]:
    """Runs the paper's reproduction into ``out``; returns the summary (as in summary.json).

    ``solver`` is the MSA solver, :data:`PAPER_SOLVER` if ``None``.

    Files are written through :class:`parastiff._output.OutputFolder`: each one atomically,
    ``summary.json`` last, stale outputs of an earlier run removed.
    """
    import parastiff as ps

    # The CLI's progress bar and parameter dump; imported here because the CLI imports us.
    from .cli import Progress, _chunk, robot_parameters

    if solver is None:
        solver = PAPER_SOLVER
    regular = g.points[pose_flags(robot, g.points) == 0][:1]
    if not regular.size:
        raise ValueError(
            f"the grid has no regular point (all {g.size} points are singular or unreachable)"
        )
    folder = OutputFolder(out, produces=PAPER_FILES, writes=paper_files(figures), command="paper")
    folder.begin()
    load_before = _load_average()
    # warm-up (one pose each) so one-time costs are not charged to a method
    robot.stiffness(regular, method="vjm")
    robot.stiffness(regular, method="msa", **({"solver": solver} if solver else {}))
    prog = Progress(8 * g.size, enabled=not quiet)
    results: dict[str, dict[str, DeflectionMap]] = {}
    timing: dict[str, float] = {}
    for method in ("vjm", "msa"):
        t0 = time.perf_counter()
        results[method] = _compute_all(robot, g, method, solver, force, prog, _chunk(g.size))
        timing[method] = time.perf_counter() - t0
    solver_times: dict[str, float] = {}
    if compare_solvers:
        w = PAPER_LOADS["fx"][1] * (force / 1000.0)
        for sol in ps.SOLVERS:
            prog.stage(f"msa {sol} fx")
            m = deflection_map(robot, g, w, method="msa", solver=sol, chunk_size=_chunk(g.size))
            solver_times[sol] = m.time_s
        solver_times["vjm"] = deflection_map(robot, g, w, method="vjm").time_s
    prog.close()
    vjm = results["vjm"]
    diffs, diff, rel = _difference_maps(vjm, results["msa"], g, force)
    cond, cond_summary = _condition(robot, g, vjm["worst"].valid)
    k_rel = np.full(g.size, np.nan)  # the measure the agreement threshold bounds (not timed)
    ok_points = vjm["worst"].valid & results["msa"]["worst"].valid
    if ok_points.any():
        k_rel[ok_points] = stiffness_agreement(robot, g.points[ok_points], solver, _chunk(g.size))

    for key, m in vjm.items():
        folder.write(f"map_{key}.csv", m.to_csv)
    arrays = _arrays(results, g, diff, rel, k_rel, cond, force)
    folder.write("maps.npz", lambda p: np.savez_compressed(p, **arrays))
    t_fig = time.perf_counter()
    if figures:
        if not quiet:
            print("writing figures ...", file=sys.stderr)
        _write_figures(folder, robot, g, vjm, diff, rel, force)
    t_fig = time.perf_counter() - t_fig

    counts = vjm["worst"].counts
    n_ok = counts["ok"]
    valid = diff.valid
    max_diff = float(np.max(diff.deflection[valid])) if valid.any() else None
    max_rel = float(np.max(rel.deflection[valid])) if valid.any() else None
    summary: dict[str, Any] = {
        "parastiff_version": getattr(ps, "__version__", "unknown"),
        "python": platform.python_version(),
        "machine": platform.machine(),
        "grid_points": g.size,
        "grid": {
            **g.describe(),
            "paper_grid": paper_grid,
            "includes_boundary": bool(np.isclose(g.x.min(), 0) and np.isclose(g.x.max(), 1)),
        },
        "point_flags": counts,
        "parameters": robot_parameters(robot),
        "force_N": force,
        "solver": solver or "default",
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
        "msa_time_relative_to_vjm": timing["msa"] / timing["vjm"] if timing["vjm"] > 0 else None,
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
    return folder.finish(_jsonable(summary))


# --------------------------------------------------------------------------------------
# The paper's qualitative claims (§VI), measured
# --------------------------------------------------------------------------------------
def _ranks(a: np.ndarray) -> np.ndarray:
    order = np.argsort(a, kind="stable")
    r = np.empty(a.size)
    r[order] = np.arange(a.size, dtype=float)
    # average ranks over ties
    _, inv, cnt = np.unique(a, return_inverse=True, return_counts=True)
    sums = np.bincount(inv, weights=r)
    return (sums / cnt)[inv]


def _distance_dependence(defl: np.ndarray, dist: np.ndarray) -> dict[str, Any]:
    """How much of the variation of ``defl`` a function of ``dist`` alone explains."""
    key = np.round(dist, 9)
    _, inv, cnt = np.unique(key, return_inverse=True, return_counts=True)
    means = np.bincount(inv, weights=defl) / cnt
    resid = defl - means[inv]
    ss_tot = float(np.sum((defl - defl.mean()) ** 2))
    eta2 = 1.0 - float(np.sum(resid**2)) / ss_tot if ss_tot > 0 else 1.0
    spread = np.zeros(cnt.size)
    np.maximum.at(spread, inv, np.abs(resid))
    rd, rv = _ranks(dist), _ranks(defl)
    rho = float(np.corrcoef(rd, rv)[0, 1]) if rd.std() > 0 and rv.std() > 0 else float("nan")
    return {
        "variance_explained_by_distance": eta2,
        "spearman_rho": rho,
        "distance_groups": int(cnt.size),
        "max_abs_deviation_within_equal_distance_m": float(spread.max()),
        "mean_deflection_m": float(defl.mean()),
    }


def paper_claims(
    robot: Any,
    maps: dict[str, DeflectionMap],
    *,
    method: str | None = None,
    threshold: float = 0.9,
    gap_tolerance: float = 1e-3,
) -> dict[str, Any]:
    """Checks the paper's §VI claims on measured maps.

    ``maps`` holds ``"fx"``, ``"fy"``, ``"fz"`` (1000 N along +X, +Y, +Z) and ``"worst"``
    maps of the same points. Returns a JSON-friendly dict:

    * ``claim1`` — "for a force along axis j the deflection depends only on the distance from
      leg j's actuator line": per axis, the share of the deflection's variance explained by
      that distance (the correlation ratio η² over groups of equal distance), the Spearman
      rank correlation with the distance and the largest deviation among points of equal
      distance. It ``holds`` if η² ≥ ``threshold`` for every axis.
    * ``claim2`` — "the worst-case point is the one farthest from the Y and Z actuator lines":
      the arg-max of the worst-case map against the regular point(s) maximising
      ``r_Y² + r_Z²``. ``exact`` if the arg-max is such a point; it ``holds`` if it is exact
      or the deflection there is within ``gap_tolerance`` (relative) of the maximum (the
      farthest point of the cube, (1, 1, 0), is on leg X's actuator line, hence singular, so
      on the boundary grid the maximum sits next to it).
    * ``equal_points`` — the remark that (1,0,0), (1,0,1) and (1,1,1) (each 1 m from two
      actuator lines and √2 m from the third) have equal worst-case deflection, evaluated
      through ``robot.max_deflection`` when the points are regular.
    """
    out: dict[str, Any] = {}
    per_axis = {}
    for j, key in enumerate(("fx", "fy", "fz")):
        m = maps[key]
        v = m.valid
        dist = leg_distances(m.points[v])[:, j]
        res = _distance_dependence(m.deflection[v], dist)
        imax = int(np.argmax(m.deflection[v]))
        res["max_at"] = [float(c) for c in m.points[v][imax]]
        res["distance_at_max_m"] = float(dist[imax])
        res["largest_distance_m"] = float(dist.max())
        res["leg"] = LEG_NAMES[j]
        res["holds"] = bool(res["variance_explained_by_distance"] >= threshold)
        per_axis[key] = res
    out["claim1"] = {
        "statement": (
            "for a force along axis j the deflection depends only on the distance "
            "from leg j's actuator line"
        ),
        "threshold_variance_explained": threshold,
        "per_axis": per_axis,
        "holds": all(r["holds"] for r in per_axis.values()),
    }

    w = maps["worst"]
    v = w.valid
    pv = w.points[v]
    d = leg_distances(pv)
    score = d[:, 1] ** 2 + d[:, 2] ** 2
    far = np.flatnonzero(score >= score.max() - 1e-9)
    imax = int(np.argmax(w.deflection[v]))
    worst_max = float(w.deflection[v][imax])
    far_defl = w.deflection[v][far]
    best_far = far[int(np.argmax(far_defl))]
    rank = int(np.count_nonzero(score > score[imax] + 1e-12))
    far_max = float(w.deflection[v][best_far])
    gap = (worst_max - far_max) / worst_max
    exact = bool(imax in set(far.tolist()) or gap <= 1e-12)
    out["claim2"] = {
        "statement": "the worst-case point is the one farthest from the Y and Z actuator lines",
        "worst_point": [float(c) for c in pv[imax]],
        "worst_deflection_m": worst_max,
        "worst_point_distances_m": {
            "X": float(d[imax, 0]),
            "Y": float(d[imax, 1]),
            "Z": float(d[imax, 2]),
        },
        "farthest_points": [[float(c) for c in pv[i]] for i in far],
        "farthest_point_deflection_m": far_max,
        "points_farther_than_worst_point": rank,
        "distance_worst_to_farthest_m": float(np.min(np.linalg.norm(pv[far] - pv[imax], axis=1))),
        "relative_gap": gap,
        "gap_tolerance": gap_tolerance,
        "exact": exact,
        "holds": bool(exact or gap <= gap_tolerance),
    }

    pts = np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [1.0, 1.0, 1.0]])
    codes = pose_flags(robot, pts)
    eq: dict[str, Any] = {
        "statement": "(1,0,0), (1,0,1) and (1,1,1) have equal worst-case deflection",
        "points": pts.tolist(),
        "flags": [FLAGS[c] for c in codes],
        "distances_m": leg_distances(pts).tolist(),
    }
    if np.all(codes == 0):
        force = float(w.force if w.force is not None else 1000.0)
        kw = _method_kwargs(method or w.method, w.solver)
        vals = np.asarray(robot.max_deflection(pts, force=force, **kw), dtype=float).reshape(-1)
        spread = float((vals.max() - vals.min()) / vals.max())
        eq.update(
            deflection_m=vals.tolist(),
            relative_spread=spread,
            holds=bool(spread <= 1e-9),
        )
    else:
        eq.update(deflection_m=None, relative_spread=None, holds=None)
    out["equal_points"] = eq
    return out
