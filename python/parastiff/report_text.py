"""How points and deflections read in reports and messages (``summary.md``, the CLI's lines).

Example
-------
>>> point_text([0.5, 0.25, 1.0]), mm_text(0.00123), mm_text(None)
('(0.5, 0.25, 1)', '1.23 mm', 'n/a')
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["mm_text", "point_text"]


def point_text(p: Sequence[float] | None) -> str:
    """A point (m) as ``"(x, y, z)"`` to 4 significant digits; ``"n/a"`` for ``None``."""
    return "n/a" if p is None else "(" + ", ".join(f"{c:.4g}" for c in p) + ")"


def mm_text(v: float | None) -> str:
    """A length in m as ``"… mm"`` to 6 significant digits; ``"n/a"`` for ``None``."""
    return "n/a" if v is None else f"{v * 1e3:.6g} mm"
