"""PEP 517 build backend of parastiff: maturin's, made to say what it is doing.

pip runs a build backend with its output captured and shows only a spinner, or "still running..."
every minute, while the first build compiles the Rust core for several minutes. This backend is
maturin's own hooks, re-exported, except that ``build_wheel`` (and ``build_editable``) let cargo
write its progress straight to the user's terminal (``/dev/tty``) when pip has captured standard
error, after one line that says what is being built. Without a terminal (CI, ``pip install -v``
where output is already shown, or ``PARASTIFF_BUILD_QUIET=1``) nothing changes.
"""

from __future__ import annotations

import contextlib
import os
import sys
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

NOTICE = (
    "parastiff: compiling the Rust extension with cargo (release profile); a first build takes "
    "several minutes, later builds reuse target/. Cargo's progress:\n"
)


@contextlib.contextmanager
def _stderr_on_terminal() -> Iterator[None]:
    """While inside, file descriptor 2 (inherited by cargo) is the terminal, if pip hid it."""
    if os.environ.get("PARASTIFF_BUILD_QUIET") or sys.stderr.isatty():
        yield
        return
    try:
        tty = os.open("/dev/tty", os.O_WRONLY | os.O_NOCTTY)
    except OSError:  # no controlling terminal: CI, a service, a pipe
        yield
        return
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        os.write(tty, NOTICE.encode())
        os.dup2(tty, 2)
        yield
    finally:
        sys.stderr.flush()
        os.dup2(saved, 2)
        os.close(saved)
        os.close(tty)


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
