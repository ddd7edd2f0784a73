"""Argument types and resource limits of the ``parastiff`` command line.

* Value parsers for argparse (``type=``): each rejects what the library would reject, with a
  one-line message naming the option (``--force -5`` is refused, ``--out ""`` is refused).
* :func:`join_negative_values`: ``--force -1000,0,0`` is a value, not an option (argparse
  only recognises plain negative numbers such as ``-5`` by itself).
* :func:`check_memory`: refuses, before allocating anything, work whose estimated memory does
  not fit (``map --grid 1000`` is 10⁹ points), with the estimate and the limit in the message.

Example
-------
>>> join_negative_values(["map", "--force", "-1000,0,0", "-q"], {"--force"})
['map', '--force=-1000,0,0', '-q']
>>> floats(3, "--at")("0.5, -0.2,1")
[0.5, -0.2, 1.0]
"""

from __future__ import annotations

import argparse
import math
import os
import re
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

__all__ = [
    "check_memory",
    "elbow",
    "finite",
    "floats",
    "join_negative_values",
    "memory_limit_bytes",
    "out_path",
    "positive_finite",
    "positive_int",
]

#: A value that starts like a negative number: ``-5``, ``-.5``, ``-1e3,0,0``, ``-inf``, ``-nan``.
_NEGATIVE = re.compile(r"^-(\d|\.\d|inf|nan)", re.IGNORECASE)


def join_negative_values(argv: Sequence[str], options: Iterable[str]) -> list[str]:
    """Rewrites ``OPTION -1,2,3`` as ``OPTION=-1,2,3`` for the value-taking ``options``."""
    opts = set(options)
    out: list[str] = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in opts and i + 1 < len(argv) and _NEGATIVE.match(argv[i + 1]):
            out.append(f"{a}={argv[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def floats(n: int | None, what: str) -> Callable[[str], list[float]]:
    """Parser of ``n`` comma-separated finite numbers (any count if ``n`` is ``None``)."""

    def parse(text: str) -> list[float]:
        try:
            vals = [float(t) for t in text.replace(" ", "").split(",") if t != ""]
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{what}: expected comma-separated numbers, got {text!r}"
            ) from None
        if n is not None and len(vals) != n:
            raise argparse.ArgumentTypeError(
                f"{what}: expected {n} comma-separated numbers, got {text!r}"
            )
        if not all(math.isfinite(v) for v in vals):
            raise argparse.ArgumentTypeError(f"{what}: values must be finite, got {text!r}")
        return vals

    return parse


def finite(text: str) -> float:
    """A finite number."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return v


def positive_finite(what: str) -> Callable[[str], float]:
    """Parser of a finite number > 0, e.g. ``positive_finite("force in N")``."""

    def parse(text: str) -> float:
        v = finite(text)
        if not v > 0:
            raise argparse.ArgumentTypeError(f"the {what} must be > 0, got {text!r}")
        return v

    return parse


def positive_int(text: str) -> int:
    """An integer >= 1."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {v}")
    return v


def elbow(text: str) -> int:
    """``+1`` or ``-1``."""
    if text.strip() in ("+1", "1", "+"):
        return 1
    if text.strip() in ("-1", "-"):
        return -1
    raise argparse.ArgumentTypeError(f"elbow must be +1 or -1, got {text!r}")


def out_path(text: str) -> Path:
    """A non-empty output path (``""`` would silently mean the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("the output path must not be empty")
    return Path(text)


def memory_limit_bytes() -> int:
    """Half of the memory available now (``MemAvailable``; else half the physical memory)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024 // 2
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") // 2
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return 4 << 30


def _gb(n: float) -> str:
    return f"{n / 2**30:.3g} GiB"


def check_memory(what: str, needed_bytes: float, hint: str, limit: int | None = None) -> None:
    """Raises ``ValueError`` (exit 2) if ``needed_bytes`` exceeds the limit.

    ``limit`` defaults to :func:`memory_limit_bytes`; ``hint`` says how to ask for less.
    """
    limit = memory_limit_bytes() if limit is None else limit
    if needed_bytes > limit:
        raise ValueError(
            f"{what} needs about {_gb(needed_bytes)} of memory, more than the limit of "
            f"{_gb(limit)} (half of the memory available); {hint}"
        )
