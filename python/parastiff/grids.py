"""Rectilinear grids of platform points: the one grid builder of the package.

Every grid (``ps.grid``, ``ps.paper_grid``, a model's ``[workspace]`` box, the CLI's ``--grid``,
``--box`` and ``--x/--y/--z``) is built by :meth:`Grid.cube`, which checks its arguments:
point counts are integers ``>= 1`` (``grid(1.5)`` raises rather than becoming 1), ranges are
finite with ``lo <= hi``.

Example
-------
>>> import parastiff as ps
>>> g = ps.grid(3)
>>> g.shape, g.size, g.points[1].tolist()
((3, 3, 3), 27, [0.0, 0.0, 0.5])
>>> ps.Grid.cube((2, 1, 1), lo=(0.2, 0.5, 0.5), hi=(0.4, 0.5, 0.5)).points.tolist()
[[0.2, 0.5, 0.5], [0.4, 0.5, 0.5]]
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._errors import InvalidParameterError

__all__ = ["Grid", "as_points", "grid", "paper_grid"]


def _invalid(name: str, value: Any, reason: str) -> InvalidParameterError:
    return InvalidParameterError(
        f"invalid parameter {name} = {value!r}: {reason}", name=name, value=value, reason=reason
    )


def _count(v: Any, name: str) -> int:
    """``v`` as a point count: an integer (not a float, not a bool) ``>= 1``."""
    if isinstance(v, (bool, np.bool_)):
        raise _invalid(name, v, "must be an integer >= 1")
    try:
        k = operator.index(v)
    except TypeError:
        raise _invalid(name, v, "must be an integer >= 1 (not a float)") from None
    if k < 1:
        raise _invalid(name, k, "grid needs at least 1 point per axis")
    return k


def _three(v: Any, name: str) -> tuple[Any, Any, Any]:
    """A scalar repeated three times, or exactly three values."""
    if v is None:
        raise _invalid(name, v, "must be a scalar or 3 values")
    if np.ndim(v) == 0:
        return (v, v, v)
    vals = list(np.asarray(v, dtype=object).reshape(-1))
    if len(vals) != 3:
        raise _invalid(name, len(vals), f"{name} must be a scalar or 3 values")
    return (vals[0], vals[1], vals[2])


def _coordinate(v: Any, name: str) -> float:
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise _invalid(name, v, "must be a finite number") from None
    if not math.isfinite(x):
        raise _invalid(name, x, "grid range must be finite")
    return x


@dataclass(frozen=True, eq=False)
class Grid:
    """A rectilinear grid of platform points (m).

    Points are ordered ``x`` slowest, ``z`` fastest (as the core's ``workspace::grid``),
    so a per-point array of length ``N`` reshapes to ``shape = (nx, ny, nz)``.

    Attributes
    ----------
    x, y, z : ndarray
        The 1-D coordinates along each axis, m.
    """

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray

    def __post_init__(self) -> None:
        for name in ("x", "y", "z"):
            a = np.asarray(getattr(self, name), dtype=float).reshape(-1)
            if a.size == 0 or not np.all(np.isfinite(a)):
                raise _invalid(
                    name, a.size, f"grid axis {name} must be a non-empty array of finite numbers"
                )
            object.__setattr__(self, name, a)

    @classmethod
    def cube(
        cls,
        n: int | Sequence[int] = 21,
        lo: float | Sequence[float] = 0.0,
        hi: float | Sequence[float] = 1.0,
    ) -> Grid:
        """``n`` points per axis (or ``(nx, ny, nz)``) from ``lo`` to ``hi`` inclusive.

        ``lo`` and ``hi`` are scalars (the same for every axis) or 3 values, m. One point
        along an axis sits at ``lo``. Raises :class:`InvalidParameterError` (a ``ValueError``)
        for a count that is not an integer ``>= 1`` or a range that is not finite with
        ``lo <= hi``.
        """
        ns = [_count(k, "n") for k in _three(n, "n")]
        los = [_coordinate(a, "lo") for a in _three(lo, "lo")]
        his = [_coordinate(b, "hi") for b in _three(hi, "hi")]
        axes = []
        for k, (nk, a, b) in enumerate(zip(ns, los, his)):
            if b < a:
                raise _invalid(
                    "lo", a, f"grid range along {'xyz'[k]} must have lo <= hi, got {a:g}..{b:g}"
                )
            axes.append(np.linspace(a, b, nk) if nk > 1 else np.array([a]))
        return cls(*axes)

    @classmethod
    def paper(cls) -> Grid:
        """The authors' interior grid: 0.1 … 0.9 m, 9 points per axis (729 points)."""
        return cls.cube(9, 0.1, 0.9)

    @property
    def shape(self) -> tuple[int, int, int]:
        """``(nx, ny, nz)``."""
        return (self.x.size, self.y.size, self.z.size)

    @property
    def size(self) -> int:
        """Number of points ``N = nx·ny·nz``."""
        return self.x.size * self.y.size * self.z.size

    @property
    def points(self) -> np.ndarray:
        """All points, shape ``(N, 3)``, m; ``x`` slowest, ``z`` fastest."""
        nx, ny, nz = self.x.size, self.y.size, self.z.size
        out = np.empty((nx * ny * nz, 3))
        # Each column repeats its axis: the values of a meshgrid, written once (no temporaries).
        out[:, 0] = np.repeat(self.x, ny * nz)
        out[:, 1] = np.tile(np.repeat(self.y, nz), nx)
        out[:, 2] = np.tile(self.z, nx * ny)
        return out

    def describe(self) -> dict[str, Any]:
        """JSON-friendly description (shape and ranges)."""
        out: dict[str, Any] = {"shape": list(self.shape), "points": self.size}
        for name in ("x", "y", "z"):
            a = getattr(self, name)
            out[name] = {"min": float(a.min()), "max": float(a.max()), "n": int(a.size)}
        return out

    def __repr__(self) -> str:
        parts = ", ".join(
            f"{n}=[{getattr(self, n).min():g}..{getattr(self, n).max():g}]×{getattr(self, n).size}"
            for n in ("x", "y", "z")
        )
        return f"Grid({parts})"


def grid(
    n: int | Sequence[int] = 21,
    lo: float | Sequence[float] = 0.0,
    hi: float | Sequence[float] = 1.0,
) -> Grid:
    """The grid of ``n`` points per axis over ``[lo, hi]`` (m), boundary included.

    The default is the paper's workspace, the 1 m cube, at 21 points per axis (9261 points).
    See :meth:`Grid.cube`.
    """
    return Grid.cube(n, lo, hi)


def paper_grid() -> Grid:
    """The authors' interior grid 0.1 … 0.9 m with 9 points per axis (see :meth:`Grid.paper`)."""
    return Grid.paper()


def as_points(where: Any, *, finite: bool = True) -> tuple[np.ndarray, Grid | None]:
    """``where`` (a :class:`Grid`, one point ``(3,)`` or points ``(N, 3)``) as ``(N, 3)`` floats.

    Returns the points and the grid they come from (``None`` for an array). Raises
    :class:`InvalidParameterError` for ``None``, a non-numeric value, a wrong shape or, with
    ``finite=True``, a NaN or infinite coordinate.
    """
    if isinstance(where, Grid):
        return where.points, where
    if where is None:
        raise _invalid("points", None, "must be a Grid or an array of shape (N, 3)")
    try:
        p = np.asarray(where, dtype=float)
    except (TypeError, ValueError):
        raise _invalid(
            "points", type(where).__name__, "must be a Grid or an array of real numbers"
        ) from None
    if p.shape == (3,):
        p = p[None, :]
    if p.ndim != 2 or p.shape[1] != 3:
        raise _invalid(
            "points", p.shape, f"points must be a Grid or an array of shape (N, 3), got {p.shape}"
        )
    if finite and not np.all(np.isfinite(p)):
        raise _invalid("points", "non-finite", "points must be finite (no NaN or inf)")
    return p, None
