"""Deflection maps over a workspace grid, computed through the batched API of any robot.

A deflection map is the platform's small displacement (twist) under one load at every
point of a grid, with a per-point flag from the core (see :mod:`parastiff.pose_status`):
``"ok"``, ``"unreachable"``, ``"singular"`` (a leg folds; ``docs/conventions.md``, "Singular
and unreachable poses"), ``"invalid"`` or ``"failed"``. Flagged points carry NaN values: they
are never computed silently and are left out of colour scales. The result is a
:class:`~parastiff.map_result.DeflectionMap`.

The robot is a :class:`parastiff.Mechanism` (``ps.Tripteron``, ``ps.Model``; anything with
their ``deflection`` and ``worst_case`` batch methods). A map is one native call per chunk
(one for all its points without ``chunk_size``): one posing, one ``K`` and one factorisation
per point, and each point's status code as the core found it (``on_error="code"``), stored
as it is (:attr:`DeflectionMap.status`). The platform orientation is the ``orientation=``
keyword ((3, 3), (N, 3, 3) or a scipy ``Rotation``); ``None`` is the robot's default.

Example
-------
>>> import parastiff as ps
>>> robot = ps.Tripteron()
>>> m = ps.deflection_map(robot, ps.grid(5), [0.0, 0.0, 1000.0, 0.0, 0.0, 0.0])
>>> m.deflection.shape, int(m.valid.sum())
((125,), 111)
>>> w = ps.worst_case_map(robot, ps.paper_grid(), force=1000.0, method="msa")
>>> fig = w.plot()                      # matplotlib Figure (3-D scatter, mm)

Units are SI: points and translations in m, rotations in rad, forces in N, moments in N·m;
twists ``[dx, dy, dz, rx, ry, rz]`` and wrenches ``[fx, fy, fz, mx, my, mz]`` are in the
global frame, at the platform point.
"""

from __future__ import annotations

import math
import operator
import time
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ._errors import InvalidParameterError
from .grids import Grid, as_points
from .map_result import DeflectionMap
from .methods import method_kwargs, takes_solver
from .pose_status import orientation_kwargs, orientation_rows, take_rows

if TYPE_CHECKING:
    from ._parastiff import Mechanism

__all__ = [
    "BYTES_PER_POINT",
    "MATRIX_UNITS",
    "ProgressFn",
    "deflection_map",
    "map_eigenvalues",
    "map_matrices",
    "progress_chunk_size",
    "worst_case_map",
]

#: The per-point 6×6 matrices :func:`map_matrices` returns, by ``quantity``: their units.
MATRIX_UNITS: dict[str, str] = {
    "stiffness": "w = K t; rows/columns [x, y, z, rx, ry, rz]; blocks N/m, N/rad (rows of "
    "forces), N*m/m, N*m/rad (rows of moments)",
    "compliance": "t = C w, C = K^-1; rows/columns [x, y, z, rx, ry, rz]; blocks m/N, m/(N*m) "
    "(rows of translations), rad/N, rad/(N*m) (rows of rotations)",
}
#: Peak memory of one map per grid point, bytes, used to refuse grids that do not fit before
#: allocating them. Measured with ``/usr/bin/time -v parastiff map --grid 100`` (10⁶ points,
#: worst case): 0.31 GB peak without ``--out``, 0.87 GB with it (the 3-D scatter dominates);
#: rounded up.
BYTES_PER_POINT = 1000

#: ``progress(poses)``: called with the number of poses finished after each batch.
ProgressFn = Callable[[int], None]


# --------------------------------------------------------------------------------------
# Computing maps
# --------------------------------------------------------------------------------------
def progress_chunk_size(n: int) -> int:
    """Poses per batched call of an ``n``-point map that reports progress: about 25 reports,
    at least 512 poses a call (fewer, larger calls cost less)."""
    return max(512, -(-n // 25))


def _chunks(n: int, chunk_size: int | None) -> list[slice]:
    """Row slices of ``chunk_size`` (``None``: all rows at once)."""
    if chunk_size is None:
        size = max(n, 1)
    else:
        bad = isinstance(chunk_size, (bool, np.bool_))
        try:
            size = operator.index(chunk_size)
        except TypeError:
            bad = True
        if bad or size < 1:
            raise InvalidParameterError(
                f"invalid parameter chunk_size = {chunk_size!r}: must be None or an integer >= 1",
                name="chunk_size",
                value=chunk_size,
                reason="must be None or an integer >= 1",
            )
    return [slice(i, min(i + size, n)) for i in range(0, n, size)]


def _describe_wrench(w: np.ndarray) -> str:
    f, m = w[:3], w[3:]
    nz = np.flatnonzero(w)
    if nz.size == 1 and nz[0] < 3:
        sign = "+" if w[nz[0]] > 0 else "-"
        return f"F = {abs(w[nz[0]]):g} N along {sign}{'XYZ'[nz[0]]}"
    parts = []
    if np.any(f):
        parts.append(f"F = ({f[0]:g}, {f[1]:g}, {f[2]:g}) N")
    if np.any(m):
        parts.append(f"M = ({m[0]:g}, {m[1]:g}, {m[2]:g}) N·m")
    return ", ".join(parts) or "no load"


def _setup(where: Any, orientation: Any) -> Any:
    pts, g = as_points(where)
    return pts, g, orientation_rows(orientation, pts.shape[0])


def _batched(
    call: Callable[..., tuple[np.ndarray, ...]],
    pts: np.ndarray,
    orient: np.ndarray | None,
    chunk_size: int | None,
    progress: ProgressFn | None,
) -> list[np.ndarray]:
    """``call(points, **orientation)`` (a batch method with ``on_error="code"``) over the rows
    in chunks, its outputs joined: one native call per chunk (one for all rows without a
    ``chunk_size``), each row's status code straight from the core."""
    parts = []
    for s in _chunks(pts.shape[0], chunk_size):
        parts.append(call(pts[s], **orientation_kwargs(take_rows(orient, s))))
        if progress is not None:
            progress(s.stop - s.start)
    if len(parts) == 1:
        return list(parts[0])
    return [np.concatenate(column) for column in zip(*parts)]


def translation_norm(twists: np.ndarray) -> np.ndarray:
    """``‖[dx, dy, dz]‖`` of each twist row, m; rescaled where the plain norm overflows
    although the twist is finite (a load near the largest float), so that a finite twist
    never shows an infinite deflection."""
    x, y, z = twists[:, 0], twists[:, 1], twists[:, 2]
    # `np.linalg.norm(twists[:, :3], axis=1)`'s sum, in its order ((x² + y²) + z²), without
    # its temporaries: the same bits.
    with np.errstate(over="ignore"):
        d = np.sqrt(x * x + y * y + z * z)
    over = np.isinf(d)
    if over.any():
        over &= np.all(np.isfinite(twists[:, :3]), axis=1)
        t = twists[over, :3]
        big = np.max(np.abs(t), axis=1)
        d[over] = big * np.linalg.norm(t / big[:, None], axis=1)
    return d


def deflection_map(
    robot: Mechanism,
    grid: Grid | Any,
    wrench: Sequence[float] | np.ndarray,
    *,
    method: str = "vjm",
    solver: str | None = None,
    orientation: Any = None,
    chunk_size: int | None = None,
    progress: ProgressFn | None = None,
    name: str = "map",
) -> DeflectionMap:
    """The deflection map of ``robot`` under one wrench over a grid.

    Parameters
    ----------
    robot : parastiff.Tripteron or parastiff.Model
        Anything with the batch API.
    grid : Grid or array_like, shape (N, 3)
        The points, m.
    wrench : array_like, shape (6,)
        ``[fx, fy, fz, mx, my, mz]`` in N and N·m, global frame, at the platform point.
    method : str
        Stiffness model (one of ``ps.METHODS``).
    solver : str, optional
        MSA linear solver (one of ``ps.SOLVERS``); ``None`` uses the library default. Ignored
        by the VJM methods; the core rejects one that conflicts with the method
        (``"msa-dense"`` with ``"sparse"``).
    orientation : (3, 3), (N, 3, 3) or scipy Rotation, optional
        Platform orientation; ``None`` is the robot's default (the Tripteron: ``None`` or the
        identity).
    chunk_size : int, optional
        Poses per batched call (``None``: all at once; else an integer ``>= 1``). Smaller
        chunks let ``progress`` report.
    progress : callable, optional
        Called with the number of poses finished after each chunk.
    name : str
        Short name of the map (used in file names).

    Returns
    -------
    DeflectionMap
        Twists, deflections and flags; flagged points are NaN.
    """
    w = np.asarray(wrench, dtype=float).reshape(-1)
    if w.shape != (6,) or not np.all(np.isfinite(w)):
        raise InvalidParameterError(
            "wrench must be 6 finite numbers [fx, fy, fz, mx, my, mz], got "
            f"{np.asarray(wrench).tolist()}",
            name="wrench",
            value=np.asarray(wrench).tolist(),
            reason="must be 6 finite numbers",
        )
    pts, g, orient = _setup(grid, orientation)
    kw = method_kwargs(method, solver)
    t0 = time.perf_counter()

    def call(p: np.ndarray, **o: Any) -> Any:
        return robot.deflection(p, w, **kw, **o, on_error="code")

    twists, status = _batched(call, pts, orient, chunk_size, progress)
    return DeflectionMap(
        points=pts,
        twists=twists,
        deflection=translation_norm(twists),
        status=status,
        method=method,
        solver=solver if takes_solver(method) else None,
        load=_describe_wrench(w),
        wrench=w,
        time_s=time.perf_counter() - t0,
        grid=g,
        name=name,
        orientation=orient,
    )


def worst_case_map(
    robot: Mechanism,
    grid: Grid | Any,
    force: float = 1000.0,
    *,
    method: str = "vjm",
    solver: str | None = None,
    orientation: Any = None,
    chunk_size: int | None = None,
    progress: ProgressFn | None = None,
    name: str = "worst",
) -> DeflectionMap:
    """The worst-case deflection map over all force directions of magnitude ``force`` (N).

    The deflection is ``force · λ_max(C_tt)`` (``C_tt`` the translational block of
    ``C = K⁻¹``), the same number as ``robot.max_deflection``; the twist is the one under
    the force ``force · v`` along the top eigenvector ``v`` of ``C_tt`` (sign arbitrary,
    normalised so that the largest component of ``v`` is positive). Both come from the
    core (``robot.worst_case`` and ``robot.deflection``). Parameters as in
    :func:`deflection_map`.
    """
    force = float(force)
    if not (math.isfinite(force) and force > 0):
        raise InvalidParameterError(
            f"invalid parameter force = {force:g}: force must be finite and > 0 N",
            name="force",
            value=force,
            reason="must be finite and > 0 N",
        )
    pts, g, orient = _setup(grid, orientation)
    kw = method_kwargs(method, solver)
    t0 = time.perf_counter()

    def call(p: np.ndarray, **o: Any) -> Any:
        return robot.worst_case(p, force, **kw, **o, twist=True, on_error="code")

    deflection, directions, twists, status = _batched(call, pts, orient, chunk_size, progress)
    return DeflectionMap(
        points=pts,
        twists=twists,
        deflection=deflection,
        status=status,
        method=method,
        solver=solver if takes_solver(method) else None,
        load=f"worst case of |F| = {force:g} N over all directions",
        force=force,
        directions=directions,
        time_s=time.perf_counter() - t0,
        grid=g,
        name=name,
        orientation=orient,
    )


def map_matrices(robot: Mechanism, m: DeflectionMap, quantity: str = "stiffness") -> np.ndarray:
    """The core's 6×6 stiffness ``K`` (or compliance ``C = K⁻¹``) at every point of ``m``.

    Computed by ``robot.stiffness`` (or ``robot.compliance``) with the map's method, solver
    and orientation, at the map's regular points; shape ``(N, 6, 6)``, NaN at flagged points
    (and at a point whose matrix the core could not compute). Global frame at the platform
    point, rows/columns ``[x, y, z, rx, ry, rz]``; units in :data:`MATRIX_UNITS`.
    """
    if quantity not in MATRIX_UNITS:
        raise InvalidParameterError(
            f"invalid parameter quantity = {quantity!r}: must be one of {sorted(MATRIX_UNITS)}",
            name="quantity",
            value=quantity,
            reason=f"must be one of {sorted(MATRIX_UNITS)}",
        )
    return _per_point(robot, m, quantity, 36).reshape(-1, 6, 6)


def map_eigenvalues(robot: Mechanism, m: DeflectionMap) -> np.ndarray:
    """The core's eigenvalues of K (``robot.eigenvalues``, the map's method, solver and
    orientation) at every point of ``m``, ascending, ``(N, 6)``; NaN rows at flagged points.
    K mixes N/m and N*m/rad (:data:`MATRIX_UNITS`)."""
    return np.sort(_per_point(robot, m, "eigenvalues", 6), axis=1)


def _per_point(robot: Mechanism, m: DeflectionMap, quantity: str, width: int) -> np.ndarray:
    """``robot.<quantity>`` at the map's regular points, ``(N, width)``, NaN rows elsewhere
    (and at a point where the core fails)."""
    out = np.full((m.points.shape[0], width), np.nan)
    rows = np.flatnonzero(m.valid)
    if rows.size:
        values, _ = getattr(robot, quantity)(
            m.points[rows],
            **method_kwargs(m.method, m.solver),
            **orientation_kwargs(take_rows(m.orientation, rows)),
            on_error="code",
        )
        out[rows] = np.asarray(values, dtype=float).reshape(rows.size, width)
    return out
