"""The measures a paper run reports: VJM against MSA, the condition of K, the rotations and
the deflection ranges on the authors' grid.

* :func:`difference_maps` — the VJM − MSA deflection maps of Fig. 6 (absolute, m, and relative).
* :func:`stiffness_agreement` — ``max|K_MSA − K_VJM| / max|K_VJM|`` per point, the measure
  :data:`~parastiff.paper.reference.AGREEMENT_THRESHOLD` bounds.
* :func:`condition` — the condition number of K (VJM) per point and its range.
* :func:`rotation_rows` — the platform's rotation under the loads of Figs. 4a–c.
* :func:`reference_ranges` — the deflection ranges on the authors' 9³ grid.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._parastiff import Tripteron
from ..grids import Grid
from ..map_result import DeflectionMap
from ..maps import deflection_map
from ..methods import method_kwargs
from .reference import PAPER_LOADS, PAPER_SOLVER

__all__ = [
    "condition",
    "difference_maps",
    "reference_ranges",
    "rotation_rows",
    "stiffness_agreement",
]


def difference_maps(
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
    robot: Tripteron, points: Any, solver: str = PAPER_SOLVER, chunk: int = 100_000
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
        k_msa = np.asarray(robot.stiffness(p, **method_kwargs("msa", solver)), dtype=float)
        diff = np.abs(k_msa.reshape(-1, 6, 6) - k_vjm).max(axis=(1, 2))
        out[i : i + chunk] = diff / np.abs(k_vjm).max(axis=(1, 2))
    return out


def condition(robot: Tripteron, g: Grid, valid: np.ndarray) -> tuple[np.ndarray, dict | None]:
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


def reference_ranges(robot: Tripteron) -> dict[str, Any]:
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
