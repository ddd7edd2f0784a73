"""Per-pose status from the core, and batched calls that keep it.

Every status here comes from the core, never from Python geometry nor from re-running rows:
``robot.status(points)`` when the robot has it (posing the legs only), otherwise its inverse
kinematics with ``on_error="status"``; and every batched computation runs with
``on_error="status"``, so the core names why each row failed while computing it. The names
are the core's (:data:`parastiff.STATUSES`); a row is

* ``"ok"`` — regular pose;
* ``"singular"`` — a leg is folded or stretched (:class:`SingularPoseError`);
* ``"unreachable"`` — a leg cannot reach the pose (:class:`UnreachablePoseError`);
* ``"invalid"`` — a NaN or infinite coordinate, or any other rejected input
  (:class:`InvalidParameterError`);
* ``"failed"`` — the pose is regular but the stiffness computation itself failed (e.g. a
  solve the core could not verify, :class:`SingularSystemError`).

Example
-------
>>> import numpy as np
>>> import parastiff as ps
>>> r = ps.Tripteron()
>>> from parastiff.pose_status import FLAGS
>>> [FLAGS[c] for c in ps.pose_flags(r, [[0.5, 0.5, 0.5], [0, 0, 0.5], [np.nan, 0, 0]])]
['ok', 'singular', 'invalid']
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ._errors import InvalidParameterError, ParastiffError
from ._parastiff import STATUSES
from .grids import as_points

__all__ = [
    "FLAGS",
    "call_batched",
    "codes_of",
    "orientation_kwargs",
    "orientation_rows",
    "pose_flags",
    "take_rows",
]

#: Per-point flags, in the order of the integer codes returned by :func:`pose_flags` (a
#: stable public order; the names are the core's :data:`parastiff.STATUSES`).
FLAGS: tuple[str, str, str, str, str] = ("ok", "singular", "unreachable", "invalid", "failed")
OK, SINGULAR, UNREACHABLE, INVALID, FAILED = range(5)
_CODE = {name: code for code, name in enumerate(FLAGS)}
# A status the core adds must get a code here, not be mislabelled: checked at import.
if set(FLAGS) != set(STATUSES):  # pragma: no cover - guards a core change
    raise ImportError(f"pose flags {FLAGS} do not match the core's statuses {STATUSES}")


def orientation_rows(orientation: Any, n: int) -> np.ndarray | None:
    """``orientation`` as ``None``, a ``(3, 3)`` or an ``(n, 3, 3)`` float array.

    Accepts anything with ``.as_matrix()`` (``scipy.spatial.transform.Rotation``). Whether the
    matrices are rotations is the core's check; here only the shape is.
    """
    if orientation is None:
        return None
    if hasattr(orientation, "as_matrix"):
        orientation = orientation.as_matrix()
    try:
        o = np.asarray(orientation, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameterError(
            "invalid parameter orientation: must be a (3, 3) or (N, 3, 3) array of numbers",
            name="orientation",
            value=type(orientation).__name__,
            reason="must be a (3, 3) or (N, 3, 3) array of numbers",
        ) from None
    if o.shape != (3, 3) and o.shape != (n, 3, 3):
        raise InvalidParameterError(
            f"invalid parameter orientation of shape {o.shape}: must be (3, 3) or ({n}, 3, 3)",
            name="orientation",
            value=o.shape,
            reason=f"must have shape (3, 3) or ({n}, 3, 3)",
        )
    return o


def take_rows(orientation: np.ndarray | None, rows: Any) -> np.ndarray | None:
    """The orientation of ``rows`` (an index array or a slice): one shared matrix stays one."""
    if orientation is None or orientation.ndim == 2:
        return orientation
    return orientation[rows]


def orientation_kwargs(orientation: np.ndarray | None) -> dict[str, Any]:
    """``{"orientation": o}``, or ``{}`` for ``None``."""
    # The Tripteron's methods take no orientation keyword: pass it only when given.
    return {} if orientation is None else {"orientation": orientation}


def codes_of(names: Any) -> np.ndarray:
    """The :data:`FLAGS` codes of the core's status names (a str or an array of them).

    A name that is not a flag raises :class:`ParastiffError`: never a silent mislabel.
    """
    names = np.asarray(names).reshape(-1).tolist()
    unknown = set(names) - set(FLAGS)
    if unknown:
        raise ParastiffError(f"the core returned an unknown pose status {sorted(unknown)}")
    return np.array([_CODE[s] for s in names], dtype=np.int8)


def row_codes(names: Any, values: np.ndarray) -> np.ndarray:
    """:func:`codes_of` the status names of an ``on_error="status"`` call, with a row whose
    ``values`` (one row per status) are not all finite counted as ``"failed"``: not a checked
    result."""
    got = codes_of(names)
    got[(got == OK) & ~np.all(np.isfinite(values), axis=1)] = FAILED
    return got


def _core_status(robot: Any, pts: np.ndarray, orient: np.ndarray | None) -> np.ndarray:
    status = getattr(robot, "status", None)
    if status is not None:
        return codes_of(status(pts, **orientation_kwargs(orient)))
    out = robot.inverse_kinematics(pts, on_error="status", **orientation_kwargs(orient))
    return codes_of(out[-1])


def pose_flags(robot: Any, points: Any, orientation: Any = None) -> np.ndarray:
    """Per-point status code from the core, shape ``(N,)``: ``FLAGS[code]`` is its name.

    Codes: ``0`` ok, ``1`` singular, ``2`` unreachable, ``3`` invalid (a NaN or infinite
    coordinate), ``4`` failed. Computes no stiffness. ``points`` is a :class:`Grid`, one point
    ``(3,)`` or ``(N, 3)``; ``orientation`` (models only) as in the robot's methods. ``None``,
    non-numeric points or a wrong shape raise :class:`InvalidParameterError`, as does a
    per-point orientation that is not a rotation (its message and ``index`` name its row of
    ``points``; the orientations of non-finite points are not checked).
    """
    pts, _ = as_points(points, finite=False)
    orient = orientation_rows(orientation, pts.shape[0])
    finite = np.all(np.isfinite(pts), axis=1)
    codes = np.full(pts.shape[0], INVALID, dtype=np.int8)
    rows = np.flatnonzero(finite)
    if rows.size:
        try:
            codes[rows] = _core_status(robot, pts[rows], take_rows(orient, rows))
        except InvalidParameterError as e:
            raise _renumbered(e, rows, pts.shape[0]) from None
    return codes


def _renumbered(e: InvalidParameterError, rows: np.ndarray, total: int) -> InvalidParameterError:
    """``e``, raised by a call over the points ``rows`` of ``total``, with its row (a bad
    orientation row rejects the whole call) renumbered as a row of all the points."""
    if e.index is None or rows.size == total:
        return e
    index = int(rows[e.index])
    # The core's message is "row i of n (status): error" or "row i (status; the first of k
    # failing rows out of n): error" (crates/parastiff-py/src/errors.rs).
    error = str(e).split("): ", 1)[-1]
    where = (
        f"row {index} of {total} ({e.status})"
        if e.failed == 1
        else f"row {index} ({e.status}; the first of {e.failed} failing rows out of {total})"
    )
    return InvalidParameterError(
        f"{where}: {error}",
        name=e.name,
        value=e.value,
        reason=e.reason,
        index=index,
        failed=e.failed,
        status=e.status,
    )


def call_batched(
    call: Callable[..., Any],
    pts: np.ndarray,
    orient: np.ndarray | None,
    codes: np.ndarray,
    width: int,
) -> np.ndarray:
    """``call(points, orientation=..., on_error="status")`` at the rows with ``codes == 0``.

    ``call`` returns ``(values, ..., status)`` like the batch methods; ``values`` reshapes to
    ``(n, width)``. Returns ``(N, width)`` values, NaN at the other rows. ``codes`` is
    updated **in place** at the rows the core rejects, with the reason the core gives (its
    status of the row), so no failure is mislabelled; a row the core calls ``"ok"`` whose
    values are not finite is ``"failed"`` (not a checked result).
    """
    out = np.full((pts.shape[0], width), np.nan)
    rows = np.flatnonzero(codes == OK)
    if not rows.size:
        return out
    o = take_rows(orient, rows)
    res = call(pts[rows], on_error="status", **orientation_kwargs(o))
    vals = np.asarray(res[0], dtype=float).reshape(rows.size, width)
    got = row_codes(res[-1], vals)
    good = got == OK
    out[rows[good]] = vals[good]
    codes[rows] = got
    return out
