"""The paper's reproduction end to end: ``parastiff paper`` (one run, shared by the module),
its files, numbers and summaries against the API. The claims and figures:
``test_paper_claims.py``."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

import parastiff as ps
from cli_support import CSV_NAMES, WRENCHES, assert_png, read_csv, run
from parastiff import paper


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
