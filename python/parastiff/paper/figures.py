"""The figures of a paper run: Figs. 4a–c, 5 and 6, their z-slices, rotations and ellipsoids.

:func:`write_figures` draws them into the run's output folder; matplotlib (through
:mod:`parastiff.plotting`) is imported only when it runs, so a run with ``figures=False``
never loads it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._output import OutputFolder
from .._parastiff import Tripteron
from ..grids import Grid
from ..map_result import DeflectionMap
from .comparison import rotation_rows
from .reference import PAPER_LOADS

__all__ = ["ELLIPSOID_POINTS", "write_figures"]

#: The poses of ``ellipsoids.png``, m: the cube's centre and four corners of an inner cube.
ELLIPSOID_POINTS = np.array(
    [[0.5, 0.5, 0.5], [0.2, 0.2, 0.8], [0.8, 0.2, 0.2], [0.2, 0.8, 0.2], [0.8, 0.8, 0.8]]
)


def write_figures(
    folder: OutputFolder,
    robot: Tripteron,
    g: Grid,
    vjm: dict[str, DeflectionMap],
    diff: DeflectionMap,
    rel: DeflectionMap,
    force: float,
) -> None:
    """Writes the PNGs of :data:`~parastiff.paper.reference.PAPER_FILES` into ``folder``.

    ``vjm`` holds the VJM maps ``"fx"``, ``"fy"``, ``"fz"`` and ``"worst"`` over ``g``;
    ``diff`` and ``rel`` are the absolute (m) and relative VJM − MSA maps; ``force`` in N.
    """
    from ..plotting import ellipsoid_figures, map_figures, rotation_figures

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
    folder.write("fig6.png", lambda p: map_figures.scatter3d(rel, p, title=title, **style))
    title = f"|d_VJM − d_MSA| / |d_VJM| (dimensionless), z-slices; {big}"
    folder.write("slices_diff.png", lambda p: map_figures.slices(rel, p, title=title, **style))
    rows = rotation_rows(vjm, force)
    title = (
        f"Platform rotation |[rx, ry, rz]| under the loads of Figs. 4a-c and any |F| = {force:g} N"
    )
    title += " (VJM); grey: singular"
    folder.write(
        "rotation.png", lambda p: rotation_figures.rotation_slices(rows, g, p, title=title)
    )
    folder.write(
        "ellipsoids.png",
        lambda p: ellipsoid_figures.ellipsoids(robot, ELLIPSOID_POINTS, p, force=force),
    )
