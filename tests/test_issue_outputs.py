"""Issue 10, item 10: the CLI's outputs are never half-written, and never stale.

A run writes each file atomically (temporary name, fsync, rename) and ``summary.json`` last,
recording every other file with its size and SHA-256. These tests SIGKILL real runs at random
moments and check what a reader finds; the checks parse the files and hash them here, with
``hashlib``, independently of ``parastiff._output``.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

from parastiff._output import JOURNAL, LOCK, OutputConflictError, OutputFolder, verify
from parastiff.map_result import CSV_HEADER

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
GRID = 4  # points per axis of the killed runs: small, so a run takes a few seconds


def cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "parastiff", *args]


def run(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run(cli(*args), capture_output=True, text=True, timeout=timeout, env=env)


def _snapshot(folder: Path) -> frozenset:
    try:
        return frozenset((p.name, p.stat().st_size, p.stat().st_mtime_ns) for p in folder.iterdir())
    except FileNotFoundError:  # not created yet, or a file vanished while listing
        return frozenset()


def killed_run(args: list[str], folder: Path, changes: int, delay_s: float) -> int | None:
    """Runs the CLI and SIGKILLs it ``delay_s`` after the ``changes``-th change seen in
    ``folder`` (a file created, grown, renamed or removed), i.e. at a random moment of the
    writing phase, often inside a write. Returns the exit code if the run ended first."""
    env = {**os.environ, "MPLBACKEND": "Agg"}
    p = subprocess.Popen(cli(*args), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    try:
        seen, last, deadline = 0, _snapshot(folder), time.monotonic() + 240
        while seen < changes and p.poll() is None:
            assert time.monotonic() < deadline, "the run neither changed the folder nor ended"
            now = _snapshot(folder)
            if now != last:
                seen, last = seen + 1, now
            time.sleep(0.001)
        time.sleep(delay_s)
    finally:
        if p.poll() is None:
            p.send_signal(signal.SIGKILL)
        p.wait(timeout=30)
    return None if p.returncode == -signal.SIGKILL else p.returncode


# ---------------------------------------------------------------- independent checks of files
def check_csv(path: Path, n_rows: int) -> None:
    text = path.read_text()
    assert text.endswith("\n"), f"{path.name} cut mid-line"
    lines = text.splitlines()
    assert lines[0] == CSV_HEADER, path.name
    assert len(lines) == n_rows + 1, f"{path.name}: {len(lines) - 1} of {n_rows} rows"
    for line in lines[1:]:
        cells = line.split(",")
        assert len(cells) == 11, f"{path.name}: incomplete row {line!r}"
        [float(c) for c in cells[:10]]
        assert cells[10] in ("ok", "singular", "unreachable")


def check_png(path: Path) -> None:
    import matplotlib.image

    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE, path.name
    assert data[-12:-4] == b"\x00\x00\x00\x00IEND", f"{path.name} has no IEND chunk (truncated)"
    assert matplotlib.image.imread(path).ndim == 3


def check_npz(path: Path) -> None:
    with zipfile.ZipFile(path) as z:
        assert z.testzip() is None, path.name
    with np.load(path, allow_pickle=False) as z:
        for key in z.files:
            z[key]


def check_outputs(folder: Path, n_rows: int) -> dict | None:
    """Every output present is complete; summary.json, if present, matches them all."""
    for p in folder.iterdir():
        if p.name.startswith("."):
            continue  # temporary files and the journal of an interrupted run: not outputs
        if p.suffix == ".csv":
            check_csv(p, n_rows)
        elif p.suffix == ".png":
            check_png(p)
        elif p.suffix == ".npz":
            check_npz(p)
        elif p.suffix == ".json":
            json.loads(p.read_text())
        elif p.suffix == ".md":
            assert p.read_text().rstrip().endswith(".")
    marker = folder / "summary.json"
    if not marker.exists():
        return None
    s = json.loads(marker.read_text())
    assert set(s["outputs"]) | {"summary.json"} == set(s["files"])
    for name, rec in s["outputs"].items():
        data = (folder / name).read_bytes()
        assert len(data) == rec["bytes"], name
        assert hashlib.sha256(data).hexdigest() == rec["sha256"], f"{name} differs from summary"
    listed = set(s["files"])
    ours = {p.name for p in folder.iterdir() if not p.name.startswith(".")}
    assert ours == listed, f"files not accounted for by summary.json: {ours ^ listed}"
    return s


@pytest.fixture(scope="module")
def complete_run(tmp_path_factory):
    """One complete small run and its duration (to place the kills)."""
    out = tmp_path_factory.mktemp("complete")
    t0 = time.perf_counter()
    r = run("paper", "--out", str(out), "--grid", str(GRID), "--quiet")
    elapsed = time.perf_counter() - t0
    assert r.returncode == 0, r.stderr
    return out, elapsed


def test_a_complete_run_is_consistent(complete_run):
    out, _ = complete_run
    s = check_outputs(out, GRID**3)
    assert s is not None and s["command"] == "paper"
    assert verify(out) == []
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temp files, no journal


@pytest.mark.parametrize("seed", range(3))
def test_sigkill_at_random_moments_leaves_only_complete_files(complete_run, tmp_path, seed):
    """A run into a fresh folder, then one with another load into a folder holding a complete
    run, each SIGKILLed at a random moment of its writing phase; then a run that completes."""
    src, _ = complete_run
    rng = np.random.default_rng(seed)
    fresh, rerun = tmp_path / "fresh", tmp_path / "rerun"
    shutil.copytree(src, rerun)
    for out, force in ((fresh, "1000"), (rerun, "900")):
        args = ["paper", "--out", str(out), "--grid", str(GRID), "--quiet", "--force", force]
        code = killed_run(args, out, int(rng.integers(1, 30)), float(rng.uniform(0, 0.3)))
        if out.exists():
            s = check_outputs(out, GRID**3)
            if code is None:
                # killed: a summary.json present must be this run's own, complete one
                assert s is None or s["force_N"] == float(force)
            else:
                assert code == 0 and s is not None and s["force_N"] == float(force)
    # the next run into the same folder recognises what the killed one left and completes
    r = run("paper", "--out", str(rerun), "--grid", str(GRID), "--quiet", "--no-figures")
    assert r.returncode == 0, r.stderr
    s = check_outputs(rerun, GRID**3)
    assert s is not None and not any(f.endswith(".png") for f in s["files"])
    assert not [p.name for p in rerun.iterdir() if p.name.startswith(".")]


def test_second_run_killed_never_leaves_new_files_beside_the_old_summary(complete_run, tmp_path):
    """Kill the second run right after its first CSV lands: the old summary.json is gone."""
    src, _ = complete_run
    out = tmp_path / "out"
    shutil.copytree(src, out)
    old_csv = (out / "map_fx.csv").read_bytes()
    env = {**os.environ, "MPLBACKEND": "Agg"}
    args = ["paper", "--out", str(out), "--grid", str(GRID), "--quiet", "--force", "900"]
    p = subprocess.Popen(cli(*args), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    try:
        deadline = time.monotonic() + 120
        while (out / "map_fx.csv").read_bytes() == old_csv and p.poll() is None:
            assert time.monotonic() < deadline
            time.sleep(0.002)
    finally:
        p.send_signal(signal.SIGKILL)
        p.wait(timeout=30)
    assert p.returncode == -signal.SIGKILL, "the run ended before it could be killed"
    assert not (out / "summary.json").exists()
    assert (out / JOURNAL).exists()  # what the interrupted run may have written
    check_outputs(out, GRID**3)


def test_no_figures_after_a_run_with_figures_removes_the_old_pngs(complete_run, tmp_path):
    src, _ = complete_run
    out = tmp_path / "out"
    shutil.copytree(src, out)
    assert list(out.glob("*.png"))
    r = run("paper", "--out", str(out), "--grid", "3", "--quiet", "--no-figures")
    assert r.returncode == 0, r.stderr
    assert not list(out.glob("*.png"))
    s = check_outputs(out, 27)
    assert s is not None and s["grid_points"] == 27


def test_unknown_files_with_our_names_are_refused(tmp_path):
    (tmp_path / "map_fx.csv").write_text("my own data\n")
    r = run("paper", "--out", str(tmp_path), "--grid", "3", "--quiet", "--no-figures")
    assert r.returncode == 2
    assert "map_fx.csv" in r.stderr and "another output folder" in r.stderr
    assert (tmp_path / "map_fx.csv").read_text() == "my own data\n"  # untouched
    assert sorted(p.name for p in tmp_path.iterdir()) == ["map_fx.csv"]


def test_another_commands_outputs_are_refused(tmp_path):
    r = run("map", "--force", "0,0,1000", "--grid", "3", "--quiet", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["command"] == "map"
    assert verify(tmp_path) == []
    check_outputs(tmp_path, 27)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    r = run("paper", "--out", str(tmp_path), "--grid", "3", "--quiet", "--no-figures")
    assert r.returncode == 2
    assert "parastiff map" in r.stderr
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


# ---------------------------------------------------------------- the writer itself
def test_a_failing_writer_leaves_the_old_file_and_no_temporary(tmp_path):
    out = OutputFolder(tmp_path, produces=("a.txt", "summary.json"), writes=("a.txt",), command="t")
    (tmp_path / "a.txt").write_text("old")
    (tmp_path / "summary.json").write_text(json.dumps({"command": "t", "files": ["a.txt"]}))
    out.begin()
    assert not (tmp_path / "summary.json").exists()

    def half(p: Path) -> None:
        p.write_text("new, half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        out.write("a.txt", half)
    assert (tmp_path / "a.txt").read_text() == "old"
    # the run still holds the folder's lock (a file of its own) until it ends
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([LOCK, JOURNAL, "a.txt"])
    with pytest.raises(RuntimeError, match=r"without writing a\.txt"):
        out.finish({})
    out.release()
    assert sorted(p.name for p in tmp_path.iterdir()) == [JOURNAL, "a.txt"]


def test_summary_records_sizes_and_hashes(tmp_path):
    out = OutputFolder(
        tmp_path,
        produces=("a.txt", "b.bin", "summary.json"),
        writes=("a.txt", "b.bin"),
        command="t",
    )
    out.begin()
    out.write_text("a.txt", "hello\n")
    out.write("b.bin", lambda p: p.write_bytes(bytes(range(256)) * 10))
    doc = out.finish({"x": 1})
    assert doc["outputs"]["a.txt"] == {
        "bytes": 6,
        "sha256": hashlib.sha256(b"hello\n").hexdigest(),
    }
    assert doc["outputs"]["b.bin"]["bytes"] == 2560
    assert json.loads((tmp_path / "summary.json").read_text()) == doc
    (tmp_path / "b.bin").write_bytes(b"tampered")
    assert verify(tmp_path) == ["b.bin: size or SHA-256 differs from summary.json"]


def test_a_foreign_summary_json_is_refused(tmp_path):
    (tmp_path / "summary.json").write_text('{"someone": "else"}')
    out = OutputFolder(tmp_path, produces=("a.txt", "summary.json"), writes=("a.txt",), command="t")
    with pytest.raises(OutputConflictError, match="not a parastiff summary"):
        out.begin()
    assert (tmp_path / "summary.json").read_text() == '{"someone": "else"}'
