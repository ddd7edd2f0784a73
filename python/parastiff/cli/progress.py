"""The command line's progress bar on stderr (only on a terminal, never with ``--quiet``).

A :class:`Progress` is called with the number of poses finished (the ``progress=`` of
:func:`parastiff.deflection_map`); :meth:`Progress.report` is the ``progress(stage, poses)``
callable of :func:`parastiff.paper.run_paper`.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress"]


class Progress:
    """A minimal progress bar over ``total`` poses on ``stream`` (default stderr).

    It draws only if ``enabled`` and the stream is a terminal; :meth:`close` ends its line.
    """

    def __init__(
        self, total: int, *, enabled: bool = True, stream: TextIO | None = None, width: int = 30
    ):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.total = max(int(total), 1)
        self.done = 0
        self.width = width
        self.label = ""
        self.t0 = time.perf_counter()

    def stage(self, label: str) -> None:
        """Names the stage now running (shown after the counts)."""
        self.label = label
        self._draw()

    def __call__(self, n: int) -> None:
        """Counts ``n`` more poses done."""
        self.done += int(n)
        self._draw()

    def report(self, stage: str, poses: int) -> None:
        """``progress(stage, poses)``: the stage running and ``poses`` more done."""
        self.label = stage
        self(poses)

    def _draw(self) -> None:
        if not self.enabled:
            return
        frac = min(self.done / self.total, 1.0)
        fill = round(frac * self.width)
        bar = "#" * fill + "-" * (self.width - fill)
        el = time.perf_counter() - self.t0
        self.stream.write(
            f"\r[{bar}] {frac * 100:5.1f}% {self.done}/{self.total} poses {el:6.1f} s  "
            f"{self.label:<24}"
        )
        self.stream.flush()

    def close(self) -> None:
        """Ends the bar's line (if it drew)."""
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()
