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
* :func:`rotation_slices` — the platform's rotation ``‖[rx, ry, rz]‖`` on z-slices, one row
  per load (:func:`rotations`).
* :func:`ellipsoids` — compliance ellipsoids: the deflections under every force direction
  of one magnitude at a few poses, computed by ``robot.deflection``.

``log=True`` draws a logarithmic colour scale and ``threshold=`` marks a value on the
colour bar (Fig. 6: the relative VJM − MSA difference against the 1e-11 agreement bound).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import figure_layout

if TYPE_CHECKING:
    from .maps import DeflectionMap, Grid

__all__ = [
    "UNITS",
    "ellipsoids",
    "rotation_slices",
    "rotations",
    "scatter3d",
    "semi_axes",
    "slices",
]

#: Display units: name -> scale from metres.
UNITS: dict[str, float] = {"m": 1.0, "mm": 1e3, "um": 1e6, "1": 1.0}
#: Smallest value drawn on a logarithmic scale (exact zeros are shown there).
LOG_FLOOR = 1e-18
#: A map whose regular values differ by at most this, relative, is constant: no minimum or
#: maximum is marked and its value is in the title.
CONSTANT_TOLERANCE = 1e-9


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
    if unit == "1":
        return what
    return f"{what} [{'µm' if unit == 'um' else unit}]"


def _fmt_point(p: np.ndarray) -> str:
    return "(" + ", ".join(f"{c:.3g}" for c in p) + ")"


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


def _norm(values: np.ndarray, log: bool, threshold: float | None) -> Any:
    from matplotlib.colors import LogNorm, Normalize

    finite = values[np.isfinite(values)]
    if not log:
        lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
        if hi - lo <= CONSTANT_TOLERANCE * max(abs(lo), abs(hi)):  # a constant: mid-scale
            pad = 0.01 * abs(lo) or 1.0
            lo, hi = lo - pad, hi + pad
        return Normalize(lo, hi)
    pos = finite[finite > 0]
    lo = float(pos.min()) if pos.size else LOG_FLOOR
    hi = float(pos.max()) if pos.size else 10 * LOG_FLOOR
    if hi <= lo * (1 + CONSTANT_TOLERANCE):
        lo, hi = lo / 1.1, hi * 1.1
    if threshold is not None:  # keep the threshold on the scale, whatever the data
        lo, hi = min(lo, threshold / 10), max(hi, threshold * 10)
    return LogNorm(max(lo, LOG_FLOOR), hi)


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
    shown = v & keep
    n = max(int(shown.sum()), 1)
    size = float(np.clip(2000.0 / n ** (2.0 / 3.0), 3.0, 40.0))
    scale = UNITS[unit]
    vals = m.deflection * scale
    if log:
        vals = np.maximum(vals, LOG_FLOOR)
    norm = _norm(vals[v], log, threshold)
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
            label=f"{kind} {_fmt_value(val, unit)} at {_fmt_point(p[i])} m",
        )
    if ax.get_legend_handles_labels()[1]:
        ax.legend(loc="upper left", fontsize=7, frameon=True, framealpha=0.8)
    _colorbar(fig, sc, _label(unit, label), unit, threshold, ax=ax, shrink=0.7, pad=0.08)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    cut = "; front octant cut away" if cut_away and m.grid is not None else ""
    if title is None:
        title = f"{m.load} ({m.method.upper()}){_orientation_text(m)}"
    text = ax.set_title(title + _constant_text(m, unit) + cut, fontsize=10)
    if own:  # wrapped to fit the figure, the axes lowered under it
        height = figure_layout.fit_text(fig, text, ax.bbox.x0 + ax.bbox.width / 2)
        box = ax.get_position()
        ax.set_position([box.x0, box.y0, box.width, box.height - height / fig.get_figheight()])
    _save(fig, path, dpi)
    return fig


def _slice_indices(nz: int, max_panels: int, must: list[int]) -> np.ndarray:
    """Evenly spaced z-indices, with the slices holding ``must`` swapped in for their nearest."""
    ks = np.unique(np.round(np.linspace(0, nz - 1, min(nz, max_panels))).astype(int))
    for k in must:
        if k not in ks:
            ks[np.argmin(np.abs(ks - k))] = k
    return np.unique(ks)


def _edges(a: np.ndarray) -> np.ndarray:
    """Cell edges around the points ``a``: midway between neighbours (a single point gets a
    1 m cell: :func:`slices` never draws one, see its flat cases)."""
    if a.size == 1:
        return np.array([a[0] - 0.5, a[0] + 0.5])
    mid = 0.5 * (a[1:] + a[:-1])
    return np.concatenate([[2 * a[0] - mid[0]], mid, [2 * a[-1] - mid[-1]]])


_AXES = "xyz"


def _coords(g: Grid, i: int) -> np.ndarray:
    """The grid's coordinates along axis ``i`` (0, 1, 2: x, y, z)."""
    return (g.x, g.y, g.z)[i]


def _heat(ax: Any, g: Grid, axes: tuple[int, int], vals: np.ndarray, norm: Any, cm: Any) -> Any:
    """A heat map of ``vals`` ``(n_a, n_b)`` over grid axes ``axes`` (both with ≥ 2 points)."""
    from matplotlib.ticker import MaxNLocator

    a, b = (_coords(g, i) for i in axes)
    im = ax.pcolormesh(_edges(a), _edges(b), np.ma.masked_invalid(vals.T), cmap=cm, norm=norm)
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
            lines.append(f"{arrow} {kind} {_fmt_value(val, unit)} at {_fmt_point(pt)}")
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
    _save(fig, path, dpi)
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
        ks = _slice_indices(nz, max_panels, [int(i % nz) for _, i, _ in ext])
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
    norm = _norm(flat, log, threshold)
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
            label=f"{kind} {_fmt_value(val, unit)} at {_fmt_point(m.points[i])} m",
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
    fig = _figure((3.0 * ncol + 1.6, 2.8 * len(rows) + 0.8))
    axes = fig.subplots(len(rows), ncol, squeeze=False)
    cm = mpl.colormaps[cmap].with_extremes(bad="0.8")
    xe, ye = _edges(grid.x), _edges(grid.y)
    for r, (row, (key, (label, values))) in enumerate(zip(axes, rows.items())):
        rot = np.asarray(values, dtype=float).reshape(-1) * 1e3
        if rot.size != grid.size:
            raise ValueError(f"row {key!r} has {rot.size} values for {grid.size} grid points")
        vals = rot.reshape(nx, ny, nz)
        norm = _norm(rot, False, None)
        imax = int(np.nanargmax(rot)) if np.isfinite(rot).any() else None
        ks = _slice_indices(nz, n_slices, [] if imax is None else [imax % nz])
        im = None
        for c, (ax, k) in enumerate(zip(row, ks)):
            im = ax.pcolormesh(xe, ye, np.ma.masked_invalid(vals[:, :, k].T), cmap=cm, norm=norm)
            text = f"{key}: z = {grid.z[k]:.3g} m"
            if imax is not None and imax % nz == k:
                pt = points[imax]
                ax.plot(pt[0], pt[1], "^", ms=8, mfc="tab:red", mec="k", ls="none")
                text += f"\n▲ max {rot[imax]:.3g} mrad at {_fmt_point(pt)}"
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
    _save(fig, path, dpi)
    return fig


def _sphere(n_az: int = 24, n_el: int = 13) -> np.ndarray:
    az, el = np.meshgrid(np.linspace(0, 2 * np.pi, n_az), np.linspace(-np.pi / 2, np.pi / 2, n_el))
    return np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=-1)


def semi_axes(robot: Any, points: Any, *, force: float = 1000.0, method: str = "vjm"):
    """Semi-axes (m, descending) and axes of the compliance ellipsoids at ``points``.

    The deflection under a force ``f`` is ``C_tt f`` (``C_tt`` the translational block of
    ``K⁻¹``, ``K`` from ``robot.stiffness``), so the forces of norm ``force`` map onto an
    ellipsoid with semi-axes ``force · eig(C_tt)`` along the eigenvectors. Returns
    ``(lengths (N, 3), directions (N, 3, 3))``, directions as columns.
    """
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    k = np.reshape(robot.stiffness(pts, method=method), (-1, 6, 6))
    ctt = np.linalg.inv(k)[:, :3, :3]
    lam, vec = np.linalg.eigh(0.5 * (ctt + np.swapaxes(ctt, 1, 2)))
    return force * lam[:, ::-1], vec[:, :, ::-1]


def ellipsoids(
    robot: Any,
    points: Any,
    path: str | Path | None = None,
    *,
    force: float = 1000.0,
    method: str = "vjm",
    size: float = 0.14,
    dpi: int = 110,
) -> Any:
    """Compliance ellipsoids at ``points``: the deflections under every force of ``force`` N.

    The surface at a point is ``{t(F·u) : ‖u‖ = 1}``, the translations of
    ``robot.deflection(point, [F·u, 0, 0, 0])`` for force directions ``u`` on a sphere
    (no mechanics re-derived here), drawn around the point magnified so that the largest
    one has semi-axis ``size`` m (the magnification is in the legend's title). Its principal
    axes (:func:`semi_axes`) are drawn as lines, the longest in black; the legend gives the
    three semi-axes in mm — the longest is the worst-case deflection of Fig. 5.
    """
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    if pts.ndim != 2 or pts.shape[1] != 3 or not np.all(np.isfinite(pts)):
        raise ValueError(f"points must be finite, shape (N, 3), got {np.shape(points)}")
    u = _sphere()
    dirs = u.reshape(-1, 3)
    wr = np.zeros((dirs.shape[0], 6))
    wr[:, :3] = force * dirs
    surfaces = []
    for p in pts:
        t = np.asarray(robot.deflection(np.repeat(p[None], len(dirs), 0), wr, method=method))
        surfaces.append(t[:, :3].reshape(u.shape))
    lengths, axes = semi_axes(robot, pts, force=force, method=method)
    mag = size / float(lengths.max())
    fig = _figure((7.6, 6.6))
    ax = fig.add_subplot(projection="3d")
    for p, surf, ln, ax3, c in zip(pts, surfaces, lengths, axes, _colors(len(pts))):
        xyz = p + mag * surf
        ax.plot_surface(
            xyz[..., 0],
            xyz[..., 1],
            xyz[..., 2],
            color=c,
            alpha=0.35,
            linewidth=0.15,
            edgecolor="0.3",
            shade=True,
        )
        for j in range(3):
            seg = np.array([p - mag * ln[j] * ax3[:, j], p + mag * ln[j] * ax3[:, j]])
            ax.plot(*seg.T, color="k" if j == 0 else c, lw=2.0 if j == 0 else 1.0)
        ax.plot(
            [],
            [],
            "s",
            color=c,
            label=f"{_fmt_point(p)}: semi-axes " + " / ".join(f"{v * 1e3:.3f}" for v in ln) + " mm",
        )
    for e in _cube_edges():
        ax.plot(*e.T, color="0.6", lw=0.8)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_zlim(0, 1)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(
        loc="upper left",
        fontsize=7,
        title=f"deflection magnified ×{mag:.3g}; black: longest axis",
        title_fontsize=7,
    )
    ax.set_title(
        f"Compliance ellipsoids: deflection under |F| = {force:g} N in every direction "
        f"({method.upper()})",
        fontsize=10,
    )
    _save(fig, path, dpi)
    return fig


def _colors(n: int) -> list[Any]:
    """``n`` distinct colours of the default cycle."""
    import matplotlib as mpl

    cyc = mpl.rcParams["axes.prop_cycle"].by_key()["color"]
    return [cyc[i % len(cyc)] for i in range(n)]


def _cube_edges() -> list[np.ndarray]:
    c = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    return [
        np.array([a, b]) for i, a in enumerate(c) for b in c[i + 1 :] if np.sum(np.abs(a - b)) == 1
    ]
