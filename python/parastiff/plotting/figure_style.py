"""What the figures of :mod:`parastiff.plotting` share: display units, the figure canvas,
colour scales and grid cells (matplotlib is imported by the functions that need it)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "CONSTANT_TOLERANCE",
    "LOG_FLOOR",
    "UNITS",
    "cell_edges",
    "colour_norm",
    "new_figure",
    "point_label",
    "save_figure",
    "slice_indices",
]

#: Display units: name -> scale from metres.
UNITS: dict[str, float] = {"m": 1.0, "mm": 1e3, "um": 1e6, "1": 1.0}
#: Smallest value drawn on a logarithmic scale (exact zeros are shown there).
LOG_FLOOR = 1e-18
#: A map whose regular values differ by at most this, relative, is constant: no minimum or
#: maximum is marked and its value is in the title.
CONSTANT_TOLERANCE = 1e-9


def new_figure(figsize: tuple[float, float]) -> Any:
    """A ``Figure`` of ``figsize`` inches on the Agg canvas with constrained layout (no
    pyplot state: saving works headless, a returned figure displays in notebooks)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig: Any, path: str | Path | None, dpi: int) -> None:
    """Writes ``fig`` to ``path`` at ``dpi`` (the format by its suffix); nothing for ``None``."""
    if path is not None:
        fig.savefig(Path(path), dpi=dpi)


def point_label(p: np.ndarray) -> str:
    """A point (m) as a figure writes it: ``"(x, y, z)"``, 3 significant digits."""
    return "(" + ", ".join(f"{c:.3g}" for c in p) + ")"


def colour_norm(values: np.ndarray, log: bool, threshold: float | None) -> Any:
    """The colour scale of ``values`` (NaN ignored): linear, or logarithmic from
    :data:`LOG_FLOOR` with ``log``; a constant is put mid-scale, and ``threshold`` (log only)
    is kept on the scale."""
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


def slice_indices(nz: int, max_panels: int, must: list[int]) -> np.ndarray:
    """Evenly spaced z-indices, with the slices holding ``must`` swapped in for their nearest."""
    ks = np.unique(np.round(np.linspace(0, nz - 1, min(nz, max_panels))).astype(int))
    for k in must:
        if k not in ks:
            ks[np.argmin(np.abs(ks - k))] = k
    return np.unique(ks)


def cell_edges(a: np.ndarray) -> np.ndarray:
    """Cell edges around the points ``a``: midway between neighbours (a single point gets a
    1 m cell: :func:`parastiff.plotting.map_figures.slices` never draws one, see its flat cases)."""
    if a.size == 1:
        return np.array([a[0] - 0.5, a[0] + 0.5])
    mid = 0.5 * (a[1:] + a[:-1])
    return np.concatenate([[2 * a[0] - mid[0]], mid, [2 * a[-1] - mid[-1]]])
