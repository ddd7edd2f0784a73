"""Property tests (hypothesis) over random regular poses and random parameter sets."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import parastiff as ps
from conftest import HI, LO, rel_err

coord = st.floats(LO, HI, allow_nan=False, allow_infinity=False)
point = st.tuples(coord, coord, coord)
batch = st.integers(1, 12).flatmap(lambda n: arrays(np.float64, (n, 3), elements=st.floats(LO, HI)))


@st.composite
def robots(draw: st.DrawFn) -> ps.Tripteron:
    """Random Tripterons that reach the whole cube interior ``[LO, HI]³``.

    Reach: ``l1 + l2 > √2`` (the farthest interior point from an actuator line) and
    ``|l1 - l2| < LO·√2`` (the nearest one).
    """
    l1 = draw(st.floats(0.74, 0.9))
    l2 = draw(st.floats(max(0.74, l1 - 0.06), min(0.9, l1 + 0.06)))
    e = draw(st.floats(1e10, 3e11))
    kwargs: dict = {
        "link_lengths": (l1, l2),
        "young_modulus": e,
        "shear_modulus": e * draw(st.floats(0.3, 0.5)),
        "actuator_stiffness": draw(st.floats(1e5, 1e8)),
        "elbow": draw(st.sampled_from([1, -1])),
    }
    section = draw(st.sampled_from(["solid", "hollow", "rectangle"]))
    if section == "solid":
        kwargs["diameter"] = draw(st.floats(0.03, 0.3))
    elif section == "hollow":
        kwargs["diameter"] = d = draw(st.floats(0.03, 0.3))
        kwargs["inner_diameter"] = d * draw(st.floats(0.0, 0.9))
    else:
        kwargs["width"] = draw(st.floats(0.03, 0.3))
        kwargs["height"] = draw(st.floats(0.03, 0.3))
    return ps.Tripteron(**kwargs)


@settings(max_examples=60, deadline=None)
@given(robot=robots(), p=point)
def test_vjm_msa_agree_for_any_parameters(robot: ps.Tripteron, p: tuple) -> None:
    k_vjm = robot.stiffness(p, method="vjm")
    for solver in ["dense", "sparse", "chain"]:
        assert rel_err(robot.stiffness(p, method="msa", solver=solver), k_vjm) < 1e-11


@settings(max_examples=60, deadline=None)
@given(robot=robots(), pts=batch)
def test_symmetric_positive_definite(robot: ps.Tripteron, pts: np.ndarray) -> None:
    for k in robot.stiffness(pts, method="msa"):
        assert rel_err(k, k.T) < 1e-12
        np.linalg.cholesky(k)  # raises unless positive definite
        assert np.linalg.eigvalsh(k).min() > 0.0


@settings(max_examples=40, deadline=None)
@given(robot=robots(), pts=batch)
def test_batch_equals_per_point(robot: ps.Tripteron, pts: np.ndarray) -> None:
    ks = robot.stiffness(pts)
    ms = robot.max_deflection(pts, force=1000.0)
    for k, m, p in zip(ks, ms, pts):
        np.testing.assert_allclose(k, robot.stiffness(p), rtol=1e-14)
        assert abs(m - robot.max_deflection(p, force=1000.0)) <= 1e-13 * m


@settings(max_examples=40, deadline=None)
@given(
    robot=robots(),
    p=point,
    w=arrays(np.float64, 6, elements=st.floats(-1e3, 1e3)),
    scale=st.floats(-10.0, 10.0),
)
def test_deflection_is_linear(robot: ps.Tripteron, p: tuple, w: np.ndarray, scale: float) -> None:
    t = robot.deflection(p, w)
    np.testing.assert_allclose(robot.deflection(p, scale * w), scale * t, rtol=1e-9, atol=1e-18)


@settings(max_examples=40, deadline=None)
@given(
    robot=robots(),
    p=point,
    direction=arrays(np.float64, 3, elements=st.floats(-1.0, 1.0)).filter(
        lambda v: np.linalg.norm(v) > 1e-3
    ),
)
def test_max_deflection_bounds_every_force(
    robot: ps.Tripteron, p: tuple, direction: np.ndarray
) -> None:
    force = 1000.0
    u = direction / np.linalg.norm(direction)
    t = robot.deflection(p, np.concatenate([force * u, np.zeros(3)]))
    assert np.linalg.norm(t[:3]) <= robot.max_deflection(p, force=force) * (1 + 1e-9)


@settings(max_examples=40, deadline=None)
@given(robot=robots(), p=point)
def test_stiffer_material_is_stiffer(robot: ps.Tripteron, p: tuple) -> None:
    params = robot.params
    params["young_modulus"] *= 2.0
    params["shear_modulus"] *= 2.0
    stiffer = ps.Tripteron(**params)
    assert stiffer.max_deflection(p) < robot.max_deflection(p)


@settings(max_examples=40, deadline=None)
@given(robot=robots())
def test_params_round_trip(robot: ps.Tripteron) -> None:
    assert ps.Tripteron(**robot.params) == robot
    assert eval(repr(robot), {"Tripteron": ps.Tripteron}) == robot


_COORD = st.one_of(
    st.floats(-0.5, 2.0, allow_nan=False),
    st.sampled_from([0.0, 1.0, float("nan"), float("inf")]),
)


@settings(max_examples=200, deadline=None)
@given(pts=st.lists(st.tuples(_COORD, _COORD, _COORD), min_size=1, max_size=8))
def test_status_is_what_each_pose_raises(robot: ps.Tripteron, pts: list) -> None:
    """The core's per-row status equals the class of the error of the single-pose call, and
    the ``on_error="nan"`` mask is the ``"ok"`` rows."""
    arr = np.array(pts, dtype=float)
    status = robot.status(arr)
    kinds = {
        "unreachable": ps.UnreachablePoseError,
        "singular": ps.SingularPoseError,
        "invalid": ps.InvalidParameterError,
    }
    for p, s in zip(arr, status):
        if s == "ok":
            assert np.isfinite(robot.stiffness(p)).all()
        else:
            with pytest.raises(kinds[s]):
                robot.stiffness(p)
    _, ok = robot.max_deflection(arr, on_error="nan")
    assert ok.tolist() == [s == "ok" for s in status]
