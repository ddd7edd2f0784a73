"""The platform's rotation on z-slices of a grid: one row of panels per load."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .figure_style import (
    cell_edges,
    colour_norm,
    new_figure,
    point_label,
    save_figure,
    slice_indices,
)

if TYPE_CHECKING:
    from ..grids import Grid
    from ..map_result import DeflectionMap

__all__ = ["rotation_slices", "rotations"]


def rotations(maps: dict[str, DeflectionMap]) -> dict[str, tuple[str, np.ndarray]]:
    """Rotation rows for :func:`rotation_slices`: ``name -> (load, ‖[rx, ry, rz]‖ in rad)``.

    One row per map, the norm of its twists' rotation part (NaN at flagged points).
    """
    return {
        k: (m.load, np.where(m.valid, np.linalg.norm(m.twists[:, 3:], axis=1), np.nan))
        for k, m in maps.items()
    }


def rotation_slices(
    rows: dict[str, tuple[str, np.ndarray]],
    grid: Grid,
    path: str | Path | None = None,
    *,
    n_slices: int = 3,
    cmap: str = "cividis",
    title: str | None = None,
    dpi: int = 100,
) -> Any:
    """Rotations of the platform (mrad) on z-slices of ``grid``, one row per entry of ``rows``.

    ``rows`` maps a short name to ``(label, values)``, ``values`` in rad per grid point (NaN
    where flagged; e.g. from :func:`rotations`). Each row has its own colour scale and
    ``n_slices`` z-slices, among them the one holding the row's maximum, which is marked.
    """
    import matplotlib as mpl

    if not rows:
        raise ValueError("rotation_slices needs at least one row")
    nx, ny, nz = grid.shape
    points = grid.points
    ncol = min(nz, n_slices)
    fig = new_figure((3.0 * ncol + 1.6, 2.8 * len(rows) + 0.8))
    axes = fig.subplots(len(rows), ncol, squeeze=False)
    cm = mpl.colormaps[cmap].with_extremes(bad="0.8")
    xe, ye = cell_edges(grid.x), cell_edges(grid.y)
    for r, (row, (key, (label, values))) in enumerate(zip(axes, rows.items())):
        rot = np.asarray(values, dtype=float).reshape(-1) * 1e3
        if rot.size != grid.size:
            raise ValueError(f"row {key!r} has {rot.size} values for {grid.size} grid points")
        vals = rot.reshape(nx, ny, nz)
        norm = colour_norm(rot, False, None)
        imax = int(np.nanargmax(rot)) if np.isfinite(rot).any() else None
        ks = slice_indices(nz, n_slices, [] if imax is None else [imax % nz])
        im = None
        for c, (ax, k) in enumerate(zip(row, ks)):
            im = ax.pcolormesh(xe, ye, np.ma.masked_invalid(vals[:, :, k].T), cmap=cm, norm=norm)
            text = f"{key}: z = {grid.z[k]:.3g} m"
            if imax is not None and imax % nz == k:
                pt = points[imax]
                ax.plot(pt[0], pt[1], "^", ms=8, mfc="tab:red", mec="k", ls="none")
                text += f"\n▲ max {rot[imax]:.3g} mrad at {point_label(pt)}"
            ax.set_title(text, fontsize=8)
            ax.set_aspect("equal")
            ax.tick_params(labelsize=6)
            if r == len(rows) - 1:
                ax.set_xlabel("x [m]", fontsize=7)
            if c == 0:
                ax.set_ylabel("y [m]", fontsize=7)
        cb = fig.colorbar(im, ax=row.tolist(), shrink=0.85)
        cb.set_label(f"rotation [mrad]\n{label}", fontsize=7)
    fig.suptitle(
        title
        if title is not None
        else "Platform rotation |[rx, ry, rz]|, z-slices; grey: singular/unreachable",
        fontsize=10,
    )
    save_figure(fig, path, dpi)
    return fig
