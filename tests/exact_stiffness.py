"""An independent reference: the VJM stiffness of posed legs in exact rational arithmetic.

Each leg's compliance at the platform point is summed from the closed-form cantilever tip
compliance of every beam (``L/EA``, ``L/GJ``, ``L³/3EI``, ``L²/2EI``, ``L/EI``) and the
``s sᵀ/k`` of every elastic joint, transported to the platform point; the passive joints'
twists ``J`` are eliminated as ``K = A − A J (Jᵀ A J)⁻¹ Jᵀ A`` with ``A = C⁻¹``. Every float
of ``Model.posed_legs`` (points, axes, rotations, section stiffnesses) is taken as the exact
number it is, so the result is the exact stiffness of that input, rounded once at the end:
what a condensation's rounding is measured against. Legs need a compliance of full rank (a
beam in them).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np

Matrix = list[list[Fraction]]


def _zeros(n: int, m: int) -> Matrix:
    return [[Fraction(0)] * m for _ in range(n)]


def _mul(a: Matrix, b: Matrix) -> Matrix:
    bt = list(zip(*b))
    return [[sum((x * y for x, y in zip(row, col)), Fraction(0)) for col in bt] for row in a]


def _t(a: Matrix) -> Matrix:
    return [list(r) for r in zip(*a)]


def _add(a: Matrix, b: Matrix, sign: int = 1) -> Matrix:
    return [[x + sign * y for x, y in zip(r, s)] for r, s in zip(a, b)]


def _inverse(a: Matrix) -> Matrix:
    """Gauss–Jordan elimination, exact."""
    n = len(a)
    m = [list(r) + [Fraction(int(i == j)) for j in range(n)] for i, r in enumerate(a)]
    for c in range(n):
        p = next(r for r in range(c, n) if m[r][c] != 0)
        m[c], m[p] = m[p], m[c]
        pivot = m[c][c]
        m[c] = [x / pivot for x in m[c]]
        for r in range(n):
            if r != c and m[r][c] != 0:
                f = m[r][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    return [r[n:] for r in m]


def _exact(v: Any) -> list[Fraction]:
    return [Fraction(float(x)) for x in np.ravel(v)]


def _cross(a: list[Fraction], b: list[Fraction]) -> list[Fraction]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _wrench_transport(r: list[Fraction]) -> Matrix:
    """``[f; m_B] = W [f; m_P]`` for ``r = P − B``: ``m_B = m_P + r × f``."""
    w = _zeros(6, 6)
    for i in range(6):
        w[i][i] = Fraction(1)
    skew = [[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]]
    for i in range(3):
        for j in range(3):
            w[3 + i][j] = Fraction(skew[i][j])
    return w


def _beam(e: dict[str, Any], p: list[Fraction]) -> Matrix:
    """A beam's tip compliance (local x along the beam), rotated and moved to ``p``."""
    b = _exact(e["end"])
    # The length as the float it is computed as (the posed end is rounded from it).
    length = Fraction(float(np.linalg.norm(np.subtract(e["end"], e["start"]))))
    ea, eiy, eiz, gj = (Fraction(float(e[k])) for k in ("ea", "ei_y", "ei_z", "gj"))
    c = _zeros(6, 6)
    c[0][0], c[3][3] = length / ea, length / gj
    c[1][1], c[5][5] = length**3 / (3 * eiz), length / eiz
    c[1][5] = c[5][1] = length**2 / (2 * eiz)
    c[2][2], c[4][4] = length**3 / (3 * eiy), length / eiy
    c[2][4] = c[4][2] = -(length**2) / (2 * eiy)
    rot = [_exact(row) for row in e["rotation"]]
    block = _zeros(6, 6)
    for i in range(3):
        for j in range(3):
            block[i][j] = block[3 + i][3 + j] = rot[i][j]
    w = _wrench_transport([pi - bi for pi, bi in zip(p, b)])
    return _mul(_mul(_t(w), _mul(_mul(block, c), _t(block))), w)


def _twist(e: dict[str, Any], p: list[Fraction]) -> list[Fraction]:
    """A joint's unit twist ``[v; ω]`` at ``p``."""
    axis = _exact(e["axis"])
    if e["joint"] == "prismatic":
        return axis + [Fraction(0)] * 3
    q = _exact(e["point"])
    return _cross(axis, [pi - qi for pi, qi in zip(p, q)]) + axis


def _leg(posed: dict[str, Any]) -> Matrix:
    elements = posed["elements"]
    p = _exact(elements[-1]["end"])
    c = _zeros(6, 6)
    passive = []
    for e in elements:
        if e["kind"] == "beam":
            c = _add(c, _beam(e, p))
        elif e["kind"] == "joint" and e["elastic"]:
            s, k = _twist(e, p), Fraction(float(e["stiffness"]))
            c = _add(c, [[si * sj / k for sj in s] for si in s])
        elif e["kind"] == "joint":
            passive.append(_twist(e, p))
    a = _inverse(c)
    if not passive:
        return a
    aj = _mul(a, _t(passive))
    return _add(a, _mul(_mul(aj, _inverse(_mul(passive, aj))), _t(aj)), -1)


def exact_stiffness(posed_legs: list[dict[str, Any]]) -> np.ndarray:
    """``K = Σ K_leg`` (6, 6) of ``Model.posed_legs(point)``, exact, then rounded."""
    k = _zeros(6, 6)
    for leg in posed_legs:
        k = _add(k, _leg(leg))
    return np.array([[float(x) for x in row] for row in k])
