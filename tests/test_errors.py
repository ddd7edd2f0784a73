"""Every error path of the Python API: a clear exception, never a crash or a silent NaN."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

import parastiff as ps

CENTRE = [0.5, 0.5, 0.5]


def test_hierarchy() -> None:
    for exc in [
        ps.UnreachablePoseError,
        ps.SingularPoseError,
        ps.InvalidParameterError,
        ps.SingularSystemError,
    ]:
        assert issubclass(exc, ps.ParastiffError)
    assert issubclass(ps.ParastiffError, ValueError)


@pytest.mark.parametrize(
    ("point", "leg"),
    [([0.0, 0.0, 0.3], "Z"), ([0.0, 0.4, 1.0], "Y"), ([0.6, 1.0, 0.0], "X")],
)
def test_singular_pose_on_each_actuator_line(
    robot: ps.Tripteron, point: list[float], leg: str
) -> None:
    with pytest.raises(ps.SingularPoseError) as info:
        robot.stiffness(point)
    e = info.value
    assert e.leg == leg
    assert e.distance == pytest.approx(0.0, abs=1e-12)
    assert e.sin_q2 is not None and abs(e.sin_q2) <= 1e-6
    assert e.tolerance == 1e-6
    assert e.index is None
    assert f"leg {leg}" in str(e) and "1.000e-6" in str(e)
    for call in [
        lambda: robot.deflection(point, np.ones(6)),
        lambda: robot.max_deflection(point),
        lambda: robot.worst_case(point),
        lambda: robot.condition_number(point),
        lambda: robot.inverse_kinematics(point),
        lambda: robot.stiffness(point, method="msa", solver="sparse"),
    ]:
        with pytest.raises(ps.SingularPoseError):
            call()


def test_singularity_tolerance_is_respected() -> None:
    near = [1e-4, 1e-4, 0.5]  # sin q2 ≈ 1.9e-4 for leg Z
    ps.Tripteron().stiffness(near)
    with pytest.raises(ps.SingularPoseError) as info:
        ps.Tripteron(singularity_tolerance=1e-3).stiffness(near)
    assert info.value.tolerance == 1e-3


def test_unreachable(robot: ps.Tripteron) -> None:
    with pytest.raises(ps.UnreachablePoseError) as info:
        robot.stiffness([2.0, 2.0, 0.5])
    e = info.value
    assert e.leg in ("X", "Y", "Z")
    assert e.distance is not None and e.reach == 1.5 and e.inner_reach == 0.0
    assert e.distance > e.reach
    # The core prints the distance to full precision and the reachable interval.
    assert repr(e.distance) in str(e) and "reachable [0, 1.5] m" in str(e)
    # Inside the inner hole of unequal links.
    with pytest.raises(ps.UnreachablePoseError) as info:
        ps.Tripteron(link_lengths=(0.9, 0.7)).stiffness([0.05, 0.05, 0.5])
    assert info.value.leg == "Z" and info.value.inner_reach == pytest.approx(0.2)


def test_batch_error_names_the_first_bad_row(robot: ps.Tripteron) -> None:
    pts = np.array([CENTRE] * 10)
    pts[3] = [0.0, 0.0, 0.2]
    pts[7] = [5.0, 5.0, 5.0]
    with pytest.raises(ps.SingularPoseError) as info:
        robot.stiffness(pts)
    e = info.value
    assert e.index == 3 and e.failed == 2
    assert str(e).startswith("row 3 ")
    assert "out of 10" in str(e) and 'on_error="nan"' in str(e)
    pts[3] = CENTRE
    with pytest.raises(ps.UnreachablePoseError) as info2:
        robot.max_deflection(pts)
    assert info2.value.index == 7 and info2.value.failed == 1
    assert str(info2.value).startswith("row 7 of 10 (unreachable): ")
    assert (e.status, info2.value.status) == ("singular", "unreachable")


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_points(robot: ps.Tripteron, bad: float) -> None:
    with pytest.raises(ps.InvalidParameterError) as info:
        robot.stiffness([0.5, bad, 0.5])
    assert info.value.name == "y"
    pts = np.full((4, 3), 0.5)
    pts[2, 2] = bad
    with pytest.raises(ps.InvalidParameterError) as info:
        robot.deflection(pts, np.ones(6))
    assert info.value.index == 2 and info.value.name == "z"
    _, ok = robot.max_deflection(pts, on_error="nan")
    assert ok.tolist() == [True, True, False, True]


@pytest.mark.parametrize(
    "points",
    [
        [0.5, 0.5],
        [[0.5, 0.5]],
        np.zeros((2, 3, 1)),
        np.zeros((2, 4)),
        0.5,
        [],
        np.zeros((3, 0)),
    ],
)
def test_wrong_point_shapes(robot: ps.Tripteron, points: object) -> None:
    with pytest.raises(ps.InvalidParameterError) as info:
        robot.stiffness(points)
    assert info.value.name == "points"
    assert "shape" in str(info.value)


@pytest.mark.parametrize(
    "points", ["abc", [1j, 0.5, 0.5], [None, 0.5, 0.5], [[0.5, 0.5, 0.5], [0.5]], object()]
)
def test_non_numeric_points(robot: ps.Tripteron, points: object) -> None:
    with pytest.raises(ps.InvalidParameterError) as info:
        robot.stiffness(points)
    assert info.value.name == "points"


def test_wrench_errors(robot: ps.Tripteron) -> None:
    pts = np.full((4, 3), 0.5)
    with pytest.raises(ps.InvalidParameterError, match="wrench"):
        robot.deflection(pts, np.ones(5))
    with pytest.raises(ps.InvalidParameterError, match="one row per point"):
        robot.deflection(pts, np.ones((3, 6)))
    w = np.ones((4, 6))
    w[1, 4] = np.nan
    with pytest.raises(ps.InvalidParameterError, match=r"row 1") as info:
        robot.deflection(pts, w)
    assert info.value.name == "wrench"
    with pytest.raises(ps.InvalidParameterError):
        robot.deflection(pts, [np.inf, 0, 0, 0, 0, 0], on_error="nan")


@pytest.mark.parametrize("force", [0.0, -1.0, math.nan, math.inf])
def test_bad_force(robot: ps.Tripteron, force: float) -> None:
    with pytest.raises(ps.InvalidParameterError) as info:
        robot.max_deflection(CENTRE, force=force)
    assert info.value.name == "force"
    with pytest.raises(ps.InvalidParameterError):
        robot.worst_case([CENTRE], force=force, on_error="nan")


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"method": "fem"}, "method"),
        ({"method": "VJM"}, "method"),
        ({"method": "msa", "solver": "cholesky"}, "solver"),
        ({"method": "vjm", "solver": "dense"}, "solver"),
        ({"method": "vjm-fd", "solver": "sparse"}, "solver"),
        ({"method": "msa-dense", "solver": "sparse"}, "solver"),
        ({"on_error": "ignore"}, "on_error"),
    ],
)
def test_bad_names(robot: ps.Tripteron, kwargs: dict, name: str) -> None:
    with pytest.raises(ps.InvalidParameterError) as info:
        robot.stiffness(CENTRE, **kwargs)
    assert info.value.name == name
    assert "must" in str(info.value)


@pytest.mark.parametrize(
    "name",
    ["diameter", "young_modulus", "shear_modulus", "actuator_stiffness"],
)
@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, math.inf])
def test_bad_positive_parameters(name: str, value: float) -> None:
    with pytest.raises(ps.InvalidParameterError) as info:
        ps.Tripteron(**{name: value})
    assert info.value.name == name
    assert "must be finite and > 0" in str(info.value)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"link_lengths": (0.0, 0.75)}, "link_length_1"),
        ({"link_lengths": (0.75, math.nan)}, "link_length_2"),
        ({"link_lengths": (0.75,)}, "link_lengths"),
        ({"link_lengths": (0.75, 0.75, 0.75)}, "link_lengths"),
        ({"inner_diameter": 0.15}, "inner_diameter"),
        ({"inner_diameter": -0.01}, "inner_diameter"),
        ({"inner_diameter": math.nan}, "inner_diameter"),
        ({"width": 0.1}, "height"),
        ({"width": 0.1, "height": -0.1}, "height"),
        ({"width": math.inf, "height": 0.1}, "width"),
        ({"section": "hollow"}, "inner_diameter"),
        ({"section": "rectangle", "width": 0.1, "height": 0.1, "diameter": 0.1}, "diameter"),
        ({"section": "solid", "width": 0.1}, "width"),
        ({"section": "triangle"}, "section"),
        ({"elbow": 0}, "elbow"),
        ({"elbow": 2}, "elbow"),
        ({"elements_per_link": 0}, "elements_per_link"),
        ({"elements_per_link": -1}, "elements_per_link"),
        ({"singularity_tolerance": 1.0}, "singularity_tolerance"),
        ({"singularity_tolerance": -1e-9}, "singularity_tolerance"),
        ({"singularity_tolerance": math.nan}, "singularity_tolerance"),
    ],
)
def test_bad_construction(kwargs: dict, name: str) -> None:
    with pytest.raises(ps.InvalidParameterError) as info:
        ps.Tripteron(**kwargs)
    assert info.value.name == name


def test_wrong_types_raise_type_error() -> None:
    with pytest.raises(TypeError):
        ps.Tripteron(link_lengths="ab")
    with pytest.raises(TypeError):
        ps.Tripteron(diameter="0.1")
    with pytest.raises(TypeError):
        ps.Tripteron(0.75)  # keyword-only
    with pytest.raises(TypeError):
        ps.Tripteron(colour="red")


def test_errors_pickle(robot: ps.Tripteron) -> None:
    pts = np.array([CENTRE, [0.0, 0.0, 0.3]])
    with pytest.raises(ps.SingularPoseError) as info:
        robot.stiffness(pts)
    e = pickle.loads(pickle.dumps(info.value))
    assert type(e) is ps.SingularPoseError
    assert str(e) == str(info.value)
    assert (e.leg, e.index, e.failed, e.sin_q2) == ("Z", 1, 1, info.value.sin_q2)


def test_no_silent_nan_in_default_mode(robot: ps.Tripteron) -> None:
    """A near-singular but regular pose yields finite numbers; bad poses raise."""
    k = robot.stiffness([1e-5, 1e-5, 0.5])
    assert np.isfinite(k).all()
    assert np.isfinite(robot.condition_number([1e-5, 1e-5, 0.5]))
