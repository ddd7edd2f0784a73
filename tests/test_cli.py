"""The ``parastiff`` command line, end to end (subprocess) and in-process: maps, stiffness,
bad input, help. Models (``--model``): ``test_cli_models.py``."""

from __future__ import annotations

import io
import json
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

import parastiff as ps
from cli_support import ROOT, assert_png, read_csv, run
from parastiff import cli
from parastiff.cli.progress import Progress


# ---------------------------------------------------------------- parastiff map / stiffness
def test_map_force_writes_files_matching_the_api(tmp_path):
    r = run(
        "map",
        "--force",
        "0,0,-1000",
        "--grid",
        "4",
        "--method",
        "msa",
        "--solver",
        "sparse",
        "--link-lengths",
        "0.8,0.8",
        "--actuator-stiffness",
        "2e6",
        "--out",
        str(tmp_path),
        "--quiet",
    )
    assert r.returncode == 0, r.stderr
    assert "F = 1000 N along -Z" in r.stdout
    for name in ("map.csv", "map.npz", "map.png", "slices.png"):
        assert (tmp_path / name).is_file()
    assert_png(tmp_path / "map.png")
    data, flags = read_csv(tmp_path / "map.csv")
    robot = ps.Tripteron(link_lengths=(0.8, 0.8), actuator_stiffness=2e6)
    ok = flags == "ok"
    t = robot.deflection(data[ok, :3], [0, 0, -1000.0, 0, 0, 0], method="vjm")
    np.testing.assert_allclose(data[ok, 3:6], t[:, :3], rtol=1e-10)


def test_map_wrench_and_ranges(tmp_path):
    r = run(
        "map",
        "--wrench",
        "100,0,0,0,0,50",
        "--x",
        "0.2,0.8,3",
        "--y",
        "0.1,0.9",
        "--z",
        "0.5,0.5,1",
        "--grid",
        "4",
        "--out",
        str(tmp_path),
        "--quiet",
    )
    assert r.returncode == 0, r.stderr
    data, flags = read_csv(tmp_path / "map.csv")
    assert data.shape == (12, 7)
    assert np.all(flags == "ok")
    np.testing.assert_allclose(np.unique(data[:, 0]), [0.2, 0.5, 0.8])
    np.testing.assert_allclose(np.unique(data[:, 2]), [0.5])
    t = ps.Tripteron().deflection(data[:, :3], [100, 0, 0, 0, 0, 50.0])
    np.testing.assert_allclose(data[:, 3:6], t[:, :3], rtol=1e-12)


def test_map_default_is_the_worst_case():
    r = run("map", "--paper-grid", "--quiet")
    assert r.returncode == 0, r.stderr
    assert "worst case of |F| = 1000 N" in r.stdout
    assert "ok 729" in r.stdout


def test_stiffness_json_matches_the_api():
    r = run("stiffness", "0.3", "0.6", "0.2", "--method", "msa", "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    robot = ps.Tripteron()
    p = [0.3, 0.6, 0.2]
    k = robot.stiffness(p, method="msa")
    np.testing.assert_allclose(np.array(d["stiffness"]), k, rtol=1e-12, atol=1e-9 * np.abs(k).max())
    # the compliance is the core's; numpy's inverse of K is the independent reference
    c = np.array(d["compliance"])
    np.testing.assert_allclose(c, np.linalg.inv(k), rtol=1e-9, atol=1e-12 * np.abs(c).max())
    np.testing.assert_array_equal(np.array(d["translational_compliance"]), c[:3, :3])
    assert d["condition_number"] == pytest.approx(robot.condition_number(p, method="msa"))
    eig = np.linalg.eigvalsh(k)
    assert d["condition_number"] == pytest.approx(eig[-1] / eig[0], rel=1e-9)
    assert d["worst_case_deflection_m"] == pytest.approx(
        robot.max_deflection(p, force=1000.0, method="msa"), rel=1e-12
    )
    assert d["worst_case_deflection_m"] == pytest.approx(
        1000.0 * np.linalg.eigvalsh(np.linalg.inv(k)[:3, :3])[-1], rel=1e-9
    )
    assert np.linalg.norm(d["worst_case_direction"]) == pytest.approx(1.0)
    if hasattr(robot, "eigenvalues"):
        np.testing.assert_allclose(d["eigenvalues"], eig, rtol=1e-9)
    else:
        assert d["eigenvalues"] is None  # never recomputed in the CLI
    assert d["model"]["source"] == "builtin"
    assert d["model"]["parameters"]["link_lengths"] == [0.75, 0.75]


def test_stiffness_text():
    r = run("stiffness", "0.5", "0.5", "0.5")
    assert r.returncode == 0, r.stderr
    assert "model: tripteron" in r.stdout
    assert "eigenvalues" in r.stdout
    assert "condition number" in r.stdout
    assert "translational compliance" in r.stdout
    d = json.loads(run("stiffness", "0.5", "0.5", "0.5", "--json").stdout)
    np.testing.assert_allclose(
        np.diag(d["translational_compliance"]), 1.203e-6, rtol=1e-3
    )  # docs/conventions.md, 'What "correct" means'


def test_cli_has_no_linear_algebra():
    """The commands print what the core computes (issue 9): no numpy linear algebra."""
    for path in (ROOT / "python" / "parastiff" / "cli").glob("*.py"):
        assert "linalg" not in path.read_text(encoding="utf-8"), path.name


def test_map_records_the_robot(tmp_path):
    r = run("map", "--grid", "3", "--actuator-stiffness", "2e6", "--quiet", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert "model: tripteron" in r.stdout
    s = json.loads((tmp_path / "map.json").read_text())
    assert s["model"]["source"] == "builtin"
    assert s["model"]["parameters"]["actuator_stiffness"] == 2e6
    assert s["grid"]["points"] == 27
    assert s["files"] == ["map.csv", "map.npz", "map.png", "slices.png", "map.json"]
    z = np.load(tmp_path / "map.npz", allow_pickle=False)
    assert json.loads(str(z["metadata"]))["model"] == s["model"]
    from PIL import Image

    desc = json.loads(Image.open(tmp_path / "map.png").info["Description"])
    assert desc["model"]["parameters"]["actuator_stiffness"] == 2e6


def test_map_box_option(tmp_path):
    r = run(
        "map", "--box", "0.2,0.4,0.3,0.5,0.5,0.5", "--grid", "3", "--quiet", "--out", str(tmp_path)
    )
    assert r.returncode == 0, r.stderr
    data, flags = read_csv(tmp_path / "map.csv")
    assert data.shape == (9, 7)
    assert np.all(flags == "ok")
    np.testing.assert_allclose(np.unique(data[:, 0]), [0.2, 0.3, 0.4])
    np.testing.assert_allclose(np.unique(data[:, 1]), [0.3, 0.4, 0.5])
    np.testing.assert_allclose(np.unique(data[:, 2]), [0.5])
    d = ps.Tripteron().max_deflection(data[:, :3], force=1000.0)
    np.testing.assert_allclose(data[:, 6], d, rtol=1e-12)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["map", "--rpy", "0,0,0.1", "--grid", "2", "-q"], "--rpy needs --model"),
        (["map", "--box", "0,1,0,1,1,0", "-q"], "zmin must be <= zmax"),
        (["map", "--box", "0,1,0,1", "-q"], "6 comma-separated"),
    ],
)
def test_model_options_bad_input(args, needle):
    r = run(*args)
    assert r.returncode == 2, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert needle in r.stderr


@pytest.mark.skipif(hasattr(ps, "Model"), reason="this build has ps.Model")
def test_model_options_without_model_support_exit_2():
    for args in (["presets"], ["map", "--model", "gough-stewart", "-q"]):
        r = run(*args)
        assert r.returncode == 2
        assert "has no Model" in r.stderr


# ---------------------------------------------------------------- bad input: exit 2, one line
@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["map", "--wrench", "1,2,3"], "6 comma-separated"),
        (["map", "--force", "a,b,c"], "numbers"),
        (["map", "--method", "fem"], "invalid choice"),
        (["map", "--grid", "0"], ">= 1"),
        (["map", "--diameter", "-0.1", "--quiet"], "diameter"),
        (["map", "--worst", "-5", "--quiet"], "force"),
        (["map", "--x", "1,0", "--quiet"], "LO must be <= HI"),
        (["paper", "--grid", "3"], "--out"),
        (["stiffness", "0", "0", "0.5"], "singular"),
        (["stiffness", "0.5", "0.5", "0.5", "--link-lengths", "0.2,0.2"], "unreachable"),
        (["stiffness", "nan", "0", "0"], "finite"),
        (["stiffness", "0.5", "0.5"], "arguments"),
        (["frobnicate"], "invalid choice"),
        ([], "COMMAND"),
    ],
)
def test_bad_input_exit_code_2_one_line(args, needle):
    r = run(*args)
    assert r.returncode == 2, (args, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr
    if args:
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1, r.stderr
        assert lines[0].startswith("parastiff"), lines[0]
        assert "error" in lines[0]
    assert needle in r.stderr


def test_unwritable_output_is_exit_1(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    r = run("map", "--grid", "2", "--quiet", "--out", str(blocker / "sub"))
    assert r.returncode == 1
    assert "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


# ---------------------------------------------------------------- help, console script, in-process
def test_help_explains_units():
    for args in (["--help"], ["paper", "--help"], ["map", "--help"], ["stiffness", "--help"]):
        r = run(*args)
        assert r.returncode == 0
        assert " m" in r.stdout
        assert "N" in r.stdout
    r = run("map", "--help")
    assert "N*m" in r.stdout
    assert "Pa" in r.stdout
    assert "--link-lengths" in r.stdout


def test_console_script():
    exe = shutil.which("parastiff", path=str(Path(sys.executable).parent)) or shutil.which(
        "parastiff"
    )
    if exe is None:
        pytest.skip("the parastiff console script is not installed")
    r = run("stiffness", "0.5", "0.5", "0.5", "--json", exe=[exe])
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["point"] == [0.5, 0.5, 0.5]
    assert run("map", "--wrench", "1", exe=[exe]).returncode == 2


def test_main_in_process(capsys):
    assert cli.main(["stiffness", "0.5", "0.5", "0.5", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["method"] == "vjm"
    assert cli.main(["--help"]) == 0
    assert cli.main(["stiffness", "0", "0", "0.2"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("parastiff: error:")
    assert len(err.strip().splitlines()) == 1


def test_progress_bar_only_on_a_terminal():
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    s = Tty()
    p = Progress(100, stream=s)
    p.stage("vjm fx")
    p(50)
    p(50)
    p.close()
    assert "100.0%" in s.getvalue()
    assert "vjm fx" in s.getvalue()
    assert "#" * 30 in s.getvalue()
    quiet = Tty()
    Progress(100, enabled=False, stream=quiet)(100)
    assert quiet.getvalue() == ""
    pipe = io.StringIO()
    Progress(100, stream=pipe)(100)
    assert pipe.getvalue() == ""
