"""Issue 24, tests that could fail: a redundant hexapod, seven U–P–S struts (the Gough–Stewart
preset with a seventh strut, leg 1 turned 60° about z), against Gosselin's mapping. Its
struts are two-force members (passive U and S), so ``K = Jᵀ diag(k) J`` exactly, with ``J``
the 7×6 matrix of the strut lines ``[u, (a − p) × u]`` from the posed joint centres and ``k``
each strut's series stiffness (actuator and the links' ``EA / L``): a reference that knows
nothing of the core's condensation. Every method's ``K``, compliance and worst case must
agree with it, and dropping struts down to five must leave the platform unheld.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import parastiff as ps
from strut_lines import strut_lines

POINTS = np.array([[0.0, 0.0, 0.8], [0.05, -0.03, 0.75], [-0.08, 0.06, 0.88]])
METHODS = [("vjm", {}), ("msa", {"solver": "chain"}), ("msa", {"solver": "dense"}),
           ("msa", {"solver": "sparse"})]  # fmt: skip


def _turned(block: str, angle: float) -> str:
    """A leg's TOML block turned by ``angle`` about z (its base and attach frames)."""
    c, s = math.cos(angle), math.sin(angle)

    def frame(m: re.Match[str]) -> str:
        x, y, z = (float(v) for v in m.group(2).split(","))
        roll, pitch, yaw = (float(v) for v in m.group(3).split(","))
        return (f"{m.group(1)} = {{ xyz = [{c * x - s * y!r}, {s * x + c * y!r}, {z!r}], "
                f"rpy = [{roll!r}, {pitch!r}, {yaw + angle!r}] }}")  # fmt: skip

    return re.sub(r"(base|attach) = \{ xyz = \[([^\]]*)\], rpy = \[([^\]]*)\] \}", frame, block)


def hexapod(legs: int) -> ps.Model:
    """The preset with its first ``legs`` struts, or all six and a seventh for ``legs = 7``."""
    text = ps.Model.preset("gough-stewart").to_toml()
    head, *blocks = text.split("[[legs]]")
    if legs == 7:
        blocks.append(_turned(blocks[0], math.pi / 3).replace('name = "1"', 'name = "7"'))
    return ps.Model.from_toml(head + "".join("[[legs]]" + b for b in blocks[:legs]))


def gosselin(robot: ps.Model, point: np.ndarray) -> np.ndarray:
    """``Jᵀ diag(k) J`` of the posed strut lines."""
    j, k = strut_lines(robot.posed_legs(point), point)
    return j.T @ np.diag(k) @ j


def test_the_seventh_strut_is_a_new_line() -> None:
    robot = hexapod(7)
    assert len(robot.posed_legs(POINTS[0])) == 7
    k6, k7 = gosselin(hexapod(6), POINTS[0]), gosselin(robot, POINTS[0])
    assert np.abs(k7 - k6).max() > 1e-3 * np.abs(k6).max()


@pytest.mark.parametrize(("method", "kw"), METHODS)
def test_seven_struts_agree_with_gosselins_mapping(method: str, kw: dict) -> None:
    robot = hexapod(7)
    k = robot.stiffness(POINTS, method, **kw)
    c = robot.compliance(POINTS, method, **kw)
    worst = robot.max_deflection(POINTS, 1000.0, method, **kw)
    for i, p in enumerate(POINTS):
        ref = gosselin(robot, p)
        assert np.abs(k[i] - ref).max() <= 1e-11 * np.abs(ref).max()
        c_ref = np.linalg.inv(ref)
        assert np.abs(c[i] - c_ref).max() <= 1e-9 * np.abs(c_ref).max()
        w_ref = 1000.0 * np.linalg.eigvalsh(c_ref[:3, :3])[-1]
        assert abs(worst[i] - w_ref) <= 1e-9 * w_ref


def test_five_struts_leave_the_platform_unheld() -> None:
    with pytest.raises(ps.UnheldPlatformError):
        hexapod(5).max_deflection(POINTS[0], 1000.0)
