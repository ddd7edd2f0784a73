"""Issue 25, item 5: what ``parastiff map`` writes, and that ``--out`` is checked first.

* ``map.csv`` names every column with its unit and has the rotations;
* ``--vtk`` writes ``map.vtu`` (meshio), read back here with ``meshio.read``;
* ``--save-stiffness K|C`` puts the core's K or C of every point in ``map.npz``;
* ``summary.json`` is documented in docs/cli.md, field by field;
* an unwritable ``--out`` (or one holding foreign files) fails before the map is computed.

Every array is compared with what the API returns for the same points.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import parastiff as ps
from parastiff import cli
from parastiff.cli import command_map
from parastiff.map_result import CSV_HEADER
from parastiff.maps import map_eigenvalues, map_matrices
from parastiff.model_source import rpy_matrix
from parastiff.pose_status import FLAGS

ROOT = Path(__file__).resolve().parent.parent
WRENCH = [300.0, -200.0, 1000.0, 20.0, -10.0, 5.0]


def run(*args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    cmd = [sys.executable, "-m", "parastiff", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)


def read_csv(path: Path) -> tuple[list[str], np.ndarray, np.ndarray]:
    lines = path.read_text().splitlines()
    names = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    data = np.array([[float(c) for c in r[:-1]] for r in rows])
    return names, data, np.array([r[-1] for r in rows])


def one_line_error(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("parastiff: error: "), err
    assert "Traceback" not in err
    return lines[0]


# ---------------------------------------------------------------- map.csv
def test_map_csv_names_units_and_has_the_rotations_of_the_core(tmp_path):
    r = run("map", "--wrench", ",".join(map(str, WRENCH)), "--grid", "4", "--quiet",
            "--out", str(tmp_path))  # fmt: skip
    assert r.returncode == 0, r.stderr
    names, data, flags = read_csv(tmp_path / "map.csv")
    assert ",".join(names) == CSV_HEADER
    assert names == ["x_m", "y_m", "z_m", "dx_m", "dy_m", "dz_m", "rx_rad", "ry_rad", "rz_rad",
                     "deflection_m", "flag"]  # fmt: skip
    ok = flags == "ok"
    assert 0 < ok.sum() < len(flags)
    t = ps.Tripteron().deflection(data[ok, :3], WRENCH)
    np.testing.assert_array_equal(data[ok, 3:9], t)  # translations and rotations, full precision
    assert np.all(np.abs(data[ok, 6:9]) > 0)  # the moments rotate the platform: not a zero column
    np.testing.assert_array_equal(data[ok, 9], np.linalg.norm(t[:, :3], axis=1))
    assert np.isnan(data[~ok, 3:]).all()


# ---------------------------------------------------------------- VTK
def test_to_vtk_reads_back_with_meshio_as_the_api_computes_it(tmp_path):
    import meshio  # the optional dependency of --vtk; in the test extra

    robot = ps.Tripteron()
    m = ps.deflection_map(robot, ps.grid(5), WRENCH, method="msa", solver="sparse")
    path = m.to_vtk(tmp_path / "m.vtu", eigenvalues=map_eigenvalues(robot, m))
    mesh = meshio.read(path)
    ok = m.valid
    assert 0 < ok.sum() < ok.size
    np.testing.assert_array_equal(mesh.points, m.points)
    assert [c.type for c in mesh.cells] == ["vertex"]
    np.testing.assert_array_equal(mesh.cells[0].data.ravel(), np.arange(ok.size))
    pd = mesh.point_data
    t = robot.deflection(m.points[ok], WRENCH, method="msa", solver="sparse")
    np.testing.assert_array_equal(pd["deflection_m"][ok], t[:, :3])
    np.testing.assert_array_equal(pd["rotation_rad"][ok], t[:, 3:])
    np.testing.assert_array_equal(pd["deflection_norm_m"], m.deflection)
    codes = ps.pose_flags(robot, m.points)
    np.testing.assert_array_equal(pd["status"], codes)
    assert [FLAGS[c] for c in pd["status"]] == m.flags.tolist()
    ev = robot.eigenvalues(m.points[ok], method="msa", solver="sparse")
    np.testing.assert_allclose(pd["stiffness_eigenvalues"][ok], np.sort(ev, axis=1), rtol=1e-9)
    for key in ("deflection_m", "rotation_rad", "deflection_norm_m", "stiffness_eigenvalues"):
        assert np.isnan(pd[key][~ok]).all(), key


def test_map_matrices_are_the_cores_with_the_maps_orientation():
    gs = ps.Model.preset("gough-stewart")
    ws = gs.workspace
    g = ps.grid(3, lo=ws["min"], hi=ws["max"])
    rot = rpy_matrix([0.0, 0.05, 0.1])
    m = ps.deflection_map(gs, g, WRENCH, orientation=rot)
    ok = m.valid
    assert ok.any()
    k, c = map_matrices(gs, m), map_matrices(gs, m, "compliance")
    assert k.shape == c.shape == (g.size, 6, 6)
    np.testing.assert_array_equal(k[ok], gs.stiffness(m.points[ok], orientation=rot))
    np.testing.assert_array_equal(c[ok], gs.compliance(m.points[ok], orientation=rot))
    assert not np.array_equal(k[ok], gs.stiffness(m.points[ok]))  # the orientation matters
    with pytest.raises(ps.InvalidParameterError, match="quantity"):
        map_matrices(gs, m, "mass")


def test_map_vtk_and_save_stiffness_from_the_cli(tmp_path):
    import meshio

    args = ["map", "--force", "0,0,-1000", "--method", "msa", "--solver", "sparse", "--grid", "3",
            "--quiet", "--vtk", "--save-stiffness", "C", "--out", str(tmp_path)]  # fmt: skip
    r = run(*args)
    assert r.returncode == 0, r.stderr
    robot = ps.Tripteron()
    z = np.load(tmp_path / "map.npz", allow_pickle=False)
    ok = z["flags"] == "ok"
    kw = {"method": "msa", "solver": "sparse"}
    assert z["compliance"].shape == (27, 6, 6) and "stiffness" not in z.files
    np.testing.assert_array_equal(z["compliance"][ok], robot.compliance(z["points"][ok], **kw))
    assert np.isnan(z["compliance"][~ok]).all()
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["saved_matrix"]["key"] == "compliance" and s["saved_matrix"]["shape"] == [27, 6, 6]
    assert "global frame" in s["saved_matrix"]["frame"] and "m/N" in s["saved_matrix"]["units"]
    assert "map.vtu" in s["files"] and "map.vtu" in s["outputs"]
    mesh = meshio.read(tmp_path / "map.vtu")
    np.testing.assert_array_equal(mesh.points, z["points"])
    np.testing.assert_array_equal(mesh.point_data["rotation_rad"], z["twists"][:, 3:])
    ev = robot.eigenvalues(z["points"][ok], **kw)
    np.testing.assert_allclose(
        mesh.point_data["stiffness_eigenvalues"][ok], np.sort(ev, axis=1), rtol=1e-9
    )
    # a later run without --vtk removes the old map.vtu (it is ours) and saves K instead
    r = run(*[a for a in args if a != "--vtk"][:-4], "--save-stiffness", "K", "--out",
            str(tmp_path))  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert not (tmp_path / "map.vtu").exists()
    z = np.load(tmp_path / "map.npz", allow_pickle=False)
    np.testing.assert_array_equal(z["stiffness"][ok], robot.stiffness(z["points"][ok], **kw))


def test_vtk_without_meshio_is_refused_before_computing(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "meshio", None)  # import meshio now raises ImportError
    calls = []
    monkeypatch.setattr(command_map, "_compute_map", lambda *a, **k: calls.append(a))
    out = tmp_path / "out"
    assert cli.main(["map", "--grid", "3", "--quiet", "--vtk", "--out", str(out)]) == 2
    line = one_line_error(capsys.readouterr().err)
    assert "meshio" in line and "parastiff[vtk]" in line
    assert calls == [] and not out.exists()
    m = ps.deflection_map(ps.Tripteron(), ps.grid(2, lo=0.3, hi=0.6), WRENCH)
    with pytest.raises(ImportError, match=r"parastiff\[vtk\]"):
        m.to_vtk(tmp_path / "m.vtu")


@pytest.mark.parametrize("option", [["--vtk"], ["--save-stiffness", "K"]])
def test_vtk_and_save_stiffness_need_out(option, monkeypatch, capsys):
    calls = []
    monkeypatch.setattr(command_map, "_compute_map", lambda *a, **k: calls.append(a))
    assert cli.main(["map", "--grid", "3", "--quiet", *option]) == 2
    assert "give --out DIR" in one_line_error(capsys.readouterr().err)
    assert calls == []


def test_save_stiffness_takes_k_or_c(capsys, tmp_path):
    assert cli.main(["map", "--grid", "2", "--save-stiffness", "X", "--out", str(tmp_path)]) == 2
    assert "invalid choice" in capsys.readouterr().err


# ---------------------------------------------------------------- --out checked before computing
def _unwritable(tmp_path: Path, kind: str) -> Path:
    if kind == "under a file":
        (tmp_path / "file").write_text("x")
        return tmp_path / "file" / "out"
    if os.geteuid() == 0:
        pytest.skip("root writes into read-only folders")
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    return ro / "out" if kind == "read-only parent" else ro


@pytest.mark.parametrize("kind", ["under a file", "read-only parent", "read-only folder"])
def test_unwritable_out_fails_fast_without_computing(tmp_path, monkeypatch, capsys, kind):
    out = _unwritable(tmp_path, kind)
    calls = []
    monkeypatch.setattr(command_map, "_compute_map", lambda *a, **k: calls.append(a))
    # a grid that would take minutes: the check must come first
    code = cli.main(["map", "--grid", "150", "--quiet", "--out", str(out)])
    line = one_line_error(capsys.readouterr().err)
    assert code == 1
    assert "cannot write the output folder" in line and str(out) in line
    assert "nothing was computed" in line
    assert calls == []


def test_unwritable_out_fails_fast_in_a_subprocess(tmp_path):
    """End to end: a 125,000-point MSA map that would take a minute exits in seconds."""
    import time

    (tmp_path / "file").write_text("x")
    t0 = time.perf_counter()
    r = run("map", "--grid", "50", "--method", "msa", "--solver", "dense", "--quiet",
            "--out", str(tmp_path / "file" / "out"))  # fmt: skip
    elapsed = time.perf_counter() - t0
    assert r.returncode == 1
    assert "cannot write the output folder" in one_line_error(r.stderr)
    assert r.stdout == ""  # no map summary printed: nothing was computed
    assert elapsed < 20, elapsed


def test_foreign_files_in_out_are_refused_before_computing(tmp_path, monkeypatch, capsys):
    (tmp_path / "map.csv").write_text("mine\n")
    calls = []
    monkeypatch.setattr(command_map, "_compute_map", lambda *a, **k: calls.append(a))
    assert cli.main(["map", "--grid", "3", "--quiet", "--out", str(tmp_path)]) == 2
    assert "map.csv" in one_line_error(capsys.readouterr().err)
    assert calls == [] and (tmp_path / "map.csv").read_text() == "mine\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["map.csv"]


def test_a_missing_out_folder_is_created_and_the_check_leaves_nothing(tmp_path):
    from parastiff._output import OutputFolder

    out = tmp_path / "a" / "b"
    OutputFolder(out, produces=("x", "summary.json"), writes=("x",), command="t").check()
    assert list(tmp_path.iterdir()) == []  # the check wrote nothing, created nothing
    r = run("map", "--grid", "3", "--quiet", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert (out / "summary.json").is_file()


# ---------------------------------------------------------------- summary.json documented
def test_map_summary_json_fields_are_documented_and_match_the_api(tmp_path):
    r = run("map", "--force", "0,0,-1000", "--grid", "3", "--quiet", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    doc = (ROOT / "docs" / "cli.md").read_text().split("## `parastiff map`", 1)[1]
    doc = doc.split("\n## ", 1)[0]
    missing = [k for k in s if f"`{k}`" not in doc]
    assert missing == [], f"summary.json fields not described in docs/cli.md: {missing}"
    for sub in ("value_m", "at"):  # the keys of min and max
        assert f'"{sub}"' in doc
    assert f"`{s['command']}`" in doc or f'`"{s["command"]}"`' in doc
    # the values are the map's, from the API
    m = ps.deflection_map(ps.Tripteron(), ps.grid(3), [0, 0, -1000.0, 0, 0, 0])
    assert s["max"]["value_m"] == pytest.approx(m.max()["value_m"], rel=1e-12)
    assert s["max"]["at"] == m.max()["at"]
    assert s["flags"] == m.counts and s["points"] == 27
    assert s["saved_matrix"] is None
    assert set(s["outputs"]) == {"map.csv", "map.npz", "map.png", "slices.png", "map.json"}
    mj = json.loads((tmp_path / "map.json").read_text())
    assert {k: v for k, v in s.items() if k not in ("command", "files", "outputs")} == {
        k: v for k, v in mj.items() if k != "files"
    }


def test_no_figures_writes_the_data_only_and_removes_old_figures(tmp_path):
    """Issue 25, item 3: the figures cost a fixed second or two against a 0.05 s map;
    ``--no-figures`` skips them (and a later run removes the earlier run's PNGs, ours)."""
    args = ["map", "--grid", "3", "--quiet", "--out", str(tmp_path)]
    assert run(*args).returncode == 0
    assert (tmp_path / "map.png").exists() and (tmp_path / "slices.png").exists()
    r = run(*args, "--no-figures")
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert "map.png" not in s["files"] and "slices.png" not in s["outputs"]
    assert not (tmp_path / "map.png").exists() and not (tmp_path / "slices.png").exists()
    z = np.load(tmp_path / "map.npz", allow_pickle=False)
    np.testing.assert_array_equal(
        z["deflection"], ps.worst_case_map(ps.Tripteron(), ps.grid(3), force=1000.0).deflection
    )
