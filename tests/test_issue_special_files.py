"""A model path that is not a regular file is refused at once, from Python and from the CLI
(issue 24, C2).

What broke: ``ps.Model.from_file`` on a FIFO with no writer blocked forever, holding the GIL,
so Ctrl-C did nothing; the CLI's ``--model FIFO`` said "no such model file". Each call runs in
a child process with a timeout, so a regression fails here instead of hanging the suite.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs os.mkfifo")


def _child(code: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=60,
    )


def test_from_file_on_a_fifo_raises_invalid_model_error(tmp_path):
    fifo = tmp_path / "model.toml"
    os.mkfifo(fifo)
    done = _child(
        f"""
        import parastiff as ps
        try:
            ps.Model.from_file({str(fifo)!r})
        except ps.InvalidModelError as e:
            print(type(e).__name__, "|", e.reason)
        """
    )
    assert done.returncode == 0, done.stderr
    name, reason = done.stdout.strip().split(" | ")
    assert name == "InvalidModelError"
    assert "not a regular file" in reason and "a FIFO" in reason


@pytest.mark.parametrize("kind", ["fifo", "folder"])
def test_the_cli_refuses_a_model_that_is_not_a_regular_file(tmp_path, kind):
    path = tmp_path / "model.toml"
    os.mkfifo(path) if kind == "fifo" else path.mkdir()
    done = subprocess.run(
        [sys.executable, "-m", "parastiff", "stiffness", "0.5", "0.5", "0.5", "--model", str(path)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode != 0
    assert "not a regular file" in done.stderr and "Traceback" not in done.stderr
