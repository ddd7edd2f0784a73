"""Issue 24, B: refusing what is right. A translational 3-UPU in a polymer (E = 2.1 GPa,
20 mm struts, cond(K) ≈ 8e5) was refused at 7 of 10 poses by every method: the
condensation's a-priori estimate of its rounding (a worst case, ``16ε κ`` of the restricted
compliance) was up to 1.2e-11 against the 1e-11 bound, while the exact stiffness of the same
posed legs is within a few 1e-12 of what VJM returns. A condensation past its estimate is
now kept when an independent formulation (the leg's MSA by dense LU) agrees with it to the
bound (``stiffness/msa/confirm.rs``), and refused with the measured distance otherwise.

The reference is the exact rational VJM of ``posed_legs`` (``tests/exact_stiffness.py``):
every returned ``K`` must be within the 1e-11 bound of it, from benign to hostile sections.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import parastiff as ps
from exact_stiffness import exact_stiffness

BOUND = 1e-11
METHODS = [("vjm", None), ("msa", "chain"), ("msa", "dense"), ("msa", "sparse")]
POINTS = np.array([[0.02 * i, -0.01 * i, 0.6 + 0.01 * i] for i in range(10)])


def upu(strut: float, young: float = 2.1e9, actuator: float = 1e6) -> ps.Model:
    """A translational 3-UPU (Tsai): base joints on a 0.4 m circle, platform joints on a
    0.15 m one, each leg's base universal (tangential axis, then the one across) mirrored
    at the platform; tube struts of diameter ``strut`` and pistons of 0.6 of it."""
    legs = []
    for i in range(3):
        phi = 2 * math.pi * i / 3
        yaw = phi + math.pi / 2
        tilt = -math.atan2(0.25, 0.6)
        legs.append(f"""
[[legs]]
name = "{i + 1}"
base = {{ xyz = [{0.4 * math.cos(phi)}, {0.4 * math.sin(phi)}, 0.0], rpy = [0.0, 0.0, {yaw}] }}
attach = {{ xyz = [{0.15 * math.cos(phi)}, {0.15 * math.sin(phi)}, 0.0], rpy = [0.0, 0.0, {yaw}] }}
seed = [{tilt}, 0.0, -0.05, 0.0, {-tilt}]
chain = [
  {{ joint = "universal", axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] }},
  {{ link = [0.0, 0.0, 0.4], section = "cylinder" }},
  {{ joint = "prismatic", axis = [0.0, 0.0, 1.0], stiffness = {actuator} }},
  {{ link = [0.0, 0.0, 0.3], section = "piston" }},
  {{ joint = "universal", axes = [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]] }},
]""")
    return ps.Model.from_toml(
        f"""name = "3-UPU"
[materials.polymer]
young_modulus = {young}
shear_modulus = {young / 2.6}
[sections.cylinder]
shape = "tube"
diameter = {strut}
inner_diameter = {0.8 * strut}
[sections.piston]
shape = "circle"
diameter = {0.6 * strut}
[defaults]
material = "polymer"
"""
        + "".join(legs)
    )


def _stiffness(robot: ps.Model, method: str, solver: str | None) -> tuple[np.ndarray, np.ndarray]:
    kw = {} if solver is None else {"solver": solver}
    return robot.stiffness(POINTS, method, on_error="status", **kw)


@pytest.mark.parametrize(("method", "solver"), METHODS)
def test_the_polymer_upu_is_returned_and_right(method: str, solver: str | None) -> None:
    robot = upu(0.02)
    k, status = _stiffness(robot, method, solver)
    assert list(status) == ["ok"] * len(POINTS)
    assert 5e5 < np.linalg.cond(k[0]) < 1.2e6  # as ill-conditioned as the (9e5)
    for i in (0, 5, 9):
        exact = exact_stiffness(robot.posed_legs(POINTS[i]))
        error = np.abs(k[i] - exact).max() / np.abs(exact).max()
        assert error < BOUND, (i, error)  # VJM measured 2.2e-12 at most, the LU paths 2e-16


@pytest.mark.parametrize(
    ("strut", "young", "actuator", "returned"),
    [
        (0.05, 2.1e9, 1e6, True),
        (0.01, 2.1e9, 1e6, True),
        (0.002, 2.1e9, 1e6, False),  # every leg past the bound, and the LU disagrees
        (0.01, 7e10, 1e-9, False),
        (0.01, 2.1e9, 1e18, True),
    ],
)
def test_every_returned_stiffness_is_within_the_bound(
    strut: float, young: float, actuator: float, returned: bool
) -> None:
    """Benign to hostile legs: a row is returned only within the bound of exact arithmetic;
    the others are refused as ill-conditioned (``failed``), none for another reason."""
    robot = upu(strut, young, actuator)
    for method, solver in METHODS[:2]:
        k, status = _stiffness(robot, method, solver)
        assert (status == "ok").any() == returned, status
        assert set(status) <= {"ok", "failed"}, status
        for i in np.flatnonzero(status == "ok")[::4]:
            exact = exact_stiffness(robot.posed_legs(POINTS[i]))
            error = np.abs(k[i] - exact).max() / np.abs(exact).max()
            assert error < BOUND, (method, i, error)


def test_a_leg_the_formulations_disagree_on_is_refused_with_the_distance() -> None:
    """An actuator of 1e-25 N/m beside 10 mm struts: the condensation and the dense LU
    differ by far more than the bound, and every method refuses the leg, naming the
    reference that failed."""
    robot = upu(0.01, actuator=1e-25)
    for method, solver in METHODS:
        kw = {} if solver is None else {"solver": solver}
        with pytest.raises(ps.IllConditionedError) as refused:
            robot.stiffness(POINTS[0], method, **kw)
        message = str(refused.value)
        estimate = float(re.search(r"estimated relative error (\S+) of", message).group(1))
        assert estimate > 1e-3, message
        assert "use the chain solver" not in message, message
        if solver in ("dense", "sparse"):
            assert message.startswith("msa-chain: ") and "checked against" in message


def test_the_rust_unit_tests_model_is_this_one() -> None:
    """``stiffness/msa/confirm.rs``'s unit test reads the 20 mm model from a file (it checks
    that the bound alone flags some of its legs and that the dense LU confirms them)."""
    path = Path(__file__).parent.parent / "crates/parastiff/tests/data/polymer_3upu.toml"
    assert ps.Model.from_file(path) == upu(0.02)
