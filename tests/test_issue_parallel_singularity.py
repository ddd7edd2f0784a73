"""Regression (issue 24, A3): near a parallel (type II) singularity of the Gough–Stewart preset
(a 6-UPS turned about z towards the singular yaw, pi/2 at the point [0, 0, 0.8]), ``K`` stayed
right to 1e-15, but within 1e-8 rad 14 of 21 ``max_deflection(1000 N)`` calls returned ``ok``
with 4e10–1.3e11 m (true >= 2.7e11 m, infinite at the singularity), and at 1e-6 rad the value
was 8e-4 off with no warning. Every derived quantity now carries an error bound from the
conditioning of ``K`` and is refused past 1e-6 (:class:`parastiff.UnheldPlatformError`, status
``"singular"``).

References, independent of the core's stiffness model: the singular yaw is located here from
the strut lines alone (the posed base and platform joint centres, their Plücker coordinates
``[u, (a - p) × u]`` as the rows of ``J``), and the worst case is computed from the same lines.
The preset's joints are passive U and S, so every strut is a two-force member and
``K = Jᵀ diag(k) J`` exactly, ``k`` the series stiffness of the actuator and the two links'
``EA / L``; the worst case is ``force · λmax(C_tt)`` with ``C = J⁻¹ diag(1/k) J⁻ᵀ``, solved
from ``J`` (error about ``cond(J) ε``, against ``cond(J)² ε`` for an inverse of ``K``).
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

import parastiff as ps
from parastiff import _parastiff
from strut_lines import strut_lines

POINT = np.array([0.0, 0.0, 0.8])
FORCE = 1000.0
EPS = float(np.finfo(float).eps)
#: The core's rounding unit of the analytic VJM (docs/conventions.md, "Held platforms").
ROUNDING = 32 * EPS
#: The core's limit on the error bound of a derived quantity.
DERIVED_BOUND = 1e-6
#: Offsets (rad) from the singular yaw, both sides. The issue's 1e-10 … 1e-4 must be refused
#: or right; 1e-3 … 3e-2 span the core's refusal edge (measured between 4.5e-3 and 5.7e-3).
OFFSETS = [0.0, 1e-10, 1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 3e-2]
SIGNED = sorted({s * o for o in OFFSETS for s in (-1.0, 1.0)})


def robot() -> ps.Model:
    return ps.Model.preset("gough-stewart")


def rotation(yaw: float) -> np.ndarray:
    return np.asarray(_parastiff.rpy_matrix([0.0, 0.0, yaw]))


def struts(yaw: float) -> tuple[np.ndarray, np.ndarray]:
    """``J`` (rows ``[u, (a - p) × u]``) and the struts' axial stiffnesses at ``yaw``."""
    return strut_lines(robot().posed_legs(POINT, rotation(yaw)), POINT)


def test_the_preset_is_a_6_ups_with_axial_struts() -> None:
    """The reference's premise: six legs U–link–P(elastic)–link–S, nothing else elastic."""
    text = robot().to_toml()
    assert text.count("[[legs]]") == 6
    assert text.count('joint = "universal"') == 6
    assert text.count('joint = "spherical"') == 6
    assert text.count('joint = "prismatic"') == 6
    assert text.count("stiffness =") == 6
    for leg in robot().posed_legs(POINT, rotation(0.0)):
        elastic_joints = [
            e["joint_type"] for e in leg["elements"] if e["kind"] == "joint" and e["elastic"]
        ]
        assert elastic_joints == ["prismatic"]


@functools.cache
def singular_yaw() -> float:
    """Bisection on ``det(J)`` between 80° and 100° (the only sign change in (0, pi))."""

    def det(yaw: float) -> float:
        try:
            return float(np.linalg.det(struts(yaw)[0]))
        except ps.SingularPoseError:
            return 0.0  # posing refused: taken as the singularity itself

    lo, hi = np.radians(80.0), np.radians(100.0)
    d_lo = det(lo)
    assert d_lo * det(hi) < 0
    while True:
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            return mid
        d = det(mid)
        if d == 0.0:
            return mid
        if (d > 0) == (d_lo > 0):
            lo, d_lo = mid, d
        else:
            hi = mid


def test_the_singular_yaw_is_a_type_ii_singularity() -> None:
    yaw = singular_yaw()
    assert abs(yaw - np.pi / 2) < 1e-14  # the symmetric design's known 90° singularity
    j, _ = struts(yaw)
    sigma = np.linalg.svd(j, compute_uv=False)
    assert sigma[-1] < 1e-14 * sigma[0]
    for offset in (1e-6, 1e-3):
        s = np.linalg.svd(struts(yaw + offset)[0], compute_uv=False)
        assert s[-1] > 0.05 * offset * s[0]  # regains rank: measured 0.09 · offset


def test_at_the_singular_yaw_the_free_direction_is_the_lines_null_twist() -> None:
    yaw = singular_yaw()
    with pytest.raises(ps.SingularSystemError) as caught:
        robot().max_deflection(POINT, FORCE, orientation=rotation(yaw))
    if isinstance(caught.value, ps.UnheldPlatformError):
        null = np.linalg.svd(struts(yaw)[0])[2][-1]
        free = np.asarray(caught.value.free_directions[0], dtype=float)
        assert abs(abs(free @ null) - 1.0) < 1e-6


def reference(yaw: float) -> tuple[float, float, np.ndarray]:
    """``(worst case, cond₂(D K D), K)`` of the strut lines at ``yaw``.

    ``cond₂(D K D)`` (``D = diag(Kᵢᵢ)^{-1/2}``) is ``cond₂(diag(√k) J D)²``, from the SVD of the
    factor, so it is resolved also where ``K`` itself rounds to an indefinite matrix. It is a
    lower bound of the core's ``κ̄`` (``cond₂(DKD) <= κ̄``)."""
    j, k = struts(yaw)
    kr = j.T @ np.diag(k) @ j
    d = 1.0 / np.sqrt(np.einsum("i,ij,ij->j", k, j, j))
    s = np.linalg.svd(np.sqrt(k)[:, None] * j * d[None, :], compute_uv=False)
    cond_eq = float((s[0] / s[-1]) ** 2) if s[-1] > 0 else np.inf
    with np.errstate(all="ignore"):
        try:
            j_inv = np.linalg.inv(j)
            c_tt = (j_inv[:3] / k) @ j_inv[:3].T
            worst = FORCE * float(np.linalg.eigvalsh(c_tt)[-1])
        except np.linalg.LinAlgError:
            worst = np.inf
    return worst, cond_eq, kr


def single(yaw: float) -> float | None:
    """The core's worst case at ``yaw``, ``None`` where it refuses."""
    try:
        return float(robot().max_deflection(POINT, FORCE, orientation=rotation(yaw)))
    except (ps.SingularSystemError, ps.SingularPoseError):
        return None


@pytest.mark.parametrize("offset", SIGNED)
def test_k_stays_right(offset: float) -> None:
    """The issue's premise: ``K`` itself is right entry by entry (or refused)."""
    yaw = singular_yaw() + offset
    _, _, kr = reference(yaw)
    try:
        k = robot().stiffness(POINT, orientation=rotation(yaw))
    except ps.SingularSystemError:
        return  # rounded to an indefinite matrix: refused already by ``stiffness``
    assert np.max(np.abs(k - kr)) <= ROUNDING * np.max(np.abs(kr))  # measured <= 6.2e-16


@pytest.mark.parametrize("offset", SIGNED)
def test_the_worst_case_is_refused_or_right(offset: float) -> None:
    yaw = singular_yaw() + offset
    worst, cond_eq, _ = reference(yaw)
    estimate = ROUNDING * cond_eq  # below the core's own bound κ̄ · ROUNDING
    value = single(yaw)
    if abs(offset) <= 1e-4:
        # cond₂(DKD) >= 1.2e9 here: an estimate above the limit, which the core must refuse
        assert estimate > DERIVED_BOUND
    if estimate > DERIVED_BOUND:
        assert value is None, f"ok {value} m at {offset:+g} rad, estimate {estimate:.2e} > 1e-6"
    if value is not None:
        # the rounding bound of an equilibrated solve (measured: 1.3 % of it at most) plus the
        # reference's own error
        tol = estimate + 64 * EPS * np.linalg.cond(struts(yaw)[0])
        assert abs(value - worst) <= tol * worst, (offset, value, worst, estimate)
    if abs(offset) >= 3e-2:
        # not refused wholesale: the core's bound is about 3.5e-8 here (cond₂(DKD) 1.4e4)
        assert value is not None


def test_the_batch_rows_are_singular_where_single_calls_refuse() -> None:
    yaws = [singular_yaw() + o for o in SIGNED]
    values, statuses = robot().max_deflection(
        np.tile(POINT, (len(yaws), 1)),
        FORCE,
        orientation=np.array([rotation(y) for y in yaws]),
        on_error="status",
    )
    for offset, yaw, value, status in zip(SIGNED, yaws, values, statuses, strict=True):
        expected = single(yaw)
        if expected is None:
            assert status == "singular", (offset, status, value)
            assert np.isnan(value)
        else:
            assert status == "ok", (offset, status)
            assert value == pytest.approx(expected, rel=1e-14)
    assert list(statuses).count("ok") >= 2  # both sides at 3e-2 (and 1e-2)
