"""Figures of deflection maps (matplotlib).

Figures are built on ``matplotlib.figure.Figure`` directly (no ``pyplot`` state), so saving
files works headless with the Agg canvas and a returned figure displays in notebooks.

* :func:`scatter3d` — the paper's Figs. 4–6: a 3-D scatter of the grid points coloured by
  deflection (mm by default), a colour bar, the load in the title. Flagged (singular or
  unreachable) points are drawn as small grey crosses and are not part of the colour scale.
* :func:`slices` — heat maps of the deflection on z-slices of the grid, one shared colour
  scale, so the inside of the cube is visible.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .maps import DeflectionMap

__all__ = ["UNITS", "scatter3d", "slices"]

#: Display units: name -> scale from metres.
UNITS: dict[str, float] = {"m": 1.0, "mm": 1e3, "um": 1e6}


def _figure(figsize: tuple[float, float]) -> Any:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Any, path: str | Path | None, dpi: int) -> None:
    if path is not None:
        fig.savefig(Path(path), dpi=dpi)


def _label(unit: str, what: str = "deflection") -> str:
    return f"{what} [{'µm' if unit == 'um' else unit}]"


def scatter3d(
    m: DeflectionMap,
    path: str | Path | None = None,
    *,
    title: str | None = None,
    ax: Any = None,
    unit: str = "mm",
    cmap: str = "viridis",
    label: str = "deflection",
    show_flagged: bool = True,
    dpi: int = 100,
) -> Any:
    """3-D scatter of ``m``'s points coloured by deflection; returns the Figure.

    Parameters
    ----------
    m : DeflectionMap
        The map.
    path : path, optional
        Where to save (format from the suffix, e.g. ``.png``).
    title : str, optional
        Defaults to the map's load and method.
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        Draw into an existing 3-D axes instead of a new figure.
    unit : {"mm", "m", "um"}
        Colour-bar unit (values are stored in m).
    """
    if unit not in UNITS:
        raise ValueError(f"unknown unit {unit!r}: expected one of {sorted(UNITS)}")
    if ax is None:
        fig = _figure((7.2, 6.0))
        ax = fig.add_subplot(projection="3d")
    else:
        fig = ax.figure
    v = m.valid
    n = max(int(v.sum()), 1)
    size = float(np.clip(2500.0 / n ** (2.0 / 3.0), 3.0, 60.0))
    p = m.points
    vals = m.deflection[v] * UNITS[unit]
    sc = ax.scatter(
        p[v, 0], p[v, 1], p[v, 2], c=vals, cmap=cmap, s=size, depthshade=False, linewidths=0
    )
    if show_flagged and (~v).any():
        ax.scatter(
            p[~v, 0],
            p[~v, 1],
            p[~v, 2],
            c="0.6",
            marker="x",
            s=size * 1.5,
            linewidths=0.8,
            depthshade=False,
            label=f"singular / unreachable ({int((~v).sum())}, not in colour scale)",
        )
        ax.legend(loc="upper left", fontsize=7, frameon=False)
    cb = fig.colorbar(sc, ax=ax, shrink=0.7, pad=0.08)
    cb.set_label(_label(unit, label))
    if unit == "m":
        cb.formatter.set_powerlimits((-2, 2))
        cb.update_ticks()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title if title is not None else f"{m.load} ({m.method.upper()})", fontsize=10)
    _save(fig, path, dpi)
    return fig


def slices(
    m: DeflectionMap,
    path: str | Path | None = None,
    *,
    title: str | None = None,
    max_panels: int = 9,
    unit: str = "mm",
    cmap: str = "viridis",
    label: str = "deflection",
    dpi: int = 100,
) -> Any:
    """Heat maps (x horizontal, y vertical) of the deflection on up to ``max_panels`` z-slices.

    Needs ``m.grid``; flagged points are grey. All panels share one colour scale.
    """
    if m.grid is None:
        raise ValueError("slices need a map computed on a Grid (m.grid is None)")
    if unit not in UNITS:
        raise ValueError(f"unknown unit {unit!r}: expected one of {sorted(UNITS)}")
    import matplotlib as mpl

    g = m.grid
    nx, ny, nz = g.shape
    vals = np.where(m.valid, m.deflection * UNITS[unit], np.nan).reshape(nx, ny, nz)
    ks = np.unique(np.round(np.linspace(0, nz - 1, min(nz, max_panels))).astype(int))
    cols = int(np.ceil(np.sqrt(ks.size)))
    rows = int(np.ceil(ks.size / cols))
    fig = _figure((3.0 * cols + 1.2, 2.8 * rows + 0.6))
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    finite = vals[np.isfinite(vals)]
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    cm = mpl.colormaps[cmap].with_extremes(bad="0.8")

    def edges(a: np.ndarray) -> np.ndarray:
        if a.size == 1:
            return np.array([a[0] - 0.5, a[0] + 0.5])
        mid = 0.5 * (a[1:] + a[:-1])
        return np.concatenate([[2 * a[0] - mid[0]], mid, [2 * a[-1] - mid[-1]]])

    xe, ye = edges(g.x), edges(g.y)
    im = None
    for ax, k in zip(axes, ks):
        im = ax.pcolormesh(
            xe, ye, np.ma.masked_invalid(vals[:, :, k].T), cmap=cm, vmin=vmin, vmax=vmax
        )
        ax.set_title(f"z = {g.z[k]:.3g} m", fontsize=9)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        ax.set_xlabel("x [m]", fontsize=8)
        ax.set_ylabel("y [m]", fontsize=8)
    for ax in axes[ks.size :]:
        ax.set_visible(False)
    if im is not None:
        cb = fig.colorbar(im, ax=axes.tolist(), shrink=0.8)
        cb.set_label(_label(unit, label))
        if unit == "m":
            cb.formatter.set_powerlimits((-2, 2))
            cb.update_ticks()
    fig.suptitle(
        title
        if title is not None
        else f"{m.load} ({m.method.upper()}), z-slices; grey: singular/unreachable",
        fontsize=10,
    )
    _save(fig, path, dpi)
    return fig
