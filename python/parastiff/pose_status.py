"""Per-pose status from the core: its codes and names, and the orientation arguments of
batched calls.

Every status here comes from the core, never from Python geometry nor from re-running rows:
``robot.status(points)`` when the robot has it (posing the legs only), otherwise its inverse
kinematics with ``on_error="status"``; the maps take each row's code from the batch call
that computes it (``on_error="code"``), so the core names why each row failed while
computing it. The names and their codes are the core's (:data:`parastiff.STATUSES`,
:data:`FLAGS`); a row is

* ``"ok"`` — regular pose;
* ``"unreachable"`` — a leg cannot reach the pose (:class:`UnreachablePoseError`);
* ``"singular"`` — a leg is folded or stretched (:class:`SingularPoseError`);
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

from typing import Any

import numpy as np

from ._errors import InvalidParameterError, ParastiffError
from ._parastiff import STATUSES
from .grids import as_points

__all__ = [
    "FLAGS",
    "codes_of",
    "orientation_kwargs",
    "orientation_rows",
    "pose_flags",
    "take_rows",
]

#: Per-point flags, in the order of the core's status codes (:data:`parastiff.STATUSES`):
#: ``FLAGS[code]`` is the name of code ``code``, as the batch methods' ``on_error="code"``
#: and :func:`pose_flags` give it.
FLAGS: tuple[str, ...] = tuple(STATUSES)
OK, UNREACHABLE, SINGULAR, INVALID, FAILED = (FLAGS.index(n) for n in (
    "ok", "unreachable", "singular", "invalid", "failed"))
_CODE = {name: code for code, name in enumerate(FLAGS)}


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
    # Any robot with the batch API may be passed, and one that is not a `Mechanism` may
    # take no orientation keyword: pass it only when given.
    return {} if orientation is None else {"orientation": orientation}


def codes_of(names: Any) -> np.ndarray:
    """The status codes (``uint8``, indices into :data:`FLAGS`) of status names (a str or
    an array of them).

    A name that is not a flag raises :class:`ParastiffError`: never a silent mislabel.
    """
    names = np.asarray(names).reshape(-1)
    unknown = set(np.unique(names).tolist()) - set(FLAGS)
    if unknown:
        raise ParastiffError(f"unknown pose status {sorted(unknown)}")
    return np.fromiter((_CODE[s] for s in names.tolist()), dtype=np.uint8, count=names.size)


def _core_status(robot: Any, pts: np.ndarray, orient: np.ndarray | None) -> np.ndarray:
    status = getattr(robot, "status", None)
    if status is not None:
        return codes_of(status(pts, **orientation_kwargs(orient)))
    out = robot.inverse_kinematics(pts, on_error="status", **orientation_kwargs(orient))
    return codes_of(out[-1])


def pose_flags(robot: Any, points: Any, orientation: Any = None) -> np.ndarray:
    """Per-point status code from the core, shape ``(N,)`` of ``uint8``: ``FLAGS[code]`` is
    its name (:data:`parastiff.STATUSES`, the core's order).

    Codes: ``0`` ok, ``1`` unreachable, ``2`` singular, ``3`` invalid (a NaN or infinite
    coordinate), ``4`` failed. Computes no stiffness (``robot.status``, posing the legs
    only). ``points`` is a :class:`Grid`, one point ``(3,)`` or ``(N, 3)``; ``orientation``
    as in the robot's methods. ``None``, non-numeric points or a wrong shape raise
    :class:`InvalidParameterError`, as does a per-point orientation that is not a rotation
    (its message and ``index`` name its row).
    """
    pts, _ = as_points(points, finite=False)
    orient = orientation_rows(orientation, pts.shape[0])
    return _core_status(robot, pts, orient)
