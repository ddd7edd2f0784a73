"""Fixed-margin layout of the map figures, and titles that fit inside their figure.

The map figures used matplotlib's constrained layout, which measures every tick label of
every axes at each draw: it was most of the time ``parastiff map --out`` spent saving its
slices figure. These figures have a known structure, so their margins are set once, in
inches. A title is wrapped until its measured extent fits the figure (a long model name made
the 3-D map's title run off the figure's left edge).
"""

from __future__ import annotations

import textwrap
from typing import Any

__all__ = ["figure", "fit_text", "margins"]

#: Room kept free between a title and the figure's side edges, inches.
TITLE_PAD = 0.1


def figure(size: tuple[float, float]) -> Any:
    """A ``Figure`` of ``size`` inches on the Agg canvas (no pyplot state, no layout engine)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    FigureCanvasAgg(fig)
    return fig


def fit_text(fig: Any, text: Any, centre: float | None = None) -> float:
    """Wraps the centred ``text`` artist (a title) at spaces until it fits between the
    figure's side edges, ``centre`` (display units; default the figure's middle) being its
    horizontal centre; returns its height in inches."""
    renderer = fig.canvas.get_renderer()
    w = fig.bbox.width
    c = w / 2 if centre is None else centre
    room = 2 * min(c, w - c) - 2 * TITLE_PAD * fig.dpi
    source = text.get_text()
    width = max(map(len, source.splitlines()), default=1)
    while text.get_window_extent(renderer).width > room and width > 12:
        width = int(width * 0.85)
        text.set_text("\n".join(textwrap.fill(line, width) for line in source.splitlines()))
    return text.get_window_extent(renderer).height / fig.dpi


def margins(fig: Any, left: float, right: float, bottom: float, top: float) -> dict[str, float]:
    """Margins in inches as the figure fractions of ``subplots_adjust`` / ``gridspec_kw``."""
    w, h = fig.get_figwidth(), fig.get_figheight()
    return {"left": left / w, "right": 1 - right / w, "bottom": bottom / h, "top": 1 - top / h}
