"""Compliance ellipsoids: the deflections under every force direction of one magnitude."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .figure_style import new_figure, point_label, save_figure

if TYPE_CHECKING:
    from .._parastiff import Mechanism

__all__ = ["ellipsoids", "semi_axes"]


def _sphere(n_az: int = 24, n_el: int = 13) -> np.ndarray:
    az, el = np.meshgrid(np.linspace(0, 2 * np.pi, n_az), np.linspace(-np.pi / 2, np.pi / 2, n_el))
    return np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=-1)


def semi_axes(robot: Mechanism, points: Any, *, force: float = 1000.0, method: str = "vjm"):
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
    robot: Mechanism,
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
    fig = new_figure((7.6, 6.6))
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
            label=f"{point_label(p)}: semi-axes "
            + " / ".join(f"{v * 1e3:.3f}" for v in ln)
            + " mm",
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
    save_figure(fig, path, dpi)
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
