"""Figures (matplotlib), apart from the library: nothing outside this subpackage imports it at
import time; the library's drawing methods (``DeflectionMap.plot``) import it when called.

Figures are built on ``matplotlib.figure.Figure`` directly (no ``pyplot`` state), so saving
files works headless with the Agg canvas and a returned figure displays in notebooks.

* :mod:`.map_figures` — :func:`scatter3d` (the paper's Figs. 4–6) and :func:`slices` of a
  deflection map;
* :mod:`.rotation_figures` — :func:`rotation_slices`, the platform's rotation on z-slices;
* :mod:`.ellipsoid_figures` — :func:`ellipsoids`, compliance ellipsoids at a few poses;
* :mod:`.figure_style` — units, canvas and colour scales the figures share;
* :mod:`.figure_layout` — fixed margins and titles that fit.

The posed mechanism is drawn by :mod:`parastiff.show` (the module the native
``Tripteron.plot`` / ``Model.plot`` call).
"""

from .ellipsoid_figures import ellipsoids, semi_axes
from .figure_style import UNITS
from .map_figures import scatter3d, slices
from .rotation_figures import rotation_slices, rotations

__all__ = [
    "UNITS",
    "ellipsoids",
    "rotation_slices",
    "rotations",
    "scatter3d",
    "semi_axes",
    "slices",
]
