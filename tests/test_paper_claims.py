"""The paper's claims (§VI) measured in maps, what its figures contain, and the paper
(``parastiff.paper``) as a subpackage of its own."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import parastiff as ps
from cli_support import WRENCHES, run
from parastiff import paper
from parastiff.paper import leg_distances, paper_claims
from parastiff.pose_status import pose_flags

# ---------------------------------------------------------------- geometry of the claims
FX = np.array([1000.0, 0, 0, 0, 0, 0])
FZ = np.array([0, 0, 1000.0, 0, 0, 0])


@pytest.fixture(scope="module")
def robot():
    return ps.Tripteron()


def test_leg_distances():
    d = leg_distances([[1.0, 0.0, 0.0], [0.0, 0.0, 0.3], [0.5, 0.5, 0.5]])
    np.testing.assert_allclose(d[0], [1.0, np.sqrt(2), 1.0])
    np.testing.assert_allclose(d[1], [np.hypot(1, 0.3), 0.7, 0.0])
    np.testing.assert_allclose(d[2], [np.sqrt(0.5)] * 3)


# ---------------------------------------------------------------- the paper's claims (§VI)
@pytest.fixture(scope="module")
def paper_maps(robot):
    g = ps.grid(11)
    maps = {
        "fx": ps.deflection_map(robot, g, FX, name="fx"),
        "fy": ps.deflection_map(robot, g, [0, 1000.0, 0, 0, 0, 0], name="fy"),
        "fz": ps.deflection_map(robot, g, FZ, name="fz"),
        "worst": ps.worst_case_map(robot, g, 1000.0),
    }
    return maps, paper_claims(robot, maps)


def test_claim1_deflection_follows_the_distance_from_leg_j(paper_maps):
    _maps, claims = paper_maps
    c1 = claims["claim1"]
    assert c1["holds"]
    for key, r in c1["per_axis"].items():
        assert r["variance_explained_by_distance"] >= 0.95, key
        assert r["spearman_rho"] >= 0.95, key  # grows with the distance
        # the maximum lies on the edge opposite leg j's actuator line (largest distance, √2 m)
        assert r["distance_at_max_m"] == pytest.approx(np.sqrt(2), abs=1e-12)
    # Fig. 4b: force along Y, maximum on the edge x = 1, z = 0
    assert c1["per_axis"]["fy"]["max_at"][0] == 1.0
    assert c1["per_axis"]["fy"]["max_at"][2] == 0.0


def test_claim2_worst_point_is_farthest_from_the_y_and_z_lines(paper_maps):
    maps, claims = paper_maps
    c2 = claims["claim2"]
    assert c2["holds"]
    assert c2["points_farther_than_worst_point"] == 0
    d = c2["worst_point_distances_m"]
    assert d["Y"] ** 2 + d["Z"] ** 2 == pytest.approx(
        max(map(sum, (leg_distances(maps["worst"].points[maps["worst"].valid])[:, 1:] ** 2)))
    )


def _maps(robot, g):
    """The paper's four maps (F along X, Y, Z and the worst case, 1000 N) over ``g``."""
    maps = {
        k: ps.deflection_map(robot, g, w, name=k)
        for k, w in (("fx", FX), ("fy", [0, 1000.0, 0, 0, 0, 0]), ("fz", FZ))
    }
    maps["worst"] = ps.worst_case_map(robot, g)
    return maps


def test_claim2_on_the_paper_grid(robot):
    g = ps.paper_grid()
    c = paper_claims(robot, _maps(robot, g))
    assert c["claim1"]["holds"]
    assert c["claim2"]["holds"]
    assert c["claim2"]["worst_point"] == pytest.approx([0.9, 0.9, 0.1])


def test_equal_points_remark_is_approximate(paper_maps):
    """(1,0,0), (1,0,1), (1,1,1) are regular; their worst cases agree only to a few per cent."""
    _, claims = paper_maps
    e = claims["equal_points"]
    assert e["flags"] == ["ok", "ok", "ok"]
    assert (
        sorted(np.round(np.sort(np.array(e["distances_m"]), axis=1), 12).tolist())
        == [[1, 1, np.round(np.sqrt(2), 12)]] * 3
    )
    assert 0 < e["relative_spread"] < 0.05


def test_claim2_on_the_default_grid_is_one_step_off(robot):
    """On the 21³ boundary grid the farthest point (1, 1, 0) is singular (leg X folds): the
    maximum sits one grid step from the farthest regular points, 0.01 % above them."""
    g = ps.grid(21)
    c = paper_claims(robot, _maps(robot, g))
    assert c["claim1"]["holds"]
    c2 = c["claim2"]
    assert c2["holds"]
    assert 0 <= c2["relative_gap"] < 1e-3
    assert c2["distance_worst_to_farthest_m"] <= 0.05 * np.sqrt(2) + 1e-12
    assert pose_flags(robot, [[1.0, 1.0, 0.0]]).tolist() == [ps.STATUSES.index("singular")]


def test_largest_rotation_over_all_directions_is_that_of_the_compliance(robot, small_maps):
    """rotation_rows' "any" row against F·σ_max(C_rt), C = K⁻¹ from robot.stiffness (MSA),
    and against brute force: the rotation under 2000 random force directions never exceeds it
    and comes within 1e-3 of it."""
    rows = paper.rotation_rows(small_maps, 1000.0)
    m = small_maps["fx"]
    idx = np.flatnonzero(m.valid)[::37]
    c = np.linalg.inv(robot.stiffness(m.points[idx], method="msa"))
    expected = 1000.0 * np.linalg.norm(c[:, 3:, :3], ord=2, axis=(1, 2))
    np.testing.assert_allclose(rows["any"][1][idx], expected, rtol=1e-9)
    assert np.all(np.isnan(rows["any"][1][~m.valid]))
    u = np.random.default_rng(1).normal(size=(2000, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    p = m.points[idx[0]]
    w = np.hstack([1000.0 * u, np.zeros((2000, 3))])
    rot = np.linalg.norm(robot.deflection(np.repeat(p[None], 2000, 0), w)[:, 3:], axis=1)
    assert rot.max() <= rows["any"][1][idx[0]] * (1 + 1e-12)
    assert rot.max() >= rows["any"][1][idx[0]] * (1 - 1e-3)


# ---------------------------------------------------------------- what the figures contain
@pytest.fixture(scope="module")
def small_maps(robot):
    g = ps.grid(7)
    maps = {k: ps.deflection_map(robot, g, w, name=k) for k, w in WRENCHES.items()}
    maps["worst"] = ps.worst_case_map(robot, g)
    return maps


def _legend_texts(ax) -> list[str]:
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_scatter_marks_the_minimum_and_maximum(small_maps):
    from parastiff import plotting

    m = small_maps["fx"]
    fig = plotting.scatter3d(m)
    ax = fig.axes[0]
    texts = _legend_texts(ax)
    v = np.flatnonzero(m.valid)
    i_min = v[np.argmin(m.deflection[v])]
    i_max = v[np.argmax(m.deflection[v])]
    for kind, i in (("min", i_min), ("max", i_max)):
        label = next(t for t in texts if t.startswith(kind))
        assert f"{m.deflection[i] * 1e3:.4g} mm" in label
        assert "(" + ", ".join(f"{c:.3g}" for c in m.points[i]) + ")" in label
        coll = next(c for c in ax.collections if c.get_label() == label)
        np.testing.assert_allclose(np.ravel(coll._offsets3d), m.points[i])
    # the point cloud is semi-transparent and the front octant is cut away
    cloud = ax.collections[0]
    assert cloud.get_alpha() < 1
    assert len(cloud._offsets3d[0]) < m.valid.sum()
    assert "cut away" in ax.get_title()


def test_fig6_is_a_log_scale_with_the_threshold_marked(small_maps):
    from matplotlib.colors import LogNorm

    from parastiff import plotting

    m = small_maps["fz"]
    rel = ps.DeflectionMap(
        m.points, m.twists, np.where(m.valid, 1e-15, np.nan), m.flags, "x", None, "rel", grid=m.grid
    )
    for fig in (
        plotting.scatter3d(rel, unit="1", log=True, threshold=1e-11),
        plotting.slices(rel, unit="1", log=True, threshold=1e-11),
    ):
        cbar_ax = fig.axes[-1]
        mappable = next(a for a in fig.axes if a.collections).collections[0]
        assert isinstance(mappable.norm, LogNorm)
        assert mappable.norm.vmin <= 1e-15 < 1e-11 < mappable.norm.vmax  # threshold on the scale
        lines = [ln.get_ydata()[0] for ln in cbar_ax.get_lines()]
        assert 1e-11 in lines


def test_slices_name_the_extremes_on_their_slices(small_maps):
    m = small_maps["worst"]
    fig = m.plot_slices(max_panels=3)  # the extremes' slices are swapped in
    titles = [a.get_title() for a in fig.axes if a.get_visible()]
    v = np.flatnonzero(m.valid)
    for kind, i in (("min", v[np.argmin(m.deflection[v])]), ("max", v[np.argmax(m.deflection[v])])):
        t = next(t for t in titles if f"{kind} {m.deflection[i] * 1e3:.4g} mm" in t)
        assert t.startswith(f"z = {m.points[i, 2]:.3g} m")


def test_rotation_figure_shows_each_loads_largest_rotation(small_maps):
    from parastiff import plotting

    rows = paper.rotation_rows(small_maps, 1000.0)
    fig = plotting.rotation_slices(rows, small_maps["fx"].grid)
    titles = "\n".join(a.get_title() for a in fig.axes)
    for key, (_label, values) in rows.items():
        assert f"{key}: z = " in titles
        assert f"max {np.nanmax(values) * 1e3:.3g} mrad" in titles
    labels = [a.get_ylabel() for a in fig.axes if "rotation [mrad]" in a.get_ylabel()]
    assert len(labels) == 4
    assert any("largest over all directions" in lab for lab in labels)


def test_ellipsoids_match_the_worst_case_of_the_core(robot):
    from parastiff import plotting

    pts = np.array([[0.5, 0.5, 0.5], [0.2, 0.2, 0.8], [0.8, 0.8, 0.2]])
    lengths, axes = plotting.semi_axes(robot, pts, force=1000.0)
    # longest semi-axis = the core's worst-case deflection (robot.max_deflection, MSA)
    np.testing.assert_allclose(
        lengths[:, 0], robot.max_deflection(pts, force=1000.0, method="msa"), rtol=1e-10
    )
    # an axis direction, pushed with 1000 N, deflects along itself by its semi-axis
    for p, ln, ax3 in zip(pts, lengths, axes):
        for j in range(3):
            t = robot.deflection(p, [*(1000.0 * ax3[:, j]), 0, 0, 0], method="msa")[:3]
            np.testing.assert_allclose(t, ln[j] * ax3[:, j], rtol=1e-9, atol=1e-15)
    fig = plotting.ellipsoids(robot, pts)
    ax = fig.axes[0]
    texts = _legend_texts(ax)
    assert len(texts) == 3
    for t, ln in zip(texts, lengths):
        assert " / ".join(f"{v * 1e3:.3f}" for v in ln) + " mm" in t
    assert "magnified" in ax.get_legend().get_title().get_text()


def test_the_paper_lives_in_its_subpackage_only():
    """paper_claims and leg_distances are parastiff.paper's; no old path re-exports them."""
    import parastiff.maps
    from parastiff import cli

    assert paper.paper_claims is paper.claims.paper_claims
    assert paper.leg_distances is paper.claims.leg_distances
    for where in (ps, parastiff.maps, cli):
        assert not hasattr(where, "paper_claims") and not hasattr(where, "leg_distances")
        assert not hasattr(where, "run_paper") and not hasattr(where, "PAPER_FILES")


def test_run_paper_reports_progress_through_a_callable(tmp_path):
    """The paper reports progress to the callable it is given (the CLI passes its bar)."""
    seen: list[tuple[str, int]] = []
    g = ps.grid(3)
    paper.run_paper(ps.Tripteron(), g, tmp_path, figures=False, progress=lambda *a: seen.append(a))
    stages = [s for s, n in seen if n == 0]
    assert stages == [f"{m} {k}" for m in ("vjm", "msa") for k in ("fx", "fy", "fz", "worst")]
    assert sum(n for _, n in seen) == paper.TIMED_MAPS * g.size


# ---------------------------------------------------------------- issue 25, item 4
def test_paper_solver_default_is_one_value_in_help_code_and_docs(tmp_path):
    """`paper --help`, docs/cli.md and the run itself name the same default MSA solver."""
    import inspect
    import re

    from parastiff.cli import entry_point

    default = paper.PAPER_SOLVER
    assert default in ps.SOLVERS
    r = run("paper", "--help")
    assert r.returncode == 0, r.stderr
    said = re.search(r"\(default:\s+(\w+)", " ".join(r.stdout.split()).split("--solver", 1)[1])
    assert said is not None and said.group(1) == default
    action = next(
        a
        for a in entry_point.build_parser()._subparsers._group_actions[0].choices["paper"]._actions
        if "--solver" in a.option_strings
    )
    assert action.default == default
    assert inspect.signature(paper.run_paper).parameters["solver"].default == default
    row = next(
        line
        for line in (Path(__file__).parent.parent / "docs" / "cli.md").read_text().splitlines()
        if line.startswith("| `--solver") and "aggregated" in line
    )
    assert f"default `{default}`" in row
    # the run without --solver uses it, and records it
    r = run("paper", "--out", str(tmp_path), "--grid", "3", "--quiet", "--no-figures")
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["solver"] == default
    assert f"(MSA solver: {default})" in (tmp_path / "summary.md").read_text()


def test_fig6_says_it_is_a_dimensionless_relative_difference(tmp_path, monkeypatch):
    """Fig. 6's colour bar and title name the relative deflection difference, without unit."""
    from parastiff.plotting import map_figures

    seen: dict = {}
    real = map_figures.scatter3d

    def spy(m, path=None, **kw):
        if path is not None and Path(path).name.startswith(".fig6"):
            seen.update(kw)
        return real(m, path, **kw)

    monkeypatch.setattr(map_figures, "scatter3d", spy)
    robot = ps.Tripteron()
    r = paper.run_paper(robot, ps.grid(3), tmp_path)
    assert seen["unit"] == "1"
    assert "relative" in seen["title"] and "dimensionless" in seen["label"]
    assert "threshold" not in seen and "threshold" not in seen["title"]
    assert f"{r['max_vjm_msa_relative_difference']:.2g}" in seen["title"]
