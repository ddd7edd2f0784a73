"""The in-tree build backend (build_backend/parastiff_build.py) is maturin's, and shows cargo's
progress on the terminal when pip hides the build's standard error.

What broke: a first `pip install .` showed only "still running..." for ten minutes while cargo
compiled, because pip captures a backend's output (issue 25).
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BACKEND = ROOT / "build_backend" / "parastiff_build.py"

maturin = pytest.importorskip("maturin")


def backend():
    spec = importlib.util.spec_from_file_location("parastiff_build", BACKEND)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_pyproject_names_this_backend() -> None:
    text = (ROOT / "pyproject.toml").read_text()
    assert 'build-backend = "parastiff_build"' in text
    assert 'backend-path = ["build_backend"]' in text


def test_every_pep517_hook_of_maturin_is_exported() -> None:
    b = backend()
    hooks = [
        "build_wheel",
        "build_sdist",
        "build_editable",
        "get_requires_for_build_wheel",
        "get_requires_for_build_sdist",
        "get_requires_for_build_editable",
        "prepare_metadata_for_build_wheel",
        "prepare_metadata_for_build_editable",
    ]
    for name in hooks:
        assert hasattr(maturin, name), name  # the hook exists upstream, so must here
        assert callable(getattr(b, name)), name


def _child_writes_to_stderr() -> None:
    # What cargo does: it inherits file descriptor 2.
    subprocess.run([sys.executable, "-c", "import sys; sys.stderr.write('Compiling x\\n')"])


def test_progress_reaches_the_terminal_when_stderr_is_captured(monkeypatch, tmp_path) -> None:
    b = backend()
    terminal = tmp_path / "tty"
    terminal.touch()
    real_open = os.open
    monkeypatch.setattr(
        b.os,
        "open",
        lambda path, flags, *a: real_open(terminal, os.O_WRONLY) if path == "/dev/tty" else None,
    )
    monkeypatch.delenv("PARASTIFF_BUILD_QUIET", raising=False)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)
    with b._stderr_on_terminal():
        _child_writes_to_stderr()
    shown = terminal.read_text()
    assert shown.startswith("parastiff: compiling the Rust extension")
    assert shown.endswith("Compiling x\n")
    # fd 2 is restored: after the block, a child's output no longer goes to the terminal
    _child_writes_to_stderr()
    assert terminal.read_text() == shown


@pytest.mark.parametrize("why", ["quiet", "no terminal"])
def test_nothing_changes_without_a_terminal_or_when_asked(monkeypatch, tmp_path, why) -> None:
    b = backend()
    terminal = tmp_path / "tty"
    terminal.touch()
    real_open = os.open

    def fake_open(path, flags, *a):
        if path != "/dev/tty":
            return real_open(path, flags, *a)
        if why == "no terminal":
            raise OSError(6, "No such device or address")
        return real_open(terminal, os.O_WRONLY)

    monkeypatch.setattr(b.os, "open", fake_open)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)
    if why == "quiet":
        monkeypatch.setenv("PARASTIFF_BUILD_QUIET", "1")
    else:
        monkeypatch.delenv("PARASTIFF_BUILD_QUIET", raising=False)
    with b._stderr_on_terminal():
        _child_writes_to_stderr()
    assert terminal.read_text() == ""
