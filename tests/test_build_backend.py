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
    # What maturin and cargo do: they inherit file descriptor 2.
    warning = "Warning: `build-backend` in pyproject.toml is not set to `maturin`, ...\\n"
    code = f"import sys; sys.stderr.write('{warning}'); sys.stderr.write('Compiling x\\n')"
    subprocess.run([sys.executable, "-c", code])


def test_progress_reaches_the_terminal_when_stderr_is_captured(monkeypatch, tmp_path) -> None:
    b = backend()
    terminal = tmp_path / "tty"
    terminal.touch()
    monkeypatch.setattr(b, "_pip_terminal", lambda: str(terminal))
    monkeypatch.delenv("PARASTIFF_BUILD_QUIET", raising=False)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)
    with b._stderr_on_terminal():
        _child_writes_to_stderr()
    shown = terminal.read_text()
    assert shown.startswith("parastiff: compiling the Rust extension")
    assert shown.endswith("Compiling x\n")
    assert "not set to `maturin`" not in shown  # maturin's warning, untrue here, is dropped
    # fd 2 is restored: after the block, a child's output no longer goes to the terminal
    _child_writes_to_stderr()
    assert terminal.read_text() == shown


@pytest.mark.parametrize(
    ("args", "profile"),
    [(None, "release"), ("--profile dev", "dev"), ("--profile=dev --quiet", "dev")],
)
def test_the_notice_names_the_profile_that_cargo_builds(monkeypatch, args, profile) -> None:
    # pyproject's profile is release; the test command asks maturin for dev.
    if args is None:
        monkeypatch.delenv("MATURIN_PEP517_ARGS", raising=False)
    else:
        monkeypatch.setenv("MATURIN_PEP517_ARGS", args)
    assert f"({profile} profile)" in backend()._notice()


@pytest.mark.parametrize("why", ["quiet", "pip not on a terminal"])
def test_nothing_changes_without_a_terminal_or_when_asked(monkeypatch, tmp_path, why) -> None:
    b = backend()
    terminal = tmp_path / "tty"
    terminal.touch()
    found = None if why == "pip not on a terminal" else str(terminal)
    monkeypatch.setattr(b, "_pip_terminal", lambda: found)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)
    if why == "quiet":
        monkeypatch.setenv("PARASTIFF_BUILD_QUIET", "1")
    else:
        monkeypatch.delenv("PARASTIFF_BUILD_QUIET", raising=False)
    with b._stderr_on_terminal():
        _child_writes_to_stderr()
    assert terminal.read_text() == ""


def test_pip_terminal_is_the_parents_stderr_only_when_it_is_a_terminal() -> None:
    # Run as pip runs the backend: a child whose parent (this test's interpreter, under pytest's
    # capture) writes its stderr to a pipe or a file, never a terminal.
    code = f"import importlib.util as u; s = u.spec_from_file_location('b', {str(BACKEND)!r}); "
    code += "m = u.module_from_spec(s); s.loader.exec_module(m); print(m._pip_terminal())"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    parent_stderr = os.path.realpath("/proc/self/fd/2")
    expected = parent_stderr if parent_stderr.startswith(("/dev/pts/", "/dev/tty")) else None
    assert done.stdout.strip() == str(expected)
