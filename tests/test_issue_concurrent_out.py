"""Two runs into one ``--out`` folder at the same time: the second is refused, clearly, and the
folder is never a mix of both (issue 24, D1).

What broke: two ``parastiff map`` runs into the same ``--out`` both exited 0 and left a folder
marked complete whose ``summary.json`` came from one run and ``map.csv`` from the other. A run
now holds a lock on the folder (``.parastiff.lock``, ``flock``) from :meth:`begin` to
:meth:`finish`; the operating system drops it if the process dies.
"""

from __future__ import annotations

import fcntl
import os
import subprocess
import sys

import pytest

from parastiff import cli
from parastiff._output import LOCK, MARKER, OutputConflictError, OutputFolder, verify


def _folder(path) -> OutputFolder:
    return OutputFolder(path, produces=["a.txt", MARKER], writes=["a.txt"], command="test")


def test_a_second_run_is_refused_while_the_first_writes(tmp_path):
    first, second = _folder(tmp_path), _folder(tmp_path)
    first.begin()
    with pytest.raises(OutputConflictError, match="another parastiff run"):
        second.check()  # refused before computing, too
    with pytest.raises(OutputConflictError, match="another parastiff run"):
        second.begin()
    first.write_text("a.txt", "first")
    first.finish({})
    assert not (tmp_path / LOCK).exists()  # the holder removes it
    second.begin()  # the folder is free again
    second.write_text("a.txt", "second")
    second.finish({})
    assert verify(tmp_path) == [] and (tmp_path / "a.txt").read_text() == "second"


def test_a_run_that_stops_early_releases_the_folder(tmp_path):
    first = _folder(tmp_path)
    first.begin()
    first.release()  # e.g. an error between begin and finish
    first.release()  # idempotent
    second = _folder(tmp_path)
    second.begin()
    second.release()


def test_a_refused_begin_does_not_keep_the_lock(tmp_path):
    (tmp_path / "a.txt").write_text("not ours")  # a foreign file: begin refuses
    with pytest.raises(OutputConflictError, match="not listed"):
        _folder(tmp_path).begin()
    (tmp_path / "a.txt").unlink()
    _folder(tmp_path).begin()  # not locked by the refused run


def test_the_cli_refuses_a_folder_another_run_holds(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    fd = os.open(out / LOCK, os.O_RDWR | os.O_CREAT)
    fcntl.flock(fd, fcntl.LOCK_EX)  # as a run in progress holds it
    try:
        code = cli.main(["map", "-q", "--grid", "3", "--out", str(out)])
    finally:
        os.close(fd)
    err = capsys.readouterr().err
    assert code != 0 and "another parastiff run is writing into" in err
    assert "Traceback" not in err
    assert sorted(p.name for p in out.iterdir()) == [LOCK]  # nothing computed or written


def test_two_map_runs_at_once_never_leave_a_mixed_folder(tmp_path):
    out = tmp_path / "out"
    runs = [
        subprocess.Popen(
            [
                sys.executable,
                "-m",
                "parastiff",
                "map",
                "-q",
                "--grid",
                "9",
                "--out",
                str(out),
                "--force",
                force,
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for force in ("1000,0,0", "0,1000,0")
    ]
    done = [(r.wait(timeout=120), r.stderr.read()) for r in runs]
    for r in runs:
        r.stdout.close()
        r.stderr.close()
    assert any(code == 0 for code, _ in done), done
    for code, err in done:  # each either completed or was refused, saying why
        assert code == 0 or "another parastiff run is writing into" in err, err
    assert verify(out) == []  # every file is the one summary.json records
    assert not (out / LOCK).exists()
