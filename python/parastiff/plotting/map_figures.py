"""Figures of deflection maps (matplotlib).

Figures are built on ``matplotlib.figure.Figure`` directly (no ``pyplot`` state), so saving
files works headless with the Agg canvas and a returned figure displays in notebooks.

* :func:`scatter3d` — the paper's Figs. 4–6: a 3-D scatter of the grid points coloured by
  deflection (mm by default), a colour bar, the load in the title. Points are small and
  semi-transparent and the octant facing the viewer is cut away, so the interior shows; the
  map's minimum and maximum are marked (value and point). Flagged (singular or
  unreachable) points are drawn as small grey crosses and are not part of the colour scale.
* :func:`slices` — heat maps of the deflection on z-slices of the grid, one shared colour
  scale, minimum and maximum marked on their slices.

``log=True`` draws a logarithmic colour scale and ``threshold=`` marks a value on the
colour bar (Fig. 6: the relative VJM − MSA difference against the 1e-11 agreement bound).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import figure_layout
from .figure_style import (
    CONSTANT_TOLERANCE,
    LOG_FLOOR,
    UNITS,
    cell_edges,
    colour_norm,
    point_label,
    save_figure,
    slice_indices,
)

if TYPE_CHECKING:
    from ..grids import Grid
    from ..map_result import DeflectionMap

__all__ = ["scatter3d", "slices"]


#: The 3-D scatter draws at most about this many grid points: beyond it, every k-th point along
#: each axis (the title says k). More points hide one another, and matplotlib's drawing time
#: grows with them: 1.5 s for the 60,000 shown points of a 41³ map, 30 times its computation.
#: The slices figure and the files keep every point; the minimum and maximum are always marked.
SCATTER_POINTS = 12_000


def _grid_stride(g: Grid, shown: int) -> int:
    """The smallest k such that every k-th point along each axis of ``g`` (with more than one
    point) leaves at most :data:`SCATTER_POINTS` of the ``shown`` points."""
    axes = sum(len(a) > 1 for a in (g.x, g.y, g.z))
    k = 1
    while axes and shown / k**axes > SCATTER_POINTS:
        k += 1
    return k


def _every_kth(g: Grid, k: int) -> np.ndarray:
    """Mask of the grid's points whose index along every axis is a multiple of ``k`` (points
    ordered x slowest, z fastest)."""
    idx = np.indices((len(g.x), len(g.y), len(g.z))).reshape(3, -1)
    return np.all(idx % k == 0, axis=0)


def _ordinal(k: int) -> str:
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


def _label(unit: str, what: str = "deflection") -> str:
    if unit == "1":
        return what
    return f"{what} [{'µm' if unit == 'um' else unit}]"


def _fmt_value(v: float, unit: str) -> str:
    return f"{v:.3g}" if unit == "1" else f"{v:.4g} {'µm' if unit == 'um' else unit}"


def _constant(m: DeflectionMap, scale: float) -> float | None:
    """The map's value (display units) if it is the same at every regular point (to
    :data:`CONSTANT_TOLERANCE`, relative), else ``None``."""
    vals = m.deflection[m.valid] * scale
    if vals.size == 0:
        return None
    lo, hi = float(vals.min()), float(vals.max())
    return float(vals.mean()) if hi - lo <= CONSTANT_TOLERANCE * max(abs(lo), abs(hi)) else None


def _extremes(m: DeflectionMap, scale: float) -> list[tuple[str, int, float]]:
    """``[("min", index, value), ("max", index, value)]`` over the regular points; none for a
    constant map (its minimum and maximum are everywhere)."""
    idx = np.flatnonzero(m.valid)
    if idx.size == 0 or _constant(m, scale) is not None:
        return []
    vals = m.deflection[idx]
    return [
        ("min", int(idx[np.argmin(vals)]), float(vals.min() * scale)),
        ("max", int(idx[np.argmax(vals)]), float(vals.max() * scale)),
    ]


def _orientation_text(m: DeflectionMap) -> str:
    """What a default title adds to the load: the platform orientation of an oriented map."""
    o = _orientation_note(m)
    return "" if o is None else f"; {o}"


def _constant_text(m: DeflectionMap, unit: str) -> str:
    """What every title of a constant map adds: its value (no extreme is marked)."""
    c = _constant(m, UNITS[unit])
    return "" if c is None else f"; constant: {_fmt_value(c, unit)} at every regular point"


def _orientation_note(m: DeflectionMap) -> str | None:
    """``"rpy = (r, p, y) rad"`` of an oriented map (``m.extra["rpy_rad"]``, else its constant
    ``m.orientation`` matrix read back as URDF roll–pitch–yaw), or ``None``."""
    rpy = m.extra.get("rpy_rad")
    if rpy is None and m.orientation is not None:
        o = np.asarray(m.orientation, dtype=float)
        if o.ndim == 3:
            if not np.all(o == o[:1]):
                return "platform orientation varies per point"
            o = o[0]
        # R = Rz(yaw) Ry(pitch) Rx(roll) (ps.rpy_matrix), read back for the label only
        rpy = [
            np.arctan2(o[2, 1], o[2, 2]),
            np.arctan2(-o[2, 0], np.hypot(o[2, 1], o[2, 2])),
            np.arctan2(o[1, 0], o[0, 0]),
        ]
    if rpy is None:
        return None
    return "rpy = (" + ", ".join(f"{float(v) + 0.0:.4g}" for v in rpy) + ") rad"


#: Marker styles of the extremes: (marker, face colour).
_EXTREME_STYLE = {"min": ("v", "tab:blue"), "max": ("^", "tab:red")}


def _colorbar(fig: Any, mappable: Any, label: str, unit: str, threshold: float | None, **kw):
    cb = fig.colorbar(mappable, **kw)
    cb.set_label(label)
    if unit == "m" and not hasattr(mappable.norm, "_scale"):
        cb.formatter.set_powerlimits((-2, 2))
        cb.update_ticks()
    if threshold is not None:
        cb.ax.axhline(threshold, color="cyan", lw=2.0)
        cb.ax.text(
            -0.3,
            threshold,
            f"threshold {threshold:g}",
            transform=cb.ax.get_yaxis_transform(),
            ha="right",
            va="center",
            fontsize=7,
            color="0.1",
            rotation=90,
        )
    return cb


def _cut_away(p: np.ndarray) -> np.ndarray:
    """Mask of points kept: all but the octant facing the default view (x high, y low, z high)."""
    mid = 0.5 * (p.min(axis=0) + p.max(axis=0))
    return ~((p[:, 0] > mid[0]) & (p[:, 1] < mid[1]) & (p[:, 2] > mid[2]))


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
    cut_away: bool = True,
    alpha: float = 0.6,
    log: bool = False,
    threshold: float | None = None,
    dpi: int = 110,
) -> Any:
    """3-D scatter of ``m``'s points coloured by deflection; returns the Figure.

    Parameters
    ----------
    m : DeflectionMap
        The map.
    path : path, optional
        Where to save (format from the suffix, e.g. ``.png``).
    title : str, optional
        Defaults to the map's load and method, with its orientation (an oriented map) and
        its value (a constant map).
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        Draw into an existing 3-D axes instead of a new figure.
    unit : {"mm", "m", "um", "1"}
        Colour-bar unit (values are stored in m; ``"1"`` for dimensionless maps).
    cut_away : bool
        Leave out the octant facing the viewer (its points are in the slices figure).
        Of a grid with more than :data:`SCATTER_POINTS` points to show, every k-th point along
        each axis is drawn (the smallest such k; the title says it).
    alpha : float
        Opacity of the points (the interior shows through).
    log, threshold : bool, float
        Logarithmic colour scale; a value marked on the colour bar (in display units).

    The minimum and maximum over the regular points are drawn (even inside the cut octant),
    with their value and point in the legend, unless the map is constant. A flat grid (one
    point along an axis) is drawn as what it is: its points, on a plane or a line.
    """
    if unit not in UNITS:
        raise ValueError(f"unknown unit {unit!r}: expected one of {sorted(UNITS)}")
    own = ax is None
    if own:
        fig = figure_layout.figure((7.6, 6.2))
        ax = fig.add_subplot(projection="3d", computed_zorder=False)
        fig.subplots_adjust(**figure_layout.margins(fig, 0.1, 0.1, 0.15, 0.1))
    else:
        fig = ax.figure
    v = m.valid
    p = m.points
    keep = _cut_away(p) if cut_away and m.grid is not None else np.ones(len(p), bool)
    stride = 1 if m.grid is None else _grid_stride(m.grid, int((v & keep).sum()))
    if stride > 1:
        keep &= _every_kth(m.grid, stride)
    shown = v & keep
    n = max(int(shown.sum()), 1)
    size = float(np.clip(2000.0 / n ** (2.0 / 3.0), 3.0, 40.0))
    scale = UNITS[unit]
    vals = m.deflection * scale
    if log:
        vals = np.maximum(vals, LOG_FLOOR)
    norm = colour_norm(vals[v], log, threshold)
    sc = ax.scatter(
        p[shown, 0],
        p[shown, 1],
        p[shown, 2],
        c=vals[shown],
        cmap=cmap,
        norm=norm,
        s=size,
        alpha=alpha,
        depthshade=False,
        linewidths=0,
    )
    if show_flagged and (~v).any():
        bad = ~v & keep
        ax.scatter(
            p[bad, 0],
            p[bad, 1],
            p[bad, 2],
            c="0.55",
            marker="x",
            s=size * 1.5,
            linewidths=0.8,
            depthshade=False,
            label=f"singular / unreachable ({int((~v).sum())}, not in colour scale)",
        )
    for kind, i, val in _extremes(m, scale):
        marker, color = _EXTREME_STYLE[kind]
        ax.scatter(
            [p[i, 0]],
            [p[i, 1]],
            [p[i, 2]],
            marker=marker,
            s=140,
            c=color,
            edgecolors="k",
            linewidths=1.0,
            depthshade=False,
            zorder=10,
            label=f"{kind} {_fmt_value(val, unit)} at {point_label(p[i])} m",
        )
    if ax.get_legend_handles_labels()[1]:
        ax.legend(loc="upper left", fontsize=7, frameon=True, framealpha=0.8)
    _colorbar(fig, sc, _label(unit, label), unit, threshold, ax=ax, shrink=0.7, pad=0.08)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    cut = "; front octant cut away" if cut_away and m.grid is not None else ""
    if stride > 1:
        cut += f"; every {_ordinal(stride)} point per axis"
    if title is None:
        title = f"{m.load} ({m.method.upper()}){_orientation_text(m)}"
    text = ax.set_title(title + _constant_text(m, unit) + cut, fontsize=10)
    if own:  # wrapped to fit the figure, the axes lowered under it
        height = figure_layout.fit_text(fig, text, ax.bbox.x0 + ax.bbox.width / 2)
        box = ax.get_position()
        ax.set_position([box.x0, box.y0, box.width, box.height - height / fig.get_figheight()])
    save_figure(fig, path, dpi)
    return fig


_AXES = "xyz"


def _coords(g: Grid, i: int) -> np.ndarray:
    """The grid's coordinates along axis ``i`` (0, 1, 2: x, y, z)."""
    return (g.x, g.y, g.z)[i]


def _heat(ax: Any, g: Grid, axes: tuple[int, int], vals: np.ndarray, norm: Any, cm: Any) -> Any:
    """A heat map of ``vals`` ``(n_a, n_b)`` over grid axes ``axes`` (both with ≥ 2 points)."""
    from matplotlib.ticker import MaxNLocator

    a, b = (_coords(g, i) for i in axes)
    im = ax.pcolormesh(
        cell_edges(a), cell_edges(b), np.ma.masked_invalid(vals.T), cmap=cm, norm=norm
    )
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)
    for axis in (ax.xaxis, ax.yaxis):  # 4 ticks, not 6: each tick is costly to draw
        axis.set_major_locator(MaxNLocator(4))
    ax.set_xlabel(f"{_AXES[axes[0]]} [m]", fontsize=8)
    ax.set_ylabel(f"{_AXES[axes[1]]} [m]", fontsize=8)
    return im


def _marks(ax: Any, m: DeflectionMap, ext: list, axes: tuple[int, int], unit: str, on) -> list:
    """Marks the extremes ``on(index)`` selects; returns their title lines."""
    lines = []
    for kind, i, val in ext:
        if on(i):
            marker, color = _EXTREME_STYLE[kind]
            pt = m.points[i]
            ax.plot(pt[axes[0]], pt[axes[1]], marker=marker, ms=9, mfc=color, mec="k", ls="none")
            arrow = "▼" if kind == "min" else "▲"
            lines.append(f"{arrow} {kind} {_fmt_value(val, unit)} at {point_label(pt)}")
    return lines


def slices(
    m: DeflectionMap,
    path: str | Path | None = None,
    *,
    title: str | None = None,
    max_panels: int = 9,
    unit: str = "mm",
    cmap: str = "viridis",
    label: str = "deflection",
    log: bool = False,
    threshold: float | None = None,
    dpi: int = 100,
) -> Any:
    """Heat maps (x horizontal, y vertical) of the deflection on up to ``max_panels`` z-slices.

    Needs ``m.grid``; flagged points are grey. All panels share one colour scale; the slices
    holding the minimum and the maximum are always among them, with both marked (not on a
    constant map). A flat grid is drawn as what it is: a grid flat along x or y (one point)
    as one heat map over its plane, a grid flat along two axes as a line graph along the
    third (never as cells of made-up width).
    """
    if m.grid is None:
        raise ValueError("slices need a map computed on a Grid (m.grid is None)")
    if unit not in UNITS:
        raise ValueError(f"unknown unit {unit!r}: expected one of {sorted(UNITS)}")
    g = m.grid
    scale = UNITS[unit]
    flat = np.where(m.valid, m.deflection * scale, np.nan)
    if log:
        flat = np.where(np.isfinite(flat), np.maximum(flat, LOG_FLOOR), np.nan)
    free = tuple(i for i, n in enumerate(g.shape) if n > 1)
    kind = "z-slices" if free[:2] == (0, 1) else "plane" if len(free) == 2 else "line"
    if title is None:
        what = {"z-slices": "z-slices", "plane": "plane", "line": "along a line"}[kind]
        title = (
            f"{m.load} ({m.method.upper()}), {what}{_orientation_text(m)}; "
            "grey: singular/unreachable"
        )
    title += _constant_text(m, unit)
    if kind == "line":
        fig = _line_figure(m, flat, free, unit, label, log, threshold)
    else:
        fig = _panels_figure(m, flat, free, kind, max_panels, unit, label, cmap, log, threshold)
    height = figure_layout.fit_text(fig, fig.suptitle(title, fontsize=10, va="top", y=1.0))
    _top(fig, height)
    save_figure(fig, path, dpi)
    return fig


def _top(fig: Any, title_height: float) -> None:
    """Grows the figure by the title's height at the top (the axes keep their size)."""
    h0 = fig.get_figheight()
    h = h0 + title_height + 0.15
    for ax in fig.axes:
        box = ax.get_position()
        ax.set_position([box.x0, box.y0 * h0 / h, box.width, box.height * h0 / h])
    fig.set_figheight(h)
    fig._suptitle.set_y(1.0 - 0.06 / h)


#: Size of one heat-map panel of :func:`slices` and the room around it, inches.
PANEL = (2.5, 2.1)
PANEL_GAP = (0.65, 0.95)  # a panel's y labels; its title (up to 3 lines) and x labels
MARGINS = (0.65, 1.35, 0.55, 0.55)  # left, right (colour bar), bottom, top (first titles)


def _panels_figure(m, flat, free, kind, max_panels, unit, label, cmap, log, threshold) -> Any:
    import matplotlib as mpl

    g = m.grid
    nx, ny, nz = g.shape
    vals = flat.reshape(nx, ny, nz)
    ext = _extremes(m, UNITS[unit])
    if kind == "z-slices":
        ks = slice_indices(nz, max_panels, [int(i % nz) for _, i, _ in ext])
        panels = [(vals[:, :, k], f"z = {g.z[k]:.3g} m", lambda i, k=k: i % nz == k) for k in ks]
        axes_ab = (0, 1)
    else:
        (flat_axis,) = {0, 1, 2} - set(free)
        where = f"{_AXES[flat_axis]} = {_coords(g, flat_axis)[0]:.3g} m"
        panels = [(np.squeeze(vals, axis=flat_axis), where, lambda i: True)]
        axes_ab = (free[0], free[1])
    cols = int(np.ceil(np.sqrt(len(panels))))
    rows = int(np.ceil(len(panels) / cols))
    (pw, ph), (gw, gh), (left, right, bottom, top) = PANEL, PANEL_GAP, MARGINS
    if len(panels) == 1:  # one plane: a larger panel
        pw, ph = 1.5 * pw, 1.5 * ph
    fig = figure_layout.figure(
        (left + cols * pw + (cols - 1) * gw + right, bottom + rows * ph + (rows - 1) * gh + top)
    )
    grid = figure_layout.margins(fig, left, right, bottom, top)
    axes = fig.subplots(
        rows, cols, squeeze=False, gridspec_kw={**grid, "wspace": gw / pw, "hspace": gh / ph}
    ).ravel()
    norm = colour_norm(flat, log, threshold)
    cm = mpl.colormaps[cmap].with_extremes(bad="0.8")
    im = None
    for ax, (v2, where, on) in zip(axes, panels):
        im = _heat(ax, g, axes_ab, v2, norm, cm)
        # the extremes are named in the title: a legend inside the panel can hide them
        ax.set_title("\n".join([where, *_marks(ax, m, ext, axes_ab, unit, on)]), fontsize=8)
    for ax in axes[len(panels) :]:
        ax.set_visible(False)
    w = fig.get_figwidth()
    cax = fig.add_axes(
        [1 - (right - 0.2) / w, grid["bottom"], 0.18 / w, grid["top"] - grid["bottom"]]
    )
    _colorbar(fig, im, _label(unit, label), unit, threshold, cax=cax)
    return fig


def _line_figure(m, flat, free, unit, label, log, threshold) -> Any:
    """The deflection along the grid's one non-flat axis (or at its single point)."""
    g = m.grid
    fig = figure_layout.figure((7.0, 4.2))
    ax = fig.add_subplot()
    fig.subplots_adjust(**figure_layout.margins(fig, 0.9, 0.3, 0.6, 0.2))
    along = free[0] if free else 2
    at = g.points[:, along]
    ok = np.isfinite(flat)
    ax.plot(at[ok], flat[ok], "-o", ms=3, color="tab:blue", label=_label(unit, label))
    if (~ok).any():
        ax.plot(
            at[~ok],
            np.full((~ok).sum(), 0.02),
            "x",
            color="0.45",
            transform=ax.get_xaxis_transform(),
            label=f"singular / unreachable ({int((~ok).sum())})",
        )
    ext = _extremes(m, UNITS[unit])
    for kind, i, val in ext:
        marker, color = _EXTREME_STYLE[kind]
        ax.plot(
            at[i],
            flat[i],
            marker=marker,
            ms=10,
            mfc=color,
            mec="k",
            ls="none",
            label=f"{kind} {_fmt_value(val, unit)} at {point_label(m.points[i])} m",
        )
    if threshold is not None:
        ax.axhline(threshold, color="cyan", lw=2.0, label=f"threshold {threshold:g}")
    if log:
        ax.set_yscale("log")
    fixed = ", ".join(f"{_AXES[i]} = {_coords(g, i)[0]:.3g} m" for i in range(3) if i != along)
    ax.set_xlabel(f"{_AXES[along]} [m]  ({fixed})")
    ax.set_ylabel(_label(unit, label))
    ax.legend(fontsize=7)
    return fig
