"""What the map figures draw (parastiff.plotting): titles inside the figure, the orientation of
an oriented map in every title, flat grids drawn as planes and lines (never as made-up 1 m
cells), no minimum/maximum markers on a constant map.

Every expected number comes from the API (the map's points and deflections, the grid,
``ps.rpy_matrix``), never from an earlier run of the figure code.
"""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps
from parastiff import cli, plotting
from parastiff.model_source import rpy_matrix

needs_models = pytest.mark.skipif(not hasattr(ps, "Model"), reason="needs ps.Model")


@pytest.fixture(scope="module")
def robot():
    return ps.Tripteron()


def _inside(fig, text) -> None:
    """``text`` (a drawn title) lies inside the figure, with something written in it."""
    assert text.get_text()
    bb = text.get_window_extent()
    assert bb.x0 >= 0 and bb.y0 >= 0, bb
    assert bb.x1 <= fig.bbox.width and bb.y1 <= fig.bbox.height, (bb, fig.bbox)


def _figure_title(fig):
    return fig._suptitle


def _quadmeshes(fig):
    from matplotlib.collections import QuadMesh

    panels = [a for a in fig.axes if a.get_visible() and not hasattr(a, "_colorbar")]
    return [c for a in panels for c in a.collections if isinstance(c, QuadMesh)]


LONG = "worst case of |F| = 1000 N over all directions, vjm — " + "a long model name " * 8


@pytest.mark.parametrize("figure", [plotting.scatter3d, plotting.slices])
def test_a_long_title_is_wrapped_inside_the_figure(robot, figure):
    m = ps.worst_case_map(robot, ps.grid(4))
    fig = figure(m, title=LONG)
    fig.canvas.draw()
    text = fig.axes[0].title if figure is plotting.scatter3d else _figure_title(fig)
    _inside(fig, text)
    assert "\n" in text.get_text()  # wrapped, every word kept
    assert text.get_text().split()[: len(LONG.split())] == LONG.split()
    assert fig.get_layout_engine() is None  # fixed margins: no layout pass per draw


@needs_models
def test_map_command_titles_fit_and_name_the_orientation(tmp_path, monkeypatch):
    figures = []
    for name in ("plot", "plot_slices"):
        method = getattr(ps.DeflectionMap, name)

        def keep(self, *a, _method=method, **kw):
            fig = _method(self, *a, **kw)
            figures.append(fig)
            return fig

        monkeypatch.setattr(ps.DeflectionMap, name, keep)
    args = ["map", "--model", "gough-stewart", "--rpy", "0,0,0.1", "--grid", "3", "-q"]
    assert cli.main([*args, "--out", str(tmp_path / "gs")]) == 0
    assert len(figures) == 2
    scatter, slices = figures
    for fig, text in ((scatter, scatter.axes[0].title), (slices, _figure_title(slices))):
        fig.canvas.draw()
        _inside(fig, text)
        flat = " ".join(text.get_text().split())
        assert "rpy = (0, 0, 0.1) rad" in flat
        assert "Gough-Stewart" in flat


@needs_models
def test_default_titles_give_an_oriented_maps_rpy():
    gs = ps.Model.preset("gough-stewart")
    ws = gs.workspace
    rpy = [0.1, -0.05, 0.2]
    g = ps.grid(3, lo=ws["min"], hi=ws["max"])
    m = ps.worst_case_map(gs, g, orientation=rpy_matrix(rpy))
    assert m.valid.any()
    for text in (plotting.scatter3d(m).axes[0].title, _figure_title(plotting.slices(m))):
        assert "rpy = (0.1, -0.05, 0.2) rad" in " ".join(text.get_text().split())


def test_a_map_flat_along_x_and_y_is_a_line(robot):
    g = ps.grid((1, 1, 7), lo=(0.4, 0.6, 0.1), hi=(0.4, 0.6, 0.9))
    m = ps.worst_case_map(robot, g)
    fig = plotting.slices(m)
    assert not _quadmeshes(fig)  # no cell of made-up width
    (ax,) = [a for a in fig.axes if a.get_visible()]
    line = next(ln for ln in ax.lines if ln.get_label() == "deflection [mm]")
    np.testing.assert_allclose(line.get_xdata(), g.z)
    np.testing.assert_allclose(line.get_ydata(), m.deflection * 1e3)
    assert ax.get_xlabel().startswith("z [m]")
    assert "x = 0.4 m" in ax.get_xlabel() and "y = 0.6 m" in ax.get_xlabel()
    i = int(np.argmax(m.deflection))
    top = next(ln for ln in ax.lines if ln.get_label().startswith("max"))
    np.testing.assert_allclose(
        [top.get_xdata()[0], top.get_ydata()[0]], [g.z[i], 1e3 * m.deflection[i]]
    )


def test_a_map_flat_along_x_is_one_plane_of_grid_sized_cells(robot):
    g = ps.grid((1, 5, 4), lo=(0.5, 0.1, 0.2), hi=(0.5, 0.9, 0.8))
    m = ps.worst_case_map(robot, g)
    fig = plotting.slices(m)
    (mesh,) = _quadmeshes(fig)
    xy = mesh.get_coordinates()  # (n_z + 1, n_y + 1, 2): y horizontal, z vertical
    dy, dz = np.diff(g.y)[0], np.diff(g.z)[0]
    np.testing.assert_allclose(xy[0, :, 0], np.r_[g.y - dy / 2, g.y[-1] + dy / 2], atol=1e-12)
    np.testing.assert_allclose(xy[:, 0, 1], np.r_[g.z - dz / 2, g.z[-1] + dz / 2], atol=1e-12)
    values = np.asarray(mesh.get_array()).reshape(g.shape[2], g.shape[1])
    np.testing.assert_allclose(values, (m.deflection * 1e3).reshape(g.shape[1:]).T)
    ax = mesh.axes
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("y [m]", "z [m]")
    assert ax.get_title().startswith("x = 0.5 m")


def test_a_flat_z_grid_is_one_xy_plane(robot):
    g = ps.grid((4, 3, 1), lo=(0.2, 0.2, 0.5), hi=(0.8, 0.8, 0.5))
    fig = plotting.slices(ps.worst_case_map(robot, g))
    (mesh,) = _quadmeshes(fig)
    dx = np.diff(g.x)[0]
    np.testing.assert_allclose(
        mesh.get_coordinates()[0, :, 0], np.r_[g.x - dx / 2, g.x[-1] + dx / 2]
    )


def _constant(m: ps.DeflectionMap, value: float) -> ps.DeflectionMap:
    d = np.where(m.valid, value, np.nan)
    return ps.DeflectionMap(m.points, m.twists, d, m.flags, "vjm", None, "const", grid=m.grid)


def test_a_constant_map_marks_no_extremes(robot):
    m = _constant(ps.worst_case_map(robot, ps.grid(4)), 2.5e-3)
    fig = plotting.scatter3d(m)
    ax = fig.axes[0]
    legend = ax.get_legend()
    labels = [] if legend is None else [t.get_text() for t in legend.get_texts()]
    assert not [t for t in labels if t.startswith(("min", "max"))]
    assert "constant: 2.5 mm" in ax.get_title()
    norm = ax.collections[0].norm
    assert norm.vmin < 2.5 < norm.vmax  # the one value mid-scale, not a degenerate bar
    fig = plotting.slices(m)
    panels = [a for a in fig.axes if a.get_visible() and _has_mesh(a)]
    assert panels
    assert not [a for a in panels if "min" in a.get_title() or "max" in a.get_title()]
    assert not [ln for a in panels for ln in a.lines]  # no marker drawn
    assert "constant: 2.5 mm" in fig._suptitle.get_text()


def _has_mesh(ax) -> bool:
    from matplotlib.collections import QuadMesh

    return any(isinstance(c, QuadMesh) for c in ax.collections)


def test_a_varying_map_still_marks_its_extremes(robot):
    m = ps.worst_case_map(robot, ps.grid(4))
    texts = [t.get_text() for t in plotting.scatter3d(m).axes[0].get_legend().get_texts()]
    assert sum(t.startswith(("min ", "max ")) for t in texts) == 2
    assert "constant" not in plotting.scatter3d(m).axes[0].get_title()


def test_a_large_grid_is_drawn_every_kth_point_with_its_extremes(robot):
    """Past ``SCATTER_POINTS`` shown points, the 3-D scatter draws every k-th point per axis
    (the title says which) and still marks the minimum and maximum of every point; a grid under
    the cap is drawn whole."""
    from parastiff.plotting import map_figures

    g = ps.grid(41)
    m = ps.deflection_map(robot, g, (1000.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    ax = plotting.scatter3d(m).axes[0]
    cloud = ax.collections[0]
    xs, ys, zs = (np.asarray(a) for a in cloud._offsets3d)
    assert 0 < len(xs) <= map_figures.SCATTER_POINTS
    assert "every 2nd point per axis" in ax.get_title()
    step = g.x[2] - g.x[0]  # every other grid coordinate, from the grid itself
    for c, axis in ((xs, g.x), (ys, g.y), (zs, g.z)):
        assert np.allclose(np.round((c - axis[0]) / step) * step + axis[0], c)
    v = np.flatnonzero(m.valid)
    for kind, i in (("min", v[np.argmin(m.deflection[v])]), ("max", v[np.argmax(m.deflection[v])])):
        marker = next(c for c in ax.collections if c.get_label().startswith(kind))
        np.testing.assert_allclose(np.ravel(marker._offsets3d), m.points[i])
    small = plotting.scatter3d(
        ps.deflection_map(robot, ps.grid(21), (1000.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    )
    assert "per axis" not in small.axes[0].get_title()
