"""Regressions: a bad row of a per-row argument (wrench, orientation) is named by its row.

Before: a non-finite row of an ``(N, 6)`` wrench array failed the whole call ("must be
finite (row i)") whatever ``on_error``, although the core's ``RowStatus::Invalid`` makes such
a row invalid, as it does a non-finite point; and a per-row orientation that is no rotation
raised without saying which row. Now a non-finite wrench row is that row's ``"invalid"``
status (NaN values with ``"nan"``/``"status"``, an ``InvalidParameterError`` naming the row
with ``"raise"``); one ``(6,)`` wrench for all rows that is not finite stays an argument error;
and a bad orientation row still rejects the whole call, its message and ``index`` naming the
row. The reference for a valid row is ``numpy.linalg.solve(K, w)`` with ``K`` from
``stiffness``, not the deflection path under test.
"""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps
from parastiff import _parastiff

POINTS = np.array([[0.5, 0.5, 0.5], [0.4, 0.6, 0.5], [0.6, 0.4, 0.45], [0.3, 0.5, 0.6]])
BAD_WRENCH_ROWS = (1, 3)


def _robots() -> list[ps.Tripteron | ps.Model]:
    return [ps.Tripteron(), ps.Model.preset("tripteron")]


def _wrenches(n: int) -> np.ndarray:
    """`n` distinct finite wrenches, with NaN in row 1 and -inf in row 3."""
    w = np.cos(np.arange(6.0 * n)).reshape(n, 6) * 1e3
    w[1, 4] = np.nan
    w[3, 0] = -np.inf
    return w


def _expect_solves(robot, points: np.ndarray, wrenches: np.ndarray, t: np.ndarray) -> None:
    """Each finite row's twist solves ``K t = w`` (``K`` of its point) to 1e-9 relative."""
    for i, w in enumerate(wrenches):
        if i in BAD_WRENCH_ROWS:
            continue
        k = robot.stiffness(points[i] if points.ndim == 2 else points)
        exact = np.linalg.solve(k, w)
        assert np.abs(t[i] - exact).max() <= 1e-9 * np.abs(exact).max(), i


@pytest.mark.parametrize("robot", _robots(), ids=["tripteron", "model"])
@pytest.mark.parametrize("layout", ["per-point", "one-point"])
def test_a_non_finite_wrench_row_is_that_rows_failure(robot, layout: str) -> None:
    points = POINTS if layout == "per-point" else POINTS[0]  # (3,): M wrenches at one pose
    wrenches = _wrenches(len(POINTS))
    expected_ok = np.array([i not in BAD_WRENCH_ROWS for i in range(len(POINTS))])

    t, ok = robot.deflection(points, wrenches, on_error="nan")
    assert t.shape == (len(POINTS), 6)
    np.testing.assert_array_equal(ok, expected_ok)
    assert np.isnan(t[~expected_ok]).all()
    _expect_solves(robot, points, wrenches, t)

    t_status, status = robot.deflection(points, wrenches, on_error="status")
    assert status.tolist() == ["ok", "invalid", "ok", "invalid"]
    np.testing.assert_array_equal(t_status, t)

    with pytest.raises(ps.InvalidParameterError) as e:
        robot.deflection(points, wrenches)
    assert (e.value.index, e.value.failed, e.value.status) == (1, 2, "invalid")
    assert e.value.name == "wrench" and np.isnan(e.value.value)
    assert str(e.value).startswith("row 1 (invalid; the first of 2 failing rows out of 4)")


@pytest.mark.parametrize("robot", _robots(), ids=["tripteron", "model"])
def test_one_bad_wrench_row_raises_naming_it(robot) -> None:
    wrenches = np.ones((4, 6))
    wrenches[2, 5] = np.inf
    with pytest.raises(ps.InvalidParameterError, match=r"^row 2 of 4 \(invalid\): ") as e:
        robot.deflection(POINTS, wrenches)
    assert (e.value.index, e.value.failed, e.value.name) == (2, 1, "wrench")
    assert e.value.value == np.inf


@pytest.mark.parametrize("robot", _robots(), ids=["tripteron", "model"])
def test_bad_points_and_bad_wrenches_are_both_invalid_rows(robot) -> None:
    points = POINTS.copy()
    points[2, 1] = np.nan
    t, status = robot.deflection(points, _wrenches(len(POINTS)), on_error="status")
    assert status.tolist() == ["ok", "invalid", "invalid", "invalid"]
    assert np.isnan(t[1:]).all() and np.isfinite(t[0]).all()
    # A bad wrench at a pose that fails too: the row has the pose's status (as documented).
    points[3] = [0.0, 0.0, 0.5]  # on leg Z's actuator line: Z folds (docs/conventions.md)
    _, status = robot.deflection(points, _wrenches(len(POINTS)), on_error="status")
    assert status.tolist() == ["ok", "invalid", "invalid", "singular"]


@pytest.mark.parametrize("robot", _robots(), ids=["tripteron", "model"])
@pytest.mark.parametrize("on_error", ["raise", "nan", "status"])
def test_one_non_finite_wrench_for_all_rows_is_an_argument_error(robot, on_error: str) -> None:
    for points in (POINTS, POINTS[0]):
        with pytest.raises(ps.InvalidParameterError, match="applies to every row") as e:
            robot.deflection(points, [0.0, 0.0, np.nan, 0.0, 0.0, 0.0], on_error=on_error)
        assert e.value.name == "wrench" and e.value.index is None


# ---- orientations: a bad row rejects the whole call, named by its row ----

N = 10


def _rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _quaternion_matrix(q: np.ndarray) -> np.ndarray:
    """The matrix of the quaternion ``(x, y, z, w)`` by the textbook formula, without
    normalising: a non-unit quaternion gives a matrix that is not orthonormal."""
    x, y, z, w = q
    return np.array(
        [
            [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
        ]
    )


class _Rotations:
    """A stand-in for a scipy ``Rotation`` of many rotations: ``as_matrix()`` gives them."""

    def __init__(self, matrices: np.ndarray) -> None:
        self._m = matrices

    def as_matrix(self) -> np.ndarray:
        return self._m


def _model_points() -> tuple[ps.Model, np.ndarray]:
    m = ps.Model.preset("gough-stewart")
    ws = m.workspace
    assert ws is not None
    lo, hi = np.array(ws["min"]), np.array(ws["max"])
    return m, lo + np.linspace(0.3, 0.7, N)[:, None] * (hi - lo)


def _rpy_rows() -> np.ndarray:
    return np.stack([_parastiff.rpy_matrix([0.01 * i, -0.02 * i, 0.03 * i]) for i in range(N)])


def _quaternion_rows() -> np.ndarray:
    q = np.array([[0.01 * i, 0.02, -0.01 * i, 1.0] for i in range(N)])
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q


def _forms(bad_row: int) -> dict[str, object]:
    """The per-row orientation forms the bindings accept, each with `bad_row` not a
    rotation: an (N, 3, 3) array of rz's, rpy_matrix rows through ``as_matrix()``, and
    quaternion rows through ``as_matrix()`` (`bad_row`'s quaternion not of unit norm)."""
    matrices = np.stack([_rz(0.02 * i) for i in range(N)])
    matrices[bad_row] *= 1.01
    rpy = _rpy_rows()
    rpy[bad_row] = np.diag([1.0, 1.0, -1.0]) @ rpy[bad_row]  # a reflection, det -1
    q = _quaternion_rows()
    q[bad_row] *= 2.0
    quaternions = np.stack([_quaternion_matrix(r) for r in q])
    return {
        "matrices": matrices,
        "rpy": _Rotations(rpy),
        "quaternions": _Rotations(quaternions),
    }


def test_the_valid_forms_are_rotations() -> None:
    """The forms' good rows are accepted: the failures below come from the bad row only."""
    m, pts = _model_points()
    good = [np.stack([_rz(0.02 * i) for i in range(N)]), _rpy_rows()]
    good.append(np.stack([_quaternion_matrix(r) for r in _quaternion_rows()]))
    for rows in good:
        k = m.stiffness(pts, orientation=_Rotations(rows))
        np.testing.assert_array_equal(k, m.stiffness(pts, orientation=rows))
        np.testing.assert_array_equal(k[4], m.stiffness(pts[4], orientation=rows[4]))


@pytest.mark.parametrize("form", ["matrices", "rpy", "quaternions"])
@pytest.mark.parametrize("on_error", ["raise", "nan", "status"])
def test_a_bad_orientation_row_is_named(form: str, on_error: str) -> None:
    m, pts = _model_points()
    orientation = _forms(bad_row=7)[form]
    with pytest.raises(ps.InvalidParameterError) as e:
        m.stiffness(pts, orientation=orientation, on_error=on_error)
    message = str(e.value)
    assert message.startswith(f"row 7 of {N} (invalid): invalid parameter orientation"), message
    assert (e.value.index, e.value.failed, e.value.status) == (7, 1, "invalid")
    assert e.value.name == "orientation"
    reason = "det R = +1" if form == "rpy" else "orthonormal"
    assert reason in e.value.reason
    assert "on_error" not in message  # the whole call fails: no policy would keep rows


def test_every_method_names_the_bad_orientation_row() -> None:
    m, pts = _model_points()
    orientation = _forms(bad_row=3)["matrices"]
    calls = {
        "deflection": lambda: m.deflection(pts, np.ones(6), orientation=orientation),
        "worst_case": lambda: m.worst_case(pts, orientation=orientation),
        "inverse_kinematics": lambda: m.inverse_kinematics(pts, orientation),
        "status": lambda: m.status(pts, orientation=orientation),
    }
    for name, call in calls.items():
        with pytest.raises(ps.InvalidParameterError, match=f"^row 3 of {N} ") as e:
            call()
        assert e.value.index == 3, name


def test_several_bad_orientation_rows_name_the_first_and_count_them() -> None:
    m, pts = _model_points()
    rows = np.stack([_rz(0.02 * i) for i in range(N)])
    rows[[2, 5, 8]] = np.diag([1.0, -1.0, 1.0])  # reflections
    rows[5, 0, 0] = np.nan
    with pytest.raises(ps.InvalidParameterError) as e:
        m.stiffness(pts, orientation=rows, on_error="nan")
    assert str(e.value).startswith(f"row 2 (invalid; the first of 3 failing rows out of {N}): ")
    assert (e.value.index, e.value.failed) == (2, 3)
    assert "det R = +1" in e.value.reason and e.value.value == pytest.approx(-1.0)


def test_one_bad_orientation_for_all_rows_has_no_row() -> None:
    m, pts = _model_points()
    for orientation in (2 * np.eye(3), _Rotations(2 * np.eye(3))):
        with pytest.raises(ps.InvalidParameterError, match=r"^invalid parameter orientation") as e:
            m.stiffness(pts, orientation=orientation)
        assert e.value.index is None and "orthonormal" in e.value.reason


def test_maps_and_pose_flags_name_the_bad_orientation_row_of_all_their_points() -> None:
    """The maps (finite points only) name the row of their points; ``pose_flags`` poses only
    the finite points, and the row the core names is renumbered as a row of all the points,
    not of that subset."""
    m, pts = _model_points()
    orientation = _forms(bad_row=7)["matrices"]
    with_nan = pts.copy()
    with_nan[[1, 2]] = np.nan  # skipped by the core call: the rows after them shift by two
    calls = {
        "deflection_map": lambda: ps.deflection_map(m, pts, np.ones(6), orientation=orientation),
        "worst_case_map": lambda: ps.worst_case_map(m, pts, orientation=orientation),
        "pose_flags": lambda: ps.pose_flags(m, pts, orientation),
        "pose_flags with NaN points": lambda: ps.pose_flags(m, with_nan, orientation),
    }
    for name, call in calls.items():
        with pytest.raises(ps.InvalidParameterError) as e:
            call()
        assert str(e.value).startswith(f"row 7 of {N} (invalid): invalid parameter "), name
        assert (e.value.index, e.value.failed, e.value.name) == (7, 1, "orientation"), name
        assert "orthonormal" in e.value.reason
    orientation[[4, 9]] = np.diag([1.0, -1.0, 1.0])
    with pytest.raises(ps.InvalidParameterError) as e:
        ps.pose_flags(m, with_nan, orientation)
    assert str(e.value).startswith(f"row 4 (invalid; the first of 3 failing rows out of {N}): ")
    assert "det R = +1" in str(e.value) and e.value.index == 4
