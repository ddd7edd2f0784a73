"""One mechanism class: ``Tripteron`` and ``Model`` share the native base ``Mechanism``, whose
batch methods are written once, with one signature (``orientation=`` included).

Before: ``PyTripteron`` and ``PyModel`` each defined 11 batch methods, whose signatures had
drifted (the Tripteron's took no ``orientation=``), and the maps converted each row's status
from a name to a code of another order.
"""

from __future__ import annotations

import inspect

import numpy as np
import pytest

import parastiff as ps

BATCH_METHODS = (
    "stiffness",
    "compliance",
    "eigenvalues",
    "condition_number",
    "deflection",
    "max_deflection",
    "worst_case",
    "status",
    "inverse_kinematics",
    "posed_legs",
    "plot",
)
POINTS = np.array([[0.5, 0.5, 0.5], [0.2, 0.7, 0.4], [0.0, 0.0, 0.3], [3.0, 3.0, 3.0]])
ROBOTS = {
    "tripteron": ps.Tripteron(),
    "model": ps.Model.preset("tripteron"),
    "gough-stewart": ps.Model.preset("gough-stewart"),
}


def _points(name: str) -> np.ndarray:
    if name == "gough-stewart":
        return np.array([[0.0, 0.0, 0.8], [0.05, -0.02, 0.85], [np.nan, 0.0, 0.8]])
    return POINTS


def test_both_classes_are_mechanisms_and_define_no_batch_method_of_their_own() -> None:
    for cls in (ps.Tripteron, ps.Model):
        assert issubclass(cls, ps.Mechanism)
        for name in BATCH_METHODS:
            assert name not in vars(cls), (cls.__name__, name)
            assert getattr(cls, name) is getattr(ps.Mechanism, name)
    assert inspect.signature(ps.Tripteron.stiffness) == inspect.signature(ps.Model.stiffness)
    assert "orientation" in inspect.signature(ps.Tripteron.worst_case).parameters
    with pytest.raises(TypeError):
        ps.Mechanism()


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_codes_are_the_status_names_indices(name: str) -> None:
    robot, pts = ROBOTS[name], _points(name)
    for method in ("stiffness", "compliance", "max_deflection"):
        values, names = getattr(robot, method)(pts, on_error="status")
        again, codes = getattr(robot, method)(pts, on_error="code")
        assert codes.dtype == np.uint8 and codes.shape == (len(pts),)
        assert [ps.STATUSES[c] for c in codes] == names.tolist()
        np.testing.assert_array_equal(values, again)
    assert {ps.STATUSES[c] for c in codes} > {"ok"}  # some row failed, as the points mean
    one = robot.stiffness(pts[0], on_error="code")
    assert one[1] == 0 and isinstance(one[1], int)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_the_worst_twist_is_the_deflection_under_the_worst_force(name: str) -> None:
    robot, pts = ROBOTS[name], _points(name)
    force = 250.0
    d, u, t, codes = robot.worst_case(pts, force, twist=True, on_error="code")
    d2, u2, codes2 = robot.worst_case(pts, force, on_error="code")
    np.testing.assert_array_equal(d, d2)
    np.testing.assert_array_equal(u, u2)
    np.testing.assert_array_equal(codes, codes2)
    ok = codes == 0
    assert ok.any() and not ok.all()
    # Signed: the largest component of each direction is positive.
    big = np.take_along_axis(u[ok], np.argmax(np.abs(u[ok]), axis=1)[:, None], axis=1)
    assert np.all(big > 0)
    wrenches = np.zeros((ok.sum(), 6))
    wrenches[:, :3] = force * u[ok]
    np.testing.assert_array_equal(t[ok], robot.deflection(pts[ok], wrenches))
    # The force's own displacement along it is the worst deflection.
    along = np.einsum("ij,ij->i", t[ok, :3], u[ok])
    np.testing.assert_allclose(along, d[ok], rtol=1e-12)
    assert np.all(np.isnan(t[~ok])) and np.all(np.isnan(d[~ok]))


def test_the_tripteron_takes_the_identity_orientation_and_says_why_not_another() -> None:
    robot = ps.Tripteron()
    k = robot.stiffness(POINTS[:2])
    np.testing.assert_array_equal(robot.stiffness(POINTS[:2], orientation=np.eye(3)), k)
    per_row = np.repeat(np.eye(3)[None], 2, axis=0)
    np.testing.assert_array_equal(robot.stiffness(POINTS[:2], orientation=per_row), k)
    c, s = np.cos(0.1), np.sin(0.1)
    rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    for orientation in (rotation, np.stack([np.eye(3), rotation])):
        with pytest.raises(ps.InvalidParameterError, match="platform does not rotate") as e:
            robot.deflection(POINTS[:2], np.ones(6), orientation=orientation)
        assert e.value.name == "orientation"
    with pytest.raises(ps.InvalidParameterError, match="orientation"):
        robot.status(POINTS[:2], orientation=np.eye(2))


def test_inverse_kinematics_has_one_signature() -> None:
    robot = ps.Tripteron()
    q = robot.inverse_kinematics(POINTS[:2])
    assert q.shape == (2, 3, 4)
    np.testing.assert_array_equal(robot.inverse_kinematics(POINTS[:2], np.eye(3)), q)
    model = ps.Model.preset("tripteron")
    assert model.inverse_kinematics(POINTS[:2], None).shape == (2, 12)
