"""Gosselin's mapping's inputs for hexapods of two-force struts (passive U and S): each posed
strut's line ``[u, (a − p) × u]`` from its base and platform joint centres, and its series
axial stiffness (the elastic joints' ``1/k`` and the links' ``L / EA``), so that
``K = Jᵀ diag(k) J`` exactly. Shared by the regression tests that need it as a reference."""

from __future__ import annotations

from typing import Any

import numpy as np


def strut_lines(
    posed_legs: list[dict[str, Any]], point: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``J`` (one row ``[u, (a − p) × u]`` per strut) and the struts' axial stiffnesses."""
    rows, k = [], []
    for leg in posed_legs:
        base = np.asarray(leg["elements"][0]["start"], dtype=float)
        a = np.asarray(leg["attachment"], dtype=float)
        u = (a - base) / np.linalg.norm(a - base)
        rows.append(np.concatenate([u, np.cross(a - point, u)]))
        flexibility = 0.0
        for e in leg["elements"]:
            if e["kind"] == "beam":
                flexibility += np.linalg.norm(np.subtract(e["end"], e["start"])) / e["ea"]
            elif e["kind"] == "joint" and e["elastic"]:
                flexibility += 1.0 / e["stiffness"]
        k.append(1.0 / flexibility)
    return np.array(rows), np.array(k)
