"""The ``parastiff`` command line, end to end (subprocess) and in-process."""

from __future__ import annotations

import io
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import parastiff as ps
from parastiff import cli
from parastiff.maps import CSV_HEADER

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


def read_csv(path: Path) -> tuple[np.ndarray, np.ndarray]:
    lines = path.read_text().splitlines()
    assert lines[0] == CSV_HEADER
    rows = [line.split(",") for line in lines[1:]]
    return np.array([[float(c) for c in r[:7]] for r in rows]), np.array([r[7] for r in rows])


def assert_png(path: Path) -> None:
    import matplotlib.image

    assert path.read_bytes()[:8] == PNG_SIGNATURE, path
    img = matplotlib.image.imread(path)
    assert img.ndim == 3, path
    assert min(img.shape[:2]) > 200, path
    assert float(np.std(img)) > 0.01, f"{path} looks blank"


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
    k = ps.Tripteron().stiffness([0.3, 0.6, 0.2], method="msa")
    np.testing.assert_allclose(np.array(d["stiffness"]), k, rtol=1e-12, atol=1e-9 * np.abs(k).max())
    np.testing.assert_allclose(d["eigenvalues"], np.linalg.eigvalsh(k), rtol=1e-9)
    assert d["condition_number"] >= 1


def test_stiffness_text():
    r = run("stiffness", "0.5", "0.5", "0.5")
    assert r.returncode == 0, r.stderr
    assert "eigenvalues" in r.stdout
    assert "condition number" in r.stdout
    assert "translational compliance" in r.stdout
    d = json.loads(run("stiffness", "0.5", "0.5", "0.5", "--json").stdout)
    np.testing.assert_allclose(
        np.diag(d["translational_compliance"]), 1.203e-6, rtol=1e-3
    )  # SPEC §5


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
    p = cli.Progress(100, stream=s)
    p.stage("vjm fx")
    p(50)
    p(50)
    p.close()
    assert "100.0%" in s.getvalue()
    assert "vjm fx" in s.getvalue()
    assert "#" * 30 in s.getvalue()
    quiet = Tty()
    cli.Progress(100, enabled=False, stream=quiet)(100)
    assert quiet.getvalue() == ""
    pipe = io.StringIO()
    cli.Progress(100, stream=pipe)(100)
    assert pipe.getvalue() == ""
