"""PEP 517 build backend of parastiff: maturin's, made to say what it is doing.

pip runs a build backend with its output captured and shows only a spinner, or "still running..."
every minute, while the first build compiles the Rust core for several minutes. This backend is
maturin's own hooks, re-exported, except that ``build_wheel`` (and ``build_editable``) let cargo
write its progress (and any compile error) straight to the terminal that pip itself writes to,
after one line that says what is being built. Only when pip's standard error is a terminal:
when it goes to a file or a pipe (CI, ``pip install . 2>&1 | tee log``, scripts/time_check.py),
or with ``PARASTIFF_BUILD_QUIET=1``, nothing changes and pip's capture gets everything.
"""

from __future__ import annotations

import contextlib
import os
import sys
import threading
from collections.abc import Iterator
from typing import Any

import maturin
from maturin import (  # noqa: F401 (the re-exported PEP 517 hooks)
    build_sdist,
    get_requires_for_build_editable,
    get_requires_for_build_sdist,
    get_requires_for_build_wheel,
    prepare_metadata_for_build_editable,
    prepare_metadata_for_build_wheel,
)


def _notice() -> str:
    """The line said before cargo's progress: the profile is maturin's ``--profile`` from
    ``MATURIN_PEP517_ARGS`` (the test command builds ``dev``), else pyproject's ``release``."""
    args = os.environ.get("MATURIN_PEP517_ARGS", "").replace("--profile=", "--profile ").split()
    profile = next((b for a, b in zip(args, args[1:]) if a == "--profile"), "release")
    return (
        f"parastiff: compiling the Rust extension with cargo ({profile} profile); a first build "
        "takes several minutes, later builds reuse target/. Cargo's progress:\n"
    )


def _pip_terminal() -> str | None:
    """The terminal that pip (this process's parent) writes its standard error to, if it is
    one (Linux's ``/proc``; elsewhere None)."""
    try:
        path = os.path.realpath(f"/proc/{os.getppid()}/fd/2")
    except OSError:
        return None
    return path if path.startswith(("/dev/pts/", "/dev/tty")) else None


#: maturin's warning that pip "will not use maturin", untrue here (this backend is maturin's).
NOT_MATURIN = b"`build-backend` in pyproject.toml is not set to `maturin`"


def _forward(source: int, terminal: int) -> None:
    """Copies lines from ``source`` to ``terminal`` until end of file, without NOT_MATURIN."""
    with os.fdopen(source, "rb", buffering=0) as lines:
        for line in iter(lines.readline, b""):
            if NOT_MATURIN not in line:
                os.write(terminal, line)


@contextlib.contextmanager
def _stderr_on_terminal() -> Iterator[None]:
    """While inside, what cargo and maturin write to file descriptor 2 (which they inherit)
    reaches pip's terminal, if pip hid it, through a pipe that drops maturin's NOT_MATURIN."""
    terminal = None if os.environ.get("PARASTIFF_BUILD_QUIET") else _pip_terminal()
    if terminal is None or sys.stderr.isatty():
        yield
        return
    try:
        tty = os.open(terminal, os.O_WRONLY | os.O_NOCTTY)
    except OSError:
        yield
        return
    sys.stderr.flush()
    saved = os.dup(2)
    source, sink = os.pipe()
    forward = threading.Thread(target=_forward, args=(source, tty), daemon=True)
    color = os.environ.get("CARGO_TERM_COLOR")
    os.environ["CARGO_TERM_COLOR"] = "always"  # a pipe, but the lines end on a terminal
    try:
        os.write(tty, _notice().encode())
        os.dup2(sink, 2)
        os.close(sink)
        forward.start()
        yield
    finally:
        sys.stderr.flush()
        os.dup2(saved, 2)  # closes the pipe's last writer: the forwarding thread ends
        os.close(saved)
        if forward.is_alive():
            forward.join()
        os.close(tty)
        if color is None:
            os.environ.pop("CARGO_TERM_COLOR", None)
        else:
            os.environ["CARGO_TERM_COLOR"] = color


def build_wheel(
    wheel_directory: str,
    config_settings: dict[str, Any] | None = None,
    metadata_directory: str | None = None,
) -> str:
    """maturin's ``build_wheel``, with cargo's progress on the terminal."""
    with _stderr_on_terminal():
        return maturin.build_wheel(wheel_directory, config_settings, metadata_directory)


def build_editable(
    wheel_directory: str,
    config_settings: dict[str, Any] | None = None,
    metadata_directory: str | None = None,
) -> str:
    """maturin's ``build_editable``, with cargo's progress on the terminal."""
    with _stderr_on_terminal():
        return maturin.build_editable(wheel_directory, config_settings, metadata_directory)
