"""Reading and checking the plain-Python leg layout of :mod:`fea.opensees_frame`.

Every key is checked (present, finite, the right shape; unit axes, rotation matrices whose
local x runs along the beam, positive rigidities and stiffnesses) and every failure is a
:class:`FrameModelError` naming the leg, the element and the key.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

#: Relative distance (to the model's size) within which two points coincide.
POINT_TOLERANCE = 1e-9


class FrameModelError(ValueError):
    """A leg description that cannot be modelled: missing keys, bad numbers, broken chain."""


def _vector(e: dict[str, Any], key: str, where: str, shape: tuple[int, ...]) -> np.ndarray:
    if key not in e:
        raise FrameModelError(f"{where}: missing key {key!r}")
    try:
        v = np.asarray(e[key], dtype=float)
    except (TypeError, ValueError) as err:
        raise FrameModelError(f"{where}.{key}: not numbers ({err})") from None
    if v.shape != shape or not np.all(np.isfinite(v)):
        raise FrameModelError(f"{where}.{key}: expected {shape} finite numbers, got {e[key]!r}")
    return v


def _positive(e: dict[str, Any], key: str, where: str) -> float:
    v = e.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)):
        raise FrameModelError(f"{where}.{key}: expected a number, got {v!r}")
    if not (np.isfinite(v) and v > 0):
        raise FrameModelError(f"{where}.{key}: must be finite and > 0, got {v!r}")
    return float(v)


def _unit_axis(e: dict[str, Any], where: str) -> np.ndarray:
    a = _vector(e, "axis", where, (3,))
    if abs(np.linalg.norm(a) - 1.0) > 1e-9:
        raise FrameModelError(f"{where}.axis: must be a unit vector, got {a.tolist()}")
    return a / np.linalg.norm(a)


def _parse_joint(e: dict[str, Any], where: str) -> dict[str, Any]:
    kind = e.get("joint")
    if kind not in ("revolute", "prismatic"):
        raise FrameModelError(f"{where}.joint: expected 'revolute' or 'prismatic', got {kind!r}")
    k = e.get("stiffness")
    return {
        "joint": kind,
        "axis": _unit_axis(e, where),
        "point": _vector(e, "point", where, (3,)),
        "stiffness": None if k is None else _positive(e, "stiffness", where),
    }


def _parse_beam(e: dict[str, Any], where: str, tol: float) -> dict[str, Any]:
    start, end = _vector(e, "start", where, (3,)), _vector(e, "end", where, (3,))
    rot = _vector(e, "rotation", where, (3, 3))
    length = float(np.linalg.norm(end - start))
    if length <= tol:
        raise FrameModelError(f"{where}: zero-length beam")
    if np.max(np.abs(rot.T @ rot - np.eye(3))) > 1e-9 or np.linalg.det(rot) < 0:
        raise FrameModelError(f"{where}.rotation: not a rotation matrix")
    if np.max(np.abs(rot[:, 0] - (end - start) / length)) > 1e-9:
        raise FrameModelError(f"{where}.rotation: local x is not along the beam")
    n = e.get("elements")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise FrameModelError(f"{where}.elements: expected an integer >= 1, got {n!r}")
    rig = {k: _positive(e, k, where) for k in ("ea", "ei_y", "ei_z", "gj")}
    return {"start": start, "end": end, "rotation": rot, "elements": int(n), **rig}


def model_size(legs: Sequence[dict[str, Any]], platform: np.ndarray) -> float:
    pts = [platform]
    for leg in legs:
        for e in leg.get("elements", []) if isinstance(leg, dict) else []:
            for key in ("point", "start", "end"):
                if isinstance(e, dict) and key in e:
                    pts.append(np.asarray(e[key], dtype=float).reshape(-1)[:3])
    spread = np.ptp(np.array(pts), axis=0) if len(pts) > 1 else np.zeros(3)
    return float(max(np.max(np.abs(spread)), 1.0))


def parse_legs(
    legs: Sequence[dict[str, Any]], tol: float
) -> list[tuple[str, list[tuple[str, dict[str, Any]]]]]:
    if not isinstance(legs, Sequence) or isinstance(legs, (str, bytes)) or not legs:
        raise FrameModelError("legs: expected a non-empty list of leg dictionaries")
    parsed = []
    for il, leg in enumerate(legs):
        if not isinstance(leg, dict) or not isinstance(leg.get("elements"), Sequence):
            raise FrameModelError(f"legs[{il}]: expected {{'name', 'elements': [...]}}")
        name = str(leg.get("name", il))
        items = []
        if not leg["elements"]:
            raise FrameModelError(f"leg {name!r}: no elements")
        for ie, e in enumerate(leg["elements"]):
            where = f"leg {name!r}.elements[{ie}]"
            kind = e.get("kind") if isinstance(e, dict) else None
            if kind == "joint":
                items.append(("joint", _parse_joint(e, where)))
            elif kind == "beam":
                items.append(("beam", _parse_beam(e, where, tol)))
            elif kind == "rigid":
                start, end = _vector(e, "start", where, (3,)), _vector(e, "end", where, (3,))
                items.append(("rigid", {"start": start, "end": end}))
            else:
                raise FrameModelError(f"{where}.kind: expected joint, beam or rigid, got {kind!r}")
        parsed.append((name, items))
    return parsed
