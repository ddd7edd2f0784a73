"""The paper's reproduction (parastiff.paper): ``parastiff paper`` end to end and the claims."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import parastiff as ps
from parastiff import paper
from parastiff.map_result import CSV_HEADER
from parastiff.paper import leg_distances, paper_claims
from parastiff.pose_status import pose_flags

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
CSV_NAMES = ("map_fx.csv", "map_fy.csv", "map_fz.csv", "map_worst.csv")
WRENCHES = {
    "fx": [1000.0, 0, 0, 0, 0, 0],
    "fy": [0, 1000.0, 0, 0, 0, 0],
    "fz": [0, 0, 1000.0, 0, 0, 0],
}


def run(
    *args: str, exe: list[str] | None = None, timeout: float = 300
) -> subprocess.CompletedProcess:
    cmd = (exe or [sys.executable, "-m", "parastiff"]) + list(args)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)


#: The CSV columns these tests read, by name (the header names each with its unit).
CSV_COLUMNS = ("x_m", "y_m", "z_m", "dx_m", "dy_m", "dz_m", "deflection_m")


def read_csv(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(x, y, z, dx, dy, dz, deflection) per row, picked by header name, and the flags."""
    lines = path.read_text().splitlines()
    assert lines[0] == CSV_HEADER
    names = lines[0].split(",")
    cols = [names.index(c) for c in CSV_COLUMNS]
    rows = [line.split(",") for line in lines[1:]]
    data = np.array([[float(r[i]) for i in cols] for r in rows])
    return data, np.array([r[names.index("flag")] for r in rows])


def assert_png(path: Path) -> None:
    import matplotlib.image

    assert path.read_bytes()[:8] == PNG_SIGNATURE, path
    img = matplotlib.image.imread(path)
    assert img.ndim == 3, path
    assert min(img.shape[:2]) > 200, path
    assert float(np.std(img)) > 0.01, f"{path} looks blank"


# ---------------------------------------------------------------- parastiff paper
@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    r = run("paper", "--out", str(out), "--grid", "6", "--quiet")
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    assert r.stdout == ""
    return out, json.loads((out / "summary.json").read_text())


def test_paper_writes_every_file(paper_run):
    out, summary = paper_run
    for name in paper.PAPER_FILES:
        assert (out / name).is_file(), name
        assert (out / name).stat().st_size > 0, name
    pngs = ("fig4a.png", "fig4b.png", "fig4c.png", "fig5.png", "fig6.png")
    for name in (*pngs, "rotation.png", "ellipsoids.png"):
        assert_png(out / name)
    slices = sorted(p.name for p in out.glob("slices_*.png"))
    assert slices == [
        "slices_diff.png",
        "slices_fx.png",
        "slices_fy.png",
        "slices_fz.png",
        "slices_worst.png",
    ]
    for name in slices:
        assert_png(out / name)
    assert sorted(summary["files"]) == sorted(paper.PAPER_FILES)


def test_paper_csv_files(paper_run):
    out, _ = paper_run
    g = ps.grid(6)
    for name in CSV_NAMES:
        data, flags = read_csv(out / name)
        assert data.shape == (216, 7)
        np.testing.assert_array_equal(data[:, :3], g.points)
        assert set(flags.tolist()) == {
            "ok",
            "singular",
        }  # the default grid includes the folding edges
        ok = flags == "ok"
        assert ok.sum() == 216 - 17
        assert np.all(np.isnan(data[~ok, 3:]))
        assert np.all(np.isfinite(data[ok, 3:]))
        np.testing.assert_allclose(data[ok, 6], np.linalg.norm(data[ok, 3:6], axis=1), rtol=1e-12)


def test_paper_numbers_match_the_api(paper_run):
    out, summary = paper_run
    robot = ps.Tripteron()
    pts = ps.grid(6).points
    rng = np.random.default_rng(0)
    for key, w in WRENCHES.items():
        data, flags = read_csv(out / f"map_{key}.csv")
        idx = rng.choice(np.flatnonzero(flags == "ok"), 10, replace=False)
        t = robot.deflection(pts[idx], w, method="vjm")
        np.testing.assert_allclose(data[idx, 3:6], t[:, :3], rtol=1e-12)
        m = summary["maps"][key]
        i = int(np.nanargmax(data[:, 6]))
        assert m["max"]["value_m"] == pytest.approx(data[i, 6], rel=1e-12)
        assert m["max"]["at"] == pytest.approx(pts[i].tolist())
        assert m["min"]["value_m"] == pytest.approx(np.nanmin(data[:, 6]), rel=1e-12)
        assert m["load"] == f"F = 1000 N along +{key[1].upper()}"
    data, flags = read_csv(out / "map_worst.csv")
    ok = flags == "ok"
    np.testing.assert_allclose(
        data[ok, 6], robot.max_deflection(pts[ok], force=1000.0, method="msa"), rtol=1e-11
    )
    # npz holds both methods and agrees with the CSV
    z = np.load(out / "maps.npz", allow_pickle=False)
    np.testing.assert_array_equal(z["vjm_worst_deflection"], data[:, 6])
    np.testing.assert_array_equal(z["flags"], flags)
    diff = np.nanmax(np.abs(z["vjm_fz_deflection"] - z["msa_fz_deflection"]))
    assert diff <= summary["max_vjm_msa_difference_m"] + 1e-300
    assert summary["max_vjm_msa_difference_m"] == pytest.approx(np.nanmax(z["difference"]))
    # the relative difference of Fig. 6, recomputed from both methods' twists
    rel = [
        np.linalg.norm(z[f"vjm_{k}_twists"][:, :3] - z[f"msa_{k}_twists"][:, :3], axis=1)
        / z[f"vjm_{k}_deflection"]
        for k in WRENCHES
    ]
    rel.append(
        np.abs(z["vjm_worst_deflection"] - z["msa_worst_deflection"]) / z["vjm_worst_deflection"]
    )
    assert summary["max_vjm_msa_relative_difference"] == pytest.approx(np.nanmax(rel), rel=1e-12)
    np.testing.assert_allclose(z["relative_difference"], np.max(rel, axis=0), rtol=1e-12)
    # the measure the threshold bounds is K's (docs/paper.md §7), recomputed from the API
    ok = z["flags"] == "ok"
    k_vjm = robot.stiffness(pts[ok], method="vjm")
    k_msa = robot.stiffness(pts[ok], method="msa", solver=paper.PAPER_SOLVER)
    k_rel = np.abs(k_msa - k_vjm).max(axis=(1, 2)) / np.abs(k_vjm).max(axis=(1, 2))
    np.testing.assert_allclose(z["stiffness_relative_difference"][ok], k_rel, rtol=1e-12)
    assert np.isnan(z["stiffness_relative_difference"][~ok]).all()
    k_max = summary["max_vjm_msa_stiffness_relative_difference"]
    assert k_max == pytest.approx(k_rel.max(), rel=1e-12)
    assert k_max < summary["agreement_threshold"] == paper.AGREEMENT_THRESHOLD == 1e-11
    assert "docs/paper.md" in summary["agreement_note"]


def test_paper_summary_json(paper_run):
    _, s = paper_run
    assert s["grid_points"] == 216
    assert s["point_flags"] == {"ok": 199, "singular": 17, "unreachable": 0}
    assert s["time_s"]["vjm"] > 0
    assert s["time_s"]["msa"] > 0
    assert s["msa_time_relative_to_vjm"] == pytest.approx(s["time_s"]["msa"] / s["time_s"]["vjm"])
    assert "speed_ratio" not in s  # one wording: "MSA takes r× the time of VJM"
    load = s["machine_load"]  # timings are read against the competition for the CPUs
    assert load["cpus"] == os.cpu_count()
    assert load["load_average_1min_before"] >= 0 and load["load_average_1min_after"] >= 0
    assert 0 <= s["max_vjm_msa_difference_m"] <= 1e-11 * 2e-3  # conventions.md: 1e-11 relative
    assert s["parameters"]["link_lengths"] == [0.75, 0.75]
    assert s["parameters"]["actuator_stiffness"] == 1e6
    assert s["grid"]["includes_boundary"] is True
    assert s["grid"]["paper_grid"] is False


def test_paper_claims_hold(paper_run):
    _, s = paper_run
    c = s["claims"]
    assert c["claim1"]["holds"]
    for r in c["claim1"]["per_axis"].values():
        assert r["variance_explained_by_distance"] > 0.95
        assert r["spearman_rho"] > 0.95
    assert c["claim2"]["holds"]
    e = c["equal_points"]
    assert e["flags"] == ["ok", "ok", "ok"]
    assert e["relative_spread"] < 0.05


def test_paper_summary_is_strict_json(paper_run):
    out, s = paper_run

    def no_constants(c: str) -> None:
        raise AssertionError(f"non-standard JSON constant {c}")

    json.loads((out / "summary.json").read_text(), parse_constant=no_constants)
    k = s["condition_number"]
    assert k["max"] >= k["min"] >= 1


def test_paper_without_regular_points_is_bad_input(tmp_path):
    r = run("paper", "--out", str(tmp_path / "x"), "--grid", "1")
    assert r.returncode == 2
    assert r.stderr.strip() == (
        "parastiff: error: the grid has no regular point (all 1 points are singular or unreachable)"
    )
    assert not (tmp_path / "x").exists()


def test_paper_summary_md(paper_run):
    out, s = paper_run
    md = (out / "summary.md").read_text()
    assert "speed ratio" not in md.lower()
    r = s["time_s"]["msa"] / s["time_s"]["vjm"]
    assert f"MSA takes **{r:.2g}×** the time of VJM" in md
    assert "Claim 1" in md
    assert "Claim 2" in md
    assert f"{s['time_s']['vjm']:.3f}" in md


def test_paper_grid_option(tmp_path):
    r = run("paper", "--out", str(tmp_path), "--paper-grid", "--no-figures", "--quiet")
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["grid_points"] == 729
    assert s["point_flags"]["ok"] == 729
    assert s["grid"]["paper_grid"] is True
    assert s["claims"]["claim2"]["worst_point"] == pytest.approx([0.9, 0.9, 0.1])
    assert not list(tmp_path.glob("*.png"))


def test_paper_progress_message(tmp_path):
    r = run("paper", "--out", str(tmp_path), "--grid", "3", "--no-figures")
    assert r.returncode == 0
    assert "VJM" in r.stderr
    assert "MSA" in r.stderr
    assert str(tmp_path) in r.stderr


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


def test_claim2_on_the_paper_grid(robot):
    g = ps.paper_grid()
    maps = {
        k: ps.deflection_map(robot, g, w, name=k)
        for k, w in (("fx", FX), ("fy", [0, 1000.0, 0, 0, 0, 0]), ("fz", FZ))
    }
    maps["worst"] = ps.worst_case_map(robot, g)
    c = paper_claims(robot, maps)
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
    maps = {
        k: ps.deflection_map(robot, g, w, name=k)
        for k, w in (("fx", FX), ("fy", [0, 1000.0, 0, 0, 0, 0]), ("fz", FZ))
    }
    maps["worst"] = ps.worst_case_map(robot, g)
    c = paper_claims(robot, maps)
    assert c["claim1"]["holds"]
    c2 = c["claim2"]
    assert c2["holds"]
    assert 0 <= c2["relative_gap"] < 1e-3
    assert c2["distance_worst_to_farthest_m"] <= 0.05 * np.sqrt(2) + 1e-12
    assert pose_flags(robot, [[1.0, 1.0, 0.0]]).tolist() == [ps.STATUSES.index("singular")]


# ---------------------------------------------------------------- summary beside the paper
def test_summary_compares_with_the_paper_in_numbers(paper_run):
    """summary.md quotes the paper's §VII timings and ~1e-15 m, and the authors' colour bars."""
    out, s = paper_run
    md = (out / "summary.md").read_text()
    p = s["paper"]
    assert p["time_s"] == {"vjm": 97.0, "msa": 4.5}  # §VII: "1 minute and 37 seconds", "4.5 s"
    assert "| 97 | 4.5 |" in md
    assert f"Paper: MSA takes {4.5 / 97:.2g}× the time of VJM" in md
    assert "paper: ~1e-15 m" in md
    assert "| 1.10 – 1.40 |" in md
    assert "| 2.0 – 2.6 |" in md


def test_authors_grid_ranges_match_the_api(paper_run):
    """parastiff's ranges on the 9³ grid 0.1…0.9, recomputed by robot.deflection."""
    out, s = paper_run
    md = (out / "summary.md").read_text()
    robot = ps.Tripteron()
    pts = np.stack(np.meshgrid(*(np.linspace(0.1, 0.9, 9),) * 3, indexing="ij"), axis=-1).reshape(
        -1, 3
    )
    loads = {**WRENCHES, "fxyz": [1000.0, 1000.0, 1000.0, 0, 0, 0]}
    for key, w in loads.items():
        d = np.linalg.norm(robot.deflection(pts, w, method="msa")[:, :3], axis=1) * 1e3
        r = s["authors_grid_ranges_mm"][key]
        assert r["points_ok"] == 729
        assert r["min_mm"] == pytest.approx(d.min(), rel=1e-10)
        assert r["max_mm"] == pytest.approx(d.max(), rel=1e-10)
        assert f"{d.min():.3f} – {d.max():.3f}" in md
    # the authors' single-axis colour bar (1.10–1.40 mm) brackets parastiff's range
    for key in WRENCHES:
        r = s["authors_grid_ranges_mm"][key]
        assert r["min_mm"] >= 1.10 and r["max_mm"] <= 1.40


def test_rotation_summary_matches_the_npz(paper_run):
    out, s = paper_run
    z = np.load(out / "maps.npz")
    for key in ("fx", "fy", "fz"):
        rot = np.linalg.norm(z[f"vjm_{key}_twists"][:, 3:], axis=1)
        assert s["rotation_max_rad"][key] == pytest.approx(np.nanmax(rot), rel=1e-12)
        assert 0 < s["rotation_max_rad"][key] < 1e-2
    assert s["rotation_max_rad"]["any"] >= max(s["rotation_max_rad"][k] for k in WRENCHES)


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


def test_summary_md_states_the_three_agreement_measures(paper_run):
    out, s = paper_run
    md = (out / "summary.md").read_text()
    k = s["max_vjm_msa_stiffness_relative_difference"]
    assert f"largest **{k:.2g}**, below the agreement threshold 1e-11" in md
    assert f"largest **{s['max_vjm_msa_difference_m']:.2g} m**" in md
    assert f"largest **{s['max_vjm_msa_relative_difference']:.2g}** — not held to 1e-11" in md
    assert "ABOVE" not in md
    # the same verdict from the renderer when K's difference is above the threshold
    bad = {**s, "max_vjm_msa_stiffness_relative_difference": 3e-11}
    assert "ABOVE the agreement threshold 1e-11" in paper.summary_markdown(bad)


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
