"""Issue 10, item 11: the command line's arguments, tried as a hostile user would.

Before: ``paper --grid 100000`` and ``--elements-per-link 99999999999999999999`` printed
tracebacks, ``map --grid 1000`` was killed by the OOM killer after 46 s,
``stiffness .5 .5 .5 --force -5`` printed a negative deflection with exit 0, ``--out ""``
wrote into the current folder, ``map --method vjm --solver dense`` was accepted silently,
``--force -1000,0,0`` failed with "expected one argument", and ``map --grid 1`` or an
all-unreachable map exited 0 with "n/a". Each now exits 2 with one line, or works.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import parastiff as ps


def run(*args: str, cwd: Path | None = None, timeout: float = 120) -> subprocess.CompletedProcess:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run(
        [sys.executable, "-m", "parastiff", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
        cwd=cwd,
    )


def assert_one_line_error(r: subprocess.CompletedProcess, needle: str, code: int = 2) -> None:
    assert r.returncode == code, (r.returncode, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("parastiff"), lines[0]
    assert needle in lines[0], lines[0]


def test_map_grid_1000_is_refused_before_allocating():
    t0 = time.perf_counter()
    r = run("map", "--grid", "1000", "--quiet")
    assert_one_line_error(r, "memory")
    assert "1e+09 points" in r.stderr
    assert time.perf_counter() - t0 < 30  # refused up front, not after computing


def test_paper_huge_grid_is_refused_and_writes_nothing(tmp_path):
    r = run("paper", "--grid", "100000", "--out", str(tmp_path / "out"))
    assert_one_line_error(r, "memory")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("value", ["99999999999999999999", str(2**63)])
@pytest.mark.parametrize("solver", ["chain", "sparse"])
def test_huge_elements_per_link_is_one_line(value, solver):
    r = run(
        "stiffness",
        ".5",
        ".5",
        ".5",
        "--method",
        "msa",
        "--solver",
        solver,
        "--elements-per-link",
        value,
    )
    assert_one_line_error(r, "elements_per_link")


@pytest.mark.parametrize("value", ["100000", str(2**62)])
@pytest.mark.parametrize(
    "method", [["--method", "msa-dense"], ["--method", "msa", "--solver", "dense"]]
)
def test_elements_per_link_beyond_memory_with_the_dense_solver_is_refused(value, method):
    t0 = time.perf_counter()
    r = run("stiffness", ".5", ".5", ".5", *method, "--elements-per-link", value)
    assert_one_line_error(r, "memory")
    assert "--elements-per-link" in r.stderr
    assert time.perf_counter() - t0 < 30


def test_msa_without_a_solver_is_not_the_dense_one():
    """``--method msa`` runs the core's default solver (auto: the chain condensation), whose
    memory does not grow like the dense system's: the core's element limit refuses instead."""
    from parastiff.methods import DEFAULT_SOLVER, msa_solver

    assert msa_solver("msa", None) == DEFAULT_SOLVER == ps.SOLVERS[0] != "dense"
    assert msa_solver("msa-dense", None) == "dense" and msa_solver("vjm", "dense") is None
    r = run("stiffness", ".5", ".5", ".5", "--method", "msa", "--elements-per-link", "100000")
    assert_one_line_error(r, "MAX_ELEMENTS_PER_LINK")
    assert "memory" not in r.stderr


@pytest.mark.parametrize("force", ["-5", "0", "-0.0"])
def test_stiffness_force_must_be_positive(force):
    r = run("stiffness", ".5", ".5", ".5", "--force", force)
    assert_one_line_error(r, "must be > 0")
    assert r.stdout == ""


@pytest.mark.parametrize("cmd", [["map", "--grid", "2", "--quiet"], ["paper", "--grid", "2"]])
def test_empty_out_is_refused(tmp_path, cmd):
    r = run(*cmd, "--out", "", cwd=tmp_path)
    assert_one_line_error(r, "must not be empty")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "method_solver",
    [["--method", "vjm", "--solver", "dense"], ["--method", "msa-dense", "--solver", "sparse"]],
)
def test_map_method_and_solver_conflict_like_the_api(method_solver):
    r = run("map", "--grid", "2", "--quiet", *method_solver)
    assert_one_line_error(r, "solver")
    with pytest.raises(ps.InvalidParameterError):
        ps.Tripteron().stiffness([0.5, 0.5, 0.5], method_solver[1], solver=method_solver[3])


def test_negative_values_after_options_are_values(tmp_path):
    r = run("map", "--force", "-1000,0,0", "--paper-grid", "--quiet")
    assert r.returncode == 0, r.stderr
    assert "F = 1000 N along -X" in r.stdout
    r = run(
        "map",
        "--wrench",
        "-1,0,0,0,0,-5",
        "--x",
        "-0.0,0.5,2",
        "--grid",
        "2",
        "--quiet",
        "--out",
        str(tmp_path),
    )
    assert r.returncode == 0, r.stderr
    data = np.loadtxt(tmp_path / "map.csv", delimiter=",", skiprows=1, usecols=range(7))
    robot = ps.Tripteron()
    ok = np.all(np.isfinite(data), axis=1)
    t = robot.deflection(data[ok, :3], [-1.0, 0, 0, 0, 0, -5.0])
    np.testing.assert_allclose(data[ok, 3:6], t[:, :3], rtol=1e-12)


def test_map_grid_1_says_no_point_was_computed(tmp_path):
    r = run("map", "--grid", "1", "--quiet", "--out", str(tmp_path / "out"))
    assert_one_line_error(r, "no point was computed")
    assert "singular 1" in r.stderr
    assert r.stdout == ""
    assert not (tmp_path / "out").exists()


def test_all_unreachable_map_exits_non_zero(tmp_path):
    r = run(
        "map", "--link-lengths", "0.2,0.2", "--grid", "3", "--quiet", "--out", str(tmp_path / "o")
    )
    assert_one_line_error(r, "no point was computed")
    assert "singular 3, unreachable 24" in r.stderr  # every point; the 3 on a rail fold
    assert not (tmp_path / "o").exists()


def test_large_maps_print_a_time_estimate_first(monkeypatch, capsys):
    from parastiff import cli
    from parastiff.cli import command_map

    monkeypatch.setattr(command_map, "LARGE_MAP", 8)
    assert cli.main(["map", "--grid", "2", "--force", "1,0,0"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err[0].startswith("parastiff: 8 points: about ")
    assert "s to compute (timed on 2048 points" in err[0]
    assert cli.main(["map", "--grid", "2", "--force", "1,0,0", "--quiet"]) == 0
    assert capsys.readouterr().err == ""


def test_negative_numbers_with_exponents_are_positional_values():
    r = run("stiffness", "-1e-3", ".5", ".5", "--json")
    assert r.returncode == 0, r.stderr
    import json

    d = json.loads(r.stdout)
    assert d["point"] == [-1e-3, 0.5, 0.5]
    k = ps.Tripteron().stiffness([-1e-3, 0.5, 0.5])
    np.testing.assert_allclose(d["stiffness"], k, rtol=1e-12, atol=1e-12 * np.abs(k).max())
